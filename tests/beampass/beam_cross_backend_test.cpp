// GL against Vulkan on the same beam cases: the same covered, hit and missed pixel counts and the same
// Table 2 cases per mode; the same bounding_px except for `tight`, whose many planes and roots round a
// little differently in the two drivers' vertex code; per pixel the same triangle, t and barycentrics
// within float rounding (the two drivers' shader code rounds differently).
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
        uint64_t bounding = 0, missed = 0, tight = 0, tight_diff = 0, covered = 0;
        size_t tight_cases = 0;
        for (size_t i = 0; i < cases.size(); ++i) {
            CAPTURE(i);
            CHECK(a[i].covered_px == b[i].covered_px);
            covered += a[i].covered_px;
            REQUIRE(a[i].modes.size() == b[i].modes.size());
            for (size_t m = 0; m < a[i].modes.size(); ++m) {
                const BeamModeResult &x = a[i].modes[m], &y = b[i].modes[m];
                CAPTURE(std::string(bound_mode_name(x.mode)));
                REQUIRE(x.mode == y.mode);
                CHECK(x.hit_px == y.hit_px);
                CHECK(x.missed_px == y.missed_px);
                CHECK(x.table2_cases == y.table2_cases);
                bounding += x.bounding_px;
                missed += x.missed_px;
                if (x.mode != NLBT_BOUND_TIGHT) {
                    CHECK(x.bounding_px == y.bounding_px);
                } else {
                    const uint64_t d = distance(x.bounding_px, y.bounding_px);
                    CHECK(d * 20 <= x.bounding_px + 20);  // 5%, or a pixel on tiny polygons
                    tight += x.bounding_px;
                    tight_diff += d;
                    tight_cases += d > 0;
                }
            }
        }
        CHECK(tight_diff * 200 <= tight);  // 0.5% overall
        out << params[p] << ": " << cases.size() << " cases, covered_px " << covered << ", bounding_px " << bounding
            << ", missed_px " << missed << " on both; tight's bounding_px differs in " << tight_cases << " cases by "
            << tight_diff << " of " << tight << " px\n";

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
        CHECK(ids == 0u);
        CHECK(hit > 1000u);
        CHECK(worst_t <= 1e-3f);  // grazing hits are ill-conditioned in t
        CHECK(worst_uv <= 1e-3f);
        out << "  tight hit images: " << hit << " hit pixels, " << ids << " with another triangle, " << exact
            << " bit-identical; t differs by at most " << worst_t << " (relative), u, v by " << worst_uv << "\n";
    }
    MESSAGE(out.str());
    test::check_no_messages();
}
