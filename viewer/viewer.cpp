// `nlbt view`: a GLFW window showing the scene beam traced each frame by nlbt's public API on the chosen backend,
// an orbit/fly camera, keys for the renderer's options, and a Dear ImGui overlay with the frame's figures.
//
// With --backend gl the window is an OpenGL 4.5 context and nlbt renders in that very context (ContextDesc::
// gl_use_current_context: it puts back the GL state it sets) into a texture the window shows texel for texel. With
// --backend vulkan the window has no GL context: the viewer makes its own Vulkan device and swapchain
// (vulkan_window.hpp) and nlbt records each frame straight into the acquired swapchain image. Either way nlbt's
// frames are render_to frames: no CPU wait for the picture, the overlay's figures from the frame's own statistics
// where the CPU has them and from take_stats (frames later) for the GPU's.
#include "viewer.hpp"

#include "args.hpp"
#include "beam_case_file.hpp"
#include "beam_options.hpp"
#include "scenes/built_in.hpp"
#ifdef NLBT_VIEWER_VULKAN
#include "vulkan_window.hpp"
#endif

#include <nlbt/nlbt.hpp>

#include <epoxy/gl.h>
// GLFW after epoxy: it must not pull in a GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

namespace nlbt::viewer {

namespace {

const std::string kHelp =
    std::string(
        "usage: nlbt view SCENE.gltf|--scene NAME [--backend vulkan|gl] [options]\n"
        "\n"
        "Opens a window onto the scene, beam traced every frame (mirrors and refractors) on the backend, with its\n"
        "animations playing. Mouse: left drag orbits, right drag pans, wheel zooms. Keys: W A S D Q E fly, B next\n"
        "bounding mode, P C0/S3, 1-4 tree depth, ] and [ twice / half the BT triangles, 0 BT resolution from the\n"
        "error bound, F Fresnel, Space pause, R reset the camera, H overlay, Esc quit.\n"
        "  --backend NAME     vulkan (the default) or gl\n"
        "  --scene NAME       a built-in scene instead of a file: teapot (Fig. 1), fig8a (two mirror teapots),\n"
        "                     fig8b (a glass sphere), fig7 (a bump-mapped mirror sphere), fig9a-d (the waving\n"
        "                     lake's four views; press F for its Fresnel, with --shadows on --caustics on its caustics)\n"
        "  --width W, --height H   the window's size (default 960 x 540)\n"
        "  --time SECONDS     where the animation starts (default 0)\n"
        "  --environment black|sky|FILE   what rays leaving the scene see (built-in scenes: sky)\n"
        "  --screenshot OUT.png   after --frames frames, write what the window shows and quit\n"
        "  --frames N         frames before the screenshot (default 1)\n"
        "  --no-overlay       no overlay (the picture alone)\n"
        "  --paused           start with the animation stopped\n"
        "  --validation       Vulkan validation layer / GL debug output; messages go to stderr\n") +
    cli::kBeamOptionsHelp;

int fail(const Error& error) {
    const Error e = cli::with_flag_names(error);
    std::cerr << "nlbt: error: " << e.message << "\n";
    return e.kind == ErrorKind::InvalidInput ? 2 : 1;
}

// What the window shows: the scene, and the built-in scene's moving parts when it is one.
struct Shown {
    Scene scene;
    std::optional<samples::MirrorTeapotScene> built_in;
    std::vector<int> deforming;
    Scene& get() { return built_in ? built_in->scene : scene; }
};

Result<Shown> load_shown(const cli::Args& args) {
    Shown shown;
    if (auto name = args.get("--scene")) {
        auto built = samples::build_named_scene(*name);
        if (!built) return built.error();
        shown.built_in = std::move(built).value();
        shown.deforming = shown.built_in->deforming_meshes();
        return shown;
    }
    if (args.positional.size() != 1) return Error::invalid("view needs one scene file or --scene NAME (see --help)");
    std::vector<std::string> warnings;
    LoadOptions load_options;
    load_options.warnings = &warnings;
    auto scene = load_gltf(args.positional[0], load_options);
    for (const auto& w : warnings) std::cerr << "nlbt: warning: " << w << "\n";
    if (!scene) return scene.error();
    shown.scene = std::move(scene).value();
    return shown;
}

// Orbit around a target; the fly keys move the target. Untouched, the frame keeps the scene's own camera.
struct OrbitCamera {
    glm::vec3 target{0.0f};
    float yaw = 0.0f, pitch = 0.0f, distance = 1.0f;
    bool moved = false;

