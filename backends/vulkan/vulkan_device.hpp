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
// What nlbt needs: Vulkan 1.2; dynamic rendering (core 1.3 feature dynamicRendering, or
// VK_KHR_dynamic_rendering with its feature); VK_KHR_push_descriptor; the 1.2 feature
// timelineSemaphore; a queue with graphics. Optional: occlusionQueryPrecise (occlusion query pools),
// pipelineStatisticsQuery (fragment-invocation pools), vertexPipelineStoresAndAtomics and
// fragmentStoresAndAtomics (shaders writing storage buffers).
// nlbt submits to `queue`; the application must not use the queue from another thread meanwhile.
struct VulkanExternalObjects {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    uint32_t api_version = VK_API_VERSION_1_2;          // as passed to vkCreateInstance
    std::vector<std::string> enabled_device_extensions; // as passed to vkCreateDevice
    // As passed to vkCreateInstance. With options.validation, VK_EXT_debug_utils must be among them:
    // nlbt then forwards the layer's messages to options.on_message (the application enables the layer).
    std::vector<std::string> enabled_instance_extensions;
    // The feature chain the device was created with (VkDeviceCreateInfo::pNext, a VkPhysicalDeviceFeatures2
    // first; wrap pEnabledFeatures in one if that was used). Read only during create_vulkan_device_over.
    const VkPhysicalDeviceFeatures2* enabled_features = nullptr;
    // The application's loader entry point; nullptr: the one of the system's libvulkan.so.1.
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
};

Result<std::unique_ptr<Device>> create_vulkan_device_over(const VulkanExternalObjects& objects,
                                                           const VulkanDeviceOptions& options);

}  // namespace nlbt::gpu
