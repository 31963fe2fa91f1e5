// The application's Vulkan objects, for a Context that renders on the engine's own device (ContextDesc::vulkan).
// The one public header that needs <vulkan/vulkan.h>; link nlbt::vulkan (nlbt::nlbt brings it when it was built).
#pragma once

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

namespace nlbt {

// nlbt uses these objects and destroys none of them; they must outlive the Context. The device must have been
// created with what nlbt needs, which Context::create checks and reports by name: Vulkan 1.2; dynamic rendering
// (core 1.3 feature dynamicRendering, or VK_KHR_dynamic_rendering with its feature); VK_KHR_push_descriptor; the 1.2
// feature timelineSemaphore; a queue with graphics. Optional: occlusionQueryPrecise, pipelineStatisticsQuery,
// vertexPipelineStoresAndAtomics and fragmentStoresAndAtomics (shaders writing storage buffers), shaderInt64.
// nlbt submits to `queue` during its calls; the application must not use that queue from another thread meanwhile.
struct VulkanObjects {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    uint32_t api_version = VK_API_VERSION_1_2;           // as passed to vkCreateInstance
    std::vector<std::string> enabled_device_extensions;  // as passed to vkCreateDevice
    // As passed to vkCreateInstance. With ContextDesc::validation, VK_EXT_debug_utils must be among them: nlbt then
    // forwards the layer's messages to ContextDesc::on_message (the application enables the layer).
    std::vector<std::string> enabled_instance_extensions;
    // The feature chain the device was created with (VkDeviceCreateInfo::pNext, a VkPhysicalDeviceFeatures2 first;
    // wrap pEnabledFeatures in one if that was used): a VkDevice cannot be asked what was enabled. Read during
    // Context::create only.
    const VkPhysicalDeviceFeatures2* enabled_features = nullptr;
    // The application's loader entry point; nullptr: the one of the system's libvulkan.so.1.
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
};

}  // namespace nlbt
