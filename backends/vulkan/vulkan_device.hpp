// Vulkan 1.2+ backend of the device interface: headless (lavapipe here, any GPU elsewhere), or over
// an application's own VkInstance / VkPhysicalDevice / VkDevice / VkQueue.
#pragma once

#include "device/device.hpp"

#include <vulkan/vulkan.h>

#include <memory>
#include <string>
#include <vector>

namespace nlbt::gpu {

struct VulkanDeviceOptions {
    bool validation = false;        // enable VK_LAYER_KHRONOS_validation and report its messages
    MessageCallback on_message;     // validation and driver messages
    int physical_device_index = -1; // -1: the first discrete GPU, else the first device
};

// Creates and owns its instance and device. Fails with a message naming what is missing
// (no loader, no device, no queue with graphics, a required extension or feature).
Result<std::unique_ptr<Device>> create_vulkan_device(const VulkanDeviceOptions& options);

// The application's objects; nlbt uses them and destroys none of them. The device must have been
// created with what nlbt needs (see docs/ARCHITECTURE.md, "Embedding"); that is checked and reported.
struct VulkanExternalObjects {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    uint32_t api_version = VK_API_VERSION_1_2;          // as passed to vkCreateInstance
    std::vector<std::string> enabled_device_extensions; // as passed to vkCreateDevice
};

Result<std::unique_ptr<Device>> create_vulkan_device_over(const VulkanExternalObjects& objects,
                                                           const VulkanDeviceOptions& options);

}  // namespace nlbt::gpu