    void reset(const SceneFrame& frame) {
        const glm::vec3 eye(frame.camera.world[3]);
        const glm::vec3 forward = -glm::normalize(glm::vec3(frame.camera.world[2]));
        const glm::vec3 centre = frame.bounds.empty() ? eye + forward : 0.5f * (frame.bounds.min + frame.bounds.max);
        // The target on the view axis, as far as the scene's centre is along it.
        distance = std::max(glm::dot(centre - eye, forward), 1e-3f);
        target = eye + forward * distance;
        yaw = std::atan2(-forward.x, -forward.z);
        pitch = std::asin(std::clamp(-forward.y, -1.0f, 1.0f));
        moved = false;
    }
    glm::vec3 eye() const {
        const glm::vec3 back(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
        return target + back * distance;
    }
    glm::mat4 view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }
};

// A full-window triangle that shows the picture texel for texel (row 0 of the picture at the window's top).
struct Blit {
    GLuint program = 0, vao = 0, texture = 0;
    int width = 0, height = 0;

    bool create() {
        const char* vs =
            "#version 450\nvoid main() { vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);\n"
            "gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }\n";
        const char* fs =
            "#version 450\nlayout(binding = 0) uniform sampler2D picture;\nlayout(location = 0) out vec4 colour;\n"
            "void main() { ivec2 size = textureSize(picture, 0); ivec2 p = ivec2(gl_FragCoord.xy);\n"
            "vec3 c = texelFetch(picture, ivec2(p.x, size.y - 1 - p.y), 0).rgb;\n"
            "colour = vec4(mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c)), 1.0); "
            "}\n";
        program = glCreateProgram();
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
        glCreateVertexArrays(1, &vao);
        return linked != 0;
    }
    // The texture nlbt renders the frame into (sRGB: the fetch decodes, the blit encodes for the window).
    GLuint target(int w, int h) {
        if (w != width || h != height) {
            if (texture) glDeleteTextures(1, &texture);
            glCreateTextures(GL_TEXTURE_2D, 1, &texture);
            glTextureStorage2D(texture, 1, GL_SRGB8_ALPHA8, w, h);
            width = w;
            height = h;
        }
        return texture;
    }
    void draw(int fb_width, int fb_height) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, fb_width, fb_height);
        glDisable(GL_FRAMEBUFFER_SRGB);  // the picture is sRGB-encoded already
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_BLEND);
        glDisable(GL_SCISSOR_TEST);
        glDisable(GL_CULL_FACE);
        glUseProgram(program);
        glBindVertexArray(vao);
        glBindTextureUnit(0, texture);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    ~Blit() {
        if (texture) glDeleteTextures(1, &texture);
        if (vao) glDeleteVertexArrays(1, &vao);
        if (program) glDeleteProgram(program);
    }
};

// The window's back buffer as a picture, top row first.
Image8 read_window(int width, int height) {
    Image8 image(width, height);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    std::vector<uint8_t> rows(image.rgba.size());
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    const size_t stride = size_t(width) * 4;
    for (int y = 0; y < height; ++y)
        std::copy_n(&rows[size_t(height - 1 - y) * stride], stride, &image.rgba[size_t(y) * stride]);
    for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
}

