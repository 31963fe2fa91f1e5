// Per-beam object culling (§4.7.1): draws whose world bounding sphere meets the beam's bounding cone (Eq. 6)
// and reaches in front of its base plane.
#include "beam_tree/beam_tree_impl.hpp"

#include "shared/beam_prepare.glsl"

namespace nlbt::beam_tree_detail {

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
            if (!glsl::beam_may_reach(beam.info, glm::vec3(spheres[d]), spheres[d].w)) continue;
            tree.culled_draws.push_back(uint32_t(d));
            tree.stats.draw_pairs_kept += 1;
            tree.stats.triangle_pairs_kept += draw_triangles[d];
        }
        beam.cull_count = uint32_t(tree.culled_draws.size()) - beam.cull_begin;
    }
}

}  // namespace nlbt::beam_tree_detail
