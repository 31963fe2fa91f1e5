// Encoding of recorded command lists: per render pass, one barrier batch, then dynamic rendering and draws.
#include "vulkan/vulkan_commands.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cstring>

namespace nlbt::gpu::vk {

namespace {

template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

constexpr VkPipelineStageFlags kShaderStages =
    VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
constexpr VkPipelineStageFlags kDepthStages =
    VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;

// Everything one render pass touches, merged per resource, so the pass gets a single barrier call.
class PassUses {
public:
    void buffer(const VulkanBuffer* b, const Access& a) { merge(b, nullptr, a, false); }
    void texture(const VulkanTexture* t, const Access& a, bool attachment) { merge(nullptr, t, a, attachment); }

    void barriers(BarrierBatch& batch, const VkRect2D& area) {
        for (Use& u : uses_) {
            if (u.buffer) {
                batch.use_buffer(u.buffer->state, u.access);
            } else {
                batch.use_image(u.texture->state, u.texture->image, u.texture->aspect, u.access,
                                u.attachment ? &area : nullptr);
            }
        }
    }

private:
    struct Use {
        const VulkanBuffer* buffer;
        const VulkanTexture* texture;
        Access access;
        bool attachment;
    };
    void merge(const VulkanBuffer* b, const VulkanTexture* t, const Access& a, bool attachment) {
        for (Use& u : uses_) {
            if (u.buffer != b || u.texture != t) continue;
            // A texture sampled while it is a target of the same pass is a feedback loop; the
            // attachment use wins (the validation layer will say more).
            assert((u.access.layout == a.layout || !t) && "a texture is both sampled and a target of one pass");
            if (attachment && !u.attachment) u.access.layout = a.layout;
            u.access.stages |= a.stages;
            u.access.read |= a.read;
            u.access.write |= a.write;
            u.attachment = u.attachment || attachment;
            return;
        }
        uses_.push_back({b, t, a, attachment});
    }
    std::vector<Use> uses_;
};

struct SlotBinding {
    const VulkanBuffer* buffer = nullptr;
    uint64_t offset = 0, size = 0;
    const VulkanTexture* texture = nullptr;
    const VulkanSampler* sampler = nullptr;
};

// The push-descriptor writes of every slot a pipeline declares, from what is bound.
struct DescriptorWrites {
    std::array<VkWriteDescriptorSet, kMaxBindingSlots> writes{};
    std::array<VkDescriptorBufferInfo, kMaxBindingSlots> buffers{};
    std::array<VkDescriptorImageInfo, kMaxBindingSlots> images{};
    uint32_t count = 0;