const char* bounds_name(Bounds b) {
    switch (b) {
        case Bounds::Paper: return "paper";
        case Bounds::Hou: return "hou";
        case Bounds::Full: return "full";
        case Bounds::Tight: return "tight";
    }
    return "?";
}

struct Input {
    OrbitCamera* camera = nullptr;
    BeamOptions* options = nullptr;
    bool options_changed = false, paused = false, overlay = true, reset = false;
    size_t bt_total = 0;  // the BT triangles of the current renderer's meshes
    double last_x = 0, last_y = 0;
};

void on_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
    ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
    if (action != GLFW_PRESS) return;
    auto& in = *static_cast<Input*>(glfwGetWindowUserPointer(window));
    BeamOptions& o = *in.options;
    switch (key) {
        case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window, 1); return;
        case GLFW_KEY_B: {
            static const Bounds order[] = {Bounds::Paper, Bounds::Hou, Bounds::Tight, Bounds::Full};
            const auto* at = std::find(std::begin(order), std::end(order), o.bounding);
            o.bounding = order[(at - std::begin(order) + 1) % 4];
            break;
        }
        case GLFW_KEY_P:
            o.parameterization =
                o.parameterization == Parameterization::C0 ? Parameterization::S3 : Parameterization::C0;
            break;
        case GLFW_KEY_1:
        case GLFW_KEY_2:
        case GLFW_KEY_3:
        case GLFW_KEY_4: o.max_depth = key - GLFW_KEY_0; break;
        case GLFW_KEY_RIGHT_BRACKET:
        case GLFW_KEY_LEFT_BRACKET: {
            const int now = o.bt_triangles ? *o.bt_triangles : int(std::max<size_t>(in.bt_total, 1));
            o.bt_triangles = std::clamp(key == GLFW_KEY_RIGHT_BRACKET ? now * 2 : now / 2, 1, 1 << 16);
            break;
        }
        case GLFW_KEY_0: o.bt_triangles.reset(); break;
        case GLFW_KEY_F: o.fresnel = !o.fresnel; break;
        case GLFW_KEY_SPACE: in.paused = !in.paused; return;
        case GLFW_KEY_R: in.reset = true; return;
        case GLFW_KEY_H: in.overlay = !in.overlay; return;
        default: return;
    }
    in.options_changed = true;
}

void on_scroll(GLFWwindow* window, double dx, double dy) {
    ImGui_ImplGlfw_ScrollCallback(window, dx, dy);
    if (ImGui::GetIO().WantCaptureMouse) return;
    auto& in = *static_cast<Input*>(glfwGetWindowUserPointer(window));
    in.camera->distance *= std::pow(0.9f, float(dy));
    in.camera->moved = true;
}

// Mouse drags and the fly keys, once a frame.
void move_camera(GLFWwindow* window, Input& in, float dt) {
    double x = 0, y = 0;
    glfwGetCursorPos(window, &x, &y);
    const float dx = float(x - in.last_x), dy = float(y - in.last_y);
    in.last_x = x;
    in.last_y = y;
    OrbitCamera& c = *in.camera;
    if (ImGui::GetIO().WantCaptureMouse) return;
    const glm::mat4 world = glm::inverse(c.view());
    const glm::vec3 right(world[0]), up(world[1]), back(world[2]);
    if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS && (dx != 0 || dy != 0)) {
        c.yaw -= dx * 0.008f;
        c.pitch = std::clamp(c.pitch + dy * 0.008f, -1.5f, 1.5f);
        c.moved = true;
    }
    if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS && (dx != 0 || dy != 0)) {
        c.target += (-dx * right + dy * up) * (0.002f * c.distance);
        c.moved = true;
    }
    const float step = dt * c.distance * 0.8f;
    const std::pair<int, glm::vec3> keys[] = {{GLFW_KEY_W, -back}, {GLFW_KEY_S, back}, {GLFW_KEY_A, -right},
                                              {GLFW_KEY_D, right}, {GLFW_KEY_E, up},   {GLFW_KEY_Q, -up}};
    for (const auto& [key, direction] : keys)
        if (glfwGetKey(window, key) == GLFW_PRESS) {
            c.target += direction * step;
            c.moved = true;
        }
}

