// Per-beam culling (§4.7.1): conservative against ray casts through every beam, and it removes what is behind.
#include "tree_fixtures.hpp"

#include "shared/beam_prepare.glsl"
#include "shared/beam_ray.glsl"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace nlbt::test {
namespace {

std::vector<glm::vec3> omega_samples(std::mt19937& rng, int n) {
    std::vector<glm::vec3> out = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, glm::vec3(1.0f / 3.0f)};
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    while (int(out.size()) < n) {
        float a = u(rng), b = u(rng);
        if (a + b > 1.0f) a = 1.0f - a, b = 1.0f - b;
        out.push_back({a, b, 1.0f - a - b});
    }
    return out;
}

glm::vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    return glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
}

TEST_CASE("culling is conservative: every draw a sampled ray of a beam hits is in the beam's list") {
    std::mt19937 rng(2024);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    size_t hits = 0, beams = 0, kept_pairs = 0, pairs = 0, hit_pairs = 0;
    size_t mutant_misses[2] = {0, 0};
    for (int scene_index = 0; scene_index < 12; ++scene_index) {
        CAPTURE(scene_index);
        TestScene s;
        const int shape = scene_index % 3;
        const glm::mat4 at = trs(glm::vec3(0.0f), random_unit(rng), 3.0f * u(rng));
        if (shape == 0) s.add("mirror", sphere_primitive(1.0f, 6, 12), SurfaceKind::Mirror, at);
        if (shape == 1)
            s.add("mirror", grid_primitive(3), SurfaceKind::Mirror, at * trs({}, {0, 1, 0}, 0.0f, {1.5f, 1.5f, 1.0f}));
        if (shape == 2)
            s.add("mirror", cap_primitive(1.5f, 0.9f, 4, 10, scene_index % 2 == 0), SurfaceKind::Mirror, at);
        for (int o = 0; o < 24; ++o) {
            const glm::vec3 pos = random_unit(rng) * (1.8f + 4.0f * u(rng));
            const float size = o < 12 ? 0.05f + 0.2f * u(rng) : 0.25f + 0.9f * u(rng);
            Primitive p = o % 2 == 0 ? box_primitive() : sphere_primitive(1.0f, 5, 8);
            s.add("object " + std::to_string(o), p, SurfaceKind::Diffuse,
                  trs(pos, random_unit(rng), 3.0f * u(rng), glm::vec3(size, size * (0.5f + u(rng)), size)));
        }
        // Looking at the mirror from a random side (a one-sided planar mirror or cap from its front).
        glm::vec3 view_dir = random_unit(rng);
        if (shape != 0) {
            const glm::vec3 n = glm::normalize(glm::mat3(at) * glm::vec3(0, 0, 1));
            if (glm::dot(view_dir, n) < 0.3f) view_dir = glm::normalize(view_dir + 1.3f * n);
        }
        s.look_at(view_dir * (5.0f + 2.0f * u(rng)), glm::vec3(0.0f), 0.9f);
        const SceneFrame frame = s.frame();
        std::vector<std::vector<glm::vec3>> tris;
        for (const DrawItem& d : frame.draws) tris.push_back(world_triangles(s.scene(), d));

        BeamTreeOptions o;
        o.parameterization = Parameterization(scene_index % 3);
        o.bump_delta = 0.2f;
        o.bump_frequency = 2.0f;
        auto tree = build_beam_tree(s.scene(), frame, s.interfaces(frame), o);
        REQUIRE(tree.has_value());
        CAPTURE(tree->stats.candidates);
        CAPTURE(tree->stats.back_facing);
        CAPTURE(tree->stats.outside_parent);
        CAPTURE(tree->stats.degenerate);
        CAPTURE(frame.camera.world[3].z);
        REQUIRE(!tree->beams.empty());
        for (size_t b = 0; b < tree->beams.size(); ++b) {
            const TreeBeam& beam = tree->beams[b];
            const auto list = tree->draws_of(b);
            const std::set<uint32_t> kept(list.begin(), list.end());
            // Mutants the check must catch: the cone's apex not pulled back from the base's centroid, and
            // the cone narrowed to half its angle.
            glsl::BeamInfo at_base = beam.info, narrow = beam.info;
            at_base.cone_apex = glm::vec4(
                (glm::vec3(beam.info.base[0]) + glm::vec3(beam.info.base[1]) + glm::vec3(beam.info.base[2])) / 3.0f,
                beam.info.cone_apex.w);
            narrow.cone_apex.w *= 0.5f;
            CHECK(kept.count(uint32_t(beam.draw)) == 0);  // never its own reflector
            std::set<uint32_t> hit;
            for (glm::vec3 w : omega_samples(rng, 150)) {
                const glsl::BeamRay r = glsl::beam_ray(beam.info, w);
                for (size_t d = 0; d < frame.draws.size(); ++d) {
                    if (int(d) == beam.draw) continue;
                    for (size_t t = 0; t < tris[d].size(); t += 3) {
                        if (!glsl::beam_intersect(r, tris[d][t], tris[d][t + 1], tris[d][t + 2]).hit) continue;
                        hits += 1;
                        hit.insert(uint32_t(d));
                        const DrawItem& di = frame.draws[d];
                        const glm::vec3 c = 0.5f * (di.world_bounds.min + di.world_bounds.max);
                        const float rad = 0.5f * glm::length(di.world_bounds.max - di.world_bounds.min);
                        mutant_misses[0] += glsl::beam_cone_meets_sphere(at_base, c, rad) ? 0 : 1;
                        mutant_misses[1] += glsl::beam_cone_meets_sphere(narrow, c, rad) ? 0 : 1;
                        if (kept.count(uint32_t(d)) == 0) {
                            FAIL_CHECK("beam " << b << " ray at ω (" << w.x << ", " << w.y << ") hits draw " << d
                                               << ", which its culling removed");
                        }
                        break;
                    }
                }
            }
            beams += 1;
            kept_pairs += kept.size();
            hit_pairs += hit.size();
            pairs += frame.draws.size() - 1;
        }
        CHECK(tree->stats.draw_pairs == tree->beams.size() * (frame.draws.size() - 1));
    }
    MESSAGE("culling: " << beams << " beams, " << hits << " ray hits checked; (beam, draw) pairs " << pairs << ", kept "
                        << kept_pairs << ", hit by a sample " << hit_pairs
                        << "; hits missed by mutants: apex at the base " << mutant_misses[0] << ", half angle "
                        << mutant_misses[1]);
    CHECK(hits > 5000);
    // The cone is loose (its apex sits far behind small bases), so even these mutants miss little.
    CHECK(mutant_misses[0] + mutant_misses[1] > 2);
    CHECK(kept_pairs < pairs * 8 / 10);  // it does cull
}

