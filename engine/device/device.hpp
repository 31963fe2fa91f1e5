// The render-device interface: the only view of a GPU the engine has. Backends implement it.
//
// Conventions every backend keeps (tests/backend pins them):
//  - Clip-space depth is [0, 1]; NDC y = -1 maps to row 0 of a render target, and row 0 is the top
//    of the picture. read_texture returns rows in that order, so PNGs come out upright on both APIs,
//    and a texture rendered by one pass samples with v = 0 at its row 0 in the next.
//  - Front faces are counter-clockwise in that NDC frame as seen on the picture (y down the image).
//  - Bindings live in one flat slot space per pipeline (set 0 in Vulkan; per-type binding points of
//    the same number in GL). Push constants are at most 128 bytes (a UBO at slot kPushConstantSlot on GL).
//  - Objects must outlive the GPU work that uses them only until the device's next wait(); backends
//    that need it keep destroyed objects alive until the GPU is done with them.
#pragma once

#include "core/error.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace nlbt::gpu {

enum class BackendType { OpenGL, Vulkan };
const char* backend_name(BackendType type);

enum class Format {
    RGBA8Unorm,
    RGBA8Srgb,   // sampled: decoded to linear before filtering
    BGRA8Unorm,  // Vulkan only (swapchain images); OpenGL has no such internal format
    BGRA8Srgb,
    RGBA16Float,
    RGBA32Float,
    R32Uint,
    RGBA32Uint,
    D32Float,
};
uint32_t format_bytes_per_pixel(Format format);
bool is_depth_format(Format format);

enum BufferUsage : uint32_t {
    BufferUsageStorage = 1u << 0,  // read (and written) by shaders, including the vertex stage (vertex pulling)
    BufferUsageUniform = 1u << 1,
    BufferUsageIndex = 1u << 2,     // 32-bit indices
    BufferUsageIndirect = 1u << 3,  // arguments of dispatch_indirect and draw_indirect, and draw counts
};

// What dispatch_indirect reads at its offset (the layout of VkDispatchIndirectCommand and GL's).
struct DispatchIndirectArgs {
    uint32_t x = 0, y = 1, z = 1;
};

// What draw_indirect reads per draw (the layouts of VkDrawIndirectCommand / VkDrawIndexedIndirectCommand and
// GL's DrawArraysIndirectCommand / DrawElementsIndirectCommand).
struct DrawIndirectArgs {
    uint32_t vertex_count = 0, instance_count = 1, first_vertex = 0, first_instance = 0;
};
struct DrawIndexedIndirectArgs {
    uint32_t index_count = 0, instance_count = 1, first_index = 0;
    int32_t vertex_offset = 0;
    uint32_t first_instance = 0;
};

struct BufferDesc {
    uint64_t size = 0;
    uint32_t usage = BufferUsageStorage;
    std::string debug_name;
};

enum TextureUsage : uint32_t {
    TextureUsageSampled = 1u << 0,
    TextureUsageColorTarget = 1u << 1,
    TextureUsageDepthTarget = 1u << 2,
};

struct TextureDesc {
    uint32_t width = 0;
    uint32_t height = 0;
    Format format = Format::RGBA8Unorm;
    uint32_t usage = TextureUsageSampled;
    std::string debug_name;
};

enum class Filter { Nearest, Linear };
enum class AddressMode { Repeat, ClampToEdge, MirroredRepeat };

struct SamplerDesc {
    Filter min_filter = Filter::Linear;
    Filter mag_filter = Filter::Linear;
    AddressMode address_u = AddressMode::Repeat;
    AddressMode address_v = AddressMode::Repeat;
};

enum class ShaderStage { Vertex, Fragment, Compute };

// A shader is named by its file in shaders/ (e.g. "passes/eye.vert"); the backend adds its prelude,
// resolves #include from the shader library and compiles with glslang (see shader/shader_compiler.hpp).
// `source` may hold the text directly (tests, applications' own shaders); then `name` is only for messages.
struct ShaderDesc {
    ShaderStage stage = ShaderStage::Vertex;
    std::string name;
    std::string source;  // empty: look `name` up in the built-in shader library
};

enum class BindingType { UniformBuffer, StorageBuffer, SampledTexture };

constexpr uint32_t kMaxBindingSlots = 15;
constexpr uint32_t kPushConstantSlot = 15;  // GL only: the UBO standing in for push constants
constexpr uint32_t kMaxPushConstantBytes = 128;

