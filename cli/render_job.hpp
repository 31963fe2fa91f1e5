// One render of a loaded scene by a named renderer (vulkan, gl, embree): what `nlbt render` and the image tests share.
// On a GPU backend a scene with mirrors goes through the beam renderer (beam tree, beam passes, composite), any
// other scene through the eye pass alone.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"
#include "core/image.hpp"
#include "device/device.hpp"
#include "render/beam_renderer.hpp"

#include <functional>
#include <memory>
#include <string>

namespace nlbt::cli {

enum class Renderer { Vulkan, OpenGL, Embree };

Result<Renderer> parse_renderer(const std::string& name);
const char* renderer_name(Renderer renderer);

struct RenderRequest {
    Renderer renderer = Renderer::Vulkan;
    int width = 256;
    int height = 256;
    float time = 0.0f;
    int max_depth = 2;        // Embree: mirror / refraction recursion (the GPU's is beam.max_depth)
    bool validation = false;  // Vulkan validation layer / GL debug output
    BeamOptions beam;         // GPU renderers, scenes with mirrors
    gpu::MessageCallback on_message;
};

struct RenderResult {
    ImageF image;
    std::string device;  // what rendered it
    size_t draws = 0;
    size_t triangles = 0;
    bool default_camera = false;
    bool default_lights = false;
    double setup_ms = 0.0;  // device creation and scene upload (Embree: BVH build)
    double render_ms = 0.0;
    double readback_ms = 0.0;
    bool beam_rendered = false;  // the beam renderer drew it; beam_stats hold its figures
    BeamFrameStats beam_stats;
};

// A renderer kept alive over many frames of one scene: the device and the uploaded scene are made once.
class RenderSession {
public:
    // The scene must have passed validate_scene (load_gltf does that) and outlive the session.
    static Result<std::unique_ptr<RenderSession>> create(const Scene& scene, const RenderRequest& request);
    ~RenderSession();
    // Renders the scene's state at `time` (request.time is ignored here).
    Result<RenderResult> render(float time);
    const std::string& device() const;
    double setup_ms() const;

private:
    struct Impl;
    explicit RenderSession(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// One frame at request.time: a session made, used once and dropped.
Result<RenderResult> render_scene(const Scene& scene, const RenderRequest& request);

}  // namespace nlbt::cli
