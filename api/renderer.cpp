// The public Context and SceneRenderer: a device from the backend factory, and per scene the beam renderer (mirrors
// or refractors) or the eye pass alone; frames evaluated from the application's FrameDesc and checked at this edge.
#include <nlbt/gltf.hpp>
#include <nlbt/renderer.hpp>

#include "backends.hpp"
#include "core/clock.hpp"
#include "render/beam_renderer.hpp"
#include "render/eye_pass.hpp"
#include "scene/frame_counts.hpp"
#include "shared/scene_data.h"

#include <cmath>
#include <deque>

namespace nlbt {

const char* backend_name(Backend backend) {
    return backend == Backend::Vulkan ? "vulkan" : "gl";
}

struct Context::Impl {
    Backend backend = Backend::Vulkan;
    std::unique_ptr<gpu::Device> device;
    std::string device_name;
};

struct SceneRenderer::Impl {
    Context::Impl* context = nullptr;
    const Scene* scene = nullptr;
    BeamOptions options;
    // One of the two: the beam renderer when the scene has mirrors or refractors, else the eye pass.
    std::unique_ptr<BeamRenderer> beams;
    std::unique_ptr<EyePass> eye;
    size_t max_size = 0;
    uint64_t frames = 0;  // rendered so far
    // render_to frames whose GPU-counted statistics are on their way back, oldest first.
    struct Pending {
        uint64_t frame = 0;
        bool beam_traced = false;
        BeamFrameStats stats;
        FrameReadbacks readbacks;
    };
    std::deque<Pending> pending;
    static constexpr size_t kMaxPending = 16;
};

namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Status validate_lights(const std::vector<WorldLight>& lights) {
    if (lights.size() > NLBT_MAX_LIGHTS)
        return Error::invalid("FrameDesc::lights: " + std::to_string(lights.size()) + " lights, at most " +
                              std::to_string(NLBT_MAX_LIGHTS));
    for (size_t i = 0; i < lights.size(); ++i) {
        const WorldLight& l = lights[i];
        const std::string where = "FrameDesc::lights[" + std::to_string(i) + "]";
        if (!finite(l.position) || !finite(l.direction) || !finite(l.color) || !std::isfinite(l.intensity) ||
            !std::isfinite(l.range) || !std::isfinite(l.inner_cone_cos) || !std::isfinite(l.outer_cone_cos))
            return Error::invalid(where + ": a value is not finite");
        if (l.type != LightType::Point && std::abs(glm::length(l.direction) - 1.0f) > 1e-3f)
            return Error::invalid(where + ": direction is not a unit vector");
        if (l.intensity < 0.0f || l.range < 0.0f) return Error::invalid(where + ": intensity or range is negative");
    }
    return ok();
}

// The frame the renderers draw: the scene evaluated at desc.time with the application's transforms, camera and
// lights. Every error names the FrameDesc field.
Result<SceneFrame> evaluate_frame(const Scene& scene, const FrameDesc& desc, size_t max_size) {
    if (desc.width < 1 || desc.height < 1 || size_t(desc.width) > max_size || size_t(desc.height) > max_size)
        return Error::invalid("FrameDesc::width/height " + std::to_string(desc.width) + "x" +
                              std::to_string(desc.height) + ": not within 1.." + std::to_string(max_size) +
                              " on this device");
    if (!std::isfinite(desc.time)) return Error::invalid("FrameDesc::time is not finite");
    if (Status s = validate_transforms(scene, desc.node_transforms); !s)
        return Error::invalid("FrameDesc::" + s.error().message);
    if (!std::isfinite(desc.jitter_px.x) || !std::isfinite(desc.jitter_px.y) || std::abs(desc.jitter_px.x) > 1.0f ||
        std::abs(desc.jitter_px.y) > 1.0f)
        return Error::invalid("FrameDesc::jitter_px is not within [-1, 1] pixels");
    if (desc.lights) NLBT_TRY(validate_lights(*desc.lights));

    EvaluateOptions eval;
    eval.time = desc.time;
    eval.aspect = float(desc.width) / float(desc.height);
    eval.node_transforms = desc.node_transforms;
    SceneFrame frame = evaluate_scene(scene, eval);
    if (desc.view) {
        frame.camera.world = glm::inverse(*desc.view);
        frame.camera.is_default = false;
    }
    if (desc.projection) frame.camera.projection_matrix = *desc.projection;
    frame.camera.jitter_ndc = 2.0f * desc.jitter_px / glm::vec2(float(desc.width), float(desc.height));
    if (Status s = validate_camera(frame.camera); !s) {
        // The camera's fields come from FrameDesc::view / projection when given.
        std::string m = s.error().message;
        if (desc.view) m = "FrameDesc::view: " + m;
        if (desc.projection) m = "FrameDesc::projection: " + m;
        return Error::invalid(m);
    }
    if (desc.lights) {
        frame.lights = *desc.lights;
        frame.default_lights = false;
    }
    return frame;
}

// The same, with what FrameResult says of it (camera, lights, what the eye draws) filled in `out`.
Result<SceneFrame> make_frame(const Scene& scene, const FrameDesc& desc, size_t max_size, FrameResult& out) {
    auto frame = evaluate_frame(scene, desc, max_size);
    if (!frame) return frame.error();
    out.default_camera = frame->camera.is_default;
    const FrameCounts counts = count_frame(scene, *frame);
    out.draws = counts.draws;
    out.triangles = counts.triangles;
    out.default_lights = counts.default_lights;
    return frame;
}

}  // namespace

