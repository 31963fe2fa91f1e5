// Recording of GL command lists: resolves framebuffers and buffer ranges up front, so replay is lean.
#include "gl/gl_command_list.hpp"

#include <cassert>
#include <cstring>

namespace nlbt::gpu::gl {

void GlCommandList::begin_render_pass(const RenderPassDesc& desc) {
    assert(!in_pass_ && "begin_render_pass inside a render pass");
    assert(desc.colors.size() <= FramebufferCache::kMaxColors);
    in_pass_ = true;
    compute_bound_ = false;
    std::memset(push_shadow_, 0, sizeof push_shadow_);  // push constants are forgotten between passes

    PassRecord pass;
    FramebufferCache::Key key;
    const Texture* first = nullptr;
    for (size_t i = 0; i < desc.colors.size(); ++i) {
        const ColorAttachment& c = desc.colors[i];
        assert(c.texture && "a colour attachment without a texture");
        auto* texture = static_cast<GlTexture*>(c.texture);
        key.colors[i] = texture->id();
        pass.attachments[pass.attachment_count++] = texture;
        if (!first) first = texture;
        if (c.load == LoadOp::Clear) {
            PassRecord::Clear& clear = pass.clears[pass.clear_count++];
            clear.draw_buffer = GLint(i);
            clear.is_uint = gl_format(texture->desc().format).is_integer;
            std::memcpy(clear.color, c.clear_color, sizeof clear.color);
            std::memcpy(clear.color_uint, c.clear_uint, sizeof clear.color_uint);
        }
    }
    if (desc.depth) {
        auto* depth = static_cast<GlTexture*>(desc.depth);
        key.depth = depth->id();
        pass.attachments[pass.attachment_count++] = depth;
        if (!first) first = depth;
        pass.clear_depth = desc.depth_load == LoadOp::Clear;
        pass.depth = desc.clear_depth;
    }
    assert(first && "a render pass without attachments");
    pass.area = desc.area;
    if (pass.area.width == 0) pass.area = Rect{0, 0, first->desc().width, first->desc().height};

    std::string error;
    shared_->ensure_current();
    pass.fbo = shared_->framebuffers.get(key, error);
    if (pass.fbo == 0) shared_->report(MessageSeverity::Error, "OpenGL render pass skipped: " + error);
    passes_.push_back(pass);
    ops_.push_back(op::BeginPass{uint32_t(passes_.size() - 1)});
}

void GlCommandList::end_render_pass() {
    assert(in_pass_ && "end_render_pass outside a render pass");
    in_pass_ = false;
    ops_.push_back(op::EndPass{});
}

void GlCommandList::set_viewport(const Viewport& viewport) {
    assert(in_pass_);
    ops_.push_back(op::SetViewport{viewport});
}

void GlCommandList::set_scissor(const Rect& rect) {
    assert(in_pass_);
    ops_.push_back(op::SetScissor{rect});
}

void GlCommandList::bind_pipeline(const Pipeline& pipeline) {
    assert(in_pass_);
    ops_.push_back(op::BindPipeline{static_cast<const GlPipeline*>(&pipeline)});
}

void GlCommandList::bind_buffer(uint32_t slot, const Buffer& buffer, uint64_t offset, uint64_t size) {
    assert((in_pass_ || compute_bound_) && slot < kMaxBindingSlots);
    const auto& b = static_cast<const GlBuffer&>(buffer);
    assert(offset < b.desc().size && offset + size <= b.desc().size);
    if (size == 0) size = b.desc().size - offset;
    ops_.push_back(op::BindBuffer{slot, b.id(), offset, size});
}

void GlCommandList::bind_texture(uint32_t slot, const Texture& texture, const Sampler& sampler) {
    assert((in_pass_ || compute_bound_) && slot < kMaxBindingSlots);
    // Replay marks textures it renders to; the binding itself is not modified through this pointer.
    auto* t = const_cast<GlTexture*>(static_cast<const GlTexture*>(&texture));
    ops_.push_back(op::BindTexture{slot, t, static_cast<const GlSampler&>(sampler).id()});
}

void GlCommandList::push_constants(const void* data, uint32_t bytes) {
    assert((in_pass_ || compute_bound_) && bytes <= kMaxPushConstantBytes);
    std::memcpy(push_shadow_, data, bytes);
    const size_t offset = push_data_.size();
    push_data_.resize(offset + push_stride_, 0);
    std::memcpy(push_data_.data() + offset, push_shadow_, sizeof push_shadow_);
    ops_.push_back(op::PushConstants{uint32_t(offset)});
}

void GlCommandList::bind_index_buffer(const Buffer& buffer, uint64_t offset) {
    assert(in_pass_ && offset % 4 == 0);
    ops_.push_back(op::BindIndexBuffer{static_cast<const GlBuffer&>(buffer).id(), offset});
}

void GlCommandList::draw(uint32_t vertex_count, uint32_t instance_count, uint32_t first_vertex,
                         uint32_t first_instance) {
    assert(in_pass_);
    if (vertex_count == 0 || instance_count == 0) return;
    ops_.push_back(op::Draw{vertex_count, instance_count, first_vertex, first_instance});
}

void GlCommandList::draw_indexed(uint32_t index_count, uint32_t instance_count, uint32_t first_index,
                                 int32_t vertex_offset, uint32_t first_instance) {
    assert(in_pass_);
    if (index_count == 0 || instance_count == 0) return;
    ops_.push_back(op::DrawIndexed{index_count, instance_count, first_index, vertex_offset, first_instance});
}

void GlCommandList::draw_indirect(const IndirectDraw& d) {
    assert(in_pass_ && d.args && (d.args->desc().usage & BufferUsageIndirect) && d.offset % 4 == 0);
    assert(!d.count || ((d.count->desc().usage & BufferUsageIndirect) && d.count_offset % 4 == 0));
    if (d.max_draws == 0) return;
    ops_.push_back(op::DrawIndirect{static_cast<const GlBuffer*>(d.args)->id(), d.offset, d.max_draws, d.stride,
                                    d.count ? static_cast<const GlBuffer*>(d.count)->id() : 0u, d.count_offset,
                                    d.indexed});
}

void GlCommandList::write_timestamp(QueryPool& pool, uint32_t index) {
    assert(index < pool.desc().count && pool.desc().type == QueryType::Timestamp);
    ops_.push_back(op::Timestamp{static_cast<const GlQueryPool&>(pool).id(index)});
}

void GlCommandList::begin_query(QueryPool& pool, uint32_t index) {
    assert(in_pass_ && index < pool.desc().count);
    const auto& p = static_cast<const GlQueryPool&>(pool);
    ops_.push_back(op::Query{p.target(), p.id(index), true});
}

void GlCommandList::end_query(QueryPool& pool, uint32_t index) {
    assert(in_pass_ && index < pool.desc().count);
    const auto& p = static_cast<const GlQueryPool&>(pool);
    ops_.push_back(op::Query{p.target(), p.id(index), false});
}

void GlCommandList::reset_queries(QueryPool& pool, [[maybe_unused]] uint32_t first, [[maybe_unused]] uint32_t count) {
    // GL query objects start over at every glBeginQuery: nothing to record.
    assert(!in_pass_ && first + count <= pool.desc().count);
    (void)pool;
}

void GlCommandList::bind_compute_pipeline(const ComputePipeline& pipeline) {
    assert(!in_pass_ && "bind_compute_pipeline inside a render pass");
    if (!compute_bound_) std::memset(push_shadow_, 0, sizeof push_shadow_);
    compute_bound_ = true;
    ops_.push_back(op::BindComputePipeline{static_cast<const GlComputePipeline*>(&pipeline)});
}

void GlCommandList::dispatch(uint32_t groups_x, uint32_t groups_y, uint32_t groups_z) {
    assert(!in_pass_ && compute_bound_ && "dispatch needs a compute pipeline, outside render passes");
    ops_.push_back(op::Dispatch{groups_x, groups_y, groups_z, 0, 0});
}

void GlCommandList::dispatch_indirect(const Buffer& args, uint64_t offset) {
    assert(!in_pass_ && compute_bound_ && "dispatch_indirect needs a compute pipeline, outside render passes");
    assert((args.desc().usage & BufferUsageIndirect) && offset % 4 == 0 &&
           offset + sizeof(DispatchIndirectArgs) <= args.desc().size);
    ops_.push_back(op::Dispatch{0, 0, 0, static_cast<const GlBuffer&>(args).id(), offset});
}

void GlCommandList::fill_buffer(Buffer& buffer, uint64_t offset, uint64_t bytes, uint32_t value) {
    assert(!in_pass_ && "fill_buffer inside a render pass");
    if (bytes == 0) bytes = buffer.desc().size - offset;
    assert(offset % 4 == 0 && bytes % 4 == 0 && offset + bytes <= buffer.desc().size);
    ops_.push_back(op::FillBuffer{static_cast<const GlBuffer&>(buffer).id(), offset, bytes, value});
}

}  // namespace nlbt::gpu::gl
