// embed_gl: the code an integrator copies. A minimal OpenGL "engine" owns its EGL context, its meshes, its shaders
// and its framebuffer, and draws its own scene; for the mirror it calls nlbt, in the same context, and its own mirror
// shader reads nlbt's picture at the fragment's pixel. Only the public API (<nlbt/nlbt.hpp>) is used.
//
//   embed_gl [--frames N] [--width W] [--height H] [--out DIR]
//
// nlbt renders the frame into a texture of the engine's (SceneRenderer::render_to: no CPU wait, no readback); the
// engine's mirror shader reads it where its mirror is. The engine's GL state survives nlbt's calls (nlbt puts back
// everything it sets), so the engine binds nothing again after calling it.
#include <nlbt/nlbt.hpp>

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

// ---- The engine's own scene: meshes with a colour, on nodes it moves itself. ----

struct EngineMesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<uint32_t> indices;
    glm::vec3 colour{1.0f};
    bool mirror = false;
    GLuint vao = 0, vbo[2] = {}, ibo = 0;
};

EngineMesh box(glm::vec3 half, glm::vec3 colour) {
    EngineMesh m;
    m.colour = colour;
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f}) {
            glm::vec3 n(0.0f);
            n[axis] = side;
            const glm::vec3 u = glm::vec3(n.y, n.z, n.x), v = glm::cross(n, u);
            const auto base = uint32_t(m.positions.size());
            for (auto [a, b] : {std::pair{-1.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {-1.f, 1.f}}) {
                m.positions.push_back((n + a * u + b * v) * half);
                m.normals.push_back(n);
            }
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    return m;
}

EngineMesh sphere(float radius, int segments, int rings) {
    EngineMesh m;
    m.mirror = true;
    for (int r = 0; r <= rings; ++r)
        for (int k = 0; k <= segments; ++k) {
            const float theta = 3.14159265f * float(r) / float(rings), phi = 6.2831853f * float(k) / float(segments);
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            m.positions.push_back(radius * n);
            m.normals.push_back(n);
        }
    for (int r = 0; r < rings; ++r)
        for (int k = 0; k < segments; ++k) {
            const uint32_t a = uint32_t(r * (segments + 1) + k), b = a + uint32_t(segments + 1);
            if (r > 0) m.indices.insert(m.indices.end(), {a, b, a + 1});
            if (r < rings - 1) m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
        }
    return m;
}

struct EngineObject {
    int mesh = 0;
    glm::mat4 world{1.0f};
};

// ---- The same scene, described to nlbt once: one node per object, the mirror a metallic-1 roughness-0 material. ----

nlbt::Scene describe(const std::vector<EngineMesh>& meshes, const std::vector<EngineObject>& objects) {
    nlbt::Scene s;
    s.environment = nlbt::Environment::Sky;
    for (const EngineMesh& m : meshes) {
        nlbt::Material material;
        material.base_color = glm::vec4(m.colour, 1.0f);
        material.metallic = m.mirror ? 1.0f : 0.0f;
        material.roughness = m.mirror ? 0.0f : 1.0f;
        s.materials.push_back(material);
        nlbt::Primitive p;
        p.positions = m.positions;
        p.normals = m.normals;
        p.indices = m.indices;
        p.material = int(s.materials.size()) - 1;
        for (const glm::vec3& v : p.positions) p.bounds.extend(v);
        s.meshes.push_back({"", {p}});
    }
    for (const EngineObject& o : objects) {
        nlbt::Node node;
        node.mesh = o.mesh;
        node.matrix = o.world;
        s.nodes.push_back(node);
        s.roots.push_back(int(s.nodes.size()) - 1);
    }
    nlbt::Light sun;
    sun.type = nlbt::LightType::Directional;
    sun.intensity = 2.0f;
    s.lights.push_back(sun);
    nlbt::Node light;
    light.light = 0;
    light.rotation = glm::quat(glm::vec3(-1.0f, 0.6f, 0.0f));
    s.nodes.push_back(light);
    s.roots.push_back(int(s.nodes.size()) - 1);
    return s;
}

// ---- The engine's GL side. ----

const char* kVertex = R"(#version 450
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 view_projection, world;
out vec3 v_normal;
void main() {
    v_normal = mat3(world) * normal;
    gl_Position = view_projection * world * vec4(position, 1.0);
})";

