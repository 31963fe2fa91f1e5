// Vulkan 1.2+ backend of the device interface: headless (lavapipe here, any GPU elsewhere), or over
// an application's own VkInstance / VkPhysicalDevice / VkDevice / VkQueue.
#pragma once

#include "device/device.hpp"

#include <vulkan/vulkan.h>
#include <nlbt/vulkan.hpp>

#include <memory>
#include <string>
#include <vector>

namespace nlbt::gpu {

struct VulkanDeviceOptions {
    bool validation = false;         // enable VK_LAYER_KHRONOS_validation and report its messages
    MessageCallback on_message;      // validation and driver messages
    int physical_device_index = -1;  // -1: the first discrete GPU, else the first device
};

// Creates and owns its instance and device. Fails with a message naming what is missing
// (no loader, no device, no queue with graphics, a required extension or feature).
Result<std::unique_ptr<Device>> create_vulkan_device(const VulkanDeviceOptions& options);

// Over the application's objects (nlbt/vulkan.hpp says what the device must have been created with).
Result<std::unique_ptr<Device>> create_vulkan_device_over(const VulkanObjects& objects,
                                                          const VulkanDeviceOptions& options);

// Recording into an application's command buffer. Between begin and end, every submit() on `device` records into
// `command_buffer` (recording, outside a render pass) instead of submitting, and uploads and deferred readbacks go
// there too; end returns the value of timeline_semaphore(device) that the application's submission of that command
// buffer must signal. The application submits it, to the device's queue, before its next call into nlbt. Nothing
// may wait meanwhile: a wait or synchronous readback is reported as an error and returns.
Status begin_external_recording(Device& device, VkCommandBuffer command_buffer);
Fence end_external_recording(Device& device);
// Ends a recording into which nothing that matters was recorded (the application resets the command buffer):
// the timeline value is not used up and readbacks recorded meanwhile are forgotten.
void abandon_external_recording(Device& device);
VkSemaphore timeline_semaphore(Device& device);

// An application's image as a texture (the image is not owned; the view nlbt makes is). `layout`: the layout the
// image is in where the recorded work begins (its earlier writes are waited for).
Result<std::unique_ptr<Texture>> wrap_vulkan_image(Device& device, VkImage image, const TextureDesc& desc,
                                                   VkImageLayout layout);
// Records the move of a wrapped image into `layout`, visible to all later work of the application.
void release_vulkan_image(Device& device, Texture& texture, VkImageLayout layout);

}  // namespace nlbt::gpu
