// The public API as an application uses it (nlbt/nlbt.hpp only, on the backend under test): a scene built in code
// with nodes, frames described by the application's camera, projection, jitter and transforms, each against the
// Embree reference of the same frame; and the errors an application can cause, naming the field.
#include "app_scene.hpp"
#include "test_scenes.hpp"
#include "test_support.hpp"

#include <nlbt/nlbt.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <doctest/doctest.h>

#include <cmath>

using namespace nlbt;

namespace {

using test::kHeight;
using test::kWidth;

ContextDesc context_desc() {
    ContextDesc desc;
    desc.backend = test::backend_under_test() == gpu::BackendType::OpenGL ? Backend::OpenGL : Backend::Vulkan;
    const gpu::DeviceOptions o = test::test_device_options();
    desc.validation = o.validation;
    desc.on_message = o.on_message;
    return desc;
}

struct Shared {
    test::AppScene app = test::app_scene();
    std::unique_ptr<Context> context;
    std::unique_ptr<SceneRenderer> renderer;
    Shared() {
        auto c = Context::create(context_desc());
        REQUIRE_MESSAGE(c.has_value(), (c ? std::string() : c.error().message));
        context = std::move(c).value();
        BeamOptions o;
        o.bt_triangles = 200;
        auto r = context->create_renderer(app.scene, o);
        REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
        renderer = std::move(r).value();
    }
};

Shared& shared() {
    static Shared s;
    return s;
}

using test::kView;

Image8 reference_of(const Scene& scene, const FrameDesc& desc) {
    return test::reference_of(scene, desc, shared().renderer->options().max_depth);
}

Image8 render(const FrameDesc& desc, FrameResult* result = nullptr) {
    auto frame = shared().renderer->render(desc);
    REQUIRE_MESSAGE(frame.has_value(), (frame ? std::string() : frame.error().message));
    if (result) *result = *frame;
    return encode_srgb(frame->image);
}

using test::app_frame;

// At most 3 % of the pixels beyond 16/255 of the reference (the mirror's BT approximation and edges), and a
// picture that differs from the plain app_frame's where `changes` (so that a field the renderers ignored would fail).
void expect_like_reference(const std::string& name, const FrameDesc& desc, bool changes = true) {
    const Image8 gpu = render(desc);
    const Image8 ref = reference_of(shared().app.scene, desc);
    CHECK(test::expect_images_close("api_" + name, gpu, ref, 16, 0.03));
    CAPTURE(name);
    if (changes) CHECK(compare_images(gpu, render(app_frame()), 2).fraction_over > 0.05);
}

}  // namespace

TEST_CASE("clip_from_gl of glm::perspective is the camera's own perspective") {
    CameraView c;
    c.yfov = 0.9f;
    c.znear = 0.1f;
    c.zfar = 50.0f;
    const glm::mat4 ours = c.perspective(4.0f / 3.0f);
    const glm::mat4 theirs = clip_from_gl(glm::perspective(0.9f, 4.0f / 3.0f, 0.1f, 50.0f));
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) CHECK(theirs[i][j] == doctest::Approx(ours[i][j]).epsilon(1e-5));
}

TEST_CASE("a mirror scene built in code renders through Context and SceneRenderer like the reference") {
    FrameResult result;
    const FrameDesc desc = app_frame();
    const Image8 gpu = render(desc, &result);
    CHECK(result.beam_traced);
    CHECK(result.stats.beams > 0);
    CHECK(result.draws == 3);
    CHECK_FALSE(result.default_camera);
    // The picture comes back to the CPU, so the frame waits at least for it (the embedding goal is none; counted
    // here so that the figure is measured, docs/PERFORMANCE.md).
    CHECK(result.cpu_waits >= 1);
    MESSAGE("CPU waits in a beam-traced frame on " << test::backend_label() << ": " << result.cpu_waits);
    CHECK(test::expect_images_close("api_mirror", gpu, reference_of(shared().app.scene, desc), 16, 0.03));
    test::check_no_messages();
}

