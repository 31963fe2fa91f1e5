// The beam pass on the backend under test: exact fragment counts, conservativeness of every bounding mode
// against `full` on random beams and triangles, a broken bound that must be caught, and the bound sources.
#include "beampass_cases.hpp"
#include "test_support.hpp"

#include "beam/beam_case.hpp"
#include "bt/atlas.hpp"
#include "core/image.hpp"
#include "shared/beam_prepare.glsl"

#include <doctest/doctest.h>

#include <chrono>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <tuple>

using namespace nlbt;

namespace {

// A parallel beam straight down the z axis over a right triangle, and one huge triangle across it.
BeamCase covered_case(int resolution) {
    BeamCase c;
    c.resolution = resolution;
    c.base = {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)};
    c.dirs = {glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1)};
    c.normals = c.dirs;
    c.triangles = {glm::vec3(-10, -10, 3), glm::vec3(20, -10, 3), glm::vec3(-10, 20, 3)};
    c.modes = {NLBT_BOUND_PAPER, NLBT_BOUND_HOU, NLBT_BOUND_TIGHT};
    return c;
}

}  // namespace

TEST_CASE("the fragment counter counts every rasterized pixel exactly") {
    gpu::Device* device = &test::shared_device();
    BeamPass* pass = &test::shared_pass();
    // Two beams whose regions are the halves of a 40x24 rectangle: with no margin the rasterizer's
    // fill rule gives each pixel of the rectangle to exactly one of them.
    BeamCase c = covered_case(8);
    BeamBatch batch;
    for (int k = 0; k < 2; ++k) {
        batch.beams.push_back(glsl::beam_prepare(c.beam()));
        batch.draws.push_back({uint32_t(k), 0, 1});
    }
    batch.regions = {beam_region({5, 3}, {45, 3}, {5, 27}), beam_region({45, 27}, {5, 27}, {45, 3})};
    for (const glm::vec3& v : c.triangles) batch.triangles.emplace_back(v, 1.0f);
    batch.triangle_ids = {7};
    REQUIRE(pass->upload(batch).has_value());
    auto targets = BeamTargets::create(*device, 64, 32, true);
    REQUIRE(targets.has_value());
    BeamDraw draw;
    draw.mode = NLBT_BOUND_FULL;
    draw.margin_px = 0.0f;
    auto st = pass->render(draw, *targets);
    REQUIRE(st.has_value());
    CHECK(st->bounding_px[0] + st->bounding_px[1] == 40u * 24u);
    CHECK(st->bounding_px[0] > 400u);
    // Every pixel of the rectangle is hit, by triangle id 7, and nothing outside it.
    const auto hits = pass->read_hits(*targets);
    size_t inside = 0, outside = 0;
    for (uint32_t y = 0; y < 32; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            const glm::uvec4 h = hits[y * 64 + x];
            const bool in = x >= 5 && x < 45 && y >= 3 && y < 27;
            if (in && h.x == 8u) ++inside;
            if (!in && h.x != 0u) ++outside;
        }
    CHECK(inside == 40u * 24u);
    CHECK(outside == 0u);

    // One region of legs R with the default margin: its R(R+1)/2 pixels (hypotenuse included), all covered.
    for (int r : {5, 37, 64}) {
        CAPTURE(r);
        auto result = run_beam_case(*pass, covered_case(r));
        REQUIRE_MESSAGE(result.has_value(), (result ? std::string() : result.error().message));
        const uint64_t n = uint64_t(r) * uint64_t(r + 1) / 2;
        CHECK(result->region_px == n);
        CHECK(result->covered_px == n);
        for (const BeamModeResult& m : result->modes) {
            CAPTURE(std::string(bound_mode_name(m.mode)));
            CHECK(m.bounding_px == n);
            CHECK(m.missed_px == 0u);
            CHECK(m.overdraw == 1.0);
        }
    }
    test::check_no_messages();
}

