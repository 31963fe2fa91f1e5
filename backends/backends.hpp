// Chooses and creates a backend by name: the one place that links every backend.
#pragma once

#include "device/device.hpp"

#include <memory>
#include <string>
#include <vector>

namespace nlbt {
struct VulkanObjects;
struct FrameTargets;
}  // namespace nlbt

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

// An application's targets of one frame (nlbt::FrameTargets) as textures of `device`, with the recording into its
// command buffer begun on Vulkan. Errors (InvalidInput) name the FrameTargets field.
struct AppFrame {
    std::unique_ptr<Texture> color, depth;
    bool recording = false;  // Vulkan: recording into the application's command buffer
};
Result<AppFrame> begin_app_frame(Device& device, const FrameTargets& targets, uint32_t width, uint32_t height);
// Moves the images into their final layouts and ends the recording: the timeline value the application's
// submission signals (0 on OpenGL).
Fence end_app_frame(Device& device, const FrameTargets& targets, AppFrame& frame);
// Ends a frame that recorded nothing that matters (an InvalidInput error): the value is not used up.
void abandon_app_frame(Device& device, AppFrame& frame);
// The Vulkan device's timeline semaphore as a 64-bit handle (0 for OpenGL).
uint64_t timeline_handle(Device& device);

}  // namespace nlbt::gpu
