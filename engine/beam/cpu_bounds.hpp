// The beam pass's CPU bound sources (BoundSource::Cpu, CpuTriangle): every pair's bounding polygon from the shared
// beam_bound code on all cores, and for CpuTriangle one enclosing triangle per pair that can be hit, compacted.
#pragma once

#include "beam/beam_pass.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace nlbt {

// A triangle in atlas pixels that holds the convex polygon `poly` (ω1, ω2 corners) placed by `region`, every
// corner at least margin_px inside each of its edges: the smallest of the four right triangles whose legs run
// along the polygon's pixel box grown by the margin. All three corners at one point when poly has no area.
// `box`, when given, gets the polygon's pixel box grown by the margin (lo.xy, hi.xy), which holds every pixel
// centre within margin_px of the polygon too.
std::array<glm::vec2, 3> beam_enclosing_triangle(const glsl::BeamPoly& poly, const glsl::BeamRegion& region,
                                                 float margin_px, glm::vec4* box = nullptr);

// A convex polygon of three or four corners in atlas pixels that holds `poly` likewise (every corner at least
// margin_px inside each of its edges): poly itself where it has four corners or fewer, else brought down to four by
// extending edges (glsl::beam_poly_reduce, which covers what it removes), each edge then moved out by the margin.
// Returns its corner count, counter-clockwise in `corners`; 0 where poly cannot be brought to four corners inside the
// base, or a corner is so flat that moving its edges out would throw it far: the enclosing triangle serves then.
// Drawn as one or two triangles it rasterizes about half the enclosing triangle's fragments at the paper's scale.
int beam_enclosing_polygon(const glsl::BeamPoly& poly, const glsl::BeamRegion& region, float margin_px,
                           std::array<glm::vec2, 4>& corners);

// Pixel centres (i + ½, j + ½) of a width × height target inside the triangle, edges included: the fragments
// a rasterizer generates for it, up to centres within its sub-pixel snapping of an edge. CpuTriangle's bounding_px.
uint64_t triangle_pixel_count(const std::array<glm::vec2, 3>& t, uint32_t width, uint32_t height);

struct CpuBoundJob {
    unsigned mode = NLBT_BOUND_TIGHT;
    bool quick = false;              // BeamDraw::quick
    float margin_px = 0.0f;          // CpuTriangle: the triangles hold the polygons grown by this
    float shrink = 1.0f;             // BeamDraw::shrink (test hook), applied before the enclosing triangle
    bool polygons = false;           // keep every pair's polygon
    bool triangles = false;          // enclosing triangles (CpuTriangle)
    bool count_pixels = false;       // triangles: count their fragments per beam
    uint32_t width = 0, height = 0;  // the target, for the pixel counts
    // Triangles, `tight`: pairs whose polygon's grown box holds at most this many pixel centres each way become
    // boxes of at most NLBT_PAIR_SMALL_BOX² pixels for the compute raster instead of triangles (0: none;
    // BeamDraw::compute_small).
    uint32_t small_box_px = 0;
    // The draws bounded: `draws` of them from `first_draw` (the default: all).
    size_t first_draw = 0, draws = SIZE_MAX;
};

// The beam pass's shader variant of a beam: its kind (NLBT_BEAM_C0, _S3, _BUMP: the synthetic field), or
// kMappedVariant for normal-mapped bump beams, whose rays come from the direction atlas (that variant computes no
// field: every branch runs on llvmpipe, taken or not).
constexpr uint32_t kPassVariants = 4, kMappedVariant = 3;
inline uint32_t pass_variant(const glsl::BeamInfo& b) {
    if (b.info.x == NLBT_BEAM_BUMP && (b.info.y & NLBT_BEAM_FLAG_MAPPED) != 0u) return kMappedVariant;
    return std::min(b.info.x, uint32_t(NLBT_BEAM_BUMP));
}

struct CpuBounds {
    std::vector<glsl::BeamPairPoly> polygons;  // job.polygons: per pair of the job's draws, in draw order
    // job.triangles: kTriangleVec4s vec4 per pair with a non-empty polygon, in draw order: (corner 0, corner 1),
    // (corner 2, the scene triangle's index as float bits, 0), the polygon's grown pixel box (lo, hi): the
    // fragment stage discards what lies outside the box before any ray math. Pairs no ray can hit are left out.
    static constexpr size_t kTriangleVec4s = 3;
    std::vector<glm::vec4> triangles;
    // Per draw of the batch: its first entry of `triangles` (pairs) and their count (0 outside the job's draws).
    std::vector<uint32_t> draw_first, draw_count;
    std::vector<uint64_t> pixels;       // per beam: the fragments of its triangles and boxes (count_pixels)
    size_t quick = 0, quick_empty = 0;  // pairs decided by the quick bound: drawn from it, or not drawn
    // job.small_box_px: boxes (beam, triangle | NLBT_PAIR_TRIANGLE_* side rule, x0 | y0 << 16, w | h << 8) for
    // passes/beam_small.glsl, grouped by shader variant (pass_variant: box_first, box_count), and how many pairs they
    // came from.
    std::vector<glm::uvec4> boxes;
    uint32_t box_first[kPassVariants] = {}, box_count[kPassVariants] = {};
    size_t boxed = 0;
};

// Bounds of every pair of the batch on all cores; work is handed out in blocks of pairs as threads free up, and
// every result has its fixed place, so the output does not depend on the thread count.
CpuBounds compute_cpu_bounds(const BeamBatch& batch, const CpuBoundJob& job);

}  // namespace nlbt