TEST_CASE("hits carry the nearest triangle's id, t and barycentrics; the colour target follows the hits") {
    gpu::Device* device = &test::shared_device();
    BeamPass* pass = &test::shared_pass();
    BeamCase c = covered_case(32);
    // A nearer triangle over part of the beam, drawn after the far one: the z-test keeps it.
    c.triangles.insert(c.triangles.end(), {glm::vec3(0, 0, 2), glm::vec3(0.5f, 0, 2), glm::vec3(0, 0.5f, 2)});
    BeamBatch batch;
    batch.beams = {glsl::beam_prepare(c.beam())};
    batch.regions = {beam_region({0, 0}, {32, 0}, {0, 32})};
    batch.draws = {{0, 0, 2}};
    for (const glm::vec3& v : c.triangles) batch.triangles.emplace_back(v, 1.0f);
    batch.triangle_ids = {10, 20};
    REQUIRE(pass->upload(batch).has_value());
    auto targets = BeamTargets::create(*device, 32, 32, true);
    REQUIRE(targets.has_value());
    BeamDraw draw;
    draw.mode = NLBT_BOUND_TIGHT;
    REQUIRE(pass->render(draw, *targets).has_value());
    const auto hits = pass->read_hits(*targets);
    ImageF color(32, 32);
    device->read_texture(*targets->color, {0, 0, 32, 32}, color.rgba.data());
    int near = 0, far = 0, bad = 0, backs = 0, owned_hits = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const glm::uvec4 h = hits[size_t(y) * 32 + size_t(x)];
            // Pixel centre → ω; P1 at (0,0), P2 at (32,0), P3 at (0,32): the point ω1 P1 + ω2 P2 + ω3 P3.
            const float px = (float(x) + 0.5f) / 32.0f, py = (float(y) + 0.5f) / 32.0f;
            const bool owned = px + py <= 1.0f;
            const float alpha = color.rgba[(size_t(y) * 32 + size_t(x)) * 4 + 3];
            if (!owned) {
                bad += h.x != 0u || alpha != 0.0f;
                continue;
            }
            float t, u, v;
            std::memcpy(&t, &h.y, 4);
            // Both triangles face +z, along the rays: the hits are on their backs, t negated.
            backs += t < 0.0f;
            owned_hits += h.x != 0u;
            t = -t;
            std::memcpy(&u, &h.z, 4);
            std::memcpy(&v, &h.w, 4);
            // The world point is (px, py) on the base: z = 2 for the near triangle (x + y ≤ 0.5), else 3.
            if (px + py <= 0.5f - 1e-4f) {
                near += h.x == 21u && std::abs(t - 2.0f) < 1e-5f && std::abs(u - 2.0f * px) < 1e-4f &&
                        std::abs(v - 2.0f * py) < 1e-4f;
            } else if (px + py > 0.5f + 1e-4f) {
                far += h.x == 11u && std::abs(t - 3.0f) < 1e-5f && std::abs(u - (px + 10.0f) / 30.0f) < 1e-4f;
            }
            bad += alpha != 1.0f;
        }
    MESSAGE("near hits " << near << ", far hits " << far);
    CHECK(near > 100);
    CHECK(far > 250);
    CHECK(bad == 0);
    CHECK(backs == owned_hits);
    CHECK(owned_hits >= near + far);
    Image8 png = encode_srgb(color);
    CHECK(write_png(test::artifact_dir() + "/beampass_hits." + test::backend_label() + ".png", png).has_value());
    test::check_no_messages();
}

