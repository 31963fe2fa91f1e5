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

// A mirror draw's bump data: its BT mesh and BtBump in object space, the draw that places them this frame, and its
// normal map as the direction pass reads it.
struct BumpSurface {
    const BtMesh* bt = nullptr;
    const BtBump* bump = nullptr;
    const DrawItem* draw = nullptr;
    float scale = 1.0f;  // the material's normal scale
    const SceneImage* image = nullptr;
    const SceneTexture* texture = nullptr;
};

// The direction pass's record of tree beam `tb` drawn whole (its smooth normals' field, axis (0, 0, 1)), as batch
// beam `index` in `region`.
glsl::BumpBeam whole_bump_record(const TreeBeam& tb, const glsl::BeamRegion& region, const BumpSurface& surface,
                                 uint32_t index);

struct SubBeams {
    std::vector<glsl::BeamInfo> beams;      // glsl::beam_prepare'd, kind NLBT_BEAM_BUMP | NLBT_BEAM_MAPPED
    std::vector<glsl::BeamRegion> regions;  // each the sub-triangle of the beam's region
    std::vector<glsl::BumpBeam> records;    // the direction pass's, their owner.x their index here (the caller
                                            // renumbers them as batch beams)
};

// Tree beam tb cut into sub-beams, appended to `out`: the whole BT triangle, or where its δ exceeds target_radians
// its four midpoint children, and so on, down to legs of at least 3 atlas texels (k = 16 at most).
//
// The rays are the whole beam's (C0 followed by the map's normals, as with one record of whole_bump_record): the
// direction pass casts, at each texel centre of the region, the smooth C0 ray reflected about the perturbed normal
// instead of the smooth one. Each sub-beam is the C0 beam of the least-squares linear field of the rays it owns (or,
// where that has no solution, of those rays at its corners), a field fitted to the map, and its δ is the largest
// angle, over the texel centres it owns, between the texel's ray and its C0 ray, as
// the CPU computes both (the direction pass filters the map in float like sample_texture, so the two agree to
// rounding), plus a margin for that rounding. Where the map is smooth at the sub-beam's scale the fit's error is of
// second order in its size: a sub-beam a tenth of a bump wide is perturbed by a fraction of a degree, where the
// map's own tilt turns rays by up to twice its angle.
//
// `parent` (optional): tb's BeamInfo with only a cone test left (NLBT_BEAM_FLAG_NO_CONE), the Eq. 6 cone of all its
// region's texel rays (NLBT_BEAM_FLAG_WIDE_CONE where they spread too far): whatever it cannot reach, none of the
// sub-beams can.
void append_sub_beams(const TreeBeam& tb, const glsl::BeamRegion& region, const BumpSurface& surface,
                      float target_radians, int leg_texels, SubBeams& out, glsl::BeamInfo* parent = nullptr);

}  // namespace nlbt
