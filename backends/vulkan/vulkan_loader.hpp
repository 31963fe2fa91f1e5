// The Vulkan entry points nlbt calls, loaded at run time so that a missing loader is an error, not a crash.
#pragma once

#include <vulkan/vulkan.h>

#include <string>

namespace nlbt::gpu::vk {

// Loader-level entry points (no instance needed).
#define NLBT_VK_GLOBAL_FUNCTIONS(X)           \
    X(vkEnumerateInstanceVersion)             \
    X(vkEnumerateInstanceLayerProperties)     \
    X(vkEnumerateInstanceExtensionProperties) \
    X(vkCreateInstance)

#define NLBT_VK_INSTANCE_FUNCTIONS(X)           \
    X(vkDestroyInstance)                        \
    X(vkEnumeratePhysicalDevices)               \
    X(vkGetPhysicalDeviceProperties)            \
    X(vkGetPhysicalDeviceProperties2)           \
    X(vkGetPhysicalDeviceFeatures2)             \
    X(vkGetPhysicalDeviceQueueFamilyProperties) \
    X(vkGetPhysicalDeviceMemoryProperties)      \
    X(vkGetPhysicalDeviceFormatProperties)      \
    X(vkEnumerateDeviceExtensionProperties)     \
    X(vkCreateDevice)                           \
    X(vkGetDeviceProcAddr)

// Only present when VK_EXT_debug_utils is enabled on the instance.
#define NLBT_VK_DEBUG_FUNCTIONS(X)     \
    X(vkCreateDebugUtilsMessengerEXT)  \
    X(vkDestroyDebugUtilsMessengerEXT) \
    X(vkSetDebugUtilsObjectNameEXT)

#define NLBT_VK_DEVICE_FUNCTIONS(X)  \
    X(vkDestroyDevice)               \
    X(vkGetDeviceQueue)              \
    X(vkDeviceWaitIdle)              \
    X(vkQueueSubmit)                 \
    X(vkAllocateMemory)              \
    X(vkFreeMemory)                  \
    X(vkMapMemory)                   \
    X(vkUnmapMemory)                 \
    X(vkCreateBuffer)                \
    X(vkDestroyBuffer)               \
    X(vkGetBufferMemoryRequirements) \
    X(vkBindBufferMemory)            \
    X(vkCreateImage)                 \
    X(vkDestroyImage)                \
    X(vkGetImageMemoryRequirements)  \
    X(vkBindImageMemory)             \
    X(vkCreateImageView)             \
    X(vkDestroyImageView)            \
    X(vkCreateSampler)               \
    X(vkDestroySampler)              \
    X(vkCreateShaderModule)          \
    X(vkDestroyShaderModule)         \
    X(vkCreateDescriptorSetLayout)   \
    X(vkDestroyDescriptorSetLayout)  \
    X(vkCreatePipelineLayout)        \
    X(vkDestroyPipelineLayout)       \
    X(vkCreateGraphicsPipelines)     \
    X(vkCreateComputePipelines)      \
    X(vkDestroyPipeline)             \
    X(vkCreateQueryPool)             \
    X(vkDestroyQueryPool)            \
    X(vkGetQueryPoolResults)         \
    X(vkCmdCopyQueryPoolResults)     \
    X(vkCreateSemaphore)             \
    X(vkDestroySemaphore)            \
    X(vkWaitSemaphores)              \
    X(vkGetSemaphoreCounterValue)    \
    X(vkCreateCommandPool)           \
    X(vkDestroyCommandPool)          \
    X(vkAllocateCommandBuffers)      \
    X(vkResetCommandBuffer)          \
    X(vkBeginCommandBuffer)          \
    X(vkEndCommandBuffer)            \
    X(vkCmdPipelineBarrier)          \
    X(vkCmdCopyBuffer)               \
    X(vkCmdCopyBufferToImage)        \
    X(vkCmdCopyImageToBuffer)        \
    X(vkCmdBindPipeline)             \
    X(vkCmdBindIndexBuffer)          \
    X(vkCmdSetViewport)              \
    X(vkCmdSetScissor)               \
    X(vkCmdPushConstants)            \
    X(vkCmdDraw)                     \
    X(vkCmdDrawIndexed)              \
    X(vkCmdDrawIndirect)             \
    X(vkCmdDrawIndexedIndirect)      \
    X(vkCmdDrawIndirectCount)        \
    X(vkCmdDrawIndexedIndirectCount) \
    X(vkCmdWriteTimestamp)           \
    X(vkCmdDispatch)                 \
    X(vkCmdDispatchIndirect)         \
    X(vkCmdFillBuffer)               \
    X(vkCmdBeginQuery)               \
    X(vkCmdEndQuery)                 \
    X(vkCmdResetQueryPool)

#define NLBT_VK_DECLARE(name) PFN_##name name = nullptr;

struct Functions {
    PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;
    NLBT_VK_GLOBAL_FUNCTIONS(NLBT_VK_DECLARE)
    NLBT_VK_INSTANCE_FUNCTIONS(NLBT_VK_DECLARE)
    NLBT_VK_DEBUG_FUNCTIONS(NLBT_VK_DECLARE)
    NLBT_VK_DEVICE_FUNCTIONS(NLBT_VK_DECLARE)
    // Core 1.3 or VK_KHR_dynamic_rendering; VK_KHR_push_descriptor.
    PFN_vkCmdBeginRenderingKHR vkCmdBeginRendering = nullptr;
    PFN_vkCmdEndRenderingKHR vkCmdEndRendering = nullptr;
    PFN_vkCmdPushDescriptorSetKHR vkCmdPushDescriptorSetKHR = nullptr;
};

#undef NLBT_VK_DECLARE

// Opens libvulkan (or takes the application's vkGetInstanceProcAddr) and loads the global entry points.
// Returns an empty string on success, else what went wrong.
std::string load_global(Functions& f, PFN_vkGetInstanceProcAddr application_loader);
// Loads instance-level entry points; returns the name of the first one missing, or empty.
std::string load_instance(Functions& f, VkInstance instance, bool debug_utils);
// Loads device-level entry points (dynamic rendering from core when core_1_3, else the KHR names).
std::string load_device(Functions& f, VkDevice device, bool core_1_3);

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" and so on, for messages.
const char* result_name(VkResult result);

}  // namespace nlbt::gpu::vk