TEST_CASE("the four bound sources draw the same images") {
    BeamPass& pass = test::shared_pass();
    const char* params[3] = {"C0", "S3", "bump"};
    for (unsigned p = 0; p < 3; ++p) {
        CAPTURE(std::string(params[p]));
        const auto cases = test::random_beam_cases(300 + p, p, 40, 48, 6);
        std::vector<BeamCaseResult> results[4];
        for (BoundSource source :
             {BoundSource::PerVertex, BoundSource::GpuPrepass, BoundSource::Cpu, BoundSource::CpuTriangle}) {
            BeamSweepOptions o;
            o.source = source;
            BeamSweepStats st;
            results[int(source)] = test::run_cases(pass, cases, o, &st);
            CHECK(st.source == source);
        }
        uint64_t cpu_bounding_diff = 0, bounding = 0, refined_gpu = 0, refined_cpu = 0, triangle_bounding = 0,
                 cpu_bounding = 0;
        for (size_t i = 0; i < cases.size(); ++i) {
            const BeamCaseResult& a = results[0][i];
            for (int s = 1; s < 4; ++s) {
                const BeamCaseResult& b = results[s][i];
                CHECK(a.covered_px == b.covered_px);
                REQUIRE(a.modes.size() == b.modes.size());
                for (size_t m = 0; m < a.modes.size(); ++m) {
                    CAPTURE(std::string(bound_mode_name(a.modes[m].mode)));
                    if (a.modes[m].mode != NLBT_BOUND_PAPER || p != NLBT_BEAM_BUMP) {
                        CHECK(a.modes[m].missed_px == 0u);
                        CHECK(b.modes[m].missed_px == 0u);
                    }
                    if (s == 3) {
                        // Enclosing triangles of the CPU's polygons: the same cases, more fragments, none missed.
                        CHECK(results[2][i].modes[m].table2_cases == b.modes[m].table2_cases);
                        triangle_bounding += b.modes[m].bounding_px;
                        cpu_bounding += results[2][i].modes[m].bounding_px;
                        continue;
                    }
                    // The GPU runs one shader for both GPU sources; the CPU's float code may differ in last bits.
                    if (s == 1) CHECK(a.modes[m].bounding_px == b.modes[m].bounding_px);
                    // S3 tight is refined on the CPU only (beam_bounds.glsl, NLBT_BEAM_S3_REFINE): a subset there.
                    const bool refined = s == 2 && p == NLBT_BEAM_S3 && a.modes[m].mode == NLBT_BOUND_TIGHT;
                    if (refined) {
                        refined_gpu += a.modes[m].bounding_px;
                        refined_cpu += b.modes[m].bounding_px;
                        continue;
                    }
                    if (s == 2) {
                        const uint64_t x = a.modes[m].bounding_px, y = b.modes[m].bounding_px;
                        cpu_bounding_diff += x > y ? x - y : y - x;
                        bounding += x;
                    }
                    // (per-vertex runs take the cases from the CPU's bound, refined for S3 tight)
                    if (p != NLBT_BEAM_S3 || a.modes[m].mode != NLBT_BOUND_TIGHT)
                        CHECK(a.modes[m].table2_cases == b.modes[m].table2_cases);
                }
            }
        }
        MESSAGE(std::string(params[p]) << ": CPU polygons rasterize " << cpu_bounding_diff
                                       << " fragments differently of " << bounding);
        CHECK(cpu_bounding_diff * 1000 <= bounding);
        MESSAGE(std::string(params[p]) << ": enclosing triangles rasterize " << triangle_bounding
                                       << " fragments, the CPU's "
                                       << "polygons " << cpu_bounding);
        // Per case a fan can rasterize more: it grows a sharp corner by its miter, up to 64 px.
        CHECK(triangle_bounding * 100 >= cpu_bounding * 99);
        CHECK(triangle_bounding <= 3 * cpu_bounding);
        if (p == NLBT_BEAM_S3) {
            MESSAGE("S3 tight: GPU (unrefined) " << refined_gpu << " fragments, CPU (refined) " << refined_cpu);
            CHECK(refined_cpu <= refined_gpu);
        }
    }
    test::check_no_messages();
}

