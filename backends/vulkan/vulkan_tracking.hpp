// Hazard tracking in queue order: which barrier (and layout change) a resource needs before its next use.
#pragma once

#include "vulkan/vulkan_loader.hpp"

#include <vector>

namespace nlbt::gpu::vk {

// One use of a resource: where, how (read and write access bits apart) and, for images, in which layout.
struct Access {
    VkPipelineStageFlags stages = 0;
    VkAccessFlags read = 0;
    VkAccessFlags write = 0;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
};

// The state of one buffer or image after everything encoded so far (encoding happens at submit, in
// submission order, so this is the state the queue will see).
struct ResourceState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags write_stages = 0;  // writes not yet ordered before later work
    VkAccessFlags write_access = 0;
    VkPipelineStageFlags read_stages = 0;     // reads since the last write (a later write must wait for them)
    VkPipelineStageFlags visible_stages = 0;  // where the last write has been made visible already
    VkAccessFlags visible_access = 0;
    // Attachment writes since the last barrier, by region: a render pass into a disjoint region of the
    // same atlas needs no barrier. Valid while `regional` holds.
    bool regional = false;
    std::vector<VkRect2D> regions;
};

// Gathers the barriers needed before one command (a render pass, a copy) and records them as one
// vkCmdPipelineBarrier.
class BarrierBatch {
public:
    void use_buffer(ResourceState& state, const Access& access);
    // `region`: the part an attachment use touches (nullptr: all of it).
    void use_image(ResourceState& state, VkImage image, VkImageAspectFlags aspect, const Access& access,
                   const VkRect2D* region = nullptr);
    // Makes transfer writes to host-visible memory readable by the host after the fence.
    void host_read_after_transfer();

    bool empty() const { return dst_stages_ == 0; }
    void record(const Functions& vk, VkCommandBuffer cb);  // and clears the batch

private:
    void add(ResourceState& state, const Access& access, VkImage image, VkImageAspectFlags aspect);

    VkPipelineStageFlags src_stages_ = 0;
    VkPipelineStageFlags dst_stages_ = 0;
    VkAccessFlags src_access_ = 0;  // the global memory barrier (buffers)
    VkAccessFlags dst_access_ = 0;
    std::vector<VkImageMemoryBarrier> images_;
};

// At most this many disjoint regions per image between barriers; beyond, a barrier resets the list.
constexpr size_t kMaxTrackedRegions = 256;

}  // namespace nlbt::gpu::vk
