// The Vulkan Device: object creation, staging uploads/readbacks, submission on a timeline semaphore.
#include "vulkan/vulkan_device_impl.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace nlbt::gpu::vk {

namespace {
constexpr uint64_t kChunkSize = 4u << 20;
constexpr uint64_t kStagingAlignment = 16;  // covers every texel size and vkCmdCopy*'s 4-byte rules
constexpr size_t kIdleChunksKept = 4;
}  // namespace

VulkanDevice::~VulkanDevice() {
    if (external_) end_external();  // the application's to submit
    if (open_index_ >= 0) flush();
    ctx_->wait_value(ctx_->submitted);
    for (StagingChunk& c : chunks_) destroy_chunk(c);
    if (pool_) ctx_->vk.vkDestroyCommandPool(ctx_->device, pool_, ctx_->allocator);
}

Status VulkanDevice::init() {
    VkCommandPoolCreateInfo info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT | VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    info.queueFamilyIndex = ctx_->queue_family;
    const VkResult r = ctx_->vk.vkCreateCommandPool(ctx_->device, &info, ctx_->allocator, &pool_);
    if (r != VK_SUCCESS) return vk_error("vkCreateCommandPool", r, "");
    return ok();
}

Result<std::unique_ptr<Buffer>> VulkanDevice::create_buffer(const BufferDesc& d) {
    return create_vk_buffer(ctx_, d);
}
Result<std::unique_ptr<Texture>> VulkanDevice::create_texture(const TextureDesc& d) {
    return create_vk_texture(ctx_, d);
}
Result<std::unique_ptr<Sampler>> VulkanDevice::create_sampler(const SamplerDesc& d) {
    return create_vk_sampler(ctx_, d);
}
Result<std::unique_ptr<Shader>> VulkanDevice::create_shader(const ShaderDesc& d) {
    return create_vk_shader(ctx_, d);
}
Result<std::unique_ptr<Pipeline>> VulkanDevice::create_pipeline(const GraphicsPipelineDesc& d) {
    return create_vk_pipeline(ctx_, d);
}
Result<std::unique_ptr<ComputePipeline>> VulkanDevice::create_compute_pipeline(const ComputePipelineDesc& d) {
    return create_vk_compute_pipeline(ctx_, d);
}
Result<std::unique_ptr<QueryPool>> VulkanDevice::create_query_pool(const QueryPoolDesc& d) {
    return create_vk_query_pool(ctx_, d);
}

std::unique_ptr<CommandList> VulkanDevice::create_command_list() {
    return std::make_unique<VulkanCommandList>();
}

VkCommandBuffer VulkanDevice::open() {
    if (external_) return external_;
    if (open_index_ >= 0) return command_buffers_[size_t(open_index_)].cb;
    recycle();
    for (size_t i = 0; i < command_buffers_.size(); ++i) {
        if (command_buffers_[i].fence <= ctx_->completed) {
            open_index_ = int(i);
            break;
        }
    }
    if (open_index_ < 0) {
        VkCommandBufferAllocateInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        info.commandPool = pool_;
        info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        info.commandBufferCount = 1;
        CommandBuffer cb;
        const VkResult r = ctx_->vk.vkAllocateCommandBuffers(ctx_->device, &info, &cb.cb);
        if (r != VK_SUCCESS) {
            // Nothing sensible can follow; every later call reports instead of crashing.
            ctx_->report(MessageSeverity::Error, vk_error("vkAllocateCommandBuffers", r, "").message);
            ctx_->lost = true;
            return VK_NULL_HANDLE;
        }
        command_buffers_.push_back(cb);
        open_index_ = int(command_buffers_.size() - 1);
    }
    CommandBuffer& cb = command_buffers_[size_t(open_index_)];
    cb.fence = ctx_->submitted + 1;
    ctx_->vk.vkResetCommandBuffer(cb.cb, 0);
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    ctx_->vk.vkBeginCommandBuffer(cb.cb, &begin);
    ctx_->work_pending = true;
    return cb.cb;
}