TEST_CASE("the application's projection: off-centre, infinite, reverse-Z and jittered, each like the reference") {
    FrameDesc desc = app_frame();
    // Off-centre: the picture's window shifted right and up (a tiled or stereo view).
    glm::mat4 off = *desc.projection;
    off[2][0] = 0.31f;  // not a whole number of pixels
    off[2][1] = -0.17f;
    desc.projection = off;
    expect_like_reference("off_centre", desc);
    // An infinite far plane (OpenGL's limit of glm::perspective as far goes to infinity): the scene lies well within
    // the finite one's far plane, so the picture stays.
    desc.projection = clip_from_gl(glm::infinitePerspective(0.9f, float(kWidth) / float(kHeight), 0.1f));
    expect_like_reference("infinite", desc, false);
    // Reverse Z (depth 1 at the near plane), finite and infinite: the same picture as forward Z.
    const float f = 1.0f / std::tan(0.45f), aspect = float(kWidth) / float(kHeight), n = 0.1f, far = 50.0f;
    glm::mat4 reverse(0.0f);
    reverse[0][0] = f / aspect;
    reverse[1][1] = -f;
    reverse[2][3] = -1.0f;
    reverse[2][2] = n / (far - n);
    reverse[3][2] = n * far / (far - n);
    desc.projection = reverse;
    expect_like_reference("reverse_z", desc, false);
    reverse[2][2] = 0.0f;
    reverse[3][2] = n;
    desc.projection = reverse;
    expect_like_reference("reverse_z_infinite", desc, false);
    // Jitter moves the picture by that many pixels: half a pixel here, against the reference's same rays.
    desc = app_frame();
    desc.jitter_px = glm::vec2(0.5f, -0.5f);
    expect_like_reference("jitter", desc);
    test::check_no_messages();
}

TEST_CASE("node transforms of a frame move the application's objects, and the mirror shows them moved") {
    FrameDesc desc = app_frame();
    const Image8 before = render(desc);
    const NodeTransform moved[] = {{shared().app.red_node, glm::translate(glm::mat4(1.0f), glm::vec3(1.2f, 0, 1.2f))}};
    desc.node_transforms = moved;
    const Image8 after = render(desc);
    CHECK(compare_images(before, after, 16).fraction_over > 0.01);
    CHECK(test::expect_images_close("api_moved", after, reference_of(shared().app.scene, desc), 16, 0.03));
    // Lights of the frame replace the scene's.
    desc = app_frame();
    WorldLight red;
    red.type = LightType::Directional;
    red.direction = glm::normalize(glm::vec3(0.3f, -1.0f, -0.2f));
    red.color = glm::vec3(1.0f, 0.2f, 0.2f);
    red.intensity = 3.0f;
    desc.lights = std::vector<WorldLight>{red};
    expect_like_reference("lights", desc);
    test::check_no_messages();
}

TEST_CASE("errors an application can cause name the field, and leave no picture") {
    auto message = [](const auto& r) { return r.has_value() ? std::string("(no error)") : r.error().message; };
    SceneRenderer& r = *shared().renderer;
    FrameDesc d = app_frame();
    d.width = 0;
    CHECK(message(r.render(d)).find("FrameDesc::width") != std::string::npos);
    d = app_frame();
    glm::mat4 ortho = clip_from_gl(glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, 0.1f, 10.0f));
    d.projection = ortho;
    CHECK(message(r.render(d)).find("FrameDesc::projection") != std::string::npos);
    d = app_frame();
    d.view = glm::scale(kView, glm::vec3(2.0f));
    CHECK(message(r.render(d)).find("not rigid") != std::string::npos);
    d = app_frame();
    const NodeTransform bad[] = {{99, glm::mat4(1.0f)}};
    d.node_transforms = bad;
    CHECK(message(r.render(d)).find("node_transforms[0]") != std::string::npos);
    d = app_frame();
    d.jitter_px = glm::vec2(3.0f, 0.0f);
    CHECK(message(r.render(d)).find("jitter_px") != std::string::npos);
    d = app_frame();
    d.lights = std::vector<WorldLight>(9);
    CHECK(message(r.render(d)).find("FrameDesc::lights") != std::string::npos);
    const int bad_mesh[] = {7};
    CHECK(message(r.update_meshes(bad_mesh)).find("meshes[0]") != std::string::npos);
    BeamOptions o;
    o.max_depth = 0;
    CHECK(message(shared().context->create_renderer(shared().app.scene, o)).find("max_depth 0") != std::string::npos);
    Scene broken = shared().app.scene;
    broken.nodes[0].mesh = 42;
    CHECK(message(shared().context->create_renderer(broken)).find("42") != std::string::npos);
    test::check_no_messages();
}
