// GL state after nlbt: an application sets unusual values for every piece of state nlbt's GL backend touches, renders
// a beam-traced frame through the public API in its own context, and reads every value back unchanged.
#include "app_scene.hpp"
#include "gl_app_context.hpp"
#include "test_support.hpp"

#include <nlbt/nlbt.hpp>

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

#include <doctest/doctest.h>

#include <functional>
#include <string>
#include <vector>

using namespace nlbt;
using nlbt::test::gl::AppContext;

namespace {

GLuint compile_program() {
    const char* vs = "#version 450\nvoid main() { gl_Position = vec4(0.0); }\n";
    const char* fs = "#version 450\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n";
    const GLuint program = glCreateProgram();
    for (auto [type, text] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
        const GLuint s = glCreateShader(type);
        glShaderSource(s, 1, &text, nullptr);
        glCompileShader(s);
        glAttachShader(program, s);
        glDeleteShader(s);
    }
    glLinkProgram(program);
    GLint linked = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &linked);
    REQUIRE(linked);
    return program;
}

// Every value the test reads, by name: the list is the test's own, not the backend's.
std::vector<std::pair<std::string, double>> read_state() {
    std::vector<std::pair<std::string, double>> out;
    const auto i = [&](const std::string& name, GLenum e) {
        GLint v[4] = {};
        glGetIntegerv(e, v);
        for (int k = 0; k < 4; ++k) out.push_back({name + "[" + std::to_string(k) + "]", double(v[k])});
    };
    const auto enabled = [&](const std::string& name, GLenum e) { out.push_back({name, double(glIsEnabled(e))}); };
    for (auto [name, cap] : {std::pair{"BLEND", GL_BLEND},
                             {"STENCIL_TEST", GL_STENCIL_TEST},
                             {"DITHER", GL_DITHER},
                             {"POLYGON_OFFSET_FILL", GL_POLYGON_OFFSET_FILL},
                             {"RASTERIZER_DISCARD", GL_RASTERIZER_DISCARD},
                             {"DEPTH_CLAMP", GL_DEPTH_CLAMP},
                             {"PRIMITIVE_RESTART", GL_PRIMITIVE_RESTART},
                             {"PRIMITIVE_RESTART_FIXED_INDEX", GL_PRIMITIVE_RESTART_FIXED_INDEX},
                             {"COLOR_LOGIC_OP", GL_COLOR_LOGIC_OP},
                             {"SAMPLE_ALPHA_TO_COVERAGE", GL_SAMPLE_ALPHA_TO_COVERAGE},
                             {"SAMPLE_COVERAGE", GL_SAMPLE_COVERAGE},
                             {"SAMPLE_MASK", GL_SAMPLE_MASK},
                             {"SAMPLE_SHADING", GL_SAMPLE_SHADING},
                             {"SCISSOR_TEST", GL_SCISSOR_TEST},
                             {"FRAMEBUFFER_SRGB", GL_FRAMEBUFFER_SRGB},
                             {"CULL_FACE", GL_CULL_FACE},
                             {"DEPTH_TEST", GL_DEPTH_TEST}})
        enabled(name, cap);
    for (auto [name, e] : {std::pair{"DRAW_FRAMEBUFFER", GL_DRAW_FRAMEBUFFER_BINDING},
                           {"READ_FRAMEBUFFER", GL_READ_FRAMEBUFFER_BINDING},
                           {"VERTEX_ARRAY", GL_VERTEX_ARRAY_BINDING},
                           {"PROGRAM", GL_CURRENT_PROGRAM},
                           {"ACTIVE_TEXTURE", GL_ACTIVE_TEXTURE},
                           {"DRAW_INDIRECT", GL_DRAW_INDIRECT_BUFFER_BINDING},
                           {"DISPATCH_INDIRECT", GL_DISPATCH_INDIRECT_BUFFER_BINDING},
                           {"PIXEL_PACK", GL_PIXEL_PACK_BUFFER_BINDING},
                           {"PIXEL_UNPACK", GL_PIXEL_UNPACK_BUFFER_BINDING},
                           {"UNIFORM", GL_UNIFORM_BUFFER_BINDING},
                           {"SHADER_STORAGE", GL_SHADER_STORAGE_BUFFER_BINDING},
                           {"QUERY_BUFFER", GL_QUERY_BUFFER_BINDING},
                           {"CLIP_ORIGIN", GL_CLIP_ORIGIN},
                           {"CLIP_DEPTH_MODE", GL_CLIP_DEPTH_MODE},
                           {"FRONT_FACE", GL_FRONT_FACE},
                           {"CULL_FACE_MODE", GL_CULL_FACE_MODE},
                           {"DEPTH_FUNC", GL_DEPTH_FUNC},
                           {"DEPTH_WRITEMASK", GL_DEPTH_WRITEMASK},
                           {"COLOR_WRITEMASK", GL_COLOR_WRITEMASK},
                           {"POLYGON_MODE", GL_POLYGON_MODE},
                           {"VIEWPORT", GL_VIEWPORT},
                           {"SCISSOR_BOX", GL_SCISSOR_BOX},
                           {"UNPACK_ALIGNMENT", GL_UNPACK_ALIGNMENT},
                           {"UNPACK_ROW_LENGTH", GL_UNPACK_ROW_LENGTH},
                           {"UNPACK_SKIP_ROWS", GL_UNPACK_SKIP_ROWS},
                           {"UNPACK_SKIP_PIXELS", GL_UNPACK_SKIP_PIXELS},
                           {"PACK_ALIGNMENT", GL_PACK_ALIGNMENT},
                           {"PACK_ROW_LENGTH", GL_PACK_ROW_LENGTH},
                           {"PACK_SKIP_ROWS", GL_PACK_SKIP_ROWS},
                           {"PACK_SKIP_PIXELS", GL_PACK_SKIP_PIXELS}})
        i(name, e);
    GLdouble range[2] = {};
    glGetDoublev(GL_DEPTH_RANGE, range);
    out.push_back({"DEPTH_RANGE near", range[0]});
    out.push_back({"DEPTH_RANGE far", range[1]});
    GLint active = 0;
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
    for (GLuint s = 0; s < 16; ++s) {
        const std::string n = std::to_string(s);
        GLint v = 0;
        GLint64 w = 0;
        glGetIntegeri_v(GL_UNIFORM_BUFFER_BINDING, s, &v), out.push_back({"UBO " + n, double(v)});
        glGetInteger64i_v(GL_UNIFORM_BUFFER_START, s, &w), out.push_back({"UBO start " + n, double(w)});
        glGetInteger64i_v(GL_UNIFORM_BUFFER_SIZE, s, &w), out.push_back({"UBO size " + n, double(w)});
        glGetIntegeri_v(GL_SHADER_STORAGE_BUFFER_BINDING, s, &v), out.push_back({"SSBO " + n, double(v)});
        glGetInteger64i_v(GL_SHADER_STORAGE_BUFFER_START, s, &w), out.push_back({"SSBO start " + n, double(w)});
        glGetInteger64i_v(GL_SHADER_STORAGE_BUFFER_SIZE, s, &w), out.push_back({"SSBO size " + n, double(w)});
        glActiveTexture(GL_TEXTURE0 + s);
        glGetIntegerv(GL_TEXTURE_BINDING_2D, &v), out.push_back({"TEXTURE_2D unit " + n, double(v)});
        glGetIntegerv(GL_SAMPLER_BINDING, &v), out.push_back({"SAMPLER unit " + n, double(v)});
    }
    glActiveTexture(GLenum(active));
    return out;
}

}  // namespace

