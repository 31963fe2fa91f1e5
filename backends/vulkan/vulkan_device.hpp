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

}  // namespace nlbt::gpu