// The engine's materials: its own Lambert with a sun, and a mirror that shows nlbt's picture at its pixel.
const char* kFragment = R"(#version 450
in vec3 v_normal;
uniform vec3 colour, sun;
uniform int mirror;
layout(binding = 0) uniform sampler2D nlbt_picture;  // nlbt's picture, row 0 at the top
layout(location = 0) out vec4 out_colour;
void main() {
    if (mirror != 0) {
        ivec2 size = textureSize(nlbt_picture, 0);
        ivec2 p = ivec2(gl_FragCoord.xy);
        // nlbt's texture is sRGB: the fetch decodes it to linear; the engine's framebuffer holds display values.
        vec3 c = texelFetch(nlbt_picture, ivec2(p.x, size.y - 1 - p.y), 0).rgb;
        vec3 srgb = mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
        // Alpha marks the engine's mirror pixels, for the check in main (the files get alpha 1).
        out_colour = vec4(srgb, 0.5);
        return;
    }
    float lambert = max(dot(normalize(v_normal), sun), 0.0);
    vec3 linear = colour * (0.15 + 0.85 * lambert);
    out_colour = vec4(pow(linear, vec3(1.0 / 2.2)), 1.0);  // the engine's own display encoding
})";

GLuint compile(const char* vs, const char* fs) {
    const GLuint program = glCreateProgram();
    for (auto [type, text] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
        const GLuint s = glCreateShader(type);
        glShaderSource(s, 1, &text, nullptr);
        glCompileShader(s);
        glAttachShader(program, s);
        glDeleteShader(s);
    }
    glLinkProgram(program);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    return ok ? program : 0;
}