    // Returns the first declared slot with nothing bound, or -1.
    int gather(const PipelineObjects& p, const std::array<SlotBinding, kMaxBindingSlots>& slots) {
        for (uint32_t s = 0; s < kMaxBindingSlots; ++s) {
            if (!p.used[s]) continue;
            const SlotBinding& b = slots[s];
            VkWriteDescriptorSet& w = writes[count];
            w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
            w.dstBinding = s;
            w.descriptorCount = 1;
            const BindingType type = p.types[s];
            if (type == BindingType::SampledTexture) {
                if (!b.texture) return int(s);
                images[count] = {b.sampler->sampler, b.texture->view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
                w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
                w.pImageInfo = &images[count];
            } else {
                if (!b.buffer) return int(s);
                buffers[count] = {b.buffer->buffer, b.offset, b.size ? b.size : VK_WHOLE_SIZE};
                w.descriptorType = type == BindingType::UniformBuffer ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                                      : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
                w.pBufferInfo = &buffers[count];
            }
            ++count;
        }
        return -1;
    }
    void push(const Functions& vk, VkCommandBuffer cb, VkPipelineBindPoint point, VkPipelineLayout layout) const {
        if (count) vk.vkCmdPushDescriptorSetKHR(cb, point, layout, 0, count, writes.data());
    }
};

// Walks the pass's commands as the GPU will see them and notes each resource a draw really uses
// (through the pipeline bound at that draw), with the access that pipeline's slot implies.
void gather_uses(const VulkanCommandList& list, size_t begin, size_t end, PassUses& uses) {
    const PassTargets& pass = list.passes[std::get<cmd::BeginPass>(list.commands[begin]).pass];
    for (const ColorAttachment& c : pass.desc.colors) {
        if (!c.texture) continue;
        const Access a{VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                       c.load == LoadOp::Load ? VkAccessFlags(VK_ACCESS_COLOR_ATTACHMENT_READ_BIT) : 0,
                       VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        uses.texture(static_cast<const VulkanTexture*>(c.texture), a, true);
    }
    if (pass.desc.depth) {
        const Access a{kDepthStages, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
                       VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
        uses.texture(static_cast<const VulkanTexture*>(pass.desc.depth), a, true);
    }

    const VulkanPipeline* pipeline = nullptr;
    std::array<SlotBinding, kMaxBindingSlots> slots{};
    const VulkanBuffer* index = nullptr;
    auto on_draw = [&](bool indexed) {
        if (!pipeline) return;
        if (indexed && index) uses.buffer(index, {VK_PIPELINE_STAGE_VERTEX_INPUT_BIT, VK_ACCESS_INDEX_READ_BIT, 0});
        for (uint32_t s = 0; s < kMaxBindingSlots; ++s) {
            if (!pipeline->used[s]) continue;
            const SlotBinding& b = slots[s];
            switch (pipeline->types[s]) {
                case BindingType::UniformBuffer:
                    if (b.buffer) uses.buffer(b.buffer, {kShaderStages, VK_ACCESS_UNIFORM_READ_BIT, 0});
                    break;
                case BindingType::StorageBuffer:
                    if (b.buffer)
                        uses.buffer(b.buffer, {kShaderStages, VK_ACCESS_SHADER_READ_BIT,
                                               pipeline->writable[s] ? VkAccessFlags(VK_ACCESS_SHADER_WRITE_BIT) : 0});
                    break;
                case BindingType::SampledTexture:
                    if (b.texture)
                        uses.texture(
                            b.texture,
                            {kShaderStages, VK_ACCESS_SHADER_READ_BIT, 0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                            false);
                    break;
            }
        }
    };
    for (size_t i = begin + 1; i < end; ++i) {
        std::visit(
            Overloaded{
                [&](const cmd::BindPipeline& c) { pipeline = c.pipeline; },
                [&](const cmd::BindBuffer& c) {
                    slots[c.slot] = {c.buffer, c.offset, c.size};
                },
                [&](const cmd::BindTexture& c) {
                    slots[c.slot] = {nullptr, 0, 0, c.texture, c.sampler};
                },
                [&](const cmd::BindIndexBuffer& c) { index = c.buffer; },
                [&](const cmd::Draw&) { on_draw(false); },
                [&](const cmd::DrawIndexed&) { on_draw(true); },
                [&](const cmd::DrawIndirect& c) {
                    on_draw(c.indexed);
                    const Access indirect{VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, VK_ACCESS_INDIRECT_COMMAND_READ_BIT, 0};
                    uses.buffer(c.args, indirect);
                    if (c.count) uses.buffer(c.count, indirect);
                },
                [](const auto&) {},
            },
            list.commands[i]);
    }
}

VkClearValue clear_value(const ColorAttachment& c) {
    VkClearValue v{};
    const Format f = c.texture->desc().format;
    if (f == Format::R32Uint || f == Format::RGBA32Uint) {
        std::memcpy(v.color.uint32, c.clear_uint, sizeof(v.color.uint32));
    } else {
        std::memcpy(v.color.float32, c.clear_color, sizeof(v.color.float32));
    }
    return v;
}

VkAttachmentLoadOp to_vk(LoadOp op) {
    switch (op) {
        case LoadOp::Load: return VK_ATTACHMENT_LOAD_OP_LOAD;
        case LoadOp::Clear: return VK_ATTACHMENT_LOAD_OP_CLEAR;
        case LoadOp::DontCare: return VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    }
    return VK_ATTACHMENT_LOAD_OP_LOAD;
}

void begin_rendering(const Functions& vk, VkCommandBuffer cb, const PassTargets& pass) {
    std::vector<VkRenderingAttachmentInfoKHR> colors;
    colors.reserve(pass.desc.colors.size());
    for (const ColorAttachment& c : pass.desc.colors) {
        VkRenderingAttachmentInfoKHR a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO_KHR};
        if (c.texture) {
            a.imageView = static_cast<const VulkanTexture*>(c.texture)->view;
            a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            a.loadOp = to_vk(c.load);
            a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            a.clearValue = clear_value(c);
        }
        colors.push_back(a);
    }
    VkRenderingAttachmentInfoKHR depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO_KHR};
    if (pass.desc.depth) {
        depth.imageView = static_cast<const VulkanTexture*>(pass.desc.depth)->view;
        depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        depth.loadOp = to_vk(pass.desc.depth_load);
        depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        depth.clearValue.depthStencil = {pass.desc.clear_depth, 0};
    }
    VkRenderingInfoKHR info{VK_STRUCTURE_TYPE_RENDERING_INFO_KHR};
    info.renderArea = pass.area;
    info.layerCount = 1;
    info.colorAttachmentCount = uint32_t(colors.size());
    info.pColorAttachments = colors.data();
    info.pDepthAttachment = pass.desc.depth ? &depth : nullptr;
    vk.vkCmdBeginRendering(cb, &info);
}

// Slots and push constants as recorded, with what changed since they were last handed to Vulkan: shared by
// the draw state of a pass and the compute state outside passes.
class BoundSlots {
public:
    explicit BoundSlots(const VulkanCommandList& list) : list_(list) {}
    void bind(uint32_t slot, const SlotBinding& b) {
        slots_[slot] = b;
        descriptors_dirty_ = true;
    }
    void push(const cmd::PushConstants& c) {
        std::memcpy(push_.data(), list_.data.data() + c.data_offset, c.bytes);
        push_bytes_ = std::max(push_bytes_, c.bytes);
        push_dirty_ = true;
    }

protected:
    // vkCmdPushConstants of what changed, up to the pipeline's range.
    void flush_push(const Functions& vk, VkCommandBuffer cb, VkPipelineLayout layout, VkShaderStageFlags stages,
                    uint32_t range) {
        if (push_dirty_ && range && push_bytes_)
            vk.vkCmdPushConstants(cb, layout, stages, 0, std::min(range, push_bytes_), push_.data());
        push_dirty_ = false;
    }

    const VulkanCommandList& list_;
    std::array<SlotBinding, kMaxBindingSlots> slots_{};
    std::array<uint8_t, kMaxPushConstantBytes> push_{};
    uint32_t push_bytes_ = 0;
    bool descriptors_dirty_ = true, push_dirty_ = false;
};

// The draw state of one pass, applied lazily at each draw (descriptors are pushed only when changed).
class DrawState : public BoundSlots {
public:
    DrawState(Context& ctx, const VulkanCommandList& list, const PassTargets& pass, VkCommandBuffer cb)
        : BoundSlots(list), ctx_(ctx), pass_(pass), cb_(cb) {}

    void bind_pipeline(const VulkanPipeline* p) {
        if (p == pipeline_) return;
        pipeline_ = p;
        matches_pass_ = matches_pass(*p);
        if (!matches_pass_) {
            ctx_.report(MessageSeverity::Error, "nlbt Vulkan: pipeline" + name() +
                                                    " was made for other target formats than this pass's; its "
                                                    "draws are skipped");
            return;
        }
        ctx_.vk.vkCmdBindPipeline(cb_, VK_PIPELINE_BIND_POINT_GRAPHICS, p->pipeline);
        descriptors_dirty_ = push_dirty_ = true;
    }
    void index(const cmd::BindIndexBuffer& c) {
        ctx_.vk.vkCmdBindIndexBuffer(cb_, c.buffer->buffer, c.offset, VK_INDEX_TYPE_UINT32);
        has_index_ = true;
    }
    // False when the draw cannot go ahead (reported).
    bool before_draw(bool indexed);

private:
    bool matches_pass(const VulkanPipeline& p) const {
        const GraphicsPipelineDesc& d = p.desc();
        if (d.color_formats.size() != pass_.desc.colors.size()) return false;
        for (size_t i = 0; i < d.color_formats.size(); ++i) {
            const Texture* t = pass_.desc.colors[i].texture;
            if (t && t->desc().format != d.color_formats[i]) return false;
        }
        if (d.has_depth != (pass_.desc.depth != nullptr)) return false;
        return !d.has_depth || pass_.desc.depth->desc().format == d.depth_format;
    }
    // For messages only: " 'name'" of the bound pipeline, or nothing.
    std::string name() const {
        return pipeline_ && !pipeline_->desc().debug_name.empty() ? " '" + pipeline_->desc().debug_name + "'"
                                                                  : std::string();
    }

    Context& ctx_;
    const PassTargets& pass_;
    VkCommandBuffer cb_;
    bool matches_pass_ = false;
    const VulkanPipeline* pipeline_ = nullptr;
    bool has_index_ = false;
};

bool DrawState::before_draw(bool indexed) {
    if (!pipeline_) {
        ctx_.report(MessageSeverity::Error, "nlbt Vulkan: draw without bind_pipeline; skipped");
        return false;
    }
    if (!matches_pass_) return false;  // reported at bind_pipeline
    if (indexed && !has_index_) {
        ctx_.report(MessageSeverity::Error,
                    "nlbt Vulkan: draw_indexed without bind_index_buffer (pipeline" + name() + "); skipped");
        return false;
    }
    if (descriptors_dirty_) {
        DescriptorWrites w;
        const int missing = w.gather(*pipeline_, slots_);
        if (missing >= 0) {
            ctx_.report(MessageSeverity::Error,
                        std::string("nlbt Vulkan: draw with no ") +
                            (pipeline_->types[size_t(missing)] == BindingType::SampledTexture ? "texture" : "buffer") +
                            " bound at slot " + std::to_string(missing) + " (pipeline" + name() + "); skipped");
            return false;
        }
        w.push(ctx_.vk, cb_, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_->layout);
        descriptors_dirty_ = false;
    }
    flush_push(ctx_.vk, cb_, pipeline_->layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
               pipeline_->desc().push_constant_bytes);
    return true;
}

VkViewport to_vk(const Viewport& v) {
    return {v.x, v.y, v.width, v.height, v.min_depth, v.max_depth};
}

VkRect2D to_vk(const Rect& r) {
    return {{r.x, r.y}, {r.width, r.height}};
}

void write_timestamp(Context& ctx, const cmd::WriteTimestamp& c, VkCommandBuffer cb, uint64_t fence) {
    ctx.vk.vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, c.pool->pool, c.index);
    c.pool->last_use = fence;
}

void encode_pass(Context& ctx, const VulkanCommandList& list, size_t begin, size_t end, VkCommandBuffer cb,
                 uint64_t fence) {
    const auto& vk = ctx.vk;
    const PassTargets& pass = list.passes[std::get<cmd::BeginPass>(list.commands[begin]).pass];
    // No targets, or an area clipped away: nothing can be drawn, and Vulkan wants a non-empty area.
    if (pass.area.extent.width == 0 || pass.area.extent.height == 0) return;
    PassUses uses;
    gather_uses(list, begin, end, uses);
    BarrierBatch batch;
    uses.barriers(batch, pass.area);
    batch.record(vk, cb);

    begin_rendering(vk, cb, pass);
    const VkViewport viewport{float(pass.area.offset.x),
                              float(pass.area.offset.y),
                              float(pass.area.extent.width),
                              float(pass.area.extent.height),
                              0.0f,
                              1.0f};
    vk.vkCmdSetViewport(cb, 0, 1, &viewport);
    vk.vkCmdSetScissor(cb, 0, 1, &pass.area);
    DrawState state(ctx, list, pass, cb);
    for (size_t i = begin + 1; i < end; ++i) {
        std::visit(Overloaded{
                       [&](const cmd::SetViewport& c) {
                           const VkViewport v = to_vk(c.viewport);
                           vk.vkCmdSetViewport(cb, 0, 1, &v);
                       },
                       [&](const cmd::SetScissor& c) {
                           const VkRect2D r = to_vk(c.rect);
                           vk.vkCmdSetScissor(cb, 0, 1, &r);
                       },
                       [&](const cmd::BindPipeline& c) { state.bind_pipeline(c.pipeline); },
                       [&](const cmd::BindBuffer& c) {
                           state.bind(c.slot, {c.buffer, c.offset, c.size});
                       },
                       [&](const cmd::BindTexture& c) {
                           state.bind(c.slot, {nullptr, 0, 0, c.texture, c.sampler});
                       },
                       [&](const cmd::PushConstants& c) { state.push(c); },
                       [&](const cmd::BindIndexBuffer& c) { state.index(c); },
                       [&](const cmd::Draw& c) {
                           if (state.before_draw(false))
                               vk.vkCmdDraw(cb, c.vertex_count, c.instance_count, c.first_vertex, c.first_instance);
                       },
                       [&](const cmd::DrawIndexed& c) {
                           if (state.before_draw(true))
                               vk.vkCmdDrawIndexed(cb, c.index_count, c.instance_count, c.first_index, c.vertex_offset,
                                                   c.first_instance);
                       },
                       [&](const cmd::DrawIndirect& c) {
                           if (!state.before_draw(c.indexed)) return;
                           if (c.count && c.indexed)
                               vk.vkCmdDrawIndexedIndirectCount(cb, c.args->buffer, c.offset, c.count->buffer,
                                                                c.count_offset, c.max_draws, c.stride);
                           else if (c.count)
                               vk.vkCmdDrawIndirectCount(cb, c.args->buffer, c.offset, c.count->buffer, c.count_offset,
                                                         c.max_draws, c.stride);
                           else if (c.indexed)
                               vk.vkCmdDrawIndexedIndirect(cb, c.args->buffer, c.offset, c.max_draws, c.stride);
                           else
                               vk.vkCmdDrawIndirect(cb, c.args->buffer, c.offset, c.max_draws, c.stride);
                       },
                       [&](const cmd::WriteTimestamp& c) { write_timestamp(ctx, c, cb, fence); },
                       [&](const cmd::BeginQuery& c) {
                           const bool occlusion = c.pool->desc().type == QueryType::Occlusion;
                           vk.vkCmdBeginQuery(cb, c.pool->pool, c.index, occlusion ? VK_QUERY_CONTROL_PRECISE_BIT : 0);
                           c.pool->last_use = fence;
                       },
                       [&](const cmd::EndQuery& c) { vk.vkCmdEndQuery(cb, c.pool->pool, c.index); },
                       [](const auto&) {},
                   },
                   list.commands[i]);
    }
    vk.vkCmdEndRendering(cb);
}

// Compute state outside render passes: the pipeline, its slots and push constants, applied at each dispatch
// after one barrier batch for what that dispatch reads and writes.
class ComputeState : public BoundSlots {
public:
    ComputeState(Context& ctx, const VulkanCommandList& list, VkCommandBuffer cb)
        : BoundSlots(list), ctx_(ctx), cb_(cb) {}

