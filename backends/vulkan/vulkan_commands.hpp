// Command lists: recorded as plain structs, encoded into a VkCommandBuffer at submit.
//
// Encoding at submit, in submission order, means every barrier and layout change is decided against
// the state the queue will really see, and a render pass's barriers (for the textures it samples,
// which are bound only inside the pass) can go before its vkCmdBeginRendering.
#pragma once

#include "vulkan/vulkan_resources.hpp"

#include <variant>
#include <vector>

namespace nlbt::gpu::vk {

namespace cmd {
struct BeginPass {
    uint32_t pass;  // index into VulkanCommandList::passes
    size_t end;     // index of the matching EndPass
};
struct EndPass {};
struct SetViewport {
    Viewport viewport;
};
struct SetScissor {
    Rect rect;
};
struct BindPipeline {
    const VulkanPipeline* pipeline;
};
struct BindBuffer {
    uint32_t slot;
    const VulkanBuffer* buffer;
    uint64_t offset, size;
};
struct BindTexture {
    uint32_t slot;
    const VulkanTexture* texture;
    const VulkanSampler* sampler;
};
struct PushConstants {
    uint32_t data_offset;  // into VulkanCommandList::data
    uint32_t bytes;
};
struct BindIndexBuffer {
    const VulkanBuffer* buffer;
    uint64_t offset;
};
struct Draw {
    uint32_t vertex_count, instance_count, first_vertex, first_instance;
};
struct DrawIndexed {
    uint32_t index_count, instance_count, first_index;
    int32_t vertex_offset;
    uint32_t first_instance;
};
struct DrawIndirect {
    const VulkanBuffer* args;
    uint64_t offset;
    uint32_t max_draws, stride;
    const VulkanBuffer* count;  // non-null: the draw count is read from it at count_offset
    uint64_t count_offset;
    bool indexed;
};
struct WriteTimestamp {
    VulkanQueryPool* pool;
    uint32_t index;
};
struct BeginQuery {
    VulkanQueryPool* pool;
    uint32_t index;
};
struct EndQuery {
    VulkanQueryPool* pool;
    uint32_t index;
};
struct ResetQueries {
    VulkanQueryPool* pool;
    uint32_t first, count;
};
struct BindComputePipeline {
    const VulkanComputePipeline* pipeline;
};
struct Dispatch {
    uint32_t x, y, z;
    const VulkanBuffer* indirect;  // non-null: read the counts from it at `offset`
    uint64_t offset;
};
struct FillBuffer {
    const VulkanBuffer* buffer;
    uint64_t offset, bytes;
    uint32_t value;
};
}  // namespace cmd

using Command = std::variant<cmd::BeginPass, cmd::EndPass, cmd::SetViewport, cmd::SetScissor, cmd::BindPipeline,
                             cmd::BindBuffer, cmd::BindTexture, cmd::PushConstants, cmd::BindIndexBuffer, cmd::Draw,
                             cmd::DrawIndexed, cmd::DrawIndirect, cmd::WriteTimestamp, cmd::BeginQuery, cmd::EndQuery,
                             cmd::ResetQueries, cmd::BindComputePipeline, cmd::Dispatch, cmd::FillBuffer>;

// A render pass as encoded: the targets and the area, already clipped to them.
struct PassTargets {
    RenderPassDesc desc;
    VkRect2D area{};
};

class VulkanCommandList final : public CommandList {
public:
    void begin_render_pass(const RenderPassDesc& desc) override;
    void end_render_pass() override;
    void set_viewport(const Viewport& viewport) override;
    void set_scissor(const Rect& rect) override;
    void bind_pipeline(const Pipeline& pipeline) override;
    void bind_buffer(uint32_t slot, const Buffer& buffer, uint64_t offset, uint64_t size) override;
    void bind_texture(uint32_t slot, const Texture& texture, const Sampler& sampler) override;
    void push_constants(const void* data, uint32_t bytes) override;
    void bind_index_buffer(const Buffer& buffer, uint64_t offset) override;
    void draw(uint32_t vertex_count, uint32_t instance_count, uint32_t first_vertex, uint32_t first_instance) override;
    void draw_indexed(uint32_t index_count, uint32_t instance_count, uint32_t first_index, int32_t vertex_offset,
                      uint32_t first_instance) override;
    void draw_indirect(const IndirectDraw& draw) override;
    void write_timestamp(QueryPool& pool, uint32_t index) override;
    void begin_query(QueryPool& pool, uint32_t index) override;
    void end_query(QueryPool& pool, uint32_t index) override;
    void reset_queries(QueryPool& pool, uint32_t first, uint32_t count) override;
    void bind_compute_pipeline(const ComputePipeline& pipeline) override;
    void dispatch(uint32_t groups_x, uint32_t groups_y, uint32_t groups_z) override;
    void dispatch_indirect(const Buffer& args, uint64_t offset) override;
    void fill_buffer(Buffer& buffer, uint64_t offset, uint64_t bytes, uint32_t value) override;

    std::vector<Command> commands;
    std::vector<PassTargets> passes;
    std::vector<uint8_t> data;  // push-constant bytes
    bool spent = false;         // submitted; recording more is a programmer error

private:
    bool in_pass_ = false;
    bool compute_bound_ = false;  // a compute pipeline is bound outside passes
    size_t pass_begin_ = 0;
};

// Records `list` into `cb`: barriers, render passes, draws and queries. `fence` is the value the
// submission will signal (query pools remember it for read_queries). Problems a caller can cause but
// the interface cannot return (a draw with an unbound slot) are reported to ctx.on_message and skipped.
void encode_commands(Context& ctx, const VulkanCommandList& list, VkCommandBuffer cb, uint64_t fence);

}  // namespace nlbt::gpu::vk