void upload(EngineMesh& m) {
    glCreateVertexArrays(1, &m.vao);
    glCreateBuffers(2, m.vbo);
    glCreateBuffers(1, &m.ibo);
    glNamedBufferData(m.vbo[0], GLsizeiptr(m.positions.size() * 12), m.positions.data(), GL_STATIC_DRAW);
    glNamedBufferData(m.vbo[1], GLsizeiptr(m.normals.size() * 12), m.normals.data(), GL_STATIC_DRAW);
    glNamedBufferData(m.ibo, GLsizeiptr(m.indices.size() * 4), m.indices.data(), GL_STATIC_DRAW);
    for (GLuint attribute = 0; attribute < 2; ++attribute) {
        glVertexArrayVertexBuffer(m.vao, attribute, m.vbo[attribute], 0, 12);
        glVertexArrayAttribFormat(m.vao, attribute, 3, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(m.vao, attribute, attribute);
        glEnableVertexArrayAttrib(m.vao, attribute);
    }
    glVertexArrayElementBuffer(m.vao, m.ibo);
}

int fail(const std::string& what) {
    std::fprintf(stderr, "embed_gl: error: %s\n", what.c_str());
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    int frames = 3, width = 320, height = 240;
    std::string out = ".";
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string key = argv[i];
        if (key == "--frames")
            frames = std::atoi(argv[i + 1]);
        else if (key == "--width")
            width = std::atoi(argv[i + 1]);
        else if (key == "--height")
            height = std::atoi(argv[i + 1]);
        else if (key == "--out")
            out = argv[i + 1];
        else
            return fail("unknown option " + key + " (--frames N, --width W, --height H, --out DIR)");
    }
    if (argc % 2 == 0) return fail("every option takes a value");
    if (frames < 1 || width < 16 || height < 16 || width > 4096 || height > 4096)
        return fail("--frames must be at least 1 and --width/--height within 16..4096");

    // The engine's context: EGL, surfaceless, OpenGL 4.5 core.
    // Asked by address: before a display exists, EGL 1.5's entry points cannot be assumed.
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYPROC>(eglGetProcAddress("eglGetPlatformDisplay"));
    if (!get_platform_display) return fail("no eglGetPlatformDisplay");
    EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr) || !eglBindAPI(EGL_OPENGL_API))
        return fail("no EGL display with desktop OpenGL");
    const EGLint attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (context == EGL_NO_CONTEXT || !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
        return fail("no OpenGL 4.5 core context");
    int code = 0;
    {
        // The engine's scene, its GPU objects and its framebuffer.
        std::vector<EngineMesh> meshes = {box({6.0f, 0.05f, 6.0f}, {0.75f, 0.72f, 0.65f}),
                                          box({0.4f, 0.4f, 0.4f}, {0.85f, 0.2f, 0.15f}),
                                          box({0.3f, 0.7f, 0.3f}, {0.2f, 0.45f, 0.85f}), sphere(0.9f, 40, 20)};
        std::vector<EngineObject> objects = {{0, glm::translate(glm::mat4(1.0f), {0.0f, -0.05f, 0.0f})},
                                             {1, glm::mat4(1.0f)},
                                             {2, glm::translate(glm::mat4(1.0f), {-1.8f, 0.7f, -1.2f})},
                                             {3, glm::translate(glm::mat4(1.0f), {0.4f, 0.9f, 0.0f})}};
        for (EngineMesh& m : meshes) upload(m);
        const GLuint program = compile(kVertex, kFragment);
        if (!program) return fail("the engine's shaders do not compile");
        GLuint colour = 0, depth = 0, fbo = 0, picture = 0;
        glCreateTextures(GL_TEXTURE_2D, 1, &colour);
        glTextureStorage2D(colour, 1, GL_RGBA8, width, height);
        glCreateRenderbuffers(1, &depth);
        glNamedRenderbufferStorage(depth, GL_DEPTH_COMPONENT32F, width, height);
        glCreateFramebuffers(1, &fbo);
        glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, colour, 0);
        glNamedFramebufferRenderbuffer(fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        glCreateTextures(GL_TEXTURE_2D, 1, &picture);  // nlbt renders into it
        glTextureStorage2D(picture, 1, GL_SRGB8_ALPHA8, width, height);

        // nlbt, in the engine's context, over the same scene.
        const nlbt::Scene scene = describe(meshes, objects);
        nlbt::ContextDesc desc;
        desc.backend = nlbt::Backend::OpenGL;
        desc.gl_use_current_context = true;
        desc.on_message = [](nlbt::MessageSeverity, const std::string& m) {
            std::fprintf(stderr, "embed_gl: nlbt: %s\n", m.c_str());
        };
        auto nlbt_context = nlbt::Context::create(desc);
        if (!nlbt_context) return fail(nlbt_context.error().message);
        auto renderer = (*nlbt_context)->create_renderer(scene);
        if (!renderer) return fail(renderer.error().message);

        // The engine's state for its own pass, set once: nlbt leaves it as it was.
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, width, height);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_CULL_FACE);
        glUseProgram(program);
        glBindTextureUnit(0, picture);
        const glm::vec3 sun = glm::normalize(glm::vec3(0.5f, 0.8f, 0.4f));
        glUniform3fv(glGetUniformLocation(program, "sun"), 1, glm::value_ptr(sun));

        for (int frame = 0; frame < frames && code == 0; ++frame) {
            // The engine's frame: its camera (OpenGL conventions) and the red box moving around the mirror.
            const float t = float(frame) / 10.0f;
            const glm::mat4 view = glm::lookAt(glm::vec3(3.2f * std::sin(0.3f * t), 2.0f, 4.2f),
                                               glm::vec3(0.0f, 0.7f, 0.0f), glm::vec3(0, 1, 0));
            const glm::mat4 projection = glm::perspective(0.8f, float(width) / float(height), 0.1f, 60.0f);
            objects[1].world = glm::translate(glm::mat4(1.0f), {1.9f * std::cos(t), 0.4f, 1.6f * std::sin(t)});

            // nlbt: the same view, the moved object; its picture goes where the engine's mirror is.
            const nlbt::NodeTransform moved[] = {{1, objects[1].world}};
            nlbt::FrameDesc f;
            f.width = width;
            f.height = height;
            f.view = view;
            f.projection = nlbt::clip_from_gl(projection);
            f.node_transforms = moved;
            nlbt::FrameTargets targets;
            targets.color_format = nlbt::TargetFormat::RGBA8Srgb;
            targets.gl_color_texture = picture;
            auto result = (*renderer)->render_to(f, targets);
            if (!result) {
                code = fail(result.error().message);
                break;
            }
            if (result->cpu_waits != 0) {
                code = fail("nlbt waited " + std::to_string(result->cpu_waits) + " times in render_to");
                break;
            }

            // The engine's own pass.
            glClearColor(0.55f, 0.7f, 0.9f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            const glm::mat4 view_projection = projection * view;
            glUniformMatrix4fv(glGetUniformLocation(program, "view_projection"), 1, GL_FALSE,
                               glm::value_ptr(view_projection));
            for (const EngineObject& o : objects) {
                const EngineMesh& m = meshes[size_t(o.mesh)];
                glUniformMatrix4fv(glGetUniformLocation(program, "world"), 1, GL_FALSE, glm::value_ptr(o.world));
                glUniform3fv(glGetUniformLocation(program, "colour"), 1, glm::value_ptr(m.colour));
                glUniform1i(glGetUniformLocation(program, "mirror"), m.mirror ? 1 : 0);
                glBindVertexArray(m.vao);
                glDrawElements(GL_TRIANGLES, GLsizei(m.indices.size()), GL_UNSIGNED_INT, nullptr);
            }

            // The engine's frame on disk (its framebuffer, top row first) and nlbt's picture beside it.
            nlbt::Image8 image(width, height);
            std::vector<uint8_t> rows(image.rgba.size());
            glGetTextureImage(colour, 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(rows.size()), rows.data());
            const size_t stride = size_t(width) * 4;
            for (int y = 0; y < height; ++y)
                std::memcpy(&image.rgba[size_t(y) * stride], &rows[size_t(height - 1 - y) * stride], stride);
            // nlbt's picture as the engine's check reads it, and where the engine drew its mirror, its pixels are
            // nlbt's: the two agree on the mirror's silhouette.
            nlbt::Image8 reflection(width, height);
            glGetTextureImage(picture, 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(reflection.rgba.size()),
                              reflection.rgba.data());
            size_t mirror = 0, same = 0;
            for (size_t i = 0; i < image.rgba.size(); i += 4) {
                if (image.rgba[i + 3] > 160) continue;
                ++mirror;
                int d = 0;
                for (int c = 0; c < 3; ++c)
                    d = std::max(d, std::abs(int(image.rgba[i + c]) - int(reflection.rgba[i + c])));
                same += d <= 2;
                image.rgba[i + 3] = 255;
            }
            const size_t pixels = size_t(width) * size_t(height);
            if (mirror * 50 < pixels || same * 100 < mirror * 99) {
                code = fail("frame " + std::to_string(frame) + ": the mirror covers " + std::to_string(mirror) +
                            " pixels, " + std::to_string(same) + " of them nlbt's picture");
                break;
            }
            const std::string n = std::to_string(frame);
            for (auto [file, what] :
                 {std::pair<std::string, const nlbt::Image8*>{out + "/embed_gl_" + n + ".png", &image},
                  {out + "/embed_gl_nlbt_" + n + ".png", &reflection}}) {
                if (auto s = nlbt::write_png(file, *what); !s) {
                    code = fail(s.error().message);
                    break;
                }
            }
            std::printf(
                "embed_gl: frame %d: %zu beams, %.0f ms in nlbt, mirror %zu px (%zu as nlbt's), wrote "
                "%s/embed_gl_%s.png\n",
                frame, result->stats.beams, result->render_ms, mirror, same, out.c_str(), n.c_str());
        }
        renderer->reset();
        nlbt_context->reset();
        glDeleteTextures(1, &picture);
        glDeleteFramebuffers(1, &fbo);
        glDeleteRenderbuffers(1, &depth);
        glDeleteTextures(1, &colour);
        glDeleteProgram(program);
        for (EngineMesh& m : meshes) {
            glDeleteVertexArrays(1, &m.vao);
            glDeleteBuffers(2, m.vbo);
            glDeleteBuffers(1, &m.ibo);
        }
    }
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
    eglTerminate(display);
    return code;
}
