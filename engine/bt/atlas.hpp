// The BT texture's layout (§4.4): one triangular region per BT triangle, two to a square cell.
#pragma once

#include "core/error.hpp"

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace nlbt {

struct AtlasOptions {
    int width = 2048;  // texels
    int height = 2048;
    // Texels between a region's triangle and anything else, measured along the axes (so along the
    // diagonal too: bilinear filtering reads the 2x2 texels around a point, up to one texel away
    // in x and in y). At least 1.
    int guard_texels = 1;
    int min_leg_texels = 4;  // a region's triangle legs are at least this long, or the atlas is too small
};

// Texel space: x right, y down, texel (i, j) covers [i, i+1) x [j, j+1), its centre at (i+0.5, j+0.5).
//
// A square cell of `size` texels holds two right isosceles triangles with legs of `leg` texels:
// the first with its right angle at the cell's top-left (inset by the guard band), the second at
// the bottom-right. A BT triangle's barycentrics (1,0,0), (0,1,0), (0,0,1) land on corner[0] (the
// right angle) and the ends of its x and y legs, so texel and barycentric are an affine map apart
// and the beam pass can render the base triangle straight into its region. The layout is
// right-angled whatever the BT triangle's shape: the texel density along its sides differs, which
// the beam's resolution absorbs. The beam pass must not cull by winding.
struct AtlasRegion {
    int x = 0, y = 0;     // the cell's top-left texel
    int size = 0;         // the cell's side
    int leg = 0;          // the triangle's legs
    int guard = 1;        // the guard band
    bool second = false;  // the triangle at the cell's bottom-right
    std::array<glm::vec2, 3> corner{};

    glm::vec2 texel_of(glm::vec3 bary) const { return bary.x * corner[0] + bary.y * corner[1] + bary.z * corner[2]; }
    glm::vec3 bary_of(glm::vec2 texel) const;
    // The triangle grown by the guard band in x and y (a Minkowski sum with a square): the texels
    // whose centres lie inside it belong to this region. The beam pass covers them (rendering its
    // base triangle enlarged to this, barycentrics extrapolated), so a bilinear lookup anywhere in
    // the triangle reads only this beam's picture.
    bool owns_texel(int i, int j) const;
    std::array<glm::vec2, 3> guarded_corners() const;
};

struct AtlasLayout {
    int width = 0, height = 0;
    int cell = 0;  // side of a cell in texels
    int leg = 0;   // legs of every region's triangle
    int guard = 0;
    std::vector<AtlasRegion> regions;  // per BT triangle

    // Normalised texture coordinates (0..1, v down like the texels) of a point of BT triangle t.
    glm::vec2 uv_of(size_t triangle, glm::vec3 bary) const {
        return regions[triangle].texel_of(bary) / glm::vec2(float(width), float(height));
    }
    // The region whose guarded triangle holds texel (i, j), or -1 (a gap between regions).
    int owner_of_texel(int i, int j) const;
};

// Lays out triangle_count regions with the largest cell that fits the atlas. Errors (InvalidInput):
// a non-positive size, a guard band below 1, and an atlas too small for the count, whose message
// gives the smallest square atlas that fits.
Result<AtlasLayout> layout_atlas(size_t triangle_count, const AtlasOptions& options);

}  // namespace nlbt
