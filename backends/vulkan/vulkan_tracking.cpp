// Barrier decisions for buffers and images: read-after-write, write-after-read/write, layout changes.
#include "vulkan/vulkan_tracking.hpp"

namespace nlbt::gpu::vk {

namespace {

bool overlaps(const VkRect2D& a, const VkRect2D& b) {
    return a.offset.x < b.offset.x + int32_t(b.extent.width) && b.offset.x < a.offset.x + int32_t(a.extent.width) &&
           a.offset.y < b.offset.y + int32_t(b.extent.height) && b.offset.y < a.offset.y + int32_t(a.extent.height);
}

bool covers(VkFlags have, VkFlags need) {
    return (need & ~have) == 0;
}

}  // namespace

void BarrierBatch::use_buffer(ResourceState& state, const Access& access) {
    add(state, access, VK_NULL_HANDLE, 0);
}

void BarrierBatch::use_image(ResourceState& state, VkImage image, VkImageAspectFlags aspect, const Access& access,
                             const VkRect2D* region) {
    // Attachment writes into a region that no pending attachment write touched: no hazard, no barrier.
    // This is what keeps many small passes into one atlas cheap.
    if (region && access.write && state.layout == access.layout && state.regional && state.read_stages == 0 &&
        covers(access.stages, state.write_stages) && state.regions.size() < kMaxTrackedRegions) {
        bool disjoint = true;
        for (const VkRect2D& r : state.regions) {
            if (overlaps(r, *region)) {
                disjoint = false;
                break;
            }
        }
        if (disjoint) {
            state.write_stages |= access.stages;
            state.write_access |= access.write;
            state.regions.push_back(*region);
            return;
        }
    }
    add(state, access, image, aspect);
    state.regional = region != nullptr && access.write != 0;
    state.regions.clear();
    if (state.regional) state.regions.push_back(*region);
}

void BarrierBatch::add(ResourceState& state, const Access& access, VkImage image, VkImageAspectFlags aspect) {
    const bool layout_change = image != VK_NULL_HANDLE && state.layout != access.layout;
    if (!layout_change && !access.write) {
        // Read after read needs nothing; read after write needs the write made visible here once.
        if (state.write_stages == 0 ||
            (covers(state.visible_stages, access.stages) && covers(state.visible_access, access.read))) {
            state.read_stages |= access.stages;
            return;
        }
        src_stages_ |= state.write_stages;
        dst_stages_ |= access.stages;
        if (image) {
            VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
            b.srcAccessMask = state.write_access;
            b.dstAccessMask = access.read;
            b.oldLayout = b.newLayout = state.layout;
            b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            b.image = image;
            b.subresourceRange = {aspect, 0, 1, 0, 1};
            images_.push_back(b);
        } else {
            src_access_ |= state.write_access;
            dst_access_ |= access.read;
        }
        state.visible_stages |= access.stages;
        state.visible_access |= access.read;
        state.read_stages |= access.stages;
        return;
    }

    if (!image && state.write_stages == 0 && state.read_stages == 0) {
        // The first use of a buffer: nothing to wait for.
        state.write_stages = access.stages;
        state.write_access = access.write;
        return;
    }
    // A write or a layout change: wait for every earlier access, make earlier writes visible.
    src_stages_ |= state.write_stages | state.read_stages;
    dst_stages_ |= access.stages;
    if (image) {
        VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
        b.srcAccessMask = state.write_access;
        b.dstAccessMask = access.read | access.write;
        b.oldLayout = state.layout;
        b.newLayout = access.layout;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = image;
        b.subresourceRange = {aspect, 0, 1, 0, 1};
        images_.push_back(b);
        state.layout = access.layout;
    } else {
        src_access_ |= state.write_access;
        dst_access_ |= access.read | access.write;
    }
    if (access.write) {
        state.write_stages = access.stages;
        state.write_access = access.write;
        state.read_stages = 0;
        state.visible_stages = 0;
        state.visible_access = 0;
    } else {
        // The layout change itself is a write that later readers in other stages must wait for.
        state.write_stages = access.stages;
        state.write_access = 0;
        state.read_stages = access.stages;
        state.visible_stages = access.stages;
        state.visible_access = access.read;
    }
}

void BarrierBatch::host_read_after_transfer() {
    src_stages_ |= VK_PIPELINE_STAGE_TRANSFER_BIT;
    dst_stages_ |= VK_PIPELINE_STAGE_HOST_BIT;
    src_access_ |= VK_ACCESS_TRANSFER_WRITE_BIT;
    dst_access_ |= VK_ACCESS_HOST_READ_BIT;
}

void BarrierBatch::record(const Functions& vk, VkCommandBuffer cb) {
    if (empty()) return;
    VkMemoryBarrier global{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    global.srcAccessMask = src_access_;
    global.dstAccessMask = dst_access_;
    const bool has_global = src_access_ != 0 || dst_access_ != 0;
    vk.vkCmdPipelineBarrier(cb, src_stages_ ? src_stages_ : VkPipelineStageFlags(VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT),
                            dst_stages_, 0, has_global ? 1 : 0, has_global ? &global : nullptr, 0, nullptr,
                            uint32_t(images_.size()), images_.data());
    src_stages_ = dst_stages_ = 0;
    src_access_ = dst_access_ = 0;
    images_.clear();
}

}  // namespace nlbt::gpu::vk