void draw_overlay(const Context& context, const BeamOptions& o, const FrameResult& f, double fps, bool paused) {
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.6f);
    ImGui::Begin("nlbt", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
    ImGui::Text("%s", context.device_name().c_str());
    // render_ms is the CPU's time in render_to (recording; on GL also the driver's work done in the calls).
    ImGui::Text("%.1f fps, nlbt %.1f ms of CPU a frame%s", fps, f.render_ms, paused ? " (paused)" : "");
    if (f.beam_traced) {
        std::string levels;
        for (int n : f.stats.beams_per_level) levels += (levels.empty() ? "" : " + ") + std::to_string(n);
        ImGui::Text("beams %zu (%s)", f.stats.beams, levels.c_str());
        ImGui::Text("pairs %zu, overdraw %.2f", f.stats.pairs_drawn, f.stats.overdraw);
        size_t bt = 0;
        for (const BtMeshInfo& m : f.stats.bt_meshes) bt += m.bt_triangles;
        ImGui::Text("BT triangles %zu (%s)", bt, o.bt_triangles ? "fixed" : "from the error bound");
    } else {
        ImGui::Text("no mirror or refractor: the eye pass alone");
    }
    ImGui::Text("[B] %s  [P] %s  [1-4] depth %d  [F] Fresnel %s", bounds_name(o.bounding),
                o.parameterization == Parameterization::C0 ? "C0" : "S3", o.max_depth, o.fresnel ? "on" : "off");
    ImGui::End();
}

}  // namespace

