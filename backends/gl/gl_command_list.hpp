// GL command lists: recorded as a compact op stream, replayed by submit (so GL state is only touched
// inside a submission, which an embedding application can bracket).
#pragma once

#include "gl/gl_objects.hpp"

#include <variant>

namespace nlbt::gpu::gl {

struct PassRecord {
    struct Clear {
        GLint draw_buffer;
        bool is_uint;
        float color[4];
        uint32_t color_uint[4];
    };
    GLuint fbo = 0;  // 0: the attachment set was unusable (reported); the pass is skipped
    Rect area;
    std::array<GlTexture*, FramebufferCache::kMaxColors + 1> attachments{};
    uint32_t attachment_count = 0;
    std::array<Clear, FramebufferCache::kMaxColors> clears{};
    uint32_t clear_count = 0;
    bool clear_depth = false;
    float depth = 1.0f;
};

namespace op {
struct BeginPass {
    uint32_t pass;
};
struct EndPass {};
struct SetViewport {
    Viewport viewport;
};
struct SetScissor {
    Rect rect;
};
struct BindPipeline {
    const GlPipeline* pipeline;
};
struct BindBuffer {
    uint32_t slot;
    GLuint buffer;
    uint64_t offset, size;
};
struct BindTexture {
    uint32_t slot;
    GlTexture* texture;
    GLuint sampler;
};
struct PushConstants {
    uint32_t offset;
};  // into CommandList::push_data
struct BindIndexBuffer {
    GLuint buffer;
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
    GLuint args;
    uint64_t offset;
    uint32_t max_draws, stride;
    GLuint count;  // non-zero: the draw count is read from it at count_offset
    uint64_t count_offset;
    bool indexed;
};
struct Query {
    GLenum target;
    GLuint id;
    bool begin;
};
struct Timestamp {
    GLuint id;
};
struct BindComputePipeline {
    const GlComputePipeline* pipeline;
};
struct Dispatch {
    uint32_t x, y, z;
    GLuint indirect;  // non-zero: read the counts from this buffer at `offset`
    uint64_t offset;
};
struct FillBuffer {
    GLuint buffer;
    uint64_t offset, bytes;
    uint32_t value;
};
}  // namespace op

using Op = std::variant<op::BeginPass, op::EndPass, op::SetViewport, op::SetScissor, op::BindPipeline, op::BindBuffer,
                        op::BindTexture, op::PushConstants, op::BindIndexBuffer, op::Draw, op::DrawIndexed, op::DrawIndirect, op::Query, op::Timestamp,
                        op::BindComputePipeline, op::Dispatch, op::FillBuffer>;

class GlCommandList final : public CommandList {
public:
    GlCommandList(std::shared_ptr<GlShared> shared, uint32_t push_stride)
        : shared_(std::move(shared)), push_stride_(push_stride) {}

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

    const std::vector<Op>& ops() const { return ops_; }
    const std::vector<PassRecord>& passes() const { return passes_; }
    const std::vector<uint8_t>& push_data() const { return push_data_; }
    bool spent = false;

private:
    std::shared_ptr<GlShared> shared_;
    uint32_t push_stride_;
    std::vector<Op> ops_;
    std::vector<PassRecord> passes_;
    std::vector<uint8_t> push_data_;  // one push_stride_ block per push_constants call
    uint8_t push_shadow_[kMaxPushConstantBytes] = {};
    bool in_pass_ = false;
    bool compute_bound_ = false;  // a compute pipeline is bound outside passes
};

// GL objects and limits that replay needs from the device.
struct ReplayResources {
    GLuint vao = 0;
    GLuint push_buffer = 0;
    bool borrowed_context = false;
    // glFlush after this many passes (0: only at submit). llvmpipe keeps a copy of its whole
    // rasterizer state per state change in the scene until it is flushed: 1000 small passes in one
    // scene took 13000 page faults and 4x the time of flushing every 4 passes.
    int passes_per_flush = 0;
};

// Executes a recorded list on the current context; restores clip control (and, over a borrowed
// context, the framebuffer, program and vertex-array bindings) at the end.
void replay(const GlCommandList& list, GlShared& shared, ReplayResources& resources);

}  // namespace nlbt::gpu::gl