TEST_CASE("culling removes objects behind a planar mirror and keeps those in front of it") {
    TestScene s;
    s.add("mirror", grid_primitive(2), SurfaceKind::Mirror, trs({}, {0, 1, 0}, 0.0f, {2.0f, 2.0f, 1.0f}));
    const int behind = s.add("behind", box_primitive(), SurfaceKind::Diffuse,
                             trs({0.3f, 0.0f, -3.0f}, {1, 0, 0}, 0.0f, glm::vec3(0.5f)));
    const int far_behind =
        s.add("far behind", sphere_primitive(1.0f, 5, 8), SurfaceKind::Diffuse, trs({-2.0f, 1.0f, -8.0f}));
    const int front = s.add("in front", box_primitive(), SurfaceKind::Diffuse,
                            trs({0.0f, 0.4f, 2.5f}, {1, 0, 0}, 0.0f, glm::vec3(0.3f)));
    const int aside = s.add("beside the camera", sphere_primitive(1.0f, 5, 8), SurfaceKind::Diffuse,
                            trs({8.0f, 0.0f, 6.0f}, {1, 0, 0}, 0.0f, glm::vec3(0.5f)));
    s.look_at({0.5f, 0.3f, 6.0f}, {0.0f, 0.0f, 0.0f}, 0.7f);
    const SceneFrame frame = s.frame();
    const auto draw_of = [&](int node) {
        for (size_t d = 0; d < frame.draws.size(); ++d)
            if (frame.draws[d].node == node) return uint32_t(d);
        return uint32_t(~0u);
    };
    auto tree = build_beam_tree(s.scene(), frame, s.interfaces(frame), {});
    REQUIRE(tree.has_value());
    REQUIRE(tree->beams.size() == 8);
    int front_kept = 0;
    for (size_t b = 0; b < tree->beams.size(); ++b) {
        for (uint32_t d : tree->draws_of(b)) {
            CHECK(d != draw_of(behind));
            CHECK(d != draw_of(far_behind));
            CHECK(d != draw_of(aside));
            front_kept += d == draw_of(front) ? 1 : 0;
        }
    }
    CHECK(front_kept > 0);
    const BeamTreeStats& st = tree->stats;
    MESSAGE("planar mirror: (beam, draw) pairs " << st.draw_pairs << ", kept " << st.draw_pairs_kept
                                                 << "; (beam, triangle) pairs " << st.triangle_pairs << ", kept "
                                                 << st.triangle_pairs_kept);
    CHECK(st.draw_pairs == 8 * 4);
    CHECK(st.draw_pairs_kept == size_t(front_kept));
    size_t others = 0;
    for (const DrawItem& d : frame.draws)
        if (d.node != frame.draws[0].node) others += s.scene().meshes[size_t(d.mesh)].primitives[0].triangle_count();
    CHECK(st.triangle_pairs == 8 * others);
    CHECK(st.triangle_pairs_kept == size_t(front_kept) * 12);
}

}  // namespace
}  // namespace nlbt::test
