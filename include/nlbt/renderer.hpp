// The library's front door: a Context (one GPU device, Vulkan or OpenGL) and a SceneRenderer per scene, which
// renders frames of that scene with the application's camera and transforms — mirrors and refractors beam traced
// (the paper's method), everything else rasterized once from the eye.
//
// Lifetimes: a Context outlives its SceneRenderers; the Scene given to create_renderer outlives its renderer and
// keeps its meshes' vertex and index counts (vertex data may change: update_meshes). Threads: a Context and its
// renderers are used from one thread at a time; on OpenGL that thread has the context current (nlbt's own, made
// current by Context::create, or the application's). Nothing is shared between Contexts.
//
// Two ways to render a frame: render() records and submits it on the Context's queue and hands back the picture as a
// CPU image (one wait for the GPU, for that image); render_to() records it into the application's own command buffer
// (Vulkan) or current context (OpenGL) and targets, with no CPU wait, any number of frames in flight, and the
// statistics that the GPU counts read back frames later (take_stats). docs/EMBEDDING.md has the frame loops.
#pragma once

#include <nlbt/image.hpp>
#include <nlbt/options.hpp>
#include <nlbt/result.hpp>
#include <nlbt/scene.hpp>
#include <nlbt/stats.hpp>

#include <glm/glm.hpp>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace nlbt {

enum class Backend { Vulkan, OpenGL };
const char* backend_name(Backend backend);  // "vulkan", "gl"

struct VulkanObjects;       // nlbt/vulkan.hpp
struct VulkanFrameTargets;  // nlbt/vulkan.hpp

// The colour format of an application's target. The picture is linear radiance: an sRGB format encodes it, the
// others receive it as it is (the engine tone-maps). BGRA formats are Vulkan's only (swapchain images).
enum class TargetFormat { RGBA8Unorm, RGBA8Srgb, BGRA8Unorm, BGRA8Srgb, RGBA16Float, RGBA32Float };

// The application's own targets a frame renders into (SceneRenderer::render_to), of the frame's size. Every pixel of
// the colour target is written (alpha 1), and the depth target, when given, gets each pixel's depth in the
// application's projection (reverse-Z included): the engine can draw over the frame with its own depth test.
struct FrameTargets {
    TargetFormat color_format = TargetFormat::RGBA8Srgb;
    // What the colour target gets: the whole shaded frame, or the reflections alone — the radiance nlbt's beams bring
    // to every visible mirror and refractor pixel with alpha 1, and (0, 0, 0, 0) on every other pixel — for an engine
    // that shades the rest itself and composites (alpha is the mask). Depth is the whole frame's either way.
    enum class Content { Frame, Reflections };
    Content content = Content::Frame;
    // Vulkan: the command buffer to record into and the images (nlbt/vulkan.hpp).
    const VulkanFrameTargets* vulkan = nullptr;
    // OpenGL: names of the application's GL_TEXTURE_2D textures in its current context, with immutable storage
    // (glTextureStorage2D) of the frame's size: colour in color_format's internal format (GL_RGBA8,
    // GL_SRGB8_ALPHA8, GL_RGBA16F, GL_RGBA32F), depth GL_DEPTH_COMPONENT32F (0: none).
    unsigned gl_color_texture = 0;
    unsigned gl_depth_texture = 0;
};

struct ContextDesc {
    Backend backend = Backend::Vulkan;
    // Vulkan: the validation layer (nlbt's own instance enables it; over the application's objects the application
    // does, see VulkanObjects). OpenGL: KHR_debug output. Either way the messages go to on_message.
    bool validation = false;
    MessageCallback on_message;
    // Vulkan over the application's instance, device and queue; nullptr: nlbt creates and owns its own (headless).
    const VulkanObjects* vulkan = nullptr;
    // OpenGL over the context current on the calling thread (4.5 core, EGL or GLX); false: nlbt creates a headless
    // EGL context of its own and makes it current. Over the application's context every piece of GL state nlbt sets
    // (capabilities, clip control, depth, colour masks, viewport, scissor, pixel store, framebuffer, program, vertex
    // array, buffer, texture and sampler bindings) is the application's again when a call returns.
    bool gl_use_current_context = false;
};

// What one frame is: when, from where, and what the application moved.
struct FrameDesc {
    int width = 0, height = 0;  // the picture, in pixels
    float time = 0.0f;          // the scene's animations are sampled here (seconds)
    // The application's camera: world to camera space (rigid) and camera to clip space in nlbt's convention (depth in
    // [0, 1], NDC y = -1 at the top row: Vulkan's; clip_from_gl converts an OpenGL one). Unset: the scene's camera
    // (or a default one framing the scene).
    std::optional<glm::mat4> view;
    std::optional<glm::mat4> projection;
    glm::vec2 jitter_px{0.0f};  // sub-pixel offset of the picture (temporal anti-aliasing), within [-1, 1] pixels
    // Per-frame transforms of scene nodes (the application's objects), replacing their local transforms.
    std::span<const NodeTransform> node_transforms;
    // Lights of this frame in world space; unset: the scene's (or a default light when it has none).
    std::optional<std::vector<WorldLight>> lights;
};