namespace {

// Vertex stage alone (rasterize = false): best of three renders per source and mode.
void vertex_cost(size_t cases_per_param, int triangles) {
    BeamPass& pass = test::shared_pass();
    auto targets = BeamTargets::create(test::shared_device(), 64, 64, false);
    REQUIRE(targets.has_value());
    const char* params[3] = {"C0", "S3", "bump"};
    for (unsigned p = 0; p < 3; ++p) {
        const auto cases = test::random_beam_cases(200 + p, p, cases_per_param, 64, triangles);
        REQUIRE(pass.upload(test::timing_batch(cases, 64)).has_value());
        std::ostringstream line;
        line << "vertex stage, " << pass.pair_count() << " " << params[p] << " pairs (ms, best of 3):";
        for (BoundSource source : {BoundSource::PerVertex, BoundSource::GpuPrepass, BoundSource::Cpu}) {
            line << "\n  " << bound_source_name(source) << ":";
            for (unsigned mode : {NLBT_BOUND_FULL, NLBT_BOUND_HOU, NLBT_BOUND_PAPER, NLBT_BOUND_TIGHT}) {
                BeamDraw d;
                d.mode = mode;
                d.source = source;
                d.rasterize = false;
                double best = 1e30, bound = 0.0;
                for (int rep = 0; rep < 3; ++rep) {
                    auto st = pass.render(d, *targets);
                    REQUIRE(st.has_value());
                    uint64_t fragments = 0;
                    for (uint64_t n : st->bounding_px) fragments += n;
                    CHECK(fragments == 0u);  // nothing rasterized
                    if (st->render_ms < best) best = st->render_ms, bound = st->bound_ms;
                }
                line << " " << bound_mode_name(mode) << " " << std::fixed << std::setprecision(1) << best;
                if (source == BoundSource::Cpu) line << " (bounds " << bound << ")";
            }
        }
        MESSAGE(line.str());
    }
    test::check_no_messages();
}

}  // namespace

TEST_CASE("small projections rasterized in compute give the enclosing triangles' image") {
    BeamPass& pass = test::shared_pass();
    if (!pass.device().info().features.compute) return;
    const char* params[3] = {"C0", "S3", "bump"};
    for (unsigned p = 0; p < 3; ++p) {
        CAPTURE(std::string(params[p]));
        auto cases = test::random_beam_cases(700 + p, p, 40, 48, 8);
        // Most triangles shrunk about their centroids to a few pixels' projection: the boxes' share.
        for (BeamCase& c : cases)
            for (size_t t = 0; t + 3 <= c.triangles.size(); t += 3) {
                if (t % 12 == 0) continue;  // every fourth keeps its size: the triangles' share, and the merge
                const glm::vec3 mid = (c.triangles[t] + c.triangles[t + 1] + c.triangles[t + 2]) / 3.0f;
                for (size_t k = t; k < t + 3; ++k) c.triangles[k] = mid + 0.06f * (c.triangles[k] - mid);
            }
        BeamSweepOptions o;
        o.source = BoundSource::CpuTriangle;
        o.quick = true;
        BeamSweepStats triangles_st, compute_st;
        const auto triangles = test::run_cases(pass, cases, o, &triangles_st);
        o.compute_small = true;
        const auto compute = test::run_cases(pass, cases, o, &compute_st);
        CHECK(triangles_st.compute_pairs == 0u);
        MESSAGE(std::string(params[p]) << ": " << compute_st.compute_pairs << " of " << compute_st.pairs
                                       << " pairs rasterized in compute");
        CHECK(compute_st.compute_pairs > 0u);
        REQUIRE(triangles.size() == compute.size());
        for (size_t i = 0; i < cases.size(); ++i) {
            CAPTURE(i);
            CHECK(triangles[i].covered_px == compute[i].covered_px);
            REQUIRE(triangles[i].modes.size() == compute[i].modes.size());
            for (size_t m = 0; m < compute[i].modes.size(); ++m) {
                CAPTURE(std::string(bound_mode_name(compute[i].modes[m].mode)));
                // The same pixels hit, with the same (triangle, t, u, v) as full's rasterized image.
                CHECK(compute[i].modes[m].hit_px == triangles[i].modes[m].hit_px);
                CHECK(compute[i].modes[m].missed_px == triangles[i].modes[m].missed_px);
                if (compute[i].modes[m].mode == NLBT_BOUND_TIGHT) CHECK(compute[i].modes[m].missed_px == 0u);
            }
        }
    }
    test::check_no_messages();
}

