// Geometry LOD (§4.7.2): per primitive a chain of index buffers over its own vertices, and the choice of a
// level for one (beam, object) pair from how large the object's bounding box projects onto the beam.
//
// The levels share the primitive's vertex arrays, so a deforming or animated mesh keeps its chain without a
// rebuild: only the vertices move. Each level carries its geometric error, an object-space distance: the largest
// distance from a vertex of the full mesh to the level's surface (and no less than meshoptimizer's own estimate),
// measured on the pose the chain was built from.
// A level is chosen when that error, times the texels per world unit of the object's projection onto the beam,
// stays within a budget in texels: the coarser the beam sees the object, the coarser its geometry.
#pragma once

#include <nlbt/scene.hpp>

#include <cstdint>
#include <vector>

namespace nlbt {

struct LodLevel {
    std::vector<uint32_t> indices;  // 3 per triangle, into the primitive's vertices
    float error = 0.0f;             // object space; 0 for level 0, the primitive's own triangles
    size_t triangle_count() const { return indices.size() / 3; }
};

struct LodChain {
    // levels[0] is the primitive's own index buffer; each next level has fewer triangles and an error no smaller.
    std::vector<LodLevel> levels;
};

struct LodOptions {
    float ratio = 0.5f;         // each level aims at this fraction of the previous level's triangles
    size_t min_triangles = 16;  // no level aims below this many triangles
    int max_levels = 10;        // level 0 included
};

// Builds the chain of `prim` (its current positions). A level that would not drop at least a tenth of the
// previous level's triangles ends the chain, so a mesh that cannot be simplified keeps level 0 alone.
LodChain build_lod_chain(const Primitive& prim, const LodOptions& options = {});

// The coarsest level whose error, in texels, is within max_error_px: error × world_scale × texels_per_unit.
// texels_per_unit ≤ 0 or not finite (no usable projection) gives level 0.
int select_lod(const LodChain& chain, float world_scale, float texels_per_unit, float max_error_px);

// The largest factor by which `world` (its upper 3×3) stretches a length.
float max_scale(const glm::mat4& world);

}  // namespace nlbt
