// Run-time loading of the Vulkan loader and of nlbt's entry points into a Functions table.
#include "vulkan/vulkan_loader.hpp"

#include <dlfcn.h>

#include <mutex>

namespace nlbt::gpu::vk {

namespace {

// The loader stays open for the life of the process: closing it under live instances helps no one.
PFN_vkGetInstanceProcAddr open_system_loader(std::string& error) {
    static std::once_flag once;
    static PFN_vkGetInstanceProcAddr loader = nullptr;
    static std::string open_error;
    std::call_once(once, [] {
        for (const char* name : {"libvulkan.so.1", "libvulkan.so"}) {
            if (void* lib = dlopen(name, RTLD_NOW | RTLD_LOCAL)) {
                loader = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(lib, "vkGetInstanceProcAddr"));
                if (loader) return;
                open_error = std::string(name) + " has no vkGetInstanceProcAddr";
                return;
            }
        }
        const char* why = dlerror();
        open_error = "cannot open the Vulkan loader libvulkan.so.1 (" + std::string(why ? why : "not found") +
                     "); install it (Debian: libvulkan1) or check LD_LIBRARY_PATH";
    });
    error = open_error;
    return loader;
}

}  // namespace

std::string load_global(Functions& f, PFN_vkGetInstanceProcAddr application_loader) {
    std::string error;
    f.vkGetInstanceProcAddr = application_loader ? application_loader : open_system_loader(error);
    if (!f.vkGetInstanceProcAddr) return error;
#define NLBT_VK_LOAD(name) f.name = reinterpret_cast<PFN_##name>(f.vkGetInstanceProcAddr(nullptr, #name));
    NLBT_VK_GLOBAL_FUNCTIONS(NLBT_VK_LOAD)
#undef NLBT_VK_LOAD
    if (!f.vkCreateInstance) return "the Vulkan loader does not provide vkCreateInstance";
    // vkEnumerateInstanceVersion is absent from 1.0 loaders; callers treat nullptr as 1.0.
    return {};
}

std::string load_instance(Functions& f, VkInstance instance, bool debug_utils) {
#define NLBT_VK_LOAD(name)                                                           \
    f.name = reinterpret_cast<PFN_##name>(f.vkGetInstanceProcAddr(instance, #name)); \
    if (!f.name) return #name;
    NLBT_VK_INSTANCE_FUNCTIONS(NLBT_VK_LOAD)
    if (debug_utils) {
        NLBT_VK_DEBUG_FUNCTIONS(NLBT_VK_LOAD)
    }
#undef NLBT_VK_LOAD
    return {};
}

std::string load_device(Functions& f, VkDevice device, bool core_1_3) {
#define NLBT_VK_LOAD(name)                                                       \
    f.name = reinterpret_cast<PFN_##name>(f.vkGetDeviceProcAddr(device, #name)); \
    if (!f.name) return #name;
    NLBT_VK_DEVICE_FUNCTIONS(NLBT_VK_LOAD)
#undef NLBT_VK_LOAD
    const char* begin = core_1_3 ? "vkCmdBeginRendering" : "vkCmdBeginRenderingKHR";
    const char* end = core_1_3 ? "vkCmdEndRendering" : "vkCmdEndRenderingKHR";
    f.vkCmdBeginRendering = reinterpret_cast<PFN_vkCmdBeginRenderingKHR>(f.vkGetDeviceProcAddr(device, begin));
    f.vkCmdEndRendering = reinterpret_cast<PFN_vkCmdEndRenderingKHR>(f.vkGetDeviceProcAddr(device, end));
    f.vkCmdPushDescriptorSetKHR =
        reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(f.vkGetDeviceProcAddr(device, "vkCmdPushDescriptorSetKHR"));
    if (!f.vkCmdBeginRendering) return begin;
    if (!f.vkCmdEndRendering) return end;
    if (!f.vkCmdPushDescriptorSetKHR) return "vkCmdPushDescriptorSetKHR";
    return {};
}

const char* result_name(VkResult result) {
    switch (result) {
        case VK_SUCCESS: return "VK_SUCCESS";
        case VK_NOT_READY: return "VK_NOT_READY";
        case VK_TIMEOUT: return "VK_TIMEOUT";
        case VK_INCOMPLETE: return "VK_INCOMPLETE";
        case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
        case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
        case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
        case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
        case VK_ERROR_MEMORY_MAP_FAILED: return "VK_ERROR_MEMORY_MAP_FAILED";
        case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
        case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
        case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
        case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
        case VK_ERROR_TOO_MANY_OBJECTS: return "VK_ERROR_TOO_MANY_OBJECTS";
        case VK_ERROR_FORMAT_NOT_SUPPORTED: return "VK_ERROR_FORMAT_NOT_SUPPORTED";
        case VK_ERROR_FRAGMENTED_POOL: return "VK_ERROR_FRAGMENTED_POOL";
        case VK_ERROR_OUT_OF_POOL_MEMORY: return "VK_ERROR_OUT_OF_POOL_MEMORY";
        default: return "VkResult error";
    }
}

}  // namespace nlbt::gpu::vk
