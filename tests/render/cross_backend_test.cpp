// GL against Vulkan on the same scenes: at most 0.1 % of pixels may differ by more than 2/255.
#include "render_job.hpp"
#include "test_support.hpp"

#include <nlbt/gltf.hpp>

#include <doctest/doctest.h>

using namespace nlbt;

namespace {

Image8 render(const Scene& scene, cli::Renderer renderer, int w, int h) {
    cli::RenderRequest request;
    request.renderer = renderer;
    request.width = w;
    request.height = h;
    const gpu::DeviceOptions options = test::test_device_options();
    request.validation = true;
    request.on_message = options.on_message;
    auto r = cli::render_scene(scene, request);
    REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
    return encode_srgb(r->image);
}

}  // namespace

TEST_CASE("GL and Vulkan render the same images") {
    for (const std::string file :
         {"unlit_shapes.gltf", "unlit_textured.gltf", "lit_scene.gltf", "mirror_plane.gltf", "animated_scene.gltf"}) {
        CAPTURE(file);
        auto scene = load_gltf(test::source_path("tests/data/gltf/" + file));
        REQUIRE_MESSAGE(scene.has_value(), (scene ? std::string() : scene.error().message));
        const Image8 gl = render(*scene, cli::Renderer::OpenGL, 192, 144);
        const Image8 vk = render(*scene, cli::Renderer::Vulkan, 192, 144);
        CHECK(test::expect_images_close("cross_" + file, gl, vk, 2, 0.001));
    }
    test::check_no_messages();
}
