// Unit tests of the core image helpers: sRGB transfer, PNG round trip, comparison figures.
#include "core/image.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

using namespace nlbt;

TEST_CASE("sRGB transfer round-trips every 8-bit value") {
    for (int i = 0; i < 256; ++i) {
        const float c = float(i) / 255.0f;
        CHECK(std::lround(linear_to_srgb(srgb_to_linear(c)) * 255.0f) == i);
    }
    CHECK(linear_to_srgb(0.5f) == doctest::Approx(0.7354).epsilon(0.001));
    CHECK(linear_to_srgb(std::nanf("")) == 0.0f);
}

TEST_CASE("PNG round trip keeps pixels and row order") {
    Image8 img(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) {
            uint8_t* p = img.pixel(x, y);
            p[0] = uint8_t(x * 80), p[1] = uint8_t(y * 200), p[2] = 7, p[3] = 255;
        }
    const std::string path = test::artifact_dir() + "/roundtrip.png";
    REQUIRE(write_png(path, img).has_value());
    auto back = read_png(path);
    REQUIRE(back.has_value());
    CHECK(back->width == 3);
    CHECK(back->height == 2);
    CHECK(back->rgba == img.rgba);
}

TEST_CASE("a PNG that cannot be written leaves nothing behind") {
    Image8 img(2, 2);
    auto status = write_png("/nonexistent-folder/x.png", img);
    CHECK_FALSE(status.has_value());
    CHECK(status.error().message.find("/nonexistent-folder/x.png") != std::string::npos);
}

TEST_CASE("comparison figures") {
    Image8 a(10, 10), b(10, 10);
    for (auto& v : a.rgba) v = 100;
    b = a;
    auto same = compare_images(a, b);
    CHECK(std::isinf(same.psnr_db));
    CHECK(same.max_channel_diff == 0);
    b.pixel(3, 4)[1] = 110;  // one pixel off by 10 in one channel
    auto d = compare_images(a, b, 2);
    CHECK(d.max_channel_diff == 10);
    CHECK(d.fraction_over == doctest::Approx(0.01));
    CHECK(d.psnr_db == doctest::Approx(10.0 * std::log10(255.0 * 255.0 / (100.0 / 300.0))));
    CHECK(fraction_within(a, b, 9) == doctest::Approx(0.99));
    Image8 c(5, 5);
    CHECK_FALSE(compare_checked(a, c).has_value());
}