struct BindingDesc {
    uint32_t slot = 0;  // < kMaxBindingSlots
    BindingType type = BindingType::StorageBuffer;
};

enum class CullMode { None, Back, Front };
enum class CompareOp { Never, Less, LessOrEqual, Greater, GreaterOrEqual, Equal, Always };

class Shader;

struct GraphicsPipelineDesc {
    const Shader* vertex = nullptr;
    const Shader* fragment = nullptr;
    std::vector<BindingDesc> bindings;
    uint32_t push_constant_bytes = 0;  // <= kMaxPushConstantBytes, visible to both stages
    CullMode cull = CullMode::None;
    bool depth_test = false;
    bool depth_write = false;
    CompareOp depth_compare = CompareOp::Less;
    std::vector<Format> color_formats;  // one per colour attachment, in order
    Format depth_format = Format::D32Float;
    bool has_depth = false;
    std::string debug_name;
};

// A compute pipeline: one compute shader, its bindings (the same flat slot space) and push constants.
struct ComputePipelineDesc {
    const Shader* compute = nullptr;
    std::vector<BindingDesc> bindings;
    uint32_t push_constant_bytes = 0;  // <= kMaxPushConstantBytes
    std::string debug_name;
};

enum class QueryType {
    Occlusion,            // samples that passed the depth test (exact count)
    FragmentInvocations,  // fragment-shader invocations (pipeline statistics)
    // The GPU's clock in nanoseconds, written by CommandList::write_timestamp once the work recorded before it
    // has finished (DeviceFeatures::timestamps). Only differences between timestamps of one submission mean
    // anything; they count GPU time, not the CPU's recording or waiting.
    Timestamp,
};

struct QueryPoolDesc {
    QueryType type = QueryType::Occlusion;
    uint32_t count = 1;
};

struct Rect {
    int32_t x = 0;
    int32_t y = 0;  // from row 0, the top of the target
    uint32_t width = 0;
    uint32_t height = 0;
};

struct Viewport {
    float x = 0, y = 0, width = 0, height = 0;  // y from row 0, the top of the target
    float min_depth = 0.0f, max_depth = 1.0f;
};

enum class LoadOp { Load, Clear, DontCare };

// One draw_indirect call: `max_draws` draws whose arguments (DrawIndirectArgs, or DrawIndexedIndirectArgs when
// `indexed`) the GPU reads from `args` (BufferUsageIndirect) at `offset` (a multiple of 4), `stride` bytes apart
// (0: packed). With `count`, the number of draws is read on the GPU too: min(the uint32 at count_offset,
// max_draws). max_draws > 1 needs DeviceFeatures::multi_draw_indirect, `count` needs draw_indirect_count; an
// indexed draw reads the index buffer bound (at offset 0 on GL, where an indirect draw cannot add one).
class Buffer;
struct IndirectDraw {
    const Buffer* args = nullptr;
    uint64_t offset = 0;
    uint32_t max_draws = 1;
    uint32_t stride = 0;
    const Buffer* count = nullptr;
    uint64_t count_offset = 0;
    bool indexed = false;
};

class Buffer {
public:
    virtual ~Buffer() = default;
    virtual const BufferDesc& desc() const = 0;
};

class Texture {
public:
    virtual ~Texture() = default;
    virtual const TextureDesc& desc() const = 0;
};

class Sampler {
public:
    virtual ~Sampler() = default;
};

class Shader {
public:
    virtual ~Shader() = default;
    virtual ShaderStage stage() const = 0;
};

class Pipeline {
public:
    virtual ~Pipeline() = default;
    virtual const GraphicsPipelineDesc& desc() const = 0;
};

class ComputePipeline {
public:
    virtual ~ComputePipeline() = default;
    virtual const ComputePipelineDesc& desc() const = 0;
};

class QueryPool {
public:
    virtual ~QueryPool() = default;
    virtual const QueryPoolDesc& desc() const = 0;
};

struct ColorAttachment {
    Texture* texture = nullptr;
    LoadOp load = LoadOp::Load;
    float clear_color[4] = {0, 0, 0, 0};    // float and unorm formats
    uint32_t clear_uint[4] = {0, 0, 0, 0};  // uint formats
};

struct RenderPassDesc {
    std::vector<ColorAttachment> colors;
    Texture* depth = nullptr;
    LoadOp depth_load = LoadOp::Clear;
    float clear_depth = 1.0f;
    // The part of the targets this pass touches (clears and draws). width 0: the whole target.
    // Many small passes into regions of one atlas texture are the common case; they must be cheap.
    Rect area;
};