struct FrameResult {
    // render(): the picture, linear RGBA, row 0 at the top; render_to(): empty (the picture is in the targets).
    ImageF image;
    bool beam_traced = false;  // the scene has mirrors or refractors: stats holds the beam renderer's figures
    BeamFrameStats stats;
    size_t draws = 0, triangles = 0;  // what the frame drew from the eye
    bool default_camera = false, default_lights = false;
    double render_ms = 0.0;  // wall time of render()
    // Of render_ms, reading the picture back to the CPU: frames of the eye pass alone (beam-traced frames count it
    // in stats.ms.composite).
    double readback_ms = 0.0;
    // Times the CPU blocked on the GPU during the call (waits for unfinished work and readbacks): render() one, for
    // its picture; render_to() none.
    uint64_t cpu_waits = 0;
    // This frame's number on its renderer (1, 2, ...): the statistics of a render_to frame arrive later under it.
    uint64_t frame = 0;
    // render_to: the statistics that the GPU counts (BeamFrameStats::fragments, covered_px, overdraw,
    // unmapped_mirror_px, gpu_ms) are not in `stats` yet; take_stats hands them over once the GPU is done.
    bool stats_pending = false;
    // render_to on Vulkan: the value of timeline_semaphore(context) the application's submission signals.
    uint64_t vulkan_signal_value = 0;
};

// The complete statistics of a frame rendered by render_to, once the GPU has finished it.
struct FrameStats {
    uint64_t frame = 0;
    bool beam_traced = false;
    BeamFrameStats stats;
};

class SceneRenderer;

class Context {
public:
    // Errors: no driver, a missing extension or feature (named), an application device that lacks what nlbt needs.
    static Result<std::unique_ptr<Context>> create(const ContextDesc& desc);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    Backend backend() const;
    const std::string& device_name() const;  // the GPU and API version that render
    // Vulkan: nlbt's timeline semaphore as a 64-bit handle (nlbt/vulkan.hpp's timeline_semaphore gives the
    // VkSemaphore); 0 on OpenGL.
    uint64_t vulkan_timeline_handle() const;

    // Uploads the scene (geometry, materials, textures) and builds the BT meshes of its mirrors and refractors.
    // The scene is validated here (validate_scene; load_gltf's scenes already are) and must outlive the renderer.
    // Errors: a bad scene or options (messages name the field), mirror meshes that cannot be simplified, devices.
    Result<std::unique_ptr<SceneRenderer>> create_renderer(const Scene& scene, const BeamOptions& options = {});

    struct Impl;

private:
    explicit Context(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

class SceneRenderer {
public:
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer&) = delete;
    SceneRenderer& operator=(const SceneRenderer&) = delete;

    // Renders one frame. Errors (InvalidInput, naming the field): a size the device cannot render, a bad camera or
    // transform, more beams than BeamOptions::max_beams, an atlas too small for the beams (with the size that fits).
    // No partial picture: an error leaves nothing.
    Result<FrameResult> render(const FrameDesc& frame);

    // Renders one frame into the application's targets without any CPU wait: on Vulkan recorded into its command
    // buffer (nlbt/vulkan.hpp: VulkanFrameTargets says what the application submits), on OpenGL issued in its
    // current context (every piece of GL state nlbt sets restored). FrameResult has no image; its statistics that
    // the GPU counts come later (take_stats). Frames in flight: the GPU work of successive frames is ordered by
    // nlbt's barriers, so the application may record the next frame while the GPU still runs this one.
    // Errors as render(), plus targets that are missing, of another size or format (named), and
    // BeamOptions::raster PairPipeline (it reads list sizes back within the frame). An InvalidInput error records
    // nothing; a Runtime error (out of memory, device lost) may leave part of a frame in the command buffer, which
    // the application then resets instead of submitting (there is no signal to add).
    Result<FrameResult> render_to(const FrameDesc& frame, const FrameTargets& targets);

    // The statistics of render_to frames that the GPU has finished, oldest first; never waits unless `wait`
    // (then it blocks for every frame given so far, which on Vulkan must have been submitted). Frames whose
    // statistics are not taken are kept for the 16 latest frames, then dropped.
    std::vector<FrameStats> take_stats(bool wait = false);

    // The vertex data (positions, normals) of these meshes changed in the Scene since the last call (deforming
    // objects): re-uploads them. Meshes keep their vertex and index counts (a mirror or refractor that does not is
    // an error naming it). A mirror's or refractor's BT mesh keeps its topology and moves with its vertices, and its
    // fine→BT map follows them from the last pose (no decimation: a per-frame operation; BtMeshInfo::reposes counts
    // them). A BT mesh built for one pose only approximates another as well as its triangles allow: a surface whose
    // curvature travels (waves) wants a BT mesh of its own (Primitive::bt_indices, e.g. the base grid).
    Status update_meshes(std::span<const int> meshes);

    // The BT mesh chosen for each mirror/refractor primitive (empty for a scene without any).
    std::span<const BtMeshInfo> bt_meshes() const;
    const BeamOptions& options() const;

    struct Impl;

private:
    friend class Context;
    explicit SceneRenderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
