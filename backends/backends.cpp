// Backend factory: parses a backend name and creates that backend's device.
#include "backends.hpp"

#include <nlbt/renderer.hpp>

#ifdef NLBT_HAVE_VULKAN
#include "vulkan/vulkan_device.hpp"
#endif
#ifdef NLBT_HAVE_GL
#include "gl/gl_device.hpp"
#endif

namespace nlbt::gpu {

Result<BackendType> parse_backend(const std::string& name) {
    if (name == "vulkan") return BackendType::Vulkan;
    if (name == "gl" || name == "opengl") return BackendType::OpenGL;
    return Error::invalid("unknown backend '" + name + "' (expected vulkan or gl)");
}

std::vector<BackendType> compiled_backends() {
    std::vector<BackendType> out;
#ifdef NLBT_HAVE_GL
    out.push_back(BackendType::OpenGL);
#endif
#ifdef NLBT_HAVE_VULKAN
    out.push_back(BackendType::Vulkan);
#endif
    return out;
}

Result<std::unique_ptr<Device>> create_device(BackendType type, [[maybe_unused]] const DeviceOptions& options) {
    if (options.vulkan && type != BackendType::Vulkan)
        return Error::invalid("Vulkan objects were given for the " + std::string(backend_name(type)) + " backend");
    switch (type) {
        case BackendType::Vulkan:
#ifdef NLBT_HAVE_VULKAN
        {
            VulkanDeviceOptions o;
            o.validation = options.validation;
            o.on_message = options.on_message;
            if (options.vulkan) return create_vulkan_device_over(*options.vulkan, o);
            return create_vulkan_device(o);
        }
#else
            return Error::runtime("this nlbt was built without the Vulkan backend (NLBT_WITH_VULKAN=OFF)");
#endif
        case BackendType::OpenGL:
#ifdef NLBT_HAVE_GL
        {
            GlDeviceOptions o;
            o.debug_output = options.validation;
            o.on_message = options.on_message;
            o.use_spirv = options.gl_use_spirv;
            if (options.gl_use_current_context) return create_gl_device_over_current_context(o);
            return create_gl_device(o);
        }
#else
            return Error::runtime("this nlbt was built without the OpenGL backend (NLBT_WITH_GL=OFF)");
#endif
    }
    return Error::runtime("unknown backend");
}

namespace {

Format format_of(TargetFormat f) {
    switch (f) {
        case TargetFormat::RGBA8Unorm: return Format::RGBA8Unorm;
        case TargetFormat::RGBA8Srgb: return Format::RGBA8Srgb;
        case TargetFormat::BGRA8Unorm: return Format::BGRA8Unorm;
        case TargetFormat::BGRA8Srgb: return Format::BGRA8Srgb;
        case TargetFormat::RGBA16Float: return Format::RGBA16Float;
        case TargetFormat::RGBA32Float: return Format::RGBA32Float;
    }
    return Format::RGBA8Unorm;
}

}  // namespace

Result<AppFrame> begin_app_frame(Device& device, const FrameTargets& targets, uint32_t width, uint32_t height) {
    if (unsigned(targets.color_format) > unsigned(TargetFormat::RGBA32Float))
        return Error::invalid("FrameTargets::color_format: unknown format " +
                              std::to_string(unsigned(targets.color_format)));
    if (unsigned(targets.content) > unsigned(FrameTargets::Content::Reflections))
        return Error::invalid("FrameTargets::content: unknown value " + std::to_string(unsigned(targets.content)));
    const TextureDesc color{width, height, format_of(targets.color_format), TextureUsageColorTarget,
                            "application colour target"};
    const TextureDesc depth{width, height, Format::D32Float, TextureUsageDepthTarget, "application depth target"};
    AppFrame out;
    if (device.info().backend == BackendType::Vulkan) {
#ifdef NLBT_HAVE_VULKAN
        const VulkanFrameTargets* v = targets.vulkan;
        if (!v) return Error::invalid("FrameTargets::vulkan: not set (a Vulkan Context records into a command buffer)");
        if (!v->command_buffer) return Error::invalid("FrameTargets::vulkan->command_buffer is VK_NULL_HANDLE");
        if (!v->color.image) return Error::invalid("FrameTargets::vulkan->color.image is VK_NULL_HANDLE");
        auto c = wrap_vulkan_image(device, v->color.image, color, v->color.layout);
        if (!c) return Error{c.error().kind, "FrameTargets::vulkan->color: " + c.error().message};
        out.color = std::move(c).value();
        if (v->depth.image) {
            auto d = wrap_vulkan_image(device, v->depth.image, depth, v->depth.layout);
            if (!d) return Error{d.error().kind, "FrameTargets::vulkan->depth: " + d.error().message};
            out.depth = std::move(d).value();
        }
        NLBT_TRY(begin_external_recording(device, v->command_buffer));
        out.recording = true;
        return out;
#endif
    } else {
#ifdef NLBT_HAVE_GL
        if (targets.vulkan) return Error::invalid("FrameTargets::vulkan is set for an OpenGL Context");
        if (!targets.gl_color_texture) return Error::invalid("FrameTargets::gl_color_texture: not set");
        if (targets.color_format == TargetFormat::BGRA8Unorm || targets.color_format == TargetFormat::BGRA8Srgb)
            return Error::invalid("FrameTargets::color_format: OpenGL has no BGRA internal format (use RGBA8)");
        auto c = wrap_gl_texture(device, targets.gl_color_texture, color);
        if (!c) return Error{c.error().kind, "FrameTargets::gl_color_texture: " + c.error().message};
        out.color = std::move(c).value();
        if (targets.gl_depth_texture) {
            auto d = wrap_gl_texture(device, targets.gl_depth_texture, depth);
            if (!d) return Error{d.error().kind, "FrameTargets::gl_depth_texture: " + d.error().message};
            out.depth = std::move(d).value();
        }
        return out;
#endif
    }
    return Error::runtime("render_to: this backend was not built");
}

Fence end_app_frame([[maybe_unused]] Device& device, [[maybe_unused]] const FrameTargets& targets, AppFrame& frame) {
    Fence value = 0;
#ifdef NLBT_HAVE_VULKAN
    if (frame.recording) {
        release_vulkan_image(device, *frame.color, targets.vulkan->color.final_layout);
        if (frame.depth) release_vulkan_image(device, *frame.depth, targets.vulkan->depth.final_layout);
        value = end_external_recording(device);
        frame.recording = false;
    }
#endif
    frame.color.reset();
    frame.depth.reset();
    return value;
}

void abandon_app_frame([[maybe_unused]] Device& device, AppFrame& frame) {
#ifdef NLBT_HAVE_VULKAN
    if (frame.recording) abandon_external_recording(device);
    frame.recording = false;
#endif
    frame.color.reset();
    frame.depth.reset();
}

uint64_t timeline_handle([[maybe_unused]] Device& device) {
#ifdef NLBT_HAVE_VULKAN
    if (device.info().backend == BackendType::Vulkan) return uint64_t(timeline_semaphore(device));
#endif
    return 0;
}

}  // namespace nlbt::gpu
