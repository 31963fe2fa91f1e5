// Replay of a recorded GL command list: redundant-state filtering, lazy bindings, barriers.
#include "gl/gl_command_list.hpp"
#include "gl/gl_state.hpp"

#include <algorithm>
#include <cassert>

namespace nlbt::gpu::gl {

namespace {

constexpr GLuint kUnknown = ~0u;  // GL state not yet set by this submission

std::array<GLuint, kMaxBindingSlots> filled(GLuint value) {
    std::array<GLuint, kMaxBindingSlots> a;
    a.fill(value);
    return a;
}

struct BufferRange {
    GLuint id = kUnknown;
    uint64_t offset = 0, size = 0;
    bool operator==(const BufferRange&) const = default;
};

GLenum gl_compare(CompareOp op) {
    switch (op) {
        case CompareOp::Never: return GL_NEVER;
        case CompareOp::Less: return GL_LESS;
        case CompareOp::LessOrEqual: return GL_LEQUAL;
        case CompareOp::Greater: return GL_GREATER;
        case CompareOp::GreaterOrEqual: return GL_GEQUAL;
        case CompareOp::Equal: return GL_EQUAL;
        case CompareOp::Always: return GL_ALWAYS;
    }
    return GL_LESS;
}

class Replayer {
public:
    Replayer(const GlCommandList& list, GlShared& shared, ReplayResources& resources)
        : list_(list), shared_(shared), res_(resources) {}

    void run() {
        // In an application's context everything the replay sets is put back when it ends.
        const GlStateGuard guard(res_.borrowed_context);
        upload_push_constants();
        set_fixed_state();
        for (const Op& op : list_.ops()) std::visit(*this, op);
    }

    void operator()(const op::BeginPass& o) {
        pass_ = &list_.passes()[o.pass];
        pipeline_ = nullptr;
        for (auto& b : buffers_) b = BufferRange{0};
        for (auto& t : textures_) t = nullptr;
        for (auto& s : samplers_) s = 0;
        push_offset_ = -1;
        pass_writes_storage_ = false;
        if (pass_->fbo == 0) return;
        if (applied_fbo_ != pass_->fbo) {
            glBindFramebuffer(GL_FRAMEBUFFER, pass_->fbo);
            applied_fbo_ = pass_->fbo;
        }
        const Rect& a = pass_->area;
        (*this)(op::SetViewport{Viewport{float(a.x), float(a.y), float(a.width), float(a.height), 0.0f, 1.0f}});
        (*this)(op::SetScissor{a});
        // Clears honour the scissor: a pass into an atlas region clears only that region.
        for (uint32_t i = 0; i < pass_->clear_count; ++i) {
            const PassRecord::Clear& c = pass_->clears[i];
            if (c.is_uint)
                glClearBufferuiv(GL_COLOR, c.draw_buffer, c.color_uint);
            else
                glClearBufferfv(GL_COLOR, c.draw_buffer, c.color);
        }
        if (pass_->clear_depth) {
            set_depth_mask(true);
            glClearBufferfv(GL_DEPTH, 0, &pass_->depth);
        }
        if (pass_->clear_count > 0 || pass_->clear_depth) mark_attachments_written();
    }

    void operator()(const op::EndPass&) {
        // Storage writes are incoherent in GL; make them visible to everything that follows.
        if (pass_writes_storage_) glMemoryBarrier(GL_ALL_BARRIER_BITS);
        pass_ = nullptr;
        if (res_.passes_per_flush > 0 && ++passes_since_flush_ >= res_.passes_per_flush) {
            glFlush();
            passes_since_flush_ = 0;
        }
    }

    void operator()(const op::SetViewport& o) {
        if (skipping()) return;
        const Viewport& v = o.viewport;
        glViewportIndexedf(0, v.x, v.y, v.width, v.height);
        glDepthRangeIndexed(0, v.min_depth, v.max_depth);
    }

    void operator()(const op::SetScissor& o) {
        if (skipping()) return;
        glScissorIndexed(0, o.rect.x, o.rect.y, GLsizei(o.rect.width), GLsizei(o.rect.height));
    }