int cmd_view(const std::vector<std::string>& argv) {
    std::set<std::string> value_options = {"--backend", "--scene",  "--width",      "--height",
                                           "--time",    "--frames", "--screenshot", "--environment"};
    value_options.insert(cli::beam_option_names().begin(), cli::beam_option_names().end());
    auto parsed = cli::parse_args(
        argv, value_options, {"--help", "--no-overlay", "--paused", "--validation", "--placeholders", "--fresnel"});
    if (!parsed) return fail(parsed.error());
    const cli::Args& args = *parsed;
    if (args.has("--help")) {
        std::cout << kHelp;
        return 0;
    }
    const std::string backend_text = args.get("--backend").value_or("vulkan");
    if (backend_text != "vulkan" && backend_text != "gl")
        return fail(Error::invalid("--backend " + backend_text + ": expected vulkan or gl"));
    const Backend backend = backend_text == "gl" ? Backend::OpenGL : Backend::Vulkan;
    auto width = args.get_int("--width", 960, 16, 8192);
    if (!width) return fail(width.error());
    auto height = args.get_int("--height", 540, 16, 8192);
    if (!height) return fail(height.error());
    auto start = args.get_double("--time", 0.0, -1e6, 1e6);
    if (!start) return fail(start.error());
    auto frames = args.get_int("--frames", 1, 1, 1000000);
    if (!frames) return fail(frames.error());
    const std::optional<std::string> screenshot = args.get("--screenshot");
    auto beam = cli::parse_beam_options(args);
    if (!beam) return fail(beam.error());
    BeamOptions options = *beam;
    auto environment = cli::parse_environment(args, Environment::Sky);
    if (!environment) return fail(environment.error());
    auto shown_result = load_shown(args);
    if (!shown_result) return fail(shown_result.error());
    Shown shown = std::move(shown_result).value();
    // Built-in scenes under the sky (or what --environment says); a glTF scene keeps its own unless told.
    if (shown.built_in || args.get("--environment")) environment->apply(shown.get());

    if (!glfwInit()) return fail(Error::runtime("view: no window system (GLFW could not start: is DISPLAY set?)"));
    const bool vulkan = backend == Backend::Vulkan;
    if (vulkan) {
        glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);  // a Vulkan swapchain, no GL context
    } else {
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    }
    glfwWindowHint(GLFW_RESIZABLE, screenshot ? GLFW_FALSE : GLFW_TRUE);
    const std::string title = "nlbt view — " + (args.get("--scene") ? *args.get("--scene") : args.positional[0]);
    GLFWwindow* window = glfwCreateWindow(*width, *height, title.c_str(), nullptr, nullptr);
    if (!window) {
        glfwTerminate();
        return fail(Error::runtime(vulkan ? "view: no window" : "view: no OpenGL 4.5 core window"));
    }
    if (!vulkan) {
        glfwMakeContextCurrent(window);
        glfwSwapInterval(screenshot ? 0 : 1);
    }
    const bool overlay = !args.has("--no-overlay");
    if (overlay) {
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;
    }
    int code = 0;
    {
#ifdef NLBT_VIEWER_VULKAN
        std::unique_ptr<VulkanWindow> vk_window;
        if (vulkan) {
            auto w = VulkanWindow::create(window, args.has("--validation"), overlay);
            if (!w)
                code = fail(w.error());
            else
                vk_window = std::move(w).value();
        }
#else
        struct NoWindow {};
        std::unique_ptr<NoWindow> vk_window;
        if (vulkan) code = fail(Error::runtime("view: this nlbt was built without the Vulkan backend"));
#endif
        ContextDesc desc;
        desc.backend = backend;
        desc.gl_use_current_context = !vulkan;  // nlbt draws in the window's context
#ifdef NLBT_VIEWER_VULKAN
        if (vk_window) desc.vulkan = &vk_window->objects();
#endif
        desc.validation = args.has("--validation");
        desc.on_message = [](MessageSeverity, const std::string& m) { std::cerr << "nlbt: driver: " << m << "\n"; };
        std::unique_ptr<Context> context;
        if (code == 0) {
            auto c = Context::create(desc);
            if (!c)
                code = fail(c.error());
            else
                context = std::move(c).value();
        }
#ifdef NLBT_VIEWER_VULKAN
        if (vk_window && context) vk_window->set_context(*context);
#endif
        Blit blit;
        if (code == 0 && !vulkan) {
            if (!blit.create()) code = fail(Error::runtime("view: the window's blit shader does not compile"));
            if (overlay) {
                ImGui_ImplGlfw_InitForOpenGL(window, false);
                ImGui_ImplOpenGL3_Init("#version 450");
            }
        }
        OrbitCamera camera;
        Input input;
        input.camera = &camera;
        input.options = &options;
        input.paused = args.has("--paused");
        input.overlay = overlay;
        glfwSetWindowUserPointer(window, &input);
        if (overlay) {
            glfwSetKeyCallback(window, on_key);
            glfwSetScrollCallback(window, on_scroll);
            glfwSetMouseButtonCallback(window, ImGui_ImplGlfw_MouseButtonCallback);
            glfwSetCharCallback(window, ImGui_ImplGlfw_CharCallback);
        }
        std::unique_ptr<SceneRenderer> renderer;
        float time = float(*start);
        double fps = 0.0;
        auto last = std::chrono::steady_clock::now();
        bool camera_set = false;
        // The overlay's figures: the frame's own, completed by its statistics from the GPU as they arrive.
        BeamFrameStats gpu_stats;
        for (int frame = 0; code == 0 && !glfwWindowShouldClose(window); ++frame) {
            glfwPollEvents();
            const auto now = std::chrono::steady_clock::now();
            const float dt = std::chrono::duration<float>(now - last).count();
            last = now;
            if (frame > 0 && dt > 0) fps = fps == 0.0 ? 1.0 / dt : 0.9 * fps + 0.1 / dt;
            if (!renderer || input.options_changed) {
                renderer.reset();
                auto r = context->create_renderer(shown.get(), options);
                if (!r) {
                    code = fail(r.error());
                    break;
                }
                renderer = std::move(r).value();
                input.options_changed = false;
                input.bt_total = 0;
                for (const BtMeshInfo& m : renderer->bt_meshes()) input.bt_total += m.bt_triangles;
            }
            // Screenshots step the animation by 1/30 s a frame, as `nlbt render --time` would sample it.
            if (!input.paused && frame > 0) time += screenshot ? 1.0f / 30.0f : dt;
            if (shown.built_in && (frame > 0 || *start != 0.0)) {
                samples::update_mirror_teapot_scene(*shown.built_in, time);
                if (Status s = renderer->update_meshes(shown.deforming); !s) {
                    code = fail(s.error());
                    break;
                }
            }
            int fb_width = 0, fb_height = 0;
            glfwGetFramebufferSize(window, &fb_width, &fb_height);
            if (fb_width <= 0 || fb_height <= 0) continue;  // minimised
            FrameDesc desc;
            desc.width = fb_width;
            desc.height = fb_height;
            desc.time = time;
            if (!camera_set || input.reset) {
                EvaluateOptions eval;
                eval.time = time;
                eval.aspect = float(fb_width) / float(fb_height);
                camera.reset(evaluate_scene(shown.get(), eval));
                camera_set = true;
                input.reset = false;
            }
            if (overlay) move_camera(window, input, dt);
            if (camera.moved) desc.view = camera.view();
            const bool last_frame = screenshot && frame + 1 == *frames;
            for (FrameStats& f : renderer->take_stats(last_frame)) gpu_stats = f.stats;
            FrameResult shown_result;
            auto ui = [&] {
                FrameResult with_gpu = shown_result;
                with_gpu.stats.overdraw = gpu_stats.overdraw;
                draw_overlay(*context, options, with_gpu, fps, input.paused);
            };
#ifdef NLBT_VIEWER_VULKAN
            if (vk_window) {
                // The overlay reads the frame's figures, which exist once render_to has returned: the window calls
                // `ui` after it.
                FrameResult pending_result;
                auto result = vk_window->frame(*renderer, desc,
                                               input.overlay ? std::function<void()>([&] {
                                                   FrameResult with_gpu = pending_result;
                                                   with_gpu.stats.overdraw = gpu_stats.overdraw;
                                                   draw_overlay(*context, options, with_gpu, fps, input.paused);
                                               })
                                                             : std::function<void()>(),
                                               last_frame ? screenshot : std::nullopt, &pending_result);
                if (!result) {
                    code = fail(result.error());
                    break;
                }
                if (last_frame) break;
                continue;
            }
#endif
            FrameTargets targets;
            targets.color_format = TargetFormat::RGBA8Srgb;
            targets.gl_color_texture = blit.target(fb_width, fb_height);
            auto result = renderer->render_to(desc, targets);
            if (!result) {
                code = fail(result.error());
                break;
            }
            shown_result = *result;
            blit.draw(fb_width, fb_height);
            if (input.overlay) {
                ImGui_ImplOpenGL3_NewFrame();
                ImGui_ImplGlfw_NewFrame();
                ImGui::NewFrame();
                ui();
                ImGui::Render();
                ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            }
            if (last_frame) {  // what the window shows, overlay included
                if (Status s = write_png(*screenshot, read_window(fb_width, fb_height)); !s) code = fail(s.error());
                break;
            }
            glfwSwapBuffers(window);
        }
        renderer.reset();
        if (overlay && !vulkan && context) {
            ImGui_ImplOpenGL3_Shutdown();
            ImGui_ImplGlfw_Shutdown();
        }
        context.reset();
        vk_window.reset();
    }
    if (overlay) ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return code;
}

}  // namespace nlbt::viewer
