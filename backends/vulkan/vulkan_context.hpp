// The Vulkan objects every nlbt object needs to die properly: device, queue, timeline, deferred destruction.
#pragma once

#include "vulkan/vulkan_device.hpp"
#include "vulkan/vulkan_loader.hpp"

#include <deque>
#include <functional>
#include <memory>
#include <string>

namespace nlbt::gpu::vk {

// What the chosen device offers beyond nlbt's hard requirements; query pools check these.
struct OptionalFeatures {
    bool occlusion_query_precise = false;
    bool pipeline_statistics_query = false;
    bool vertex_stores = false;        // vertexPipelineStoresAndAtomics
    bool fragment_stores = false;      // fragmentStoresAndAtomics
    bool multi_draw_indirect = false;  // multiDrawIndirect
    bool draw_indirect_count = false;  // drawIndirectCount (Vulkan 1.2)
};

// Shared by the device and every object it created (through shared_ptr), so that destroying the
// Device before its textures does not leave them pointing at nothing. It owns the instance and the
// device only when nlbt created them.
class Context {
public:
    Functions vk;
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    // The application's host allocator for every device-level object nlbt creates and destroys (null: Vulkan's).
    const VkAllocationCallbacks* allocator = nullptr;
    bool owns_instance = false;
    bool owns_device = false;
    bool debug_utils = false;  // object names and the messenger
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    MessageCallback on_message;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory{};
    OptionalFeatures features;
    uint32_t timestamp_valid_bits = 0;  // of the queue's family; 0: no timestamps

    // The timeline semaphore's value is the Fence: submission n signals n.
    VkSemaphore timeline = VK_NULL_HANDLE;
    uint64_t submitted = 0;
    uint64_t completed = 0;
    uint64_t blocking_waits = 0;  // wait_value calls that found the value not yet reached
    // Set while recorded but unsubmitted uploads exist: objects destroyed now must wait for submitted + 1.
    bool work_pending = false;
    bool lost = false;  // VK_ERROR_DEVICE_LOST seen: every further wait returns at once

    Context() = default;
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;
    ~Context();

    // Creates the timeline semaphore; called once the device exists.
    Status init_timeline();

    // Runs `destroy` once the GPU can no longer be using what it frees.
    void defer(std::function<void()> destroy);
    // Polls the timeline and runs the destructions that are due.
    void collect();
    // Blocks until `value` has been signalled (or the device is lost).
    void wait_value(uint64_t value);

    // Memory of a type in `type_bits` with `wanted` properties; errors name what was asked for.
    Result<VkDeviceMemory> allocate(const VkMemoryRequirements& requirements, VkMemoryPropertyFlags wanted,
                                    const char* what);

    void set_name(VkObjectType type, uint64_t handle, const std::string& name) const;
    void report(MessageSeverity severity, const std::string& text) const;

private:
    struct Deferred {
        uint64_t fence;
        std::function<void()> destroy;
    };
    std::deque<Deferred> deferred_;
};

// "vkCreateImage failed: VK_ERROR_OUT_OF_DEVICE_MEMORY (texture 'atlas' 1024x1024)".
Error vk_error(const char* call, VkResult result, const std::string& what);

}  // namespace nlbt::gpu::vk