// Records GPU work. Draw state (pipeline, bindings, push constants, viewport, scissor) is set inside
// a render pass and forgotten at its end. Setting the viewport does not set the scissor; a pass starts
// with both covering its area.
// Compute work is recorded outside render passes: bind_compute_pipeline, then bind_buffer and
// push_constants as for draws (that state lasts until the next render pass or compute pipeline), then
// dispatches. Work is ordered as recorded: a dispatch sees every storage write of the dispatches, draws
// and fills recorded before it, and later work sees its writes (the backends place the barriers).
class CommandList {
public:
    virtual ~CommandList() = default;

    virtual void begin_render_pass(const RenderPassDesc& desc) = 0;
    virtual void end_render_pass() = 0;

    virtual void set_viewport(const Viewport& viewport) = 0;
    virtual void set_scissor(const Rect& rect) = 0;
    virtual void bind_pipeline(const Pipeline& pipeline) = 0;
    // size 0: from offset to the end of the buffer.
    virtual void bind_buffer(uint32_t slot, const Buffer& buffer, uint64_t offset = 0, uint64_t size = 0) = 0;
    // Textures as buffers: inside a render pass, or for the compute pipeline bound outside one.
    virtual void bind_texture(uint32_t slot, const Texture& texture, const Sampler& sampler) = 0;
    virtual void push_constants(const void* data, uint32_t bytes) = 0;
    virtual void bind_index_buffer(const Buffer& buffer, uint64_t offset = 0) = 0;  // uint32 indices

    virtual void draw(uint32_t vertex_count, uint32_t instance_count = 1, uint32_t first_vertex = 0,
                      uint32_t first_instance = 0) = 0;
    // The vertex shader sees the index value (plus vertex_offset) as NLBT_VERTEX_INDEX.
    virtual void draw_indexed(uint32_t index_count, uint32_t instance_count = 1, uint32_t first_index = 0,
                              int32_t vertex_offset = 0, uint32_t first_instance = 0) = 0;

    // Inside a render pass: draws whose arguments come from GPU memory (see IndirectDraw), written by earlier
    // work of any kind (the backends place the barriers).
    virtual void draw_indirect(const IndirectDraw& draw) = 0;

    // Inside a render pass; one query index is used once per submission (reset_queries first).
    virtual void begin_query(QueryPool& pool, uint32_t index) = 0;
    virtual void end_query(QueryPool& pool, uint32_t index) = 0;
    // Inside or outside a render pass, for a Timestamp pool (reset_queries first, as for the others).
    virtual void write_timestamp(QueryPool& pool, uint32_t index) = 0;
    // Outside a render pass.
    virtual void reset_queries(QueryPool& pool, uint32_t first, uint32_t count) = 0;

    // Outside a render pass: compute. Groups of the shader's local size; counts within the device's limits.
    virtual void bind_compute_pipeline(const ComputePipeline& pipeline) = 0;
    virtual void dispatch(uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1) = 0;
    // The group counts are read on the GPU from `args` (BufferUsageIndirect) at `offset` (a multiple of 4),
    // as written by earlier work: no CPU round trip.
    virtual void dispatch_indirect(const Buffer& args, uint64_t offset = 0) = 0;
    // Outside a render pass: sets `bytes` (a multiple of 4; 0: to the end) from `offset` to copies of `value`.
    virtual void fill_buffer(Buffer& buffer, uint64_t offset, uint64_t bytes, uint32_t value) = 0;
};

// The public message types (nlbt/result.hpp), for the backends.
using nlbt::MessageCallback;
using nlbt::MessageSeverity;

// What a device can do beyond the interface's baseline, asked once at creation (instead of probing or
// matching device names).
struct DeviceFeatures {
    bool compute = false;                // compute pipelines, dispatch, dispatch_indirect, fill_buffer
    bool vertex_storage_writes = false;  // vertex shaders may write storage buffers (and use atomics)
    bool fragment_storage_writes = false;
    bool int64_atomics = false;        // 64-bit atomics on storage buffers
    bool multi_draw_indirect = false;  // draw_indirect with max_draws > 1
    bool draw_indirect_count = false;  // draw_indirect with a GPU-written draw count
    bool timestamps = false;           // QueryType::Timestamp and write_timestamp
    // The device is a CPU (a software rasterizer such as llvmpipe or lavapipe): its vertex stage is slow
    // and single-threaded, compute and fragments use every core.
    bool software = false;
    uint32_t max_compute_groups_x = 0;  // largest dispatch in x
};

