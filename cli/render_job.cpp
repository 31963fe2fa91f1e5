// Renders a scene with the GPU eye pass on a chosen backend, or with the Embree reference.
#include "render_job.hpp"
#include "core/clock.hpp"

#include <nlbt/scene.hpp>
#include "backends.hpp"
#include "beam_options.hpp"
#include "reference/reference_renderer.hpp"
#include "render/eye_pass.hpp"

#include <chrono>

namespace nlbt::cli {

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

struct RenderSession::Impl {
    const Scene* scene = nullptr;
    RenderRequest request;
    std::string device_name;
    double setup_ms = 0.0;
    std::unique_ptr<gpu::Device> device;  // GPU renderers
    std::unique_ptr<EyePass> pass;        // destroyed before the device (declared after it)
    std::unique_ptr<BeamRenderer> beams;  // instead of pass when the scene has mirrors
};

RenderSession::RenderSession(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RenderSession::~RenderSession() = default;
const std::string& RenderSession::device() const {
    return impl_->device_name;
}
double RenderSession::setup_ms() const {
    return impl_->setup_ms;
}

Result<std::unique_ptr<RenderSession>> RenderSession::create(const Scene& scene, const RenderRequest& request) {
    auto impl = std::make_unique<Impl>();
    impl->scene = &scene;
    impl->request = request;
    const auto t0 = Clock::now();
    if (request.renderer == Renderer::Embree) {
        impl->device_name = "Embree 3 (CPU)";
    } else {
        gpu::DeviceOptions device_options;
        device_options.validation = request.validation;
        device_options.on_message = request.on_message;
        const auto type = request.renderer == Renderer::Vulkan ? gpu::BackendType::Vulkan : gpu::BackendType::OpenGL;
        auto device = gpu::create_device(type, device_options);
        if (!device) return device.error();
        impl->device = std::move(device).value();
        impl->device_name = impl->device->info().device_name + " (" + impl->device->info().api_version + ")";
        if (scene_has_mirrors(scene)) {
            auto beams = BeamRenderer::create(*impl->device, scene, request.beam);
            if (!beams) return beams.error();
            impl->beams = std::move(beams).value();
        } else {
            auto pass = EyePass::create(*impl->device, scene);
            if (!pass) return pass.error();
            impl->pass = std::move(pass).value();
        }
    }
    impl->setup_ms = ms_since(t0);
    return std::unique_ptr<RenderSession>(new RenderSession(std::move(impl)));
}

Result<RenderResult> RenderSession::render(float time) {
    const Scene& scene = *impl_->scene;
    const RenderRequest& request = impl_->request;
    RenderResult out;
    out.device = impl_->device_name;
    out.setup_ms = impl_->setup_ms;
    EvaluateOptions eval;
    eval.time = time;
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

    const auto t0 = Clock::now();
    if (impl_->beams) {
        auto image = impl_->beams->render(frame, request.width, request.height, &out.beam_stats);
        if (!image) return image.error();
        out.beam_rendered = true;
        out.render_ms = ms_since(t0);
        out.image = std::move(image).value();
        return out;
    }
    if (!impl_->pass) {
        reference::ReferenceOptions options;
        options.width = request.width;
        options.height = request.height;
        options.max_depth = request.max_depth;
        options.exceeded =
            request.beam.placeholders ? reference::ExceededShading::Placeholder : reference::ExceededShading::BaseColor;
        options.fresnel = request.beam.fresnel;
        auto image = reference::render_reference(scene, frame, options);
        if (!image) return image.error();
        out.render_ms = ms_since(t0);
        out.image = std::move(image).value();
        return out;
    }
    EyePassStats stats;
    auto image = impl_->pass->render(frame, request.width, request.height, &stats);
    if (!image) return image.error();
    out.render_ms = stats.upload_ms + stats.render_ms;
    out.readback_ms = stats.readback_ms;
    out.image = std::move(image).value();
    return out;
}

Result<RenderResult> render_scene(const Scene& scene, const RenderRequest& request) {
    auto session = RenderSession::create(scene, request);
    if (!session) return session.error();
    return (*session)->render(request.time);
}

}  // namespace nlbt::cli
