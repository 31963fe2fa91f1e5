// Renders a scene with the GPU eye pass on a chosen backend, or with the Embree reference.
#include "render_job.hpp"

#include "backends.hpp"
#include "reference/reference_renderer.hpp"
#include "render/eye_pass.hpp"
#include "scene/evaluate.hpp"

#include <chrono>

namespace nlbt::cli {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
}  // namespace

Result<Renderer> parse_renderer(const std::string& name) {
    if (name == "vulkan") return Renderer::Vulkan;
    if (name == "gl" || name == "opengl") return Renderer::OpenGL;
    if (name == "embree") return Renderer::Embree;
    return Error::invalid("unknown backend '" + name + "' (expected vulkan, gl or embree)");
}

const char* renderer_name(Renderer renderer) {
    switch (renderer) {
        case Renderer::Vulkan: return "vulkan";
        case Renderer::OpenGL: return "gl";
        case Renderer::Embree: return "embree";
    }
    return "unknown";
}

Result<RenderResult> render_scene(const Scene& scene, const RenderRequest& request) {
    RenderResult out;
    EvaluateOptions eval;
    eval.time = request.time;
    eval.aspect = float(request.width) / float(request.height);
    const SceneFrame frame = evaluate_scene(scene, eval);
    out.default_camera = frame.camera.is_default;
    out.draws = frame.draws.size();
    bool any_lit = false;
    for (const DrawItem& d : frame.draws) {
        const Primitive& p = scene.meshes[size_t(d.mesh)].primitives[size_t(d.primitive)];
        out.triangles += p.triangle_count();
        any_lit = any_lit || scene.material(p.material).kind() == SurfaceKind::Diffuse;
    }
    // Only worth telling when some surface is lit by it.
    out.default_lights = frame.default_lights && any_lit;

    auto t0 = Clock::now();
    if (request.renderer == Renderer::Embree) {
        reference::ReferenceOptions options;
        options.width = request.width;
        options.height = request.height;
        options.max_depth = request.max_depth;
        auto image = reference::render_reference(scene, frame, options);
        if (!image) return image.error();
        out.render_ms = ms_since(t0);
        out.image = std::move(image).value();
        out.device = "Embree 3 (CPU)";
        return out;
    }

    gpu::DeviceOptions device_options;
    device_options.validation = request.validation;
    device_options.on_message = request.on_message;
    auto device = gpu::create_device(request.renderer == Renderer::Vulkan ? gpu::BackendType::Vulkan
                                                                         : gpu::BackendType::OpenGL,
                                     device_options);
    if (!device) return device.error();
    out.device = (*device)->info().device_name + " (" + (*device)->info().api_version + ")";
    auto pass = EyePass::create(**device, scene);
    if (!pass) return pass.error();
    out.setup_ms = ms_since(t0);
    EyePassStats stats;
    auto image = (*pass)->render(frame, request.width, request.height, &stats);
    if (!image) return image.error();
    out.render_ms = stats.upload_ms + stats.render_ms;
    out.readback_ms = stats.readback_ms;
    out.image = std::move(image).value();
    return out;
}

}  // namespace nlbt::cli
