// Recording of command lists into plain structs (encoding is in vulkan_encode.cpp).
#include "vulkan/vulkan_commands.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace nlbt::gpu::vk {

namespace {

// The extent of the pass's targets: the first colour target, else the depth target.
VkExtent2D target_extent(const RenderPassDesc& desc) {
    for (const ColorAttachment& c : desc.colors)
        if (c.texture) return {c.texture->desc().width, c.texture->desc().height};
    if (desc.depth) return {desc.depth->desc().width, desc.depth->desc().height};
    return {0, 0};
}

}  // namespace

void VulkanCommandList::begin_render_pass(const RenderPassDesc& desc) {
    assert(!spent && !in_pass_ && "begin_render_pass: a pass is open or the list was submitted");
    PassTargets pass{desc, {}};
    const VkExtent2D extent = target_extent(desc);
    Rect a = desc.area;
    if (a.width == 0) a = Rect{0, 0, extent.width, extent.height};
    // An area outside the targets is a caller bug; clip it rather than hand the driver a bad area.
    const int32_t x0 = std::clamp(a.x, 0, int32_t(extent.width));
    const int32_t y0 = std::clamp(a.y, 0, int32_t(extent.height));
    const int32_t x1 = std::clamp(int32_t(int64_t(a.x) + a.width), x0, int32_t(extent.width));
    const int32_t y1 = std::clamp(int32_t(int64_t(a.y) + a.height), y0, int32_t(extent.height));
    assert(x0 == a.x && y0 == a.y && uint32_t(x1 - x0) == a.width && uint32_t(y1 - y0) == a.height &&
           "render pass area outside its targets");
    pass.area = {{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
    passes.push_back(std::move(pass));
    pass_begin_ = commands.size();
    commands.push_back(cmd::BeginPass{uint32_t(passes.size() - 1), 0});
    in_pass_ = true;
    compute_bound_ = false;
}

void VulkanCommandList::end_render_pass() {
    assert(in_pass_ && "end_render_pass without begin_render_pass");
    std::get<cmd::BeginPass>(commands[pass_begin_]).end = commands.size();
    commands.push_back(cmd::EndPass{});
    in_pass_ = false;
}

void VulkanCommandList::set_viewport(const Viewport& viewport) {
    assert(in_pass_);
    commands.push_back(cmd::SetViewport{viewport});
}

void VulkanCommandList::set_scissor(const Rect& rect) {
    assert(in_pass_);
    commands.push_back(cmd::SetScissor{rect});
}

void VulkanCommandList::bind_pipeline(const Pipeline& pipeline) {
    assert(in_pass_);
    commands.push_back(cmd::BindPipeline{static_cast<const VulkanPipeline*>(&pipeline)});
}

void VulkanCommandList::bind_buffer(uint32_t slot, const Buffer& buffer, uint64_t offset, uint64_t size) {
    assert((in_pass_ || compute_bound_) && slot < kMaxBindingSlots);
    commands.push_back(cmd::BindBuffer{slot, static_cast<const VulkanBuffer*>(&buffer), offset, size});
}

void VulkanCommandList::bind_texture(uint32_t slot, const Texture& texture, const Sampler& sampler) {
    assert((in_pass_ || compute_bound_) && slot < kMaxBindingSlots);
    assert((texture.desc().usage & TextureUsageSampled) && "bind_texture: texture lacks TextureUsageSampled");
    commands.push_back(cmd::BindTexture{slot, static_cast<const VulkanTexture*>(&texture),
                                        static_cast<const VulkanSampler*>(&sampler)});
}

void VulkanCommandList::push_constants(const void* bytes, uint32_t count) {
    assert((in_pass_ || compute_bound_) && count <= kMaxPushConstantBytes && count % 4 == 0);
    count = std::min(count, kMaxPushConstantBytes);
    const uint32_t at = uint32_t(data.size());
    data.resize(at + count);
    std::memcpy(data.data() + at, bytes, count);
    commands.push_back(cmd::PushConstants{at, count});
}

void VulkanCommandList::bind_index_buffer(const Buffer& buffer, uint64_t offset) {
    assert(in_pass_ && (buffer.desc().usage & BufferUsageIndex) && offset % 4 == 0);
    commands.push_back(cmd::BindIndexBuffer{static_cast<const VulkanBuffer*>(&buffer), offset});
}

void VulkanCommandList::draw(uint32_t vertex_count, uint32_t instance_count, uint32_t first_vertex,
                             uint32_t first_instance) {
    assert(in_pass_);
    commands.push_back(cmd::Draw{vertex_count, instance_count, first_vertex, first_instance});
}

void VulkanCommandList::draw_indexed(uint32_t index_count, uint32_t instance_count, uint32_t first_index,
                                     int32_t vertex_offset, uint32_t first_instance) {
    assert(in_pass_);
    commands.push_back(cmd::DrawIndexed{index_count, instance_count, first_index, vertex_offset, first_instance});
}

void VulkanCommandList::draw_indirect(const IndirectDraw& d) {
    assert(in_pass_ && d.args && (d.args->desc().usage & BufferUsageIndirect) && d.offset % 4 == 0);
    assert(!d.count || ((d.count->desc().usage & BufferUsageIndirect) && d.count_offset % 4 == 0));
    const uint32_t stride =
        d.stride ? d.stride : uint32_t(d.indexed ? sizeof(DrawIndexedIndirectArgs) : sizeof(DrawIndirectArgs));
    if (d.max_draws == 0) return;
    commands.push_back(cmd::DrawIndirect{static_cast<const VulkanBuffer*>(d.args), d.offset, d.max_draws, stride,
                                         static_cast<const VulkanBuffer*>(d.count), d.count_offset, d.indexed});
}

void VulkanCommandList::write_timestamp(QueryPool& pool, uint32_t index) {
    assert(index < pool.desc().count && pool.desc().type == QueryType::Timestamp);
    commands.push_back(cmd::WriteTimestamp{static_cast<VulkanQueryPool*>(&pool), index});
}

void VulkanCommandList::begin_query(QueryPool& pool, uint32_t index) {
    assert(in_pass_ && index < pool.desc().count);
    commands.push_back(cmd::BeginQuery{static_cast<VulkanQueryPool*>(&pool), index});
}

void VulkanCommandList::end_query(QueryPool& pool, uint32_t index) {
    assert(in_pass_ && index < pool.desc().count);
    commands.push_back(cmd::EndQuery{static_cast<VulkanQueryPool*>(&pool), index});
}

void VulkanCommandList::reset_queries(QueryPool& pool, uint32_t first, uint32_t count) {
    assert(!in_pass_ && "reset_queries inside a render pass");
    assert(uint64_t(first) + count <= pool.desc().count);
    commands.push_back(cmd::ResetQueries{static_cast<VulkanQueryPool*>(&pool), first, count});
}

void VulkanCommandList::bind_compute_pipeline(const ComputePipeline& pipeline) {
    assert(!in_pass_ && "bind_compute_pipeline inside a render pass");
    commands.push_back(cmd::BindComputePipeline{static_cast<const VulkanComputePipeline*>(&pipeline)});
    compute_bound_ = true;
}

void VulkanCommandList::dispatch(uint32_t groups_x, uint32_t groups_y, uint32_t groups_z) {
    assert(!in_pass_ && compute_bound_ && "dispatch needs a compute pipeline, outside render passes");
    commands.push_back(cmd::Dispatch{groups_x, groups_y, groups_z, nullptr, 0});
}

void VulkanCommandList::dispatch_indirect(const Buffer& args, uint64_t offset) {
    assert(!in_pass_ && compute_bound_ && "dispatch_indirect needs a compute pipeline, outside render passes");
    assert((args.desc().usage & BufferUsageIndirect) && offset % 4 == 0 &&
           offset + sizeof(DispatchIndirectArgs) <= args.desc().size);
    commands.push_back(cmd::Dispatch{0, 0, 0, static_cast<const VulkanBuffer*>(&args), offset});
}

void VulkanCommandList::fill_buffer(Buffer& buffer, uint64_t offset, uint64_t bytes, uint32_t value) {
    assert(!in_pass_ && "fill_buffer inside a render pass");
    if (bytes == 0) bytes = buffer.desc().size - offset;
    assert(offset % 4 == 0 && bytes % 4 == 0 && offset + bytes <= buffer.desc().size);
    commands.push_back(cmd::FillBuffer{static_cast<const VulkanBuffer*>(&buffer), offset, bytes, value});
}

}  // namespace nlbt::gpu::vk
