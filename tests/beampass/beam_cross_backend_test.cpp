// GL against Vulkan on the same beam cases. The two drivers' shader code rounds floats differently (a few
// ulps), so counts may differ where that matters: covered and missed pixels by a pixel where a ray grazes
// a triangle's edge, bounding_px where a polygon edge passes a pixel centre (mostly tight's roots); full's
// bounding_px is exact. Per pixel: the same triangle, t and barycentrics within float rounding.
#include "beampass_cases.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <sstream>

using namespace nlbt;

namespace {

std::unique_ptr<gpu::Device> make_device(gpu::BackendType type) {
    auto d = gpu::create_device(type, test::test_device_options());
    REQUIRE_MESSAGE(d.has_value(), (d ? std::string() : d.error().message));
    return std::move(d).value();
}

std::unique_ptr<BeamPass> make_pass(gpu::Device& device) {
    auto p = BeamPass::create(device);
    REQUIRE_MESSAGE(p.has_value(), (p ? std::string() : p.error().message));
    return std::move(p).value();
}

uint64_t distance(uint64_t a, uint64_t b) {
    return a > b ? a - b : b - a;
}

}  // namespace

TEST_CASE("GL and Vulkan count the same pixels and draw the same hits") {
    auto gl = make_device(gpu::BackendType::OpenGL);
    auto vk = make_device(gpu::BackendType::Vulkan);
    auto gl_pass = make_pass(*gl);
    auto vk_pass = make_pass(*vk);
    const char* params[3] = {"C0", "S3", "bump"};
    std::ostringstream out;
    for (unsigned p = 0; p < 3; ++p) {
        CAPTURE(std::string(params[p]));
        const auto cases = test::random_beam_cases(4000 + p, p, 120, 48, 6);
        const auto a = test::run_cases(*gl_pass, cases, {});
        const auto b = test::run_cases(*vk_pass, cases, {});
        uint64_t covered = 0, covered_diff = 0, bounding = 0, bounding_diff = 0, missed = 0, missed_diff = 0;
        uint64_t pairs = 0, table2_diff = 0;
        size_t identical = 0;
        for (size_t i = 0; i < cases.size(); ++i) {
            CAPTURE(i);
            const uint64_t dc = distance(a[i].covered_px, b[i].covered_px);
            CHECK(dc <= 2u);
            covered += a[i].covered_px;
            covered_diff += dc;
            bool same = dc == 0;
            REQUIRE(a[i].modes.size() == b[i].modes.size());
            for (size_t m = 0; m < a[i].modes.size(); ++m) {
                const BeamModeResult &x = a[i].modes[m], &y = b[i].modes[m];
                CAPTURE(std::string(bound_mode_name(x.mode)));
                REQUIRE(x.mode == y.mode);
                CHECK(distance(x.hit_px, y.hit_px) <= 2u);
                CHECK(distance(x.missed_px, y.missed_px) <= 2u);
                const uint64_t db = distance(x.bounding_px, y.bounding_px);
                if (x.mode == NLBT_BOUND_FULL) CHECK(db == 0u);  // exact corners: no rounding in the vertex stage
                CHECK(db * 20 <= x.bounding_px + 20);            // 5%, or a pixel on tiny polygons
                bounding += x.bounding_px;
                bounding_diff += db;
                missed += x.missed_px;
                missed_diff += distance(x.missed_px, y.missed_px);
                for (int k = 0; k < 6; ++k) {
                    pairs += x.table2_cases[k];
                    table2_diff += distance(x.table2_cases[k], y.table2_cases[k]);
                }
                same = same && x.hit_px == y.hit_px && x.missed_px == y.missed_px && db == 0 &&
                       x.table2_cases == y.table2_cases;
            }
            identical += same;
        }
        CHECK(covered_diff * 10000 <= covered);
        CHECK(bounding_diff * 200 <= bounding);  // 0.5% overall
        CHECK(table2_diff * 100 <= pairs);
        out << params[p] << ": " << identical << " of " << cases.size() << " cases identical; covered_px " << covered
            << " (GL - Vulkan differ by " << covered_diff << "), bounding_px " << bounding << " (" << bounding_diff
            << "), missed_px " << missed << " (" << missed_diff << "), Table 2 cases of " << pairs << " pairs ("
            << table2_diff << ")\n";

        // The hit images of one mode, pixel by pixel.
        BeamBatch batch = test::timing_batch(cases, 48);
        for (size_t k = 0; k < batch.regions.size(); ++k) {
            const float x = float(k % 16) * 50.0f, y = float(k / 16) * 50.0f;
            batch.regions[k] = beam_region({x, y}, {x + 48, y}, {x, y + 48});
        }
        std::vector<glm::uvec4> hits[2];
        for (int d = 0; d < 2; ++d) {
            BeamPass& pass = d == 0 ? *gl_pass : *vk_pass;
            REQUIRE(pass.upload(batch).has_value());
            auto targets = BeamTargets::create(pass.device(), 800, 400, false);
            REQUIRE(targets.has_value());
            BeamDraw draw;
            draw.mode = NLBT_BOUND_TIGHT;
            REQUIRE(pass.render(draw, *targets).has_value());
            hits[d] = pass.read_hits(*targets);
        }
        size_t hit = 0, ids = 0, exact = 0;
        float worst_t = 0.0f, worst_uv = 0.0f;  // relative in t, absolute in the barycentrics
        for (size_t i = 0; i < hits[0].size(); ++i) {
            const glm::uvec4 x = hits[0][i], y = hits[1][i];
            ids += x.x != y.x;
            if (x.x == 0u || x.x != y.x) continue;
            ++hit;
            exact += x == y;
            float fx[3], fy[3];
            std::memcpy(fx, &x.y, 12);
            std::memcpy(fy, &y.y, 12);
            worst_t = std::max(worst_t, std::abs(fx[0] - fy[0]) / std::abs(fx[0]));
            worst_uv = std::max({worst_uv, std::abs(fx[1] - fy[1]), std::abs(fx[2] - fy[2])});
        }
        CHECK(ids * 10000 <= hit);  // an edge or a tie decided the other way: rare
        CHECK(hit > 1000u);
        CHECK(worst_t <= 1e-3f);  // grazing hits are ill-conditioned in t
        CHECK(worst_uv <= 1e-3f);
        out << "  tight hit images: " << hit << " hit pixels, " << ids << " with another triangle, " << exact
            << " bit-identical; t differs by at most " << worst_t << " (relative), u, v by " << worst_uv << "\n";
    }
    MESSAGE(out.str());
    test::check_no_messages();
}