Fence VulkanDevice::flush() {
    if (external_) return ctx_->submitted + 1;  // the application submits it
    const VkCommandBuffer cb = open();
    if (!cb) return ctx_->submitted;
    ctx_->vk.vkEndCommandBuffer(cb);
    const uint64_t value = ctx_->submitted + 1;
    VkTimelineSemaphoreSubmitInfo timeline{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
    timeline.signalSemaphoreValueCount = 1;
    timeline.pSignalSemaphoreValues = &value;
    VkSubmitInfo info{VK_STRUCTURE_TYPE_SUBMIT_INFO, &timeline};
    info.commandBufferCount = 1;
    info.pCommandBuffers = &cb;
    info.signalSemaphoreCount = 1;
    info.pSignalSemaphores = &ctx_->timeline;
    const VkResult r = ctx_->vk.vkQueueSubmit(ctx_->queue, 1, &info, VK_NULL_HANDLE);
    open_index_ = -1;
    ctx_->work_pending = false;
    ctx_->submitted = value;
    if (r != VK_SUCCESS) {
        // The value will never be signalled: treat the device as lost so that waits return.
        ctx_->report(MessageSeverity::Error, vk_error("vkQueueSubmit", r, "").message);
        ctx_->lost = true;
    }
    ctx_->collect();
    return value;
}

Fence VulkanDevice::submit(CommandList& commands) {
    auto& list = static_cast<VulkanCommandList&>(commands);
    assert(!list.spent && "submit: this command list was submitted already");
    if (list.spent) return ctx_->submitted;
    list.spent = true;
    const VkCommandBuffer cb = open();
    if (!cb) return ctx_->submitted;
    encode_commands(*ctx_, list, cb, ctx_->submitted + 1);
    return flush();
}

uint64_t VulkanDevice::cpu_waits() const {
    return ctx_->blocking_waits;
}

void VulkanDevice::wait(Fence fence) {
    if (fence > ctx_->submitted && refuse_wait("wait")) return;
    ctx_->wait_value(fence);
}

bool VulkanDevice::refuse_wait(const char* what) const {
    if (!external_) return false;
    ctx_->report(MessageSeverity::Error, std::string(what) +
                                             ": waits for work recorded into the application's command buffer, "
                                             "which only the application submits; not waiting");
    return true;
}

Status VulkanDevice::begin_external(VkCommandBuffer cb) {
    if (!cb) return Error::invalid("begin_external_recording: the command buffer is VK_NULL_HANDLE");
    if (external_) return Error::invalid("begin_external_recording: already recording into a command buffer");
    if (ctx_->lost) return Error::runtime("Vulkan: the device was lost");
    // nlbt's own pending uploads go first, on the queue, ahead of the application's submission.
    if (open_index_ >= 0) flush();
    external_ = cb;
    ctx_->work_pending = true;  // objects destroyed while recording wait for the application's submission
    return ok();
}

Fence VulkanDevice::end_external() {
    if (!external_) return ctx_->submitted;
    external_ = VK_NULL_HANDLE;
    ctx_->work_pending = false;
    ctx_->submitted += 1;
    return ctx_->submitted;
}

void VulkanDevice::abandon_external() {
    if (!external_) return;
    external_ = VK_NULL_HANDLE;
    ctx_->work_pending = false;
    const uint64_t never = ctx_->submitted + 1;
    for (auto it = readbacks_.begin(); it != readbacks_.end();)
        it = it->second.fence == never ? readbacks_.erase(it) : std::next(it);
}

Result<std::unique_ptr<Texture>> VulkanDevice::wrap_image(VkImage image, const TextureDesc& desc,
                                                          VkImageLayout layout) {
    return wrap_vk_image(ctx_, image, desc, layout);
}

void VulkanDevice::release_image(Texture& texture, VkImageLayout layout) {
    auto& t = static_cast<VulkanTexture&>(texture);
    const VkCommandBuffer cb = open();
    if (!cb) return;
    BarrierBatch batch;
    batch.use_image(
        t.state, t.image, t.aspect,
        {VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_READ_BIT, VK_ACCESS_MEMORY_WRITE_BIT, layout});
    batch.record(ctx_->vk, cb);
}

void VulkanDevice::wait_idle() {
    if (refuse_wait("wait_idle")) return;
    if (open_index_ >= 0) flush();
    ctx_->wait_value(ctx_->submitted);
    recycle();
}

void VulkanDevice::destroy_chunk(StagingChunk& c) {
    if (c.mapped) ctx_->vk.vkUnmapMemory(ctx_->device, c.memory);
    ctx_->vk.vkDestroyBuffer(ctx_->device, c.buffer, ctx_->allocator);
    ctx_->vk.vkFreeMemory(ctx_->device, c.memory, ctx_->allocator);
    c = {};
}

void VulkanDevice::harvest() {
    for (auto& [id, r] : readbacks_) {
        if (r.harvested || r.fence > ctx_->completed) continue;
        r.data.assign(r.staged, r.staged + r.bytes);
        if (r.timestamps) to_nanoseconds(reinterpret_cast<uint64_t*>(r.data.data()), uint32_t(r.bytes / 8));
        r.staged = nullptr;
        r.harvested = true;
    }
}

void VulkanDevice::recycle() {
    ctx_->collect();
    harvest();
    size_t idle = 0;
    for (auto it = chunks_.begin(); it != chunks_.end();) {
        if (it->fence > ctx_->completed) {
            ++it;
            continue;
        }
        it->used = 0;
        // Keep a few default-sized chunks; give back one-off large ones and any surplus.
        if (it->size > kChunkSize || ++idle > kIdleChunksKept) {
            destroy_chunk(*it);
            it = chunks_.erase(it);
        } else {
            ++it;
        }
    }
}

Result<VulkanDevice::Staging> VulkanDevice::stage(uint64_t bytes) {
    const uint64_t fence = ctx_->submitted + 1;  // the open command buffer's
    harvest();                                   // before any finished chunk is handed out again
    for (StagingChunk& c : chunks_) {
        if (c.fence <= ctx_->completed) c.used = 0;
        const uint64_t at = (c.used + kStagingAlignment - 1) / kStagingAlignment * kStagingAlignment;
        if ((c.fence <= ctx_->completed || c.fence == fence) && at + bytes <= c.size) {
            c.used = at + bytes;
            c.fence = fence;
            return Staging{c.buffer, at, c.mapped + at};
        }
    }
    StagingChunk c;
    c.size = std::max(kChunkSize, bytes);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = c.size;
    info.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VkResult r = ctx_->vk.vkCreateBuffer(ctx_->device, &info, ctx_->allocator, &c.buffer);
    if (r != VK_SUCCESS) return vk_error("vkCreateBuffer", r, "staging buffer");
    VkMemoryRequirements req;
    ctx_->vk.vkGetBufferMemoryRequirements(ctx_->device, c.buffer, &req);
    auto memory = ctx_->allocate(req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                 "staging buffer");
    if (!memory) {
        destroy_chunk(c);
        return memory.error();
    }
    c.memory = *memory;
    r = ctx_->vk.vkBindBufferMemory(ctx_->device, c.buffer, c.memory, 0);
    void* mapped = nullptr;
    if (r == VK_SUCCESS) r = ctx_->vk.vkMapMemory(ctx_->device, c.memory, 0, VK_WHOLE_SIZE, 0, &mapped);
    if (r != VK_SUCCESS) {
        destroy_chunk(c);
        return vk_error("vkMapMemory", r, "staging buffer");
    }
    c.mapped = static_cast<uint8_t*>(mapped);
    c.used = bytes;
    c.fence = fence;
    chunks_.push_back(c);
    return Staging{c.buffer, 0, c.mapped};
}

void VulkanDevice::write_buffer(Buffer& buffer, uint64_t offset, const void* data, uint64_t bytes) {
    auto& b = static_cast<VulkanBuffer&>(buffer);
    if (bytes == 0) return;
    if (offset + bytes > b.desc().size || offset + bytes < offset) {
        ctx_->report(MessageSeverity::Error, "write_buffer: " + std::to_string(bytes) + " bytes at " +
                                                 std::to_string(offset) + " do not fit the buffer of " +
                                                 std::to_string(b.desc().size) + "; nothing written");
        return;
    }
    const VkCommandBuffer cb = open();
    auto staging = stage(bytes);
    if (!cb || !staging) {
        if (!staging) ctx_->report(MessageSeverity::Error, "write_buffer: " + staging.error().message);
        return;
    }
    std::memcpy(staging->data, data, bytes);
    BarrierBatch batch;
    batch.use_buffer(b.state, {VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_ACCESS_TRANSFER_WRITE_BIT});
    batch.record(ctx_->vk, cb);
    const VkBufferCopy region{staging->offset, offset, bytes};
    ctx_->vk.vkCmdCopyBuffer(cb, staging->buffer, b.buffer, 1, &region);
}

void VulkanDevice::write_texture(Texture& texture, const void* data) {
    auto& t = static_cast<VulkanTexture&>(texture);
    const TextureDesc& d = t.desc();
    const uint64_t bytes = uint64_t(d.width) * d.height * format_bytes_per_pixel(d.format);
    const VkCommandBuffer cb = open();
    auto staging = stage(bytes);
    if (!cb || !staging) {
        if (!staging) ctx_->report(MessageSeverity::Error, "write_texture: " + staging.error().message);
        return;
    }
    std::memcpy(staging->data, data, bytes);
    BarrierBatch batch;
    batch.use_image(
        t.state, t.image, t.aspect,
        {VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_ACCESS_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
    batch.record(ctx_->vk, cb);
    VkBufferImageCopy region{};
    region.bufferOffset = staging->offset;
    region.imageSubresource = {t.aspect, 0, 0, 1};
    region.imageExtent = {d.width, d.height, 1};
    ctx_->vk.vkCmdCopyBufferToImage(cb, staging->buffer, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
}

void VulkanDevice::read_texture(const Texture& texture, const Rect& rect, void* out) {
    const auto& t = static_cast<const VulkanTexture&>(texture);
    const TextureDesc& d = t.desc();
    const uint64_t bytes = uint64_t(rect.width) * rect.height * format_bytes_per_pixel(d.format);
    if (bytes == 0) return;
    if (rect.x < 0 || rect.y < 0 || uint64_t(rect.x) + rect.width > d.width ||
        uint64_t(rect.y) + rect.height > d.height) {
        ctx_->report(MessageSeverity::Error, "read_texture: rect outside the " + std::to_string(d.width) + "x" +
                                                 std::to_string(d.height) + " texture; returning zeros");
        std::memset(out, 0, bytes);
        return;
    }
    if (refuse_wait("read_texture")) {
        std::memset(out, 0, bytes);
        return;
    }
    const VkCommandBuffer cb = open();
    auto staging = stage(bytes);
    if (!cb || !staging) {
        if (!staging) ctx_->report(MessageSeverity::Error, "read_texture: " + staging.error().message);
        std::memset(out, 0, bytes);
        return;
    }
    BarrierBatch batch;
    batch.use_image(
        t.state, t.image, t.aspect,
        {VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
    batch.record(ctx_->vk, cb);
    VkBufferImageCopy region{};
    region.bufferOffset = staging->offset;
    region.imageSubresource = {t.aspect, 0, 0, 1};
    region.imageOffset = {rect.x, rect.y, 0};
    region.imageExtent = {rect.width, rect.height, 1};
    ctx_->vk.vkCmdCopyImageToBuffer(cb, t.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging->buffer, 1, &region);
    batch.host_read_after_transfer();
    batch.record(ctx_->vk, cb);
    ctx_->wait_value(flush());
    // Vulkan's row 0 is the top row already (positive-height viewports), so rows copy straight.
    std::memcpy(out, staging->data, bytes);
}

void VulkanDevice::read_buffer(const Buffer& buffer, uint64_t offset, uint64_t bytes, void* out) {
    const auto& b = static_cast<const VulkanBuffer&>(buffer);
    if (bytes == 0) return;
    if (offset + bytes > b.desc().size || offset + bytes < offset) {
        ctx_->report(MessageSeverity::Error, "read_buffer: " + std::to_string(bytes) + " bytes at " +
                                                 std::to_string(offset) + " exceed the buffer of " +
                                                 std::to_string(b.desc().size) + "; returning zeros");
        std::memset(out, 0, bytes);
        return;
    }
    if (refuse_wait("read_buffer")) {
        std::memset(out, 0, bytes);
        return;
    }
    const VkCommandBuffer cb = open();
    auto staging = stage(bytes);
    if (!cb || !staging) {
        if (!staging) ctx_->report(MessageSeverity::Error, "read_buffer: " + staging.error().message);
        std::memset(out, 0, bytes);
        return;
    }
    BarrierBatch batch;
    batch.use_buffer(b.state, {VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT, 0});
    batch.record(ctx_->vk, cb);
    const VkBufferCopy region{offset, staging->offset, bytes};
    ctx_->vk.vkCmdCopyBuffer(cb, b.buffer, staging->buffer, 1, &region);
    batch.host_read_after_transfer();
    batch.record(ctx_->vk, cb);
    ctx_->wait_value(flush());
    std::memcpy(out, staging->data, bytes);
}

void VulkanDevice::read_queries(QueryPool& pool, uint32_t first, uint32_t count, uint64_t* out) {
    auto& p = static_cast<VulkanQueryPool&>(pool);
    std::fill(out, out + count, 0);
    if (count == 0) return;
    if (uint64_t(first) + count > p.desc().count) {
        ctx_->report(MessageSeverity::Error, "read_queries: queries " + std::to_string(first) + "+" +
                                                 std::to_string(count) + " exceed the pool of " +
                                                 std::to_string(p.desc().count) + "; returning zeros");
        return;
    }
    if (p.last_use > ctx_->submitted && refuse_wait("read_queries")) return;
    ctx_->wait_value(p.last_use);
    // No WAIT flag: after the fence every query that was submitted has its result, and one that never
    // was must not hang the caller.
    const VkResult r = ctx_->vk.vkGetQueryPoolResults(ctx_->device, p.pool, first, count, count * sizeof(uint64_t), out,
                                                      sizeof(uint64_t), VK_QUERY_RESULT_64_BIT);
    if (r == VK_NOT_READY)
        ctx_->report(MessageSeverity::Warning, "read_queries: some of queries " + std::to_string(first) + ".." +
                                                   std::to_string(first + count - 1) +
                                                   " were never ended in a submitted list; they read 0");
    else if (r != VK_SUCCESS)
        ctx_->report(MessageSeverity::Error, vk_error("vkGetQueryPoolResults", r, "").message);
    if (p.desc().type == QueryType::Timestamp) to_nanoseconds(out, count);
}

void VulkanDevice::to_nanoseconds(uint64_t* values, uint32_t count) const {
    // Ticks of timestampPeriod nanoseconds, valid in the low timestampValidBits.
    const uint32_t bits = ctx_->timestamp_valid_bits;
    const uint64_t mask = bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1;
    const double period = ctx_->properties.limits.timestampPeriod;
    for (uint32_t i = 0; i < count; ++i) values[i] = uint64_t(double(values[i] & mask) * period + 0.5);
}

Readback VulkanDevice::read_buffer_later(const Buffer& buffer, uint64_t offset, uint64_t bytes) {
    const auto& b = static_cast<const VulkanBuffer&>(buffer);
    if (bytes == 0 || offset + bytes > b.desc().size || offset + bytes < offset) {
        ctx_->report(MessageSeverity::Error, "read_buffer_later: " + std::to_string(bytes) + " bytes at " +
                                                 std::to_string(offset) + " are not within the buffer of " +
                                                 std::to_string(b.desc().size) + "; nothing read");
        return 0;
    }
    const VkCommandBuffer cb = open();
    auto staging = stage(bytes);
    if (!cb || !staging) {
        if (!staging) ctx_->report(MessageSeverity::Error, "read_buffer_later: " + staging.error().message);
        return 0;
    }
    BarrierBatch batch;
    batch.use_buffer(b.state, {VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT, 0});
    batch.record(ctx_->vk, cb);
    const VkBufferCopy region{offset, staging->offset, bytes};
    ctx_->vk.vkCmdCopyBuffer(cb, b.buffer, staging->buffer, 1, &region);
    batch.host_read_after_transfer();
    batch.record(ctx_->vk, cb);
    const Readback id = next_readback_++;
    readbacks_[id] = {ctx_->submitted + 1, staging->data, bytes, false, false, {}};
    return id;
}

Readback VulkanDevice::read_queries_later(QueryPool& pool, uint32_t first, uint32_t count) {
    auto& p = static_cast<VulkanQueryPool&>(pool);
    if (count == 0 || uint64_t(first) + count > p.desc().count) {
        ctx_->report(MessageSeverity::Error, "read_queries_later: queries " + std::to_string(first) + "+" +
                                                 std::to_string(count) + " are not within the pool of " +
                                                 std::to_string(p.desc().count) + "; nothing read");
        return 0;
    }
    const VkCommandBuffer cb = open();
    const uint64_t bytes = uint64_t(count) * sizeof(uint64_t);
    auto staging = stage(bytes);
    if (!cb || !staging) {
        if (!staging) ctx_->report(MessageSeverity::Error, "read_queries_later: " + staging.error().message);
        return 0;
    }
    // On the GPU, after the queries' own commands (query commands on one queue run in submission order).
    ctx_->vk.vkCmdCopyQueryPoolResults(cb, p.pool, first, count, staging->buffer, staging->offset, sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    BarrierBatch batch;
    batch.host_read_after_transfer();
    batch.record(ctx_->vk, cb);
    p.last_use = ctx_->submitted + 1;
    const Readback id = next_readback_++;
    readbacks_[id] = {ctx_->submitted + 1, staging->data, bytes, p.desc().type == QueryType::Timestamp, false, {}};
    return id;
}

bool VulkanDevice::take_readback(Readback readback, void* out, bool wait) {
    const auto it = readbacks_.find(readback);
    if (it == readbacks_.end()) {
        ctx_->report(MessageSeverity::Error,
                     "take_readback: readback " + std::to_string(readback) + " does not exist (taken already?)");
        return false;
    }
    PendingReadback& r = it->second;
    // Still in the open command buffer: nlbt's own is submitted now (no wait) so that the copy happens; an
    // application's is theirs to submit.
    if (!r.harvested && r.fence > ctx_->submitted && open_index_ >= 0 && !external_) flush();
    if (!r.harvested) {
        ctx_->collect();
        if (r.fence > ctx_->completed) {
            if (!wait || r.fence > ctx_->submitted) return false;
            ctx_->wait_value(r.fence);
        }
        harvest();
    }
    std::memcpy(out, r.data.data(), r.bytes);
    readbacks_.erase(it);
    return true;
}

void VulkanDevice::drop_readback(Readback readback) {
    readbacks_.erase(readback);
}

}  // namespace nlbt::gpu::vk

namespace nlbt::gpu {

namespace {
vk::VulkanDevice* as_vulkan(Device& device) {
    return device.info().backend == BackendType::Vulkan ? static_cast<vk::VulkanDevice*>(&device) : nullptr;
}
}  // namespace

Status begin_external_recording(Device& device, VkCommandBuffer command_buffer) {
    vk::VulkanDevice* d = as_vulkan(device);
    if (!d) return Error::invalid("begin_external_recording: not a Vulkan device");
    return d->begin_external(command_buffer);
}

Fence end_external_recording(Device& device) {
    vk::VulkanDevice* d = as_vulkan(device);
    return d ? d->end_external() : 0;
}

void abandon_external_recording(Device& device) {
    if (vk::VulkanDevice* d = as_vulkan(device)) d->abandon_external();
}

VkSemaphore timeline_semaphore(Device& device) {
    vk::VulkanDevice* d = as_vulkan(device);
    return d ? d->timeline() : VK_NULL_HANDLE;
}

Result<std::unique_ptr<Texture>> wrap_vulkan_image(Device& device, VkImage image, const TextureDesc& desc,
                                                   VkImageLayout layout) {
    vk::VulkanDevice* d = as_vulkan(device);
    if (!d) return Error::invalid("wrap_vulkan_image: not a Vulkan device");
    return d->wrap_image(image, desc, layout);
}

void release_vulkan_image(Device& device, Texture& texture, VkImageLayout layout) {
    if (vk::VulkanDevice* d = as_vulkan(device)) d->release_image(texture, layout);
}

}  // namespace nlbt::gpu
