// One render of a loaded scene by a named renderer (vulkan, gl, embree): what `nlbt render` and the image tests share.
#pragma once

#include "core/error.hpp"
#include "core/image.hpp"
#include "device/device.hpp"
#include "scene/scene.hpp"

#include <functional>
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
    int max_depth = 8;          // Embree: mirror / refraction recursion
    bool validation = false;    // Vulkan validation layer / GL debug output
    gpu::MessageCallback on_message;
};

struct RenderResult {
    ImageF image;
    std::string device;         // what rendered it
    size_t draws = 0;
    size_t triangles = 0;
    bool default_camera = false;
    bool default_lights = false;
    double setup_ms = 0.0;      // device creation and scene upload (Embree: BVH build)
    double render_ms = 0.0;
    double readback_ms = 0.0;
};

// The scene must have passed validate_scene (load_gltf does that).
Result<RenderResult> render_scene(const Scene& scene, const RenderRequest& request);

}  // namespace nlbt::cli