    void bind_pipeline(const VulkanComputePipeline* p) {
        if (p == pipeline_) return;
        pipeline_ = p;
        pipeline_dirty_ = descriptors_dirty_ = push_dirty_ = true;
    }
    // A render pass rebinds the graphics state only, but its push descriptors and push constants are
    // recorded against another layout: re-push after one.
    void after_render_pass() { descriptors_dirty_ = push_dirty_ = true; }

    void dispatch(const cmd::Dispatch& c) {
        const auto& vk = ctx_.vk;
        if (!pipeline_) {
            ctx_.report(MessageSeverity::Error, "nlbt Vulkan: dispatch without bind_compute_pipeline; skipped");
            return;
        }
        BarrierBatch batch;
        for (uint32_t s = 0; s < kMaxBindingSlots; ++s) {
            if (!pipeline_->used[s]) continue;
            const SlotBinding& b = slots_[s];
            if (pipeline_->types[s] == BindingType::SampledTexture) {
                if (!b.texture || !b.sampler) {
                    ctx_.report(MessageSeverity::Error, "nlbt Vulkan: dispatch with no texture bound at slot " +
                                                            std::to_string(s) + name() + "; skipped");
                    return;
                }
                batch.use_image(b.texture->state, b.texture->image, b.texture->aspect,
                                {VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT, 0,
                                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
                continue;
            }
            if (!b.buffer) {
                ctx_.report(MessageSeverity::Error, "nlbt Vulkan: dispatch with no buffer bound at slot " +
                                                        std::to_string(s) + name() + "; skipped");
                return;
            }
            const bool uniform = pipeline_->types[s] == BindingType::UniformBuffer;
            batch.use_buffer(b.buffer->state, {VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                                               uniform ? VkAccessFlags(VK_ACCESS_UNIFORM_READ_BIT)
                                                       : VkAccessFlags(VK_ACCESS_SHADER_READ_BIT),
                                               pipeline_->writable[s] ? VkAccessFlags(VK_ACCESS_SHADER_WRITE_BIT) : 0});
        }
        if (c.indirect)
            batch.use_buffer(c.indirect->state,
                             {VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, VK_ACCESS_INDIRECT_COMMAND_READ_BIT, 0});
        batch.record(vk, cb_);
        if (pipeline_dirty_) {
            vk.vkCmdBindPipeline(cb_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_->pipeline);
            pipeline_dirty_ = false;
        }
        if (descriptors_dirty_) {
            DescriptorWrites w;
            w.gather(*pipeline_, slots_);  // every slot was checked above
            w.push(vk, cb_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_->layout);
            descriptors_dirty_ = false;
        }
        flush_push(vk, cb_, pipeline_->layout, VK_SHADER_STAGE_COMPUTE_BIT, pipeline_->desc().push_constant_bytes);
        if (c.indirect)
            vk.vkCmdDispatchIndirect(cb_, c.indirect->buffer, c.offset);
        else if (c.x && c.y && c.z)
            vk.vkCmdDispatch(cb_, c.x, c.y, c.z);
    }

private:
    std::string name() const {
        return pipeline_ && !pipeline_->desc().debug_name.empty() ? " (pipeline '" + pipeline_->desc().debug_name + "')"
                                                                  : std::string();
    }

    Context& ctx_;
    VkCommandBuffer cb_;
    const VulkanComputePipeline* pipeline_ = nullptr;
    bool pipeline_dirty_ = true;
};

void fill_buffer(Context& ctx, const cmd::FillBuffer& c, VkCommandBuffer cb) {
    BarrierBatch batch;
    batch.use_buffer(c.buffer->state, {VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_ACCESS_TRANSFER_WRITE_BIT});
    batch.record(ctx.vk, cb);
    ctx.vk.vkCmdFillBuffer(cb, c.buffer->buffer, c.offset, c.bytes, c.value);
}

}  // namespace

void encode_commands(Context& ctx, const VulkanCommandList& list, VkCommandBuffer cb, uint64_t fence) {
    ComputeState compute(ctx, list, cb);
    for (size_t i = 0; i < list.commands.size(); ++i) {
        const Command& c = list.commands[i];
        if (const auto* begin = std::get_if<cmd::BeginPass>(&c)) {
            if (begin->end == 0) {
                ctx.report(MessageSeverity::Error, "nlbt Vulkan: submit with a render pass still open; pass skipped");
                return;
            }
            encode_pass(ctx, list, i, begin->end, cb, fence);
            compute.after_render_pass();
            i = begin->end;
            continue;
        }
        std::visit(Overloaded{
                       [&](const cmd::ResetQueries& r) {
                           ctx.vk.vkCmdResetQueryPool(cb, r.pool->pool, r.first, r.count);
                           r.pool->last_use = fence;
                       },
                       [&](const cmd::BindComputePipeline& b) { compute.bind_pipeline(b.pipeline); },
                       [&](const cmd::BindBuffer& b) {
                           compute.bind(b.slot, {b.buffer, b.offset, b.size});
                       },
                       [&](const cmd::BindTexture& t) {
                           compute.bind(t.slot, {nullptr, 0, 0, t.texture, t.sampler});
                       },
                       [&](const cmd::PushConstants& p) { compute.push(p); },
                       [&](const cmd::Dispatch& d) { compute.dispatch(d); },
                       [&](const cmd::FillBuffer& f) { fill_buffer(ctx, f, cb); },
                       [&](const cmd::WriteTimestamp& t) { write_timestamp(ctx, t, cb, fence); },
                       [](const auto&) {},
                   },
                   c);
    }
}

}  // namespace nlbt::gpu::vk
