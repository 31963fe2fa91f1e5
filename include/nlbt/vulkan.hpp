// The application's Vulkan objects, for a Context that renders on the engine's own device (ContextDesc::vulkan).
// The one public header that needs <vulkan/vulkan.h>; link nlbt::vulkan (nlbt::nlbt brings it when it was built).
#pragma once

#include <nlbt/renderer.hpp>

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
    // The application's host allocator (allocator hooks): passed to every device-level Vulkan object nlbt creates
    // and destroys — buffers, images, views, samplers, shader modules, pipelines and layouts, query pools, the
    // command pool, the timeline semaphore, device memory. nullptr: the driver's. Must outlive the Context.
    const VkAllocationCallbacks* allocation_callbacks = nullptr;
};

// One of the application's images a frame renders into (FrameTargets::vulkan). The image has the frame's size, one
// mip level and layer, and the usage COLOR_ATTACHMENT (colour) or DEPTH_STENCIL_ATTACHMENT (depth,
// VK_FORMAT_D32_SFLOAT); its format is FrameTargets::color_format's (R8G8B8A8_UNORM / _SRGB, B8G8R8A8_UNORM / _SRGB,
// R16G16B16A16_SFLOAT, R32G32B32A32_SFLOAT).
struct VulkanImageTarget {
    VkImage image = VK_NULL_HANDLE;
    // Where the application's earlier work leaves it (UNDEFINED: its contents are not needed; every pixel is
    // written). nlbt's first use waits for all earlier work of the queue on it.
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    // Where nlbt leaves it, made visible to all later work (e.g. SHADER_READ_ONLY_OPTIMAL to sample it,
    // PRESENT_SRC_KHR for a swapchain image, COLOR_ATTACHMENT_OPTIMAL to draw over it).
    VkImageLayout final_layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
};

// A frame recorded into the application's command buffer (SceneRenderer::render_to on a Vulkan Context).
//
// `command_buffer` is recording (begun by the application, for the Context's queue family) and outside a render pass;
// nlbt records the whole frame into it — uploads, barriers, passes, the picture into `color` (and depth into
// `depth`), deferred statistics copies — and submits nothing itself. The application then submits it to the Context's
// queue with its own wait and signal semaphores, adding a signal of timeline_semaphore(context) with
// FrameResult::vulkan_signal_value (VkTimelineSemaphoreSubmitInfo), before its next call into nlbt on that Context:
// that signal is how nlbt learns the frame is done (statistics, staging memory) without ever waiting for it. Frames
// are submitted in the order they were recorded; any number may be in flight.
struct VulkanFrameTargets {
    VkCommandBuffer command_buffer = VK_NULL_HANDLE;
    VulkanImageTarget color;
    VulkanImageTarget depth;  // image VK_NULL_HANDLE: no depth
};

// nlbt's timeline semaphore on a Vulkan Context (VK_NULL_HANDLE on OpenGL): signal FrameResult::vulkan_signal_value
// on it when submitting a frame recorded by render_to. Owned by the Context.
inline VkSemaphore timeline_semaphore(const Context& context) {
    return reinterpret_cast<VkSemaphore>(context.vulkan_timeline_handle());
}

}  // namespace nlbt
