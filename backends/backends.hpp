// Chooses and creates a backend by name: the one place that links every backend.
#pragma once

#include "device/device.hpp"

#include <memory>
#include <string>
#include <vector>

namespace nlbt {
struct VulkanObjects;
}

namespace nlbt::gpu {

struct DeviceOptions {
    bool validation = false;  // Vulkan validation layer / GL debug output
    MessageCallback on_message;
    bool gl_use_spirv = true;
    // Over the application's objects instead of nlbt's own (nlbt/vulkan.hpp; the context current on this thread).
    const VulkanObjects* vulkan = nullptr;
    bool gl_use_current_context = false;
};

// "vulkan" or "gl"; anything else is an InvalidInput error that lists the names.
Result<BackendType> parse_backend(const std::string& name);
std::vector<BackendType> compiled_backends();
// Runtime errors (no driver, missing extension) say what was missing.
Result<std::unique_ptr<Device>> create_device(BackendType type, const DeviceOptions& options);

}  // namespace nlbt::gpu
