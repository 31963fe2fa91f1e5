// The Fig. 1 sample scene: counts at both scales, every frame's deformation, no hidden state.
#include "scenes/dynamic_scene.hpp"
#include "mesh_checks.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace nlbt {
namespace {

using samples::MirrorTeapotScene;
using samples::SceneScale;

float max_displacement(const Primitive& a, const Primitive& b) {
    float d = 0.0f;
    for (size_t v = 0; v < a.positions.size(); ++v) d = std::max(d, glm::distance(a.positions[v], b.positions[v]));
    return d;
}

void check_primitive(const Primitive& p) {
    REQUIRE(p.normals.size() == p.positions.size());
    for (size_t v = 0; v < p.positions.size(); ++v) {
        REQUIRE(std::isfinite(p.positions[v].x + p.positions[v].y + p.positions[v].z));
        REQUIRE(std::abs(glm::length(p.normals[v]) - 1.0f) < 1e-4f);
        REQUIRE(glm::all(glm::greaterThanEqual(p.positions[v], p.bounds.min)));
        REQUIRE(glm::all(glm::lessThanEqual(p.positions[v], p.bounds.max)));
    }
    for (uint32_t i : p.indices) REQUIRE(i < p.positions.size());
}

TEST_CASE("mirror teapot scene: triangle counts at both scales") {
    const MirrorTeapotScene small = samples::build_mirror_teapot_scene({SceneScale::Small});
    const MirrorTeapotScene paper = samples::build_mirror_teapot_scene({SceneScale::Paper});
    std::printf(
        "[scene] small: %zu triangles; paper: %zu triangles (teapot %zu, creature %zu, %zu butterflies of %zu)\n",
        small.triangle_count(), paper.triangle_count(),
        paper.scene.meshes[size_t(paper.teapot_mesh)].primitives[0].triangle_count(),
        paper.scene.meshes[size_t(paper.creature_mesh)].primitives[0].triangle_count(), paper.butterflies.size(),
        paper.scene.meshes[size_t(paper.butterfly_meshes[0])].primitives[0].triangle_count());
    CHECK(small.triangle_count() > 2000);
    CHECK(small.triangle_count() < 6000);
    CHECK(std::abs(double(paper.triangle_count()) - 78100.0) < 0.02 * 78100.0);  // Table 3: 78.1K
    for (const MirrorTeapotScene* s : {&small, &paper}) {
        CHECK(s->scene.materials[size_t(s->scene.meshes[size_t(s->teapot_mesh)].primitives[0].material)].kind() ==
              SurfaceKind::Mirror);
        CHECK(s->scene.cameras.size() == 1);
        CHECK(s->scene.lights.size() == 1);
        CHECK(s->scene.images.size() == 1);
        const Material& floor =
            s->scene.materials[size_t(s->scene.meshes[size_t(s->floor_mesh)].primitives[0].material)];
        CHECK(floor.base_color_texture == 0);
        CHECK(floor.kind() == SurfaceKind::Diffuse);
        for (const Mesh& m : s->scene.meshes)
            for (const Primitive& p : m.primitives) check_primitive(p);
        // The creature is closed: capped tubes.
        const test::EdgeReport creature =
            test::edge_report(s->scene.meshes[size_t(s->creature_mesh)].primitives[0].indices);
        CHECK(creature.boundary_edges == 0);
        CHECK(creature.non_manifold_edges == 0);
        CHECK(creature.inconsistent_edges == 0);
    }
}

TEST_CASE("mirror teapot scene: the creature and the butterflies deform every frame; the rest stands") {
    MirrorTeapotScene s = samples::build_mirror_teapot_scene({SceneScale::Small});
    const Scene before = s.scene;
    samples::update_mirror_teapot_scene(s, 0.37f);
    const auto prim = [](const Scene& sc, int mesh) -> const Primitive& {
        return sc.meshes[size_t(mesh)].primitives[0];
    };
    CHECK(max_displacement(prim(before, s.creature_mesh), prim(s.scene, s.creature_mesh)) > 0.1f);
    CHECK(glm::distance(before.nodes[size_t(s.creature_node)].translation,
                        s.scene.nodes[size_t(s.creature_node)].translation) > 0.5f);
    for (size_t b = 0; b < s.butterflies.size(); ++b) {
        CAPTURE(b);
        CHECK(max_displacement(prim(before, s.butterfly_meshes[b]), prim(s.scene, s.butterfly_meshes[b])) > 0.01f);
        CHECK(glm::distance(before.nodes[size_t(s.butterfly_nodes[b])].translation,
                            s.scene.nodes[size_t(s.butterfly_nodes[b])].translation) > 0.05f);
    }
    CHECK(max_displacement(prim(before, s.teapot_mesh), prim(s.scene, s.teapot_mesh)) == 0.0f);
    CHECK(max_displacement(prim(before, s.floor_mesh), prim(s.scene, s.floor_mesh)) == 0.0f);
    // Butterflies beat out of step: their wing poses differ at one instant.
    const Primitive& w0 = prim(s.scene, s.butterfly_meshes[0]);
    const Primitive& w1 = prim(s.scene, s.butterfly_meshes[1]);
    CHECK(max_displacement(w0, w1) > 0.01f);
    for (const Mesh& m : s.scene.meshes) check_primitive(m.primitives[0]);
    // The hooves stay near the ground however the legs swing.
    for (float t : {0.0f, 0.2f, 0.45f, 0.7f}) {
        samples::update_mirror_teapot_scene(s, t);
        const Aabb& box = prim(s.scene, s.creature_mesh).bounds;
        CHECK(box.min.y > -0.25f);
        CHECK(box.min.y < 0.35f);
    }
}

TEST_CASE("mirror teapot scene: a pose depends on t alone") {
    MirrorTeapotScene s = samples::build_mirror_teapot_scene({SceneScale::Small});
    samples::update_mirror_teapot_scene(s, 1.25f);
    const Scene at = s.scene;
    samples::update_mirror_teapot_scene(s, 7.5f);
    samples::update_mirror_teapot_scene(s, 1.25f);
    for (size_t m = 0; m < at.meshes.size(); ++m)
        CHECK(max_displacement(at.meshes[m].primitives[0], s.scene.meshes[m].primitives[0]) == 0.0f);
    for (size_t n = 0; n < at.nodes.size(); ++n) CHECK(at.nodes[n].translation == s.scene.nodes[n].translation);
}

TEST_CASE("mirror teapot scene: update timing") {
    for (SceneScale scale : {SceneScale::Small, SceneScale::Paper}) {
        MirrorTeapotScene s = samples::build_mirror_teapot_scene({scale});
        constexpr int kFrames = 20;
        const auto t0 = std::chrono::steady_clock::now();
        for (int f = 0; f < kFrames; ++f) samples::update_mirror_teapot_scene(s, float(f) / 30.0f);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / kFrames;
        size_t moving = s.scene.meshes[size_t(s.creature_mesh)].primitives[0].positions.size();
        for (int m : s.butterfly_meshes) moving += s.scene.meshes[size_t(m)].primitives[0].positions.size();
        std::printf("[timing] update_mirror_teapot_scene (%s, %zu triangles, %zu moving vertices): %.3f ms per frame\n",
                    scale == SceneScale::Small ? "small" : "paper", s.triangle_count(), moving, ms);
        CHECK(ms < 200.0);
    }
}

}  // namespace
}  // namespace nlbt
