// Renders a scene through the public API (nlbt/renderer.hpp) on a chosen backend, or with the Embree reference.
#include "render_job.hpp"
#include "core/clock.hpp"

#include <nlbt/scene.hpp>
#ifdef NLBT_HAVE_EMBREE
#include "reference/reference_renderer.hpp"
#else
#include "mirror_compare.hpp"
#endif

#include <nlbt/renderer.hpp>

#include "scene/frame_counts.hpp"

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
    // GPU renderers: the library's public front door, as an application uses it.
    std::unique_ptr<Context> context;
    std::unique_ptr<SceneRenderer> renderer;  // destroyed before the context (declared after it)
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
#ifndef NLBT_HAVE_EMBREE
        return no_reference_error("--backend embree");
#endif
        impl->device_name = "Embree 3 (CPU)";
    } else {
        ContextDesc desc;
        desc.backend = request.renderer == Renderer::Vulkan ? Backend::Vulkan : Backend::OpenGL;
        desc.validation = request.validation;
        desc.on_message = request.on_message;
        auto context = Context::create(desc);
        if (!context) return context.error();
        impl->context = std::move(context).value();
        impl->device_name = impl->context->device_name();
        auto renderer = impl->context->create_renderer(scene, request.beam);
        if (!renderer) return renderer.error();
        impl->renderer = std::move(renderer).value();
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
    if (impl_->renderer) {
        FrameDesc desc;
        desc.width = request.width;
        desc.height = request.height;
        desc.time = time;
        auto frame = impl_->renderer->render(desc);
        if (!frame) return frame.error();
        out.image = std::move(frame->image);
        out.draws = frame->draws;
        out.triangles = frame->triangles;
        out.default_camera = frame->default_camera;
        out.default_lights = frame->default_lights;
        out.render_ms = frame->render_ms - frame->readback_ms;
        out.readback_ms = frame->readback_ms;
        out.beam_rendered = frame->beam_traced;
        out.beam_stats = std::move(frame->stats);
        return out;
    }
    EvaluateOptions eval;
    eval.time = time;
    eval.aspect = float(request.width) / float(request.height);
    const SceneFrame frame = evaluate_scene(scene, eval);
    out.default_camera = frame.camera.is_default;
    const FrameCounts counts = count_frame(scene, frame);
    out.draws = counts.draws;
    out.triangles = counts.triangles;
    out.default_lights = counts.default_lights;
#ifdef NLBT_HAVE_EMBREE
    const auto t0 = Clock::now();
    reference::ReferenceOptions options;
    options.width = request.width;
    options.height = request.height;
    options.max_depth = request.max_depth;
    options.exceeded =
        request.beam.placeholders ? reference::ExceededShading::Placeholder : reference::ExceededShading::BaseColor;
    options.fresnel = request.beam.fresnel;
    options.shadows = request.beam.shadows;
    options.shadows_first_directional_only = true;  // as the GPU renderers
    options.caustics = request.beam.caustics;
    options.caustic_map_side = request.beam.caustic_map_size;
    auto image = reference::render_reference(scene, frame, options);
    if (!image) return image.error();
    out.render_ms = ms_since(t0);
    out.image = std::move(image).value();
    return out;
#else
    return no_reference_error("--backend embree");
#endif
}

Result<RenderResult> render_scene(const Scene& scene, const RenderRequest& request) {
    auto session = RenderSession::create(scene, request);
    if (!session) return session.error();
    return (*session)->render(request.time);
}

}  // namespace nlbt::cli
