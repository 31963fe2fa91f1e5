// Backend factory: parses a backend name and creates that backend's device.
#include "backends.hpp"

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

}  // namespace nlbt::gpu
