// glTF files nobody in this project wrote (Debian's assimp-testmodels): both GPU backends against Embree,
// and the package's deliberately broken files refused with a message.
#include "render_job.hpp"
#include "test_support.hpp"

#include <nlbt/gltf.hpp>

#include <doctest/doctest.h>

#include <filesystem>

using namespace nlbt;

namespace {

const std::string kModels = "/usr/share/assimp/models/glTF2/";

Image8 render(const Scene& scene, cli::Renderer renderer) {
    cli::RenderRequest request;
    request.renderer = renderer;
    request.width = 160;
    request.height = 120;
    const gpu::DeviceOptions options = test::test_device_options();
    request.validation = options.validation;
    request.on_message = options.on_message;
    auto r = cli::render_scene(scene, request);
    REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
    return encode_srgb(r->image);
}

}  // namespace

TEST_CASE("foreign glTF models render like the reference") {
    // scripts/test installs assimp-testmodels; without it this test fails rather than passing vacuously.
    REQUIRE_MESSAGE(std::filesystem::exists(kModels), "Debian package assimp-testmodels is not installed");
    const cli::Renderer gpu =
        test::backend_under_test() == gpu::BackendType::OpenGL ? cli::Renderer::OpenGL : cli::Renderer::Vulkan;
    for (const std::string file :
         {"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", "BoxTextured-glTF/BoxTextured.gltf",
          "BoxTextured-glTF-Embedded/BoxTextured.gltf", "ClearCoat-glTF/ClearCoatTest.gltf",
          "textureTransform/TextureTransformTest.gltf", "cameras/Cameras.gltf"}) {
        CAPTURE(file);
        auto scene = load_gltf(kModels + file);
        REQUIRE_MESSAGE(scene.has_value(), (scene ? std::string() : scene.error().message));
        const Image8 a = render(*scene, gpu);
        const Image8 b = render(*scene, cli::Renderer::Embree);
        std::string name = file.substr(file.find('/') + 1);
        CHECK(test::expect_images_close("foreign_" + name, a, b, 8, 0.01));
    }
    test::check_no_messages();
}

TEST_CASE("foreign broken files are refused with a message naming the problem") {
    REQUIRE(std::filesystem::exists(kModels));
    const std::pair<const char*, const char*> cases[] = {
        {"IndexOutOfRange/IndexOutOfRange.gltf", "out of range"},
        {"IndexOutOfRange/AllIndicesOutOfRange.gltf", "out of range"},
        {"MissingBin/BoxTextured.gltf", "BoxTextured0.bin"},
        {"RecursiveNodes/RecursiveNodes.gltf", "cycle"},
        {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "infinite"},
    };
    for (const auto& [file, fragment] : cases) {
        CAPTURE(std::string(file));
        auto scene = load_gltf(kModels + file);
        REQUIRE_FALSE(scene.has_value());
        CHECK(scene.error().kind == ErrorKind::InvalidInput);
        CHECK(scene.error().message.find(fragment) != std::string::npos);
        CHECK(scene.error().message.find(file) != std::string::npos);
    }
}
