// Image tests of the eye pass against the Embree reference, on the backend under test.
#include "render_job.hpp"
#include "test_support.hpp"

#include <nlbt/gltf.hpp>

#include <doctest/doctest.h>

using namespace nlbt;

namespace {

Scene load(const std::string& name) {
    auto scene = load_gltf(test::source_path("tests/data/gltf/" + name));
    REQUIRE_MESSAGE(scene.has_value(), (scene ? std::string() : scene.error().message));
    return std::move(scene).value();
}

Image8 render(const Scene& scene, cli::Renderer renderer, int w, int h, float time = 0.0f) {
    cli::RenderRequest request;
    request.renderer = renderer;
    request.width = w;
    request.height = h;
    request.time = time;
    const gpu::DeviceOptions options = test::test_device_options();
    request.validation = options.validation;
    request.on_message = options.on_message;
    auto r = cli::render_scene(scene, request);
    REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
    return encode_srgb(r->image);
}

cli::Renderer gpu_renderer() {
    return test::backend_under_test() == gpu::BackendType::OpenGL ? cli::Renderer::OpenGL : cli::Renderer::Vulkan;
}

// Primary visibility of unlit scenes: at least 99 % of the pixels within 8/255 of the reference.
void check_against_reference(const std::string& file, int w, int h, int tolerance, double max_fraction,
                             float time = 0) {
    const Scene scene = load(file);
    const Image8 gpu = render(scene, gpu_renderer(), w, h, time);
    const Image8 ref = render(scene, cli::Renderer::Embree, w, h, time);
    CHECK(test::expect_images_close(file, gpu, ref, tolerance, max_fraction));
    test::check_no_messages();
}

}  // namespace

TEST_CASE("unlit overlapping shapes match the reference (primary visibility)") {
    check_against_reference("unlit_shapes.gltf", 160, 120, 8, 0.01);
}

TEST_CASE("an unlit textured quad matches the reference (texture orientation and sampling)") {
    check_against_reference("unlit_textured.gltf", 128, 128, 8, 0.01);
}

TEST_CASE("a lit scene matches the reference (shared shading model)") {
    check_against_reference("lit_scene.gltf", 160, 120, 8, 0.01);
}

TEST_CASE("non-square images keep the aspect: the same scene at 200x100 and 100x200") {
    check_against_reference("unlit_shapes.gltf", 200, 100, 8, 0.01);
    check_against_reference("unlit_shapes.gltf", 100, 200, 8, 0.01);
}

TEST_CASE("an animated scene matches the reference at several times, and it does move") {
    for (float t : {0.0f, 0.3f, 0.8f}) {
        CAPTURE(t);
        check_against_reference("animated_scene.gltf", 128, 96, 8, 0.01, t);
    }
    const Scene scene = load("animated_scene.gltf");
    const Image8 a = render(scene, gpu_renderer(), 128, 96, 0.0f);
    const Image8 b = render(scene, gpu_renderer(), 128, 96, 0.8f);
    CHECK(compare_images(a, b, 8).fraction_over > 0.02);
    test::check_no_messages();
}
