// GL embedding: nlbt renders through an application's own EGL context and leaves it usable.
#include "gl_app_context.hpp"
#include "gl_test_helpers.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdlib>

using namespace nlbt;
using namespace nlbt::test::gl;

namespace {

const bool g_label_gl = [] { return setenv("NLBT_TEST_BACKEND", "gl", 1) == 0; }();

// The application's own rendering: a clear of its own framebuffer, read back with its own state.
void app_clear_and_check(const char* when) {
    CAPTURE(when);
    GLuint texture = 0, fbo = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &texture);
    glTextureStorage2D(texture, 1, GL_RGBA8, 8, 8);
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, texture, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    uint8_t px[8 * 8 * 4] = {};
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, 8, 8, GL_RGBA, GL_UNSIGNED_BYTE, px);
    CHECK(int(px[2]) == 255);
    CHECK(int(px[8 * 8 * 4 - 2]) == 255);
    CHECK(glGetError() == GL_NO_ERROR);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &texture);
}

int g_app_messages = 0;
void GLAPIENTRY app_debug_callback(GLenum, GLenum, GLuint, GLenum, GLsizei, const GLchar*, const void* user) {
    ++*static_cast<int*>(const_cast<void*>(user));
}

}  // namespace

TEST_CASE("gl embedding: nlbt over the application's context renders and leaves the context usable") {
    AppContext app;
    app_clear_and_check("before nlbt");
    GLint origin_before = 0;
    glClipControl(GL_UPPER_LEFT, GL_NEGATIVE_ONE_TO_ONE);  // the application's own convention
    glGetIntegerv(GL_CLIP_ORIGIN, &origin_before);
    // The application's own debug callback and framebuffer binding, which nlbt must hand back.
    glEnable(GL_DEBUG_OUTPUT);
    glDebugMessageCallback(app_debug_callback, &g_app_messages);
    GLuint app_fbo = 0;
    glCreateFramebuffers(1, &app_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, app_fbo);

    {
        gpu::GlDeviceOptions options;
        options.debug_output = true;
        options.on_message = test::test_device_options().on_message;
        auto created = gpu::create_gl_device_over_current_context(options);
        REQUIRE_MESSAGE(created.has_value(), (created ? std::string() : created.error().message));
        auto device = std::move(created).value();
        CHECK_FALSE(device->info().owns_context);

        auto vs = make_shader(*device, gpu::ShaderStage::Vertex, "pulled.vert", kPulledVertex);
        auto fs = make_shader(*device, gpu::ShaderStage::Fragment, "color.frag", kColorFragment);
        gpu::GraphicsPipelineDesc desc;
        desc.vertex = vs.get();
        desc.fragment = fs.get();
        desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
        desc.push_constant_bytes = 32;
        desc.color_formats = {gpu::Format::RGBA8Unorm};
        auto pipeline = must(device->create_pipeline(desc));
        // A triangle over the top-left half of the target: the diagonal, the top row and the left column.
        const std::vector<Vertex> v = {
            {{-1, -1, 0.5f, 1}, {1, 0, 0, 1}}, {{-1, 1, 0.5f, 1}, {1, 0, 0, 1}}, {{1, -1, 0.5f, 1}, {1, 0, 0, 1}}};
        auto vbuf = storage_buffer(*device, v.data(), v.size() * sizeof(Vertex));
        auto target = must(device->create_texture(
            {32, 32, gpu::Format::RGBA8Unorm, gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "embedded"}));

        auto list = device->create_command_list();
        gpu::RenderPassDesc pass;
        pass.colors = {{target.get(), gpu::LoadOp::Clear, {0, 1, 0, 1}}};
        list->begin_render_pass(pass);
        list->bind_pipeline(*pipeline);
        list->bind_buffer(0, *vbuf);
        const float push[8] = {1, 1, 1, 1, 0, 0, 0, 0};
        list->push_constants(push, sizeof push);
        list->draw(3);
        list->end_render_pass();
        device->wait(device->submit(*list));

        GLint origin_after = 0;
        glGetIntegerv(GL_CLIP_ORIGIN, &origin_after);
        CHECK(origin_after == origin_before);  // restored after the submission
        GLint fbo_after = 0;
        glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo_after);
        CHECK(GLuint(fbo_after) == app_fbo);

        Image8 image = read_rgba8(*device, *target);
        CHECK(int(image.pixel(1, 1)[0]) == 255);    // top-left: inside the triangle
        CHECK(int(image.pixel(30, 30)[1]) == 255);  // bottom-right: the clear colour
        CHECK(int(image.pixel(30, 30)[0]) == 0);
        CHECK(int(image.pixel(28, 1)[0]) == 255);  // top row, right: inside (rows from the top)
        CHECK(int(image.pixel(1, 28)[0]) == 255);  // left column, bottom: inside
        test::check_no_messages();
        // While nlbt listens, the application's messages still reach the application.
        glDebugMessageInsert(GL_DEBUG_SOURCE_APPLICATION, GL_DEBUG_TYPE_MARKER, 1, GL_DEBUG_SEVERITY_NOTIFICATION, -1,
                             "app");
        CHECK(g_app_messages == 1);
        test::check_no_messages();  // a notification is not forwarded to nlbt's on_message
    }

    CHECK(eglGetCurrentContext() == app.context);
    GLint origin_end = 0;
    glGetIntegerv(GL_CLIP_ORIGIN, &origin_end);
    CHECK(origin_end == GL_UPPER_LEFT);
    void* callback = nullptr;
    glGetPointerv(GL_DEBUG_CALLBACK_FUNCTION, &callback);
    CHECK(callback == reinterpret_cast<void*>(&app_debug_callback));
    glDebugMessageInsert(GL_DEBUG_SOURCE_APPLICATION, GL_DEBUG_TYPE_MARKER, 1, GL_DEBUG_SEVERITY_HIGH, -1, "app");
    CHECK(g_app_messages == 2);  // the application's own message reached its own callback
    glDeleteFramebuffers(1, &app_fbo);
    app_clear_and_check("after nlbt");
}

TEST_CASE("gl embedding: without a current context the device is refused with a message") {
    REQUIRE(eglGetCurrentContext() == EGL_NO_CONTEXT);
    auto created = gpu::create_gl_device_over_current_context({});
    REQUIRE_FALSE(created.has_value());
    CHECK(created.error().message.find("no GL context is current") != std::string::npos);
}

TEST_CASE("gl embedding: a compatibility-profile context is refused with a message") {
    AppContext app(EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT);
    auto created = gpu::create_gl_device_over_current_context({});
    REQUIRE_FALSE(created.has_value());
    CHECK(created.error().message.find("not a core profile") != std::string::npos);
    CHECK(eglGetCurrentContext() == app.context);
}
