// Small helpers of the device interface that every backend shares.
#include "device/device.hpp"

namespace nlbt::gpu {

const char* backend_name(BackendType type) {
    switch (type) {
        case BackendType::OpenGL: return "gl";
        case BackendType::Vulkan: return "vulkan";
    }
    return "unknown";
}

uint32_t format_bytes_per_pixel(Format format) {
    switch (format) {
        case Format::RGBA8Unorm:
        case Format::RGBA8Srgb:
        case Format::BGRA8Unorm:
        case Format::BGRA8Srgb:
        case Format::R32Uint:
        case Format::D32Float: return 4;
        case Format::RGBA16Float: return 8;
        case Format::RGBA32Float:
        case Format::RGBA32Uint: return 16;
    }
    return 0;
}

bool is_depth_format(Format format) {
    return format == Format::D32Float;
}

}  // namespace nlbt::gpu