TEST_CASE("vertex-stage cost per bound source and mode") {
    vertex_cost(30, 10);
}

TEST_CASE("slow: vertex-stage cost per bound source and mode, 2000 pairs" * doctest::skip()) {
    vertex_cost(200, 10);
}

TEST_CASE("an atlas of random beams: the colour target is written exactly where the hits are") {
    gpu::Device& device = test::shared_device();
    BeamPass& pass = test::shared_pass();
    auto cases = test::random_beam_cases(77, NLBT_BEAM_S3, 24, 64, 8);
    BeamBatch batch = test::timing_batch(cases, 64);
    auto layout = layout_atlas(cases.size(), {6 * 69, 2 * 69, 1, 4});
    REQUIRE(layout.has_value());
    REQUIRE(layout->leg == 64);
    for (size_t k = 0; k < cases.size(); ++k) batch.regions[k] = beam_region(layout->regions[k]);
    REQUIRE(pass.upload(batch).has_value());
    auto targets = BeamTargets::create(device, uint32_t(layout->width), uint32_t(layout->height), true);
    REQUIRE(targets.has_value());
    BeamDraw draw;
    draw.mode = NLBT_BOUND_TIGHT;
    REQUIRE(pass.render(draw, *targets).has_value());
    const auto hits = pass.read_hits(*targets);
    ImageF color(layout->width, layout->height);
    device.read_texture(*targets->color, {0, 0, targets->width(), targets->height()}, color.rgba.data());
    size_t hit = 0, mismatched = 0, foreign = 0;
    for (int y = 0; y < layout->height; ++y)
        for (int x = 0; x < layout->width; ++x) {
            const size_t i = size_t(y) * size_t(layout->width) + size_t(x);
            hit += hits[i].x != 0u;
            mismatched += (hits[i].x != 0u) != (color.rgba[4 * i + 3] == 1.0f);
            // Every hit lies in its own beam's region (its guarded triangle).
            if (hits[i].x != 0u) {
                const int owner = layout->owner_of_texel(x, y);
                const uint32_t id = hits[i].x - 1u;
                foreign += owner < 0 || id < batch.draws[size_t(owner)].first ||
                           id >= batch.draws[size_t(owner)].first + batch.draws[size_t(owner)].count;
            }
        }
    MESSAGE("S3 atlas " << layout->width << "x" << layout->height << ": " << hit << " hit pixels");
    CHECK(hit > 2000u);
    CHECK(mismatched == 0u);
    CHECK(foreign == 0u);
    CHECK(write_png(test::artifact_dir() + "/beampass_atlas." + test::backend_label() + ".png", encode_srgb(color))
              .has_value());
    test::check_no_messages();
}