    void operator()(const op::BindPipeline& o) { pipeline_ = o.pipeline; }
    void operator()(const op::BindBuffer& o) { buffers_[o.slot] = BufferRange{o.buffer, o.offset, o.size}; }
    void operator()(const op::BindTexture& o) {
        textures_[o.slot] = o.texture;
        samplers_[o.slot] = o.sampler;
    }
    void operator()(const op::PushConstants& o) { push_offset_ = o.offset; }

    void operator()(const op::BindIndexBuffer& o) {
        if (applied_element_buffer_ != o.buffer) {
            glVertexArrayElementBuffer(res_.vao, o.buffer);
            applied_element_buffer_ = o.buffer;
        }
        index_offset_ = o.offset;
    }

    void operator()(const op::Draw& o) {
        if (skipping() || !prepare_draw()) return;
        glDrawArraysInstancedBaseInstance(GL_TRIANGLES, GLint(o.first_vertex), GLsizei(o.vertex_count),
                                          GLsizei(o.instance_count), o.first_instance);
        mark_attachments_written();
    }

    void operator()(const op::DrawIndexed& o) {
        if (skipping() || !prepare_draw()) return;
        assert(applied_element_buffer_ != kUnknown && applied_element_buffer_ != 0 &&
               "draw_indexed without an index buffer");
        const uintptr_t offset = uintptr_t(index_offset_ + uint64_t(o.first_index) * 4);
        glDrawElementsInstancedBaseVertexBaseInstance(GL_TRIANGLES, GLsizei(o.index_count), GL_UNSIGNED_INT,
                                                      reinterpret_cast<const void*>(offset), GLsizei(o.instance_count),
                                                      o.vertex_offset, o.first_instance);
        mark_attachments_written();
    }

    void operator()(const op::DrawIndirect& o) {
        if (skipping() || !prepare_draw()) return;
        if (o.indexed && (applied_element_buffer_ == kUnknown || applied_element_buffer_ == 0 || index_offset_ != 0)) {
            shared_.report(MessageSeverity::Error,
                           "nlbt OpenGL: an indexed draw_indirect needs an index buffer bound at offset 0; skipped");
            return;
        }
        // Arguments and counts written by shaders must be visible to the command stream.
        glMemoryBarrier(GL_COMMAND_BARRIER_BIT);
        glBindBuffer(GL_DRAW_INDIRECT_BUFFER, o.args);
        const void* args = reinterpret_cast<const void*>(uintptr_t(o.offset));
        if (o.count) {
            glBindBuffer(GL_PARAMETER_BUFFER_ARB, o.count);
            if (o.indexed)
                glMultiDrawElementsIndirectCountARB(GL_TRIANGLES, GL_UNSIGNED_INT, args, GLintptr(o.count_offset),
                                                    GLsizei(o.max_draws), GLsizei(o.stride));
            else
                glMultiDrawArraysIndirectCountARB(GL_TRIANGLES, args, GLintptr(o.count_offset), GLsizei(o.max_draws),
                                                  GLsizei(o.stride));
            glBindBuffer(GL_PARAMETER_BUFFER_ARB, 0);
        } else if (o.indexed) {
            glMultiDrawElementsIndirect(GL_TRIANGLES, GL_UNSIGNED_INT, args, GLsizei(o.max_draws), GLsizei(o.stride));
        } else {
            glMultiDrawArraysIndirect(GL_TRIANGLES, args, GLsizei(o.max_draws), GLsizei(o.stride));
        }
        glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
        mark_attachments_written();
    }

    void operator()(const op::Timestamp& o) { glQueryCounter(o.id, GL_TIMESTAMP); }

    void operator()(const op::Query& o) {
        if (skipping()) return;
        if (o.begin)
            glBeginQuery(o.target, o.id);
        else
            glEndQuery(o.target);
    }

    void operator()(const op::BindComputePipeline& o) {
        compute_ = o.pipeline;
        for (auto& b : buffers_) b = BufferRange{0};
        push_offset_ = -1;
    }

    // The texture and sampler bound at slot s, on its unit.
    void bind_sampled(uint32_t s) {
        const GLuint id = textures_[s] ? textures_[s]->id() : 0;
        if (applied_texture_[s] != id) {
            glBindTextureUnit(s, id);
            applied_texture_[s] = id;
        }
        if (applied_sampler_[s] != samplers_[s]) {
            glBindSampler(s, samplers_[s]);
            applied_sampler_[s] = samplers_[s];
        }
    }