Context::Context(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Context::~Context() = default;

Result<std::unique_ptr<Context>> Context::create(const ContextDesc& desc) {
    if (desc.vulkan && desc.backend != Backend::Vulkan)
        return Error::invalid("ContextDesc::vulkan is set but ContextDesc::backend is OpenGL");
    gpu::DeviceOptions options;
    options.validation = desc.validation;
    options.on_message = desc.on_message;
    options.vulkan = desc.vulkan;
    options.gl_use_current_context = desc.gl_use_current_context;
    auto device = gpu::create_device(
        desc.backend == Backend::Vulkan ? gpu::BackendType::Vulkan : gpu::BackendType::OpenGL, options);
    if (!device) return device.error();
    auto impl = std::make_unique<Impl>();
    impl->backend = desc.backend;
    impl->device = std::move(device).value();
    impl->device_name = impl->device->info().device_name + " (" + impl->device->info().api_version + ")";
    return std::unique_ptr<Context>(new Context(std::move(impl)));
}

uint64_t Context::vulkan_timeline_handle() const {
    return gpu::timeline_handle(*impl_->device);
}

Backend Context::backend() const {
    return impl_->backend;
}

const std::string& Context::device_name() const {
    return impl_->device_name;
}

Result<std::unique_ptr<SceneRenderer>> Context::create_renderer(const Scene& scene, const BeamOptions& options) {
    NLBT_TRY(validate_scene(scene));
    NLBT_TRY(validate(options));
    auto impl = std::make_unique<SceneRenderer::Impl>();
    impl->context = impl_.get();
    impl->scene = &scene;
    impl->options = options;
    impl->max_size = impl_->device->info().max_texture_size;
    if (scene_has_mirrors(scene)) {
        auto beams = BeamRenderer::create(*impl_->device, scene, options);
        if (!beams) return beams.error();
        impl->beams = std::move(beams).value();
    } else {
        auto eye = EyePass::create(*impl_->device, scene);
        if (!eye) return eye.error();
        impl->eye = std::move(eye).value();
        impl->eye->set_shadows(options.shadows ? options.shadow_map_size : 0);
    }
    return std::unique_ptr<SceneRenderer>(new SceneRenderer(std::move(impl)));
}

SceneRenderer::SceneRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SceneRenderer::~SceneRenderer() = default;

Result<FrameResult> SceneRenderer::render(const FrameDesc& desc) {
    const auto t0 = Clock::now();
    const uint64_t waits0 = impl_->context->device->cpu_waits();
    FrameResult out;
    auto frame = make_frame(*impl_->scene, desc, impl_->max_size, out);
    if (!frame) return frame.error();
    if (impl_->beams) {
        auto image = impl_->beams->render(*frame, desc.width, desc.height, &out.stats);
        if (!image) return image.error();
        out.image = std::move(image).value();
        out.beam_traced = true;
    } else {
        EyePassStats eye;
        NLBT_TRY(impl_->eye->draw_shadow_map(*frame));
        auto image = impl_->eye->render(*frame, desc.width, desc.height, &eye);
        if (!image) return image.error();
        out.image = std::move(image).value();
        out.readback_ms = eye.readback_ms;
    }
    out.render_ms = ms_since(t0);
    out.cpu_waits = impl_->context->device->cpu_waits() - waits0;
    out.frame = ++impl_->frames;
    return out;
}

Result<FrameResult> SceneRenderer::render_to(const FrameDesc& desc, const FrameTargets& targets) {
    const auto t0 = Clock::now();
    gpu::Device& device = *impl_->context->device;
    const uint64_t waits0 = device.cpu_waits();
    FrameResult out;
    auto frame = make_frame(*impl_->scene, desc, impl_->max_size, out);
    if (!frame) return frame.error();
    auto app = gpu::begin_app_frame(device, targets, uint32_t(desc.width), uint32_t(desc.height));
    if (!app) return app.error();
    // A reverse-Z projection is drawn as its forward twin (nlbt's depth targets): the application's depth is 1 - it.
    const bool reverse = frame->camera.projection_matrix && is_reverse_z(*frame->camera.projection_matrix);
    Impl::Pending pending;
    Status drawn = ok();
    if (impl_->beams) {
        const BeamOutput output{app->color.get(), app->depth.get(), reverse,
                                targets.content == FrameTargets::Content::Reflections};
        drawn = impl_->beams->render_to(*frame, desc.width, desc.height, output, pending.stats, pending.readbacks);
        out.beam_traced = true;
    } else {
        drawn = impl_->eye->draw_shadow_map(*frame);
        if (drawn) drawn = impl_->eye->draw(*frame, desc.width, desc.height);
        // No mirror in the scene: the reflections alone are nothing (every pixel 0, 0, 0, 0).
        if (drawn)
            drawn = impl_->eye->output(*app->color, app->depth.get(), reverse,
                                       targets.content == FrameTargets::Content::Reflections);
    }
    if (!drawn) {
        // Invalid input is found before anything is recorded. Anything else may have recorded part of the frame: it
        // is abandoned all the same (the timeline value stays unused, so nothing ever waits for it).
        pending.readbacks.drop(device);
        gpu::abandon_app_frame(device, *app);
        if (drawn.error().kind == ErrorKind::InvalidInput) return drawn.error();
        return Error{drawn.error().kind, drawn.error().message +
                                             " (the command buffer may hold part of a frame: reset it instead of "
                                             "submitting it)"};
    }
    out.vulkan_signal_value = gpu::end_app_frame(device, targets, *app);
    out.stats = pending.stats;
    out.stats_pending = !pending.readbacks.empty();
    out.frame = ++impl_->frames;
    if (out.stats_pending) {
        pending.frame = out.frame;
        pending.beam_traced = out.beam_traced;
        impl_->pending.push_back(std::move(pending));
        while (impl_->pending.size() > Impl::kMaxPending) {
            impl_->pending.front().readbacks.drop(device);
            impl_->pending.pop_front();
        }
    }
    out.render_ms = ms_since(t0);
    out.cpu_waits = device.cpu_waits() - waits0;
    return out;
}

std::vector<FrameStats> SceneRenderer::take_stats(bool wait) {
    std::vector<FrameStats> out;
    gpu::Device& device = *impl_->context->device;
    while (!impl_->pending.empty()) {
        Impl::Pending& p = impl_->pending.front();
        if (!p.readbacks.finish(device, p.stats, wait)) break;
        out.push_back({p.frame, p.beam_traced, std::move(p.stats)});
        impl_->pending.pop_front();
    }
    return out;
}

Status SceneRenderer::update_meshes(std::span<const int> meshes) {
    const Scene& scene = *impl_->scene;
    for (size_t i = 0; i < meshes.size(); ++i)
        if (meshes[i] < 0 || size_t(meshes[i]) >= scene.meshes.size())
            return Error::invalid("update_meshes: meshes[" + std::to_string(i) + "] = " + std::to_string(meshes[i]) +
                                  " is not a mesh of the scene");
    if (impl_->beams) return impl_->beams->update_meshes(meshes);
    for (int m : meshes) NLBT_TRY(impl_->eye->update_mesh(m));
    return ok();
}

std::span<const BtMeshInfo> SceneRenderer::bt_meshes() const {
    if (impl_->beams) return impl_->beams->bt_meshes();
    return {};
}

const BeamOptions& SceneRenderer::options() const {
    return impl_->options;
}

}  // namespace nlbt
