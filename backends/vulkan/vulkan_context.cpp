// Timeline, deferred destruction and memory allocation shared by the Vulkan device and its objects.
#include "vulkan/vulkan_context.hpp"

namespace nlbt::gpu::vk {

Error vk_error(const char* call, VkResult result, const std::string& what) {
    return Error::runtime(std::string("Vulkan: ") + call + " failed: " + result_name(result) +
                          (what.empty() ? std::string() : " (" + what + ")"));
}

Context::~Context() {
    if (device) {
        // Nothing may be in flight while its objects go: wait for our own work, not the whole queue,
        // which may be the application's.
        wait_value(submitted);
        for (auto& d : deferred_) d.destroy();
        deferred_.clear();
        if (timeline) vk.vkDestroySemaphore(device, timeline, allocator);
        if (owns_device) vk.vkDestroyDevice(device, nullptr);
    }
    if (messenger) vk.vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr);
    if (owns_instance && instance) vk.vkDestroyInstance(instance, nullptr);
}

Status Context::init_timeline() {
    VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    type.initialValue = 0;
    VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &type};
    const VkResult r = vk.vkCreateSemaphore(device, &info, allocator, &timeline);
    if (r != VK_SUCCESS) return vk_error("vkCreateSemaphore", r, "timeline semaphore");
    set_name(VK_OBJECT_TYPE_SEMAPHORE, uint64_t(timeline), "nlbt timeline");
    return ok();
}

void Context::defer(std::function<void()> destroy) {
    const uint64_t fence = submitted + (work_pending ? 1 : 0);
    if (fence <= completed) {
        destroy();
        return;
    }
    deferred_.push_back({fence, std::move(destroy)});
}

void Context::collect() {
    if (!lost && timeline) {
        uint64_t value = 0;
        const VkResult r = vk.vkGetSemaphoreCounterValue(device, timeline, &value);
        if (r == VK_ERROR_DEVICE_LOST) {
            lost = true;
            report(MessageSeverity::Error, "Vulkan: the device was lost (VK_ERROR_DEVICE_LOST)");
        } else if (r == VK_SUCCESS && value > completed) {
            completed = value;
        }
    }
    if (lost) completed = submitted;
    while (!deferred_.empty() && deferred_.front().fence <= completed) {
        deferred_.front().destroy();
        deferred_.pop_front();
    }
}

void Context::wait_value(uint64_t value) {
    if (value <= completed || lost || !timeline) {
        collect();
        return;
    }
    ++blocking_waits;
    VkSemaphoreWaitInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
    info.semaphoreCount = 1;
    info.pSemaphores = &timeline;
    info.pValues = &value;
    const VkResult r = vk.vkWaitSemaphores(device, &info, UINT64_MAX);
    if (r == VK_ERROR_DEVICE_LOST) {
        lost = true;
        report(MessageSeverity::Error, "Vulkan: the device was lost (VK_ERROR_DEVICE_LOST) while waiting");
    } else if (r == VK_SUCCESS && value > completed) {
        completed = value;
    }
    collect();
}

Result<VkDeviceMemory> Context::allocate(const VkMemoryRequirements& requirements, VkMemoryPropertyFlags wanted,
                                         const char* what) {
    // First choice: a type with all of `wanted`; device-local is a wish, host visibility a need.
    auto find = [&](VkMemoryPropertyFlags flags) -> int {
        for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
            if ((requirements.memoryTypeBits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & flags) == flags)
                return int(i);
        }
        return -1;
    };
    int type = find(wanted);
    if (type < 0 && (wanted & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT))
        type = find(wanted & ~VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    if (type < 0)
        return Error::runtime(std::string("Vulkan: no memory type for ") + what + " (properties 0x" +
                              std::to_string(wanted) + ")");
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = requirements.size;
    info.memoryTypeIndex = uint32_t(type);
    VkDeviceMemory out = VK_NULL_HANDLE;
    const VkResult r = vk.vkAllocateMemory(device, &info, allocator, &out);
    if (r != VK_SUCCESS)
        return vk_error("vkAllocateMemory", r, std::string(what) + ", " + std::to_string(requirements.size) + " bytes");
    return out;
}

void Context::set_name(VkObjectType type, uint64_t handle, const std::string& name) const {
    if (!debug_utils || name.empty() || !vk.vkSetDebugUtilsObjectNameEXT) return;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = name.c_str();
    vk.vkSetDebugUtilsObjectNameEXT(device, &info);
}

void Context::report(MessageSeverity severity, const std::string& text) const {
    if (on_message) on_message(severity, text);
}

}  // namespace nlbt::gpu::vk