    void operator()(const op::Dispatch& o) {
        assert(compute_ && "dispatch without a compute pipeline");
        if (!compute_) return;
        const ComputePipelineDesc& d = compute_->desc();
        if (applied_program_ != compute_->program()) {
            glUseProgram(compute_->program());
            applied_program_ = compute_->program();
        }
        for (const BindingDesc& b : d.bindings) {
            if (b.type == BindingType::UniformBuffer)
                bind_range(GL_UNIFORM_BUFFER, applied_ubo_[b.slot], buffers_[b.slot], b.slot);
            else if (b.type == BindingType::StorageBuffer)
                bind_range(GL_SHADER_STORAGE_BUFFER, applied_ssbo_[b.slot], buffers_[b.slot], b.slot);
            else
                bind_sampled(b.slot);
        }
        bind_push(d.push_constant_bytes);
        if (o.indirect) {
            glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, o.indirect);
            glDispatchComputeIndirect(GLintptr(o.offset));
            glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, 0);
        } else if (o.x && o.y && o.z) {
            glDispatchCompute(o.x, o.y, o.z);
        }
        // Storage writes are incoherent in GL: make them visible to everything recorded after.
        glMemoryBarrier(GL_ALL_BARRIER_BITS);
    }

    void operator()(const op::FillBuffer& o) {
        glClearNamedBufferSubData(o.buffer, GL_R32UI, GLintptr(o.offset), GLsizeiptr(o.bytes), GL_RED_INTEGER,
                                  GL_UNSIGNED_INT, &o.value);
        glMemoryBarrier(GL_ALL_BARRIER_BITS);
    }

private:
    bool skipping() const { return !pass_ || pass_->fbo == 0; }

    void bind_push(uint32_t push_constant_bytes) {
        if (push_constant_bytes > 0 && push_offset_ >= 0 && applied_push_ != push_offset_) {
            glBindBufferRange(GL_UNIFORM_BUFFER, kPushConstantSlot, res_.push_buffer, GLintptr(push_offset_),
                              kMaxPushConstantBytes);
            applied_push_ = push_offset_;
        }
    }

    void upload_push_constants() {
        const auto& data = list_.push_data();
        if (data.empty()) return;
        // New storage each time (orphaning): the GPU may still read the previous submission's blocks.
        glNamedBufferData(res_.push_buffer, GLsizeiptr(data.size()), data.data(), GL_STREAM_DRAW);
    }

    // Everything nlbt relies on and an application (or GL's defaults) may have set otherwise.
    void set_fixed_state() {
        glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
        // GL's lower-left origin stores NDC y = -1 at row 0, as Vulkan does; but GL measures winding
        // with y up, so "counter-clockwise as seen on the picture (y down)" is GL_CW.
        glFrontFace(GL_CW);
        glBindVertexArray(res_.vao);
        glEnable(GL_SCISSOR_TEST);
        glEnable(GL_FRAMEBUFFER_SRGB);  // sRGB targets encode, as in Vulkan
        for (GLenum cap : {GL_BLEND, GL_STENCIL_TEST, GL_DITHER, GL_POLYGON_OFFSET_FILL, GL_RASTERIZER_DISCARD,
                           GL_DEPTH_CLAMP, GL_PRIMITIVE_RESTART, GL_PRIMITIVE_RESTART_FIXED_INDEX, GL_COLOR_LOGIC_OP,
                           GL_SAMPLE_ALPHA_TO_COVERAGE, GL_SAMPLE_COVERAGE, GL_SAMPLE_MASK, GL_SAMPLE_SHADING})
            glDisable(cap);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    }

    void set_depth_mask(bool on) {
        if (applied_depth_mask_ == int(on)) return;
        glDepthMask(on ? GL_TRUE : GL_FALSE);
        applied_depth_mask_ = int(on);
    }

    bool attached(const GlTexture* texture) const {
        for (uint32_t i = 0; i < pass_->attachment_count; ++i)
            if (pass_->attachments[i] == texture) return true;
        return false;
    }