TEST_CASE("gl: every piece of GL state nlbt touches is the application's again after a beam-traced frame") {
    AppContext app;
    const test::AppScene scene = test::app_scene();
    ContextDesc desc;
    desc.backend = Backend::OpenGL;
    desc.gl_use_current_context = true;
    desc.validation = true;
    std::vector<std::string> messages;
    desc.on_message = [&](MessageSeverity, const std::string& m) { messages.push_back(m); };
    auto context = Context::create(desc);
    REQUIRE_MESSAGE(context.has_value(), (context ? std::string() : context.error().message));
    BeamOptions options;
    options.bt_triangles = 100;
    auto renderer = (*context)->create_renderer(scene.scene, options);
    REQUIRE_MESSAGE(renderer.has_value(), (renderer ? std::string() : renderer.error().message));

    // The application's objects and its unusual state, set after nlbt's set-up (which may have bound things too).
    GLuint buffers[8], textures[4], samplers[2], fbo = 0, vao = 0;
    glCreateBuffers(8, buffers);
    for (GLuint b : buffers) glNamedBufferData(b, 4096, nullptr, GL_DYNAMIC_DRAW);
    glCreateTextures(GL_TEXTURE_2D, 4, textures);
    for (GLuint t : textures) glTextureStorage2D(t, 1, GL_RGBA8, 8, 8);
    glCreateSamplers(2, samplers);
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, textures[0], 0);
    glCreateVertexArrays(1, &vao);
    const GLuint program = compile_program();
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glBindVertexArray(vao);
    glUseProgram(program);
    for (GLenum cap : {GL_BLEND, GL_STENCIL_TEST, GL_POLYGON_OFFSET_FILL, GL_DEPTH_CLAMP, GL_PRIMITIVE_RESTART,
                       GL_SAMPLE_ALPHA_TO_COVERAGE, GL_CULL_FACE, GL_DEPTH_TEST})
        glEnable(cap);
    for (GLenum cap : {GL_DITHER, GL_SCISSOR_TEST, GL_FRAMEBUFFER_SRGB}) glDisable(cap);
    glClipControl(GL_UPPER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
    glFrontFace(GL_CW);
    glCullFace(GL_FRONT_AND_BACK);
    glDepthFunc(GL_GEQUAL);
    glDepthMask(GL_FALSE);
    glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glViewport(3, 5, 17, 19);
    glScissor(1, 2, 7, 9);
    glDepthRange(0.25, 0.75);
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, buffers[0]);
    glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, buffers[1]);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, buffers[2]);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffers[3]);
    glBindBuffer(GL_QUERY_BUFFER, buffers[4]);
    for (GLuint s = 0; s < 16; ++s) {
        glBindBufferRange(GL_UNIFORM_BUFFER, s, buffers[5], 256 * (s % 4), 256);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, s, buffers[6 + s % 2]);
        glBindTextureUnit(s, textures[1 + s % 3]);
        glBindSampler(s, samplers[s % 2]);
    }
    glBindBuffer(GL_UNIFORM_BUFFER, buffers[7]);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers[5]);
    glActiveTexture(GL_TEXTURE5);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 7);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 1);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 2);
    glPixelStorei(GL_PACK_ALIGNMENT, 8);
    glPixelStorei(GL_PACK_ROW_LENGTH, 5);
    glPixelStorei(GL_PACK_SKIP_ROWS, 3);
    glPixelStorei(GL_PACK_SKIP_PIXELS, 4);
    REQUIRE(glGetError() == GL_NO_ERROR);
    const auto before = read_state();

    FrameDesc frame;
    frame.width = 96;
    frame.height = 64;
    frame.view = glm::lookAt(glm::vec3(0.5f, 2.2f, 5.0f), glm::vec3(0.0f, 0.6f, 0.0f), glm::vec3(0, 1, 0));
    auto result = (*renderer)->render(frame);
    REQUIRE_MESSAGE(result.has_value(), (result ? std::string() : result.error().message));
    CHECK(result->beam_traced);
    // Deforming a mesh uploads through the same device: its state comes back too.
    const int mesh[] = {0};
    REQUIRE((*renderer)->update_meshes(mesh).has_value());

    const auto after = read_state();
    REQUIRE(after.size() == before.size());
    int changed = 0;
    for (size_t k = 0; k < before.size(); ++k)
        if (before[k].second != after[k].second) {
            ++changed;
            FAIL_CHECK(before[k].first << ": " << before[k].second << " before nlbt, " << after[k].second << " after");
        }
    CHECK(changed == 0);
    CHECK(glGetError() == GL_NO_ERROR);
    CHECK(eglGetCurrentContext() == app.context);
    for (const std::string& m : messages) FAIL_CHECK("GL debug message: " << m);

    renderer->reset();
    context->reset();
    glDeleteProgram(program);
    glDeleteVertexArrays(1, &vao);
    glDeleteFramebuffers(1, &fbo);
    glDeleteSamplers(2, samplers);
    glDeleteTextures(4, textures);
    glDeleteBuffers(8, buffers);
}