TEST_CASE("split draws and submissions render the same atlas as one draw per beam in one submission") {
    gpu::Device& device = test::shared_device();
    BeamPass& pass = test::shared_pass();
    auto cases = test::random_beam_cases(91, NLBT_BEAM_C0, 12, 32, 6);
    BeamBatch batch = test::timing_batch(cases, 32);
    auto layout = layout_atlas(cases.size(), {4 * 37, 2 * 37, 1, 4});
    REQUIRE(layout.has_value());
    for (size_t k = 0; k < cases.size(); ++k) batch.regions[k] = beam_region(layout->regions[k]);
    auto targets = BeamTargets::create(device, uint32_t(layout->width), uint32_t(layout->height), false);
    REQUIRE(targets.has_value());
    auto render = [&](const BeamBatch& b, size_t limit) {
        pass.limit_pairs_per_submission(limit);
        REQUIRE(pass.upload(b).has_value());
        const size_t submissions = pass.submissions();
        auto st = pass.render(BeamDraw{}, *targets);
        REQUIRE(st.has_value());
        pass.limit_pairs_per_submission(BeamPass::kMaxPairsPerSubmission);
        return std::make_tuple(pass.read_hits(*targets), st->bounding_px, st->polygons, submissions);
    };
    const auto [hits1, px1, poly1, n1] = render(batch, BeamPass::kMaxPairsPerSubmission);
    // Every beam's range as one draw per triangle, in reverse order, in submissions of 5 pairs.
    BeamBatch split = batch;
    split.draws.clear();
    for (const BeamBatch::Draw& d : batch.draws)
        for (uint32_t k = d.count; k-- > 0;) split.draws.push_back({d.beam, d.first + k, 1});
    const auto [hits2, px2, poly2, n2] = render(split, 5);
    CHECK(n1 == 1u);
    CHECK(n2 == (split.draws.size() + 4) / 5);
    CHECK(px1 == px2);
    size_t covered = 0, differ = 0;
    for (size_t i = 0; i < hits1.size(); ++i) {
        covered += hits1[i].x != 0u;
        // Equal t keeps the earlier triangle, so only exact ties may differ; random cases have none.
        differ += hits1[i] != hits2[i];
    }
    CHECK(covered > 500u);
    CHECK(differ == 0u);
    REQUIRE(poly1.size() == poly2.size());
    test::check_no_messages();
}

TEST_CASE("bad input comes back as errors that say what and where") {
    gpu::Device& device = test::shared_device();
    BeamPass& pass = test::shared_pass();
    auto message = [](const auto& r) { return r.has_value() ? std::string("(no error)") : r.error().message; };
    BeamCase c = covered_case(16);
    BeamBatch batch;
    batch.beams = {glsl::beam_prepare(c.beam())};
    batch.regions = {beam_region({0, 0}, {16, 0}, {0, 16})};
    batch.draws = {{0, 0, 2}};
    for (const glm::vec3& v : c.triangles) batch.triangles.emplace_back(v, 1.0f);
    batch.triangle_ids = {0};
    auto r1 = pass.upload(batch);
    CHECK(message(r1).find("draw 0 (beam 0) draws triangles 0..2 of 1") != std::string::npos);
    batch.draws = {{1, 0, 1}};
    CHECK(message(pass.upload(batch)).find("draw 0 names beam 1 of 1") != std::string::npos);
    batch.draws = {{0, 0, 1}};
    batch.triangle_ids = {0xffffffffu};
    CHECK(message(pass.upload(batch)).find("triangle id of triangle 0") != std::string::npos);
    batch.triangle_ids = {3};
    REQUIRE(pass.upload(batch).has_value());
    auto small = BeamTargets::create(device, 8, 8, false);
    REQUIRE(small.has_value());
    CHECK(message(pass.render(BeamDraw{}, *small)).find("region of beam 0 reaches outside the 8x8 atlas") !=
          std::string::npos);
    CHECK(message(BeamTargets::create(device, 0, 8, false)).find("0x8") != std::string::npos);

    c.resolution = 2;
    CHECK(message(run_beam_case(pass, c)).find("beam case 0: resolution 2 is outside 4..1024") != std::string::npos);
    c.resolution = 16;
    c.triangles.pop_back();
    CHECK(message(run_beam_case(pass, c)).find("2 triangle corners are not whole triangles") != std::string::npos);
    c = covered_case(16);
    c.dirs[1] = glm::vec3(0.0f);
    CHECK(message(run_beam_case(pass, c)).find("ray direction 2 has zero length") != std::string::npos);
    c = covered_case(16);
    c.modes = {7};
    CHECK(message(run_beam_case(pass, c)).find("unknown bounding mode 7") != std::string::npos);
    test::check_no_messages();
}
