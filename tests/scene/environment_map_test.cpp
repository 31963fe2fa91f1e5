// Equirectangular environment maps (scene/environment_map.hpp): loading and the lookup every CPU renderer uses.
#include "scene/environment_map.hpp"
#include "core/image.hpp"
#include "shared/environment.glsl"
#include "shared/glsl_cpp.h"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

using namespace nlbt;

namespace {

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("nlbt_env_" + name)).string();
}

}  // namespace

TEST_CASE("environment map: directions read the latitude-longitude image where glTF's axes say") {
    // u = 0.5 looks down -z, growing towards +x; v = 0 is the zenith.
    CHECK(glsl::environment_map_uv(glm::vec3(0, 0, -1)).x == doctest::Approx(0.5f));
    CHECK(glsl::environment_map_uv(glm::vec3(1, 0, 0)).x == doctest::Approx(0.75f));
    CHECK(glsl::environment_map_uv(glm::vec3(-1, 0, 0)).x == doctest::Approx(0.25f));
    CHECK(glsl::environment_map_uv(glm::vec3(0, 3, 0)).y == doctest::Approx(0.0f));
    CHECK(glsl::environment_map_uv(glm::vec3(0, -1, 0)).y == doctest::Approx(1.0f));
    CHECK(glsl::environment_map_uv(glm::vec3(0, 0, 2)).y == doctest::Approx(0.5f));

    // A 4x2 map: each texel its own colour; bilinear between centres, u repeating, v clamped.
    ImageF map(4, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            float* p = map.pixel(x, y);
            p[0] = float(x);
            p[1] = float(y);
            p[2] = 0.0f;
            p[3] = 1.0f;
        }
    // Straight up (v = 0, clamped onto the top row's centre) at u = 0.5: between texels 1 and 2 of row 0.
    const glm::vec3 up = sample_environment_map(map, glm::vec3(0, 1, 0.0f) + glm::vec3(0, 0, -1e-6f));
    CHECK(up.y == doctest::Approx(0.0f));
    CHECK(up.x == doctest::Approx(1.5f).epsilon(0.01));
    // Looking down +z: u = 0 (or 1), the seam: half texel 3, half texel 0 (repeat), v = 0.5 between the rows.
    const glm::vec3 back = sample_environment_map(map, glm::vec3(0, 0, 1));
    CHECK(back.x == doctest::Approx(1.5f).epsilon(0.01));  // (3 + 0) / 2
    CHECK(back.y == doctest::Approx(0.5f));
}

TEST_CASE("environment map: PNGs are decoded from sRGB, bad files are refused with the file named") {
    Image8 img(8, 4);
    for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = (i % 4 == 3) ? 255 : 188;
    const std::string png = temp_path("grey.png");
    REQUIRE(write_png(png, img).has_value());
    auto map = load_environment_map(png);
    REQUIRE(map.has_value());
    CHECK(map->width == 8);
    CHECK(map->height == 4);
    CHECK(map->pixel(3, 2)[0] == doctest::Approx(srgb_to_linear(188.0f / 255.0f)));
    CHECK(map->pixel(3, 2)[3] == 1.0f);

    const std::string text = temp_path("not_an_image.png");
    std::ofstream(text) << "hello";
    auto bad = load_environment_map(text);
    REQUIRE(!bad);
    CHECK(bad.error().message.find(text) != std::string::npos);
    CHECK(bad.error().message.find("cannot read the image") != std::string::npos);

    Image8 thin(1, 4);
    const std::string thin_png = temp_path("thin.png");
    REQUIRE(write_png(thin_png, thin).has_value());
    auto refused = load_environment_map(thin_png);
    REQUIRE(!refused);
    CHECK(refused.error().message.find("1x4") != std::string::npos);
    std::filesystem::remove(png);
    std::filesystem::remove(text);
    std::filesystem::remove(thin_png);
}
