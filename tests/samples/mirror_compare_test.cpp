// The Fig. 1 comparison: error statistics over the mirror mask, the error map's colours, and the mask itself.
#include "mirror_compare.hpp"

#include "test_support.hpp"

#include <nlbt/gltf.hpp>
#include <nlbt/scene.hpp>
#include "reference/reference_renderer.hpp"

#include <doctest/doctest.h>

using namespace nlbt;

namespace {

Image8 filled(int w, int h, uint8_t v) {
    Image8 img(w, h);
    for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = (i % 4 == 3) ? 255 : v;
    return img;
}

}  // namespace

TEST_CASE("mirror_error_stats counts mirror pixels against 16/255 and all pixels against 8/255") {
    // 4 x 2 pixels: the top row is mirror. Differences (green channel): 0, 16, 17, 40 on top; 8, 9, 0, 0 below.
    Image8 a = filled(4, 2, 100), b = filled(4, 2, 100);
    const int diffs[8] = {0, 16, 17, 40, 8, 9, 0, 0};
    for (int i = 0; i < 8; ++i) b.pixel(i % 4, i / 4)[1] = uint8_t(100 + diffs[i]);
    const std::vector<uint8_t> mask = {1, 1, 1, 1, 0, 0, 0, 0};
    const cli::MirrorErrorStats s = cli::mirror_error_stats(a, b, mask);
    CHECK(s.pixels == 8);
    CHECK(s.mirror_pixels == 4);
    CHECK(s.mirror_within == doctest::Approx(0.5));     // 0 and 16
    CHECK(s.all_within == doctest::Approx(4.0 / 8.0));  // 0, 8, 0, 0
    CHECK(s.max_mirror_diff == 40);

    // The error map: red beyond the pixel's own tolerance, blue tint on mirror pixels within it.
    const Image8 map = cli::mirror_error_map(a, b, mask);
    auto rgb = [&](int x, int y) {
        const uint8_t* p = map.pixel(x, y);
        return std::array<int, 3>{p[0], p[1], p[2]};
    };
    CHECK(rgb(0, 0) == std::array<int, 3>{0, 0, 72});       // mirror, exact
    CHECK(rgb(1, 0) == std::array<int, 3>{128, 128, 128});  // mirror, 16 ×8, within
    CHECK(rgb(2, 0) == std::array<int, 3>{255, 0, 0});      // mirror, 17: beyond 16
    CHECK(rgb(0, 1) == std::array<int, 3>{64, 64, 64});     // elsewhere, 8: within
    CHECK(rgb(1, 1) == std::array<int, 3>{255, 0, 0});      // elsewhere, 9: beyond 8

    const Image8 strip = cli::comparison_strip(a, b, mask);
    CHECK(strip.width == 12);
    CHECK(strip.height == 2);
    CHECK(strip.pixel(5, 0)[1] == 116);   // the reference's second pixel
    CHECK(strip.pixel(10, 0)[0] == 255);  // the error map's third pixel

    // Without mirror pixels the mirror share is 1, not a division by zero.
    CHECK(cli::mirror_error_stats(a, a, std::vector<uint8_t>(8, 0)).mirror_within == 1.0);
}

TEST_CASE("the mirror mask is where the reference's camera rays hit a mirror first") {
    auto scene = load_gltf(test::source_path("tests/data/gltf/mirror_plane.gltf"));
    REQUIRE(scene.has_value());
    EvaluateOptions eval;
    eval.aspect = 64.0f / 48.0f;
    const SceneFrame frame = evaluate_scene(*scene, eval);
    auto ref = cli::render_mirror_reference(*scene, frame, 64, 48, BeamOptions{});
    REQUIRE(ref.has_value());
    // The eye pass's view of the same frame: mirrors in the placeholder colour, everything else as the reference.
    reference::ReferenceOptions eye;
    eye.width = 64;
    eye.height = 48;
    eye.eye_pass_placeholders = true;
    auto flat = reference::render_reference(*scene, frame, eye);
    REQUIRE(flat.has_value());
    size_t mirror = 0, differing_inside = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            const float* p = ref->image.pixel(x, y);
            const float* q = flat->pixel(x, y);
            const bool same = p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
            if (ref->mirror_mask[size_t(y) * 64 + size_t(x)]) {
                ++mirror;
                differing_inside += !same;
            } else {
                CAPTURE(x);
                CAPTURE(y);
                REQUIRE(same);
            }
        }
    CHECK(mirror > 64 * 48 / 20);  // the plane fills a good part of the view
    CHECK(mirror < 64 * 48);
    CHECK(differing_inside > mirror / 2);  // reflections, not the placeholder
}