    void mark_attachments_written() {
        for (uint32_t i = 0; i < pass_->attachment_count; ++i)
            pass_->attachments[i]->last_write = shared_.texture_barriers + 1;
    }

    void bind_range(GLenum target, BufferRange& applied, const BufferRange& wanted, uint32_t slot) {
        if (wanted.id == 0 || applied == wanted) return;
        glBindBufferRange(target, slot, wanted.id, GLintptr(wanted.offset), GLsizeiptr(wanted.size));
        applied = wanted;
    }

    bool prepare_draw() {
        assert(pipeline_ && "draw without a pipeline");
        if (!pipeline_) return false;
        const GlPipeline& p = *pipeline_;
        const GraphicsPipelineDesc& d = p.desc();
        if (applied_program_ != p.program()) {
            glUseProgram(p.program());
            applied_program_ = p.program();
        }
        if (applied_cull_ != int(d.cull)) {
            if (d.cull == CullMode::None) {
                glDisable(GL_CULL_FACE);
            } else {
                glEnable(GL_CULL_FACE);
                glCullFace(d.cull == CullMode::Back ? GL_BACK : GL_FRONT);
            }
            applied_cull_ = int(d.cull);
        }
        const bool depth_test = d.has_depth && d.depth_test;
        if (applied_depth_test_ != int(depth_test)) {
            if (depth_test)
                glEnable(GL_DEPTH_TEST);
            else
                glDisable(GL_DEPTH_TEST);
            applied_depth_test_ = int(depth_test);
        }
        if (depth_test && applied_depth_func_ != gl_compare(d.depth_compare)) {
            applied_depth_func_ = gl_compare(d.depth_compare);
            glDepthFunc(applied_depth_func_);
        }
        set_depth_mask(d.has_depth && d.depth_write);

        for (const BindingDesc& b : d.bindings) {
            const uint32_t s = b.slot;
            if (b.type == BindingType::UniformBuffer) {
                bind_range(GL_UNIFORM_BUFFER, applied_ubo_[s], buffers_[s], s);
            } else if (b.type == BindingType::StorageBuffer) {
                bind_range(GL_SHADER_STORAGE_BUFFER, applied_ssbo_[s], buffers_[s], s);
            } else {
                GlTexture* t = textures_[s];
                // Sampling a texture attached to this framebuffer (another region of the same atlas)
                // is defined only for texels written before a texture barrier.
                if (t && t->last_write > shared_.texture_barriers && attached(t)) {
                    glTextureBarrier();
                    ++shared_.texture_barriers;
                }
                bind_sampled(s);
            }
        }
        bind_push(d.push_constant_bytes);
        if (p.writes_storage()) pass_writes_storage_ = true;
        return true;
    }

    const GlCommandList& list_;
    GlShared& shared_;
    ReplayResources& res_;

    // What the list asked for in the current pass.
    const PassRecord* pass_ = nullptr;
    const GlPipeline* pipeline_ = nullptr;
    const GlComputePipeline* compute_ = nullptr;
    BufferRange buffers_[kMaxBindingSlots];
    GlTexture* textures_[kMaxBindingSlots] = {};
    GLuint samplers_[kMaxBindingSlots] = {};
    int64_t push_offset_ = -1;
    uint64_t index_offset_ = 0;
    bool pass_writes_storage_ = false;
    int passes_since_flush_ = 0;

    // What GL has, as far as this submission set it.
    GLuint applied_fbo_ = kUnknown;
    GLuint applied_program_ = kUnknown;
    GLuint applied_element_buffer_ = kUnknown;
    int applied_cull_ = -1, applied_depth_test_ = -1, applied_depth_mask_ = -1;
    GLenum applied_depth_func_ = 0;
    BufferRange applied_ubo_[kMaxBindingSlots];
    BufferRange applied_ssbo_[kMaxBindingSlots];
    std::array<GLuint, kMaxBindingSlots> applied_texture_ = filled(kUnknown);
    std::array<GLuint, kMaxBindingSlots> applied_sampler_ = filled(kUnknown);
    int64_t applied_push_ = -1;
};

}  // namespace

void replay(const GlCommandList& list, GlShared& shared, ReplayResources& resources) {
    Replayer(list, shared, resources).run();
}

}  // namespace nlbt::gpu::gl
