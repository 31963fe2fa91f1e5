// Per-beam object culling (§4.7.1): draws whose world bounding sphere meets the beam's bounding cone (Eq. 6)
// and reaches in front of its base plane.
#include "beam_tree/beam_tree_impl.hpp"

#include "shared/beam_prepare.glsl"

namespace nlbt::beam_tree_detail {
namespace {

// Eq. 6's cone reaches back from the base to its apex, behind the reflector (for a planar mirror, to
// near the virtual eye), so it keeps objects behind the mirror. Every ray, though, starts within µb of
// the base plane (the origins' offset bound, 0 for C0 and bump) and goes to the side nb points to (the
// clamp keeps every direction, S3 control directions included, above Πb; bump beams with a valid
// extremal cone stay inside it). So a sphere wholly more than µb behind the base plane cannot be hit.
bool behind_base(const glsl::BeamInfo& info, glm::vec3 centre, float radius) {
    if ((info.info.y & NLBT_BEAM_FLAG_NO_CONE) != 0u) return false;
    const glm::vec3 p1 = glsl::beam_xyz(info.base[0]);
    const float h = glm::dot(centre - p1, glsl::beam_xyz(info.normal));
    const float slack = 1e-5f * (glm::length(p1) + glm::length(centre) + radius);
    return h < -(radius + info.offsets.x + slack);
}

}  // namespace

void cull_level(BeamTree& tree, const BeamLevel& level, const SceneFrame& frame,
                const std::vector<size_t>& draw_triangles) {
    // Spheres around the world boxes: the box's centre and half its diagonal.
    std::vector<glm::vec4> spheres(frame.draws.size());
    for (size_t d = 0; d < frame.draws.size(); ++d) {
        const Aabb& b = frame.draws[d].world_bounds;
        spheres[d] = b.empty() ? glm::vec4(0.0f, 0.0f, 0.0f, -1.0f)
                               : glm::vec4(0.5f * (b.min + b.max), 0.5f * glm::length(b.max - b.min));
    }
    for (int i = level.first; i < level.first + level.count; ++i) {
        TreeBeam& beam = tree.beams[size_t(i)];
        beam.cull_begin = uint32_t(tree.culled_draws.size());
        for (size_t d = 0; d < frame.draws.size(); ++d) {
            // The reflector itself: its beams start on it (see build_beam_tree). A beam inside its
            // refractor sees the far side, so keeps it.
            if (int(d) == beam.draw && beam.medium != beam.interface) continue;
            tree.stats.draw_pairs += 1;
            tree.stats.triangle_pairs += draw_triangles[d];
            if (spheres[d].w < 0.0f) continue;  // nothing to draw
            if (!beam_may_reach(beam.info, glm::vec3(spheres[d]), spheres[d].w)) continue;
            tree.culled_draws.push_back(uint32_t(d));
            tree.stats.draw_pairs_kept += 1;
            tree.stats.triangle_pairs_kept += draw_triangles[d];
        }
        beam.cull_count = uint32_t(tree.culled_draws.size()) - beam.cull_begin;
    }
}

}  // namespace nlbt::beam_tree_detail

namespace nlbt {

bool beam_may_reach(const glsl::BeamInfo& info, glm::vec3 centre, float radius) {
    return glsl::beam_cone_meets_sphere(info, centre, radius) && !beam_tree_detail::behind_base(info, centre, radius);
}

}  // namespace nlbt
