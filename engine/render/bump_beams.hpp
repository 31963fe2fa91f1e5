// The beams of a normal-mapped mirror for one frame (§4.3.2): the direction pass's record of a whole beam, and the
// sub-beams that BeamOptions::bump_split cuts it into.
#pragma once

#include <nlbt/scene.hpp>
#include "beam_tree/beam_tree.hpp"
#include "bt/bt_bump.hpp"
#include "shared/beam_pass.h"
#include "shared/bump.glsl"

#include <vector>

namespace nlbt {

// A mirror draw's bump data: its BT mesh and BtBump in object space, the draw that places them this frame.
struct BumpSurface {
    const BtMesh* bt = nullptr;
    const BtBump* bump = nullptr;
    const DrawItem* draw = nullptr;
    float scale = 1.0f;  // the material's normal scale
};

// The direction pass's record of tree beam `tb` drawn whole (its smooth normals' field, axis (0, 0, 1)), as batch
// beam `index` in `region`.
glsl::BumpBeam whole_bump_record(const TreeBeam& tb, const glsl::BeamRegion& region, const BumpSurface& surface,
                                 uint32_t index);

// The subdivision level (k = 2^level) a beam of BT triangle `triangle` is split at: the coarsest whose sub-beams are
// perturbed by at most target_radians (twice the largest cone half-angle), within the finest whose sub-triangles
// keep legs of at least 4 atlas texels (region legs `leg_texels`).
int bump_split_level(const BtBump& bump, size_t triangle, float target_radians, int leg_texels);

struct SubBeams {
    std::vector<glsl::BeamInfo> beams;      // glsl::beam_prepare'd, kind NLBT_BEAM_BUMP | NLBT_BEAM_MAPPED
    std::vector<glsl::BeamRegion> regions;  // each the sub-triangle of the beam's region
    std::vector<glsl::BumpBeam> records;    // the direction pass's, their axis.w = first_index + k
};

// Tree beam tb cut into the k x k sub-beams of `level` (bt_bump.hpp's split_corners order), to be batch beams
// first_index, first_index + 1, ...: each a C0 beam whose corner directions are tb's C0 rays reflected about its cone
// axis instead of the smooth normal, bounded by δ = 2β of its cone. Appended to `out`.
void append_sub_beams(const TreeBeam& tb, const glsl::BeamRegion& region, const BumpSurface& surface, int level,
                      uint32_t first_index, SubBeams& out);

}  // namespace nlbt