struct DeviceInfo {
    BackendType backend = BackendType::Vulkan;
    std::string device_name;    // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string api_version;    // e.g. "Vulkan 1.3.230" or "OpenGL 4.5 (Core Profile) Mesa 22.3.6"
    bool spirv_shaders = true;  // GL: false when the driver's own GLSL compiler is used
    uint32_t max_texture_size = 0;
    // The largest range of one storage buffer binding a shader may see (Vulkan maxStorageBufferRange, GL
    // GL_MAX_SHADER_STORAGE_BLOCK_SIZE); passes keep each storage buffer within it.
    uint64_t max_storage_buffer_range = 0;
    bool owns_context = true;  // false when created over an application's own GPU objects
    DeviceFeatures features;
};

using Fence = uint64_t;

// GPU data on its way to the CPU without a wait (Device::read_buffer_later, read_queries_later). 0: none.
using Readback = uint64_t;

class Device {
public:
    virtual ~Device() = default;

    virtual const DeviceInfo& info() const = 0;

    virtual Result<std::unique_ptr<Buffer>> create_buffer(const BufferDesc& desc) = 0;
    virtual Result<std::unique_ptr<Texture>> create_texture(const TextureDesc& desc) = 0;
    virtual Result<std::unique_ptr<Sampler>> create_sampler(const SamplerDesc& desc) = 0;
    // A compile error names the shader file and line, as glslang reports them.
    virtual Result<std::unique_ptr<Shader>> create_shader(const ShaderDesc& desc) = 0;
    virtual Result<std::unique_ptr<Pipeline>> create_pipeline(const GraphicsPipelineDesc& desc) = 0;
    // Needs features.compute.
    virtual Result<std::unique_ptr<ComputePipeline>> create_compute_pipeline(const ComputePipelineDesc& desc) = 0;
    virtual Result<std::unique_ptr<QueryPool>> create_query_pool(const QueryPoolDesc& desc) = 0;

    // Uploads happen in order with submitted work: the data is visible to work submitted afterwards.
    virtual void write_buffer(Buffer& buffer, uint64_t offset, const void* data, uint64_t bytes) = 0;
    // Whole texture, tightly packed rows, row 0 first.
    virtual void write_texture(Texture& texture, const void* data) = 0;

    virtual std::unique_ptr<CommandList> create_command_list() = 0;
    virtual Fence submit(CommandList& commands) = 0;  // the list is spent; create a new one
    virtual void wait(Fence fence) = 0;
    virtual void wait_idle() = 0;

    // Synchronous readback (waits for all submitted work). Rows of `rect` from its top, tightly packed.
    virtual void read_texture(const Texture& texture, const Rect& rect, void* out) = 0;
    virtual void read_buffer(const Buffer& buffer, uint64_t offset, uint64_t bytes, void* out) = 0;
    // Waits for the results; `out` gets `count` values.
    virtual void read_queries(QueryPool& pool, uint32_t first, uint32_t count, uint64_t* out) = 0;

    // Deferred readbacks, for statistics read frames later: the copy is recorded in order with the work submitted
    // so far (it sees all of it) and nothing waits. take_readback hands the bytes to `out` once the GPU has done that
    // copy: without `wait` it returns false while it has not (ask again later; the device submits what it holds back
    // so that it will), with `wait` it blocks until then (a counted wait if it had to). Each readback is taken once;
    // drop_readback forgets one that will not be. Over an application's command buffer (the Vulkan backend's
    // external recording) the readback completes once the application's submission has.
    virtual Readback read_buffer_later(const Buffer& buffer, uint64_t offset, uint64_t bytes) = 0;
    // `count` 64-bit results of queries ended in submitted lists (timestamps in nanoseconds, as read_queries).
    virtual Readback read_queries_later(QueryPool& pool, uint32_t first, uint32_t count) = 0;
    virtual bool take_readback(Readback readback, void* out, bool wait) = 0;
    virtual void drop_readback(Readback readback) = 0;

    // How many times so far the CPU blocked on the GPU: waits for work not yet finished, and readbacks (GL cannot
    // tell whether a readback had to wait: each counts). The embedding API reports it per frame (FrameResult).
    virtual uint64_t cpu_waits() const = 0;
};

}  // namespace nlbt::gpu
