// The Fig. 1 mirror-teapot scene: beams and build/cull timings at small and paper scale, and the beam
// math's bounds checked (by the double-precision oracle of tests/beam) on the tree's own beams.
#include "beam_cases.hpp"
#include "tree_fixtures.hpp"

#include "scenes/dynamic_scene.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>

namespace nlbt::test {
namespace {

struct TeapotRun {
    samples::MirrorTeapotScene scene;
    BtMesh bt;
};

TeapotRun teapot_run(samples::SceneScale scale, int bt_triangles) {
    TeapotRun r;
    samples::TeapotSceneOptions o;
    o.scale = scale;
    r.scene = samples::build_mirror_teapot_scene(o);
    auto bt = build_bt_mesh(r.scene.scene.meshes[size_t(r.scene.teapot_mesh)].primitives[0], bt_triangles);
    REQUIRE(bt.has_value());
    r.bt = std::move(bt.value());
    return r;
}

Result<BeamTree> build_frame(TeapotRun& run, float t, const BeamTreeOptions& options, SceneFrame* out = nullptr) {
    samples::update_mirror_teapot_scene(run.scene, t);
    EvaluateOptions eo;
    eo.time = t;
    eo.aspect = options.aspect;
    const SceneFrame frame = evaluate_scene(run.scene.scene, eo);
    auto in = find_beam_interfaces(run.scene.scene, frame,
                                   [&](int mesh, int) { return mesh == run.scene.teapot_mesh ? &run.bt : nullptr; });
    REQUIRE(in.has_value());
    REQUIRE(in->size() == 1);
    auto tree = build_beam_tree(run.scene.scene, frame, in.value(), options);
    if (out) *out = frame;
    return tree;
}

TEST_CASE("mirror teapot: beams per level and build / cull times at small and paper scale") {
    struct Case {
        samples::SceneScale scale;
        const char* name;
        int bt;
    };
    for (const Case c :
         {Case{samples::SceneScale::Small, "small", 500}, Case{samples::SceneScale::Paper, "paper", 1000},
          Case{samples::SceneScale::Paper, "paper", 2000}}) {
        CAPTURE(c.name);
        TeapotRun run = teapot_run(c.scale, c.bt);
        for (Parameterization p : {Parameterization::C0, Parameterization::S3}) {
            BeamTreeOptions o;
            o.aspect = 1280.0f / 1024.0f;
            o.parameterization = p;
            o.max_depth = 1;  // the eye's beams (self-reflection at level 2: the test below)
            std::vector<double> build, cull;
            BeamTree last;
            for (int frame = -1; frame < 5; ++frame) {
                auto tree = build_frame(run, 0.7f * float(std::max(frame, 0)), o);
                if (frame < 0) continue;  // warm-up: the first build after the BT mesh pays for fresh pages
                REQUIRE(tree.has_value());
                build.push_back(tree->stats.build_ms);
                cull.push_back(tree->stats.cull_ms);
                last = std::move(tree.value());
            }
            std::sort(build.begin(), build.end());
            std::sort(cull.begin(), cull.end());
            const BeamTreeStats& st = last.stats;
            REQUIRE(st.beams_per_level.size() == 1);
            const int beams = st.beams_per_level[0];
            std::printf(
                "[timing] beam tree, mirror teapot %s (%zu triangles, %zu draws), BT %zu triangles, %s: %d beams "
                "(%zu back-facing, %zu off-screen), build %.2f ms, cull %.2f ms (median of 5 frames); culled "
                "(beam, draw) pairs %zu of %zu (%.1f%%), (beam, triangle) pairs %zu of %zu (%.1f%%)\n",
                c.name, run.scene.triangle_count(), run.scene.scene.nodes.size(), run.bt.triangle_count(),
                p == Parameterization::C0 ? "C0" : "S3", beams, st.back_facing, st.outside_parent, build[2], cull[2],
                st.draw_pairs - st.draw_pairs_kept, st.draw_pairs,
                100.0 * double(st.draw_pairs - st.draw_pairs_kept) / double(st.draw_pairs),
                st.triangle_pairs - st.triangle_pairs_kept, st.triangle_pairs,
                100.0 * double(st.triangle_pairs - st.triangle_pairs_kept) / double(st.triangle_pairs));
            // About half of the BT mesh faces the eye (more on coarse meshes: silhouette triangles whose
            // vertex normals face it count too), and the whole teapot is in view.
            CHECK(beams > int(run.bt.triangle_count()) * 4 / 10);
            CHECK(beams < int(run.bt.triangle_count()) * 7 / 10);
            CHECK(st.outside_parent == 0);
            CHECK(st.draw_pairs_kept < st.draw_pairs);
            CHECK(st.draw_pairs_kept > 0);
            for (size_t b = 0; b < last.beams.size(); ++b)
                for (uint32_t d : last.draws_of(b)) CHECK(int(d) != last.beams[b].draw);
        }
    }
}

// Self-reflection (SelfReach): the teapot is one mesh, so its spout, handle and knob seen in its body and lid are
// level-2 beams on its own interface, each reaching into its parent's half-space; a convex reflector has none.
TEST_CASE("mirror teapot: level 2 holds the teapot's own concave parts; a convex sphere never sees itself") {
    TeapotRun run = teapot_run(samples::SceneScale::Small, 500);
    BeamTreeOptions o;
    o.aspect = 1280.0f / 1024.0f;
    o.max_depth = 2;
    auto tree = build_frame(run, 0.7f, o);
    REQUIRE(tree.has_value());
    REQUIRE(tree->levels.size() == 2);
    const BeamLevel& l1 = tree->levels[0];
    const BeamLevel& l2 = tree->levels[1];
    std::set<int> parents;
    for (int i = l2.first; i < l2.first + l2.count; ++i) {
        const TreeBeam& b = tree->beams[size_t(i)];
        const TreeBeam& p = tree->beams[size_t(b.parent)];
        CHECK(b.interface == p.interface);
        CHECK(b.bt_triangle != p.bt_triangle);
        const SelfReach reach = self_reach(p);
        CHECK(reach.reaches(glsl::beam_xyz(b.beam.base[0]), glsl::beam_xyz(b.beam.base[1]),
                            glsl::beam_xyz(b.beam.base[2])));
        parents.insert(b.parent);
    }
    MESSAGE("teapot: " << l1.count << " level-1 beams, " << parents.size() << " of them see the teapot itself; "
                       << l2.count << " level-2 beams; " << tree->stats.self_hidden
                       << " own BT triangles out of their parent's half-space");
    CHECK(l2.count > 20);
    CHECK(parents.size() < size_t(l1.count));  // the top of the lid sees only the room
    CHECK(tree->stats.self_hidden > size_t(l2.count));

    TestScene ball;
    ball.add("ball", sphere_primitive(1.0f, 12, 24), SurfaceKind::Mirror, trs({0, 0, 0}));
    ball.look_at({0.3f, 0.5f, 3.0f}, {0, 0, 0}, 1.0f);
    auto convex = ball.build(o);
    REQUIRE(convex.has_value());
    CHECK(convex->levels.size() == 1);
    CHECK(convex->stats.self_hidden > 0u);
}

TEST_CASE("mirror teapot: the bounds of the beam math stay conservative on the tree's beams (kept direction lengths)") {
    TeapotRun run = teapot_run(samples::SceneScale::Small, 500);
    std::mt19937 rng(11);
    for (Parameterization p : {Parameterization::C0, Parameterization::S3}) {
        CAPTURE(int(p));
        BeamTreeOptions o;
        o.parameterization = p;
        SceneFrame frame;
        auto tree = build_frame(run, 1.3f, o, &frame);
        REQUIRE(tree.has_value());
        std::vector<std::vector<glm::vec3>> tris;
        for (const DrawItem& d : frame.draws) tris.push_back(world_triangles(run.scene.scene, d));
        int cases = 0, projections = 0, missed_tight = 0, missed_paper = 0, missed_hou = 0;
        for (size_t b = 0; b < tree->beams.size(); b += 5) {
            const TreeBeam& beam = tree->beams[b];
            const BeamOracle oracle(beam.info);
            // The scene triangles that rays of the beam hit (so that each case has a projection).
            std::set<std::pair<uint32_t, size_t>> seen;
            for (glm::vec3 w : {glm::vec3(0.6f, 0.2f, 0.2f), glm::vec3(0.2f, 0.6f, 0.2f), glm::vec3(0.2f, 0.2f, 0.6f),
                                glm::vec3(1.0f / 3.0f), glm::vec3(0.05f, 0.05f, 0.9f)}) {
                const glsl::BeamRay r = glsl::beam_ray(beam.info, w);
                for (uint32_t d : tree->draws_of(b)) {
                    for (size_t t = 0; t < tris[d].size(); t += 3) {
                        if (!glsl::beam_intersect(r, tris[d][t], tris[d][t + 1], tris[d][t + 2]).hit) continue;
                        if (!seen.insert({d, t}).second) continue;
                        const Tri q = {dvec3(tris[d][t]), dvec3(tris[d][t + 1]), dvec3(tris[d][t + 2])};
                        const CoverageSamples samples = true_projection(oracle, q, 6, 6);
                        if (samples.points.empty()) continue;
                        cases += 1;
                        projections += int(samples.points.size());
                        missed_tight += check_coverage(samples, bound(beam.info, q, NLBT_BOUND_TIGHT).poly).missed;
                        missed_paper += check_coverage(samples, bound(beam.info, q, NLBT_BOUND_PAPER).poly).missed;
                        missed_hou += check_coverage(samples, bound(beam.info, q, NLBT_BOUND_HOU).poly).missed;
                    }
                }
            }
        }
        MESSAGE("teapot beams: " << cases << " (beam, triangle) cases with projections, " << projections
                                 << " projections; missed by tight / paper / hou: " << missed_tight << " / "
                                 << missed_paper << " / " << missed_hou);
        CHECK(cases > 30);
        CHECK(missed_tight == 0);
        CHECK(missed_paper == 0);
        CHECK(missed_hou == 0);
    }
}

}  // namespace
}  // namespace nlbt::test
