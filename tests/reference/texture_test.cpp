// Base colour texture sampling against hand-computed texel values: nearest, bilinear, the three wrap modes, sRGB.
#include "test_scenes.hpp"

#include <doctest/doctest.h>

using namespace nlbt;
using namespace nlbt::test;
using reference::sample_base_color;

namespace {

// sRGB-decoded 8-bit values (IEC 61966-2-1), computed by hand: ((v/255 + 0.055) / 1.055)^2.4.
constexpr float k64 = 0.0512695f;
constexpr float k128 = 0.2158605f;

// A 4x2 image whose red channel along row 0 is 0, 64, 128, 255 and along row 1 is 255 everywhere;
// green 0 everywhere, alpha 128 (alpha is linear: 128/255).
SceneImage strip() {
    SceneImage image;
    image.width = 4;
    image.height = 2;
    const uint8_t reds[4] = {0, 64, 128, 255};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) image.rgba.insert(image.rgba.end(), {y == 0 ? reds[x] : uint8_t(255), 0, 0, 128});
    return image;
}

SceneTexture sampler(FilterMode filter, WrapMode wrap) {
    SceneTexture t;
    t.image = 0;
    t.mag = filter;
    t.min = filter;
    t.wrap_s = wrap;
    t.wrap_t = WrapMode::ClampToEdge;
    return t;
}

// Red channel at (u, v) with v on row 0's centre unless given.
float red(FilterMode filter, WrapMode wrap, float u, float v = 0.25f) {
    return sample_base_color(strip(), sampler(filter, wrap), {u, v}).x;
}

}  // namespace

TEST_CASE("nearest sampling picks the texel whose square holds the point, decoded from sRGB") {
    using enum FilterMode;
    using enum WrapMode;
    CHECK(red(Nearest, Repeat, 0.125f) == 0.0f);
    CHECK(red(Nearest, Repeat, 0.2499f) == 0.0f);
    CHECK(red(Nearest, Repeat, 0.2501f) == doctest::Approx(k64).epsilon(1e-5));
    CHECK(red(Nearest, Repeat, 0.625f) == doctest::Approx(k128).epsilon(1e-5));
    CHECK(red(Nearest, Repeat, 0.99f) == 1.0f);
    CHECK(red(Nearest, Repeat, 0.125f, 0.75f) == 1.0f);  // v = 0.75 is row 1 (rows top first)
    const glm::vec4 texel = sample_base_color(strip(), sampler(Nearest, Repeat), {0.625f, 0.25f});
    CHECK(texel.y == 0.0f);
    CHECK(texel.w == doctest::Approx(128.0f / 255.0f));
    // Outside [0, 1]: u = -0.1 is texel -1.
    CHECK(red(Nearest, Repeat, -0.1f) == 1.0f);          // wraps to texel 3
    CHECK(red(Nearest, ClampToEdge, -0.1f) == 0.0f);     // clamps to texel 0
    CHECK(red(Nearest, MirroredRepeat, -0.1f) == 0.0f);  // mirrors to texel 0
    CHECK(red(Nearest, Repeat, 1.3f) == doctest::Approx(k64).epsilon(1e-5));
    CHECK(red(Nearest, ClampToEdge, 1.3f) == 1.0f);
    CHECK(red(Nearest, MirroredRepeat, 1.3f) == doctest::Approx(k128).epsilon(1e-5));  // 5.2 -> texel 2
}

TEST_CASE("bilinear sampling blends the decoded texels around the point, with the wrap modes at the edges") {
    using enum FilterMode;
    using enum WrapMode;
    // Exactly on texel centres: the texel itself.
    CHECK(red(Linear, Repeat, 0.375f) == doctest::Approx(k64).epsilon(1e-5));
    CHECK(red(Linear, Repeat, 0.625f) == doctest::Approx(k128).epsilon(1e-5));
    // Half-way between texels 1 and 2: the mean of the linear values (the sRGB decode of 96 would be 0.1170).
    CHECK(red(Linear, Repeat, 0.5f) == doctest::Approx(0.5f * (k64 + k128)).epsilon(1e-5));
    CHECK(red(Linear, Repeat, 0.4375f) == doctest::Approx(0.75f * k64 + 0.25f * k128).epsilon(1e-5));
    // u = 0: half-way between texel 0 and its left neighbour, which the wrap mode names.
    CHECK(red(Linear, Repeat, 0.0f) == doctest::Approx(0.5f));  // texel 3 (1.0) and texel 0 (0.0)
    CHECK(red(Linear, ClampToEdge, 0.0f) == 0.0f);              // texel 0 twice
    CHECK(red(Linear, MirroredRepeat, 0.0f) == 0.0f);           // texel 0 and its mirror image, texel 0
    // u = 1.125: u * 4 - 0.5 = 4 exactly, i.e. texel 4 at full weight.
    CHECK(red(Linear, Repeat, 1.125f) == 0.0f);          // texel 0
    CHECK(red(Linear, ClampToEdge, 1.125f) == 1.0f);     // texel 3
    CHECK(red(Linear, MirroredRepeat, 1.125f) == 1.0f);  // texel 3 (mirror of 4)
    // Vertical blend between the rows (v = 0.5 is the border; t clamps).
    CHECK(red(Linear, Repeat, 0.125f, 0.5f) == doctest::Approx(0.5f));
    CHECK(red(Linear, Repeat, 0.125f, 0.0f) == 0.0f);  // clamped in v: row 0 only
}

TEST_CASE("a textured unlit quad shows its texels upright, top-left texel in the top-left corner") {
    // A 4x4 nearest-filtered texture over a quad filling a 16x16 picture: each texel covers 4x4 pixels.
    TestScene s;
    SceneImage image;
    image.width = 4;
    image.height = 4;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) image.rgba.insert(image.rgba.end(), {uint8_t(x * 85), uint8_t(y * 85), 255, 255});
    s.scene.images.push_back(image);
    s.scene.textures.push_back(sampler(FilterMode::Nearest, WrapMode::Repeat));
    Material m = unlit({1, 1, 1});
    m.base_color = {0.5f, 1.0f, 1.0f, 1.0f};  // the factor multiplies the texel
    m.base_color_texture = 0;
    s.add(quad_z(-2, 2, -2, 2, -2, s.add_material(m)));
    s.frame.camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.57079632679f);
    auto rendered = reference::render_reference(s.scene, s.frame, options(16, 16));
    REQUIRE(rendered.has_value());
    int wrong = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const float* p = rendered->pixel(x, y);
            const float r = 0.5f * srgb_to_linear(float((x / 4) * 85) / 255.0f);
            const float g = srgb_to_linear(float((y / 4) * 85) / 255.0f);
            if (std::abs(p[0] - r) > 1e-6f || std::abs(p[1] - g) > 1e-6f || p[2] != 1.0f) ++wrong;
        }
    CHECK(wrong == 0);
}
