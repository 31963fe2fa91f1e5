// Conformance of every backend's compute: dispatch, indirect dispatch from GPU-written arguments,
// atomics, fills, and ordering between dispatches and draws (run once per backend, as test_device).
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <numeric>
#include <thread>
#include <vector>

using namespace nlbt;
using namespace nlbt::gpu;

namespace {

std::unique_ptr<ComputePipeline> compute_pipeline(Device& device, const char* name, const char* source,
                                                  std::vector<BindingDesc> bindings, uint32_t push_bytes = 0) {
    auto shader = device.create_shader({ShaderStage::Compute, name, source});
    REQUIRE_MESSAGE(shader.has_value(), (shader ? std::string() : shader.error().message));
    auto pipeline = device.create_compute_pipeline({shader->get(), std::move(bindings), push_bytes, name});
    REQUIRE_MESSAGE(pipeline.has_value(), (pipeline ? std::string() : pipeline.error().message));
    return std::move(pipeline).value();
}

std::unique_ptr<Buffer> buffer(Device& device, uint64_t bytes, uint32_t usage = BufferUsageStorage) {
    auto b = device.create_buffer({bytes, usage, "compute test"});
    REQUIRE(b.has_value());
    return std::move(b).value();
}

// Appends the odd inputs to a list (atomic counter) and writes the indirect arguments for the next pass.
const char* kAppend = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(0)) readonly buffer In { uint values[]; };
layout(std430, NLBT_SET_BINDING(1)) buffer List { uint count; uint items[]; };
layout(std430, NLBT_SET_BINDING(2)) buffer Args { uint groups[3]; };
NLBT_PUSH_CONSTANTS Push { uvec4 n; } push;
void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.n.x || (values[i] & 1u) == 0u) return;
    const uint at = atomicAdd(count, 1u);
    items[at] = values[i];
    atomicMax(groups[0], at / 64u + 1u);
}
)";

// One invocation per listed item: sums them (atomics) and counts the invocations that ran.
const char* kSum = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(1)) readonly buffer List { uint count; uint items[]; };
layout(std430, NLBT_SET_BINDING(3)) buffer Result { uint sum; uint invocations; uint minimum; };
void main() {
    atomicAdd(invocations, 1u);
    const uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    atomicAdd(sum, items[i]);
    atomicMin(minimum, items[i]);
}
)";

}  // namespace

TEST_CASE("compute: a dispatch appends, an indirect dispatch sized on the GPU consumes, fills reset") {
    auto device = test::create_test_device();
    REQUIRE(device->info().features.compute);
    auto append = compute_pipeline(
        *device, "append.comp", kAppend,
        {{0, BindingType::StorageBuffer}, {1, BindingType::StorageBuffer}, {2, BindingType::StorageBuffer}}, 16);
    auto sum =
        compute_pipeline(*device, "sum.comp", kSum, {{1, BindingType::StorageBuffer}, {3, BindingType::StorageBuffer}});
    constexpr uint32_t kCount = 1000;
    std::vector<uint32_t> values(kCount);
    std::iota(values.begin(), values.end(), 1u);
    auto in = buffer(*device, kCount * 4);
    auto list = buffer(*device, (kCount + 1) * 4);
    auto args = buffer(*device, sizeof(DispatchIndirectArgs), BufferUsageStorage | BufferUsageIndirect);
    auto result = buffer(*device, 16);
    device->write_buffer(*in, 0, values.data(), kCount * 4);

    for (int round = 0; round < 2; ++round) {  // the second round proves the fills reset everything
        auto cl = device->create_command_list();
        cl->fill_buffer(*list, 0, 4, 0u);
        const DispatchIndirectArgs zero{0, 1, 1};
        device->write_buffer(*args, 0, &zero, sizeof zero);
        cl->fill_buffer(*result, 0, 8, 0u);
        cl->fill_buffer(*result, 8, 4, 0xffffffffu);
        cl->bind_compute_pipeline(*append);
        cl->bind_buffer(0, *in);
        cl->bind_buffer(1, *list);
        cl->bind_buffer(2, *args);
        const uint32_t push[4] = {kCount, 0, 0, 0};
        cl->push_constants(push, sizeof push);
        cl->dispatch((kCount + 63) / 64);
        cl->bind_compute_pipeline(*sum);
        cl->bind_buffer(1, *list);
        cl->bind_buffer(3, *result);
        cl->dispatch_indirect(*args, 0);
        device->wait(device->submit(*cl));

        uint32_t r[3] = {};
        device->read_buffer(*result, 0, sizeof r, r);
        CHECK(r[0] == 250000u);  // 1 + 3 + ... + 999
        CHECK(r[1] == 512u);     // ceil(500 / 64) = 8 groups of 64: the count came from the GPU
        CHECK(r[2] == 1u);
        DispatchIndirectArgs a;
        device->read_buffer(*args, 0, sizeof a, &a);
        CHECK(a.x == 8u);
        CHECK(a.y == 1u);
    }
}

TEST_CASE("compute: a draw reads what a dispatch wrote, and a dispatch reads what a draw's fragments wrote") {
    auto device = test::create_test_device();
    // Dispatch writes NDC positions of a full-screen triangle; the draw's fragments count themselves into
    // a buffer; a second dispatch copies the count. All in one submission: ordering is the backend's job.
    const char* make = R"(#version 450
layout(local_size_x = 4) in;
layout(std430, NLBT_SET_BINDING(1)) buffer Positions { vec4 positions[]; };
void main() {
    const vec2 p[3] = vec2[3](vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));
    if (gl_GlobalInvocationID.x < 3u) positions[gl_GlobalInvocationID.x] = vec4(p[gl_GlobalInvocationID.x], 0.0, 1.0);
}
)";
    const char* vert = R"(#version 450
layout(std430, NLBT_SET_BINDING(1)) readonly buffer Positions { vec4 positions[]; };
void main() { gl_Position = positions[uint(NLBT_VERTEX_INDEX)]; }
)";
    const char* frag = R"(#version 450
layout(std430, NLBT_SET_BINDING(2)) buffer Counter { uint fragments; };
layout(location = 0) out vec4 out_color;
void main() { atomicAdd(fragments, 1u); out_color = vec4(1.0); }
)";
    const char* copy = R"(#version 450
layout(local_size_x = 1) in;
layout(std430, NLBT_SET_BINDING(2)) readonly buffer Counter { uint fragments; };
layout(std430, NLBT_SET_BINDING(3)) buffer Copy { uint copied; };
void main() { copied = fragments; }
)";
    auto maker = compute_pipeline(*device, "make.comp", make, {{1, BindingType::StorageBuffer}});
    auto copier = compute_pipeline(*device, "copy.comp", copy,
                                   {{2, BindingType::StorageBuffer}, {3, BindingType::StorageBuffer}});
    auto vs = device->create_shader({ShaderStage::Vertex, "pos.vert", vert});
    auto fs = device->create_shader({ShaderStage::Fragment, "count.frag", frag});
    REQUIRE(vs.has_value());
    REQUIRE_MESSAGE(fs.has_value(), (fs ? std::string() : fs.error().message));
    GraphicsPipelineDesc pd;
    pd.vertex = vs->get();
    pd.fragment = fs->get();
    pd.bindings = {{1, BindingType::StorageBuffer}, {2, BindingType::StorageBuffer}};
    pd.color_formats = {Format::RGBA8Unorm};
    auto draw = device->create_pipeline(pd);
    REQUIRE_MESSAGE(draw.has_value(), (draw ? std::string() : draw.error().message));
    auto target = device->create_texture({32, 16, Format::RGBA8Unorm, TextureUsageColorTarget, "target"});
    REQUIRE(target.has_value());
    auto positions = buffer(*device, 3 * 16);
    auto counter = buffer(*device, 4);
    auto copied = buffer(*device, 4);

    auto cl = device->create_command_list();
    cl->fill_buffer(*counter, 0, 0, 0u);
    cl->fill_buffer(*positions, 0, 0, 0u);
    cl->bind_compute_pipeline(*maker);
    cl->bind_buffer(1, *positions);
    cl->dispatch(1);
    RenderPassDesc rp;
    rp.colors = {{target->get(), LoadOp::Clear}};
    cl->begin_render_pass(rp);
    cl->bind_pipeline(**draw);
    cl->bind_buffer(1, *positions);
    cl->bind_buffer(2, *counter);
    cl->draw(3);
    cl->end_render_pass();
    cl->bind_compute_pipeline(*copier);
    cl->bind_buffer(2, *counter);
    cl->bind_buffer(3, *copied);
    cl->dispatch(1);
    device->wait(device->submit(*cl));
    uint32_t n = 0;
    device->read_buffer(*copied, 0, 4, &n);
    CHECK(n == 32u * 16u);
}

TEST_CASE("compute: a pipeline whose shader uses an undeclared slot is an error naming it") {
    auto device = test::create_test_device();
    auto shader = device->create_shader({ShaderStage::Compute, "append.comp", kAppend});
    REQUIRE(shader.has_value());
    auto pipeline =
        device->create_compute_pipeline({shader->get(), {{0, BindingType::StorageBuffer}}, 16, "missing slots"});
    REQUIRE_FALSE(pipeline.has_value());
    CHECK(pipeline.error().message.find("slot") != std::string::npos);
}

namespace {

// A quad per 8-pixel column k of a 32×8 target, from vertex indices 6k .. 6k + 5.
const char* kColumnVert = R"(#version 450
void main() {
    const uint v = uint(NLBT_VERTEX_INDEX);
    const uint k = v / 6u, c = v % 6u;
    const vec2 corner[6] = vec2[6](vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(1.0, 1.0), vec2(0.0, 0.0), vec2(1.0, 1.0),
                                   vec2(0.0, 1.0));
    const vec2 p = corner[c];
    gl_Position = vec4(-1.0 + 0.5 * (float(k) + p.x), -1.0 + 2.0 * p.y, 0.5, 1.0);
}
)";
const char* kWhiteFrag = R"(#version 450
layout(location = 0) out vec4 out_color;
void main() { out_color = vec4(1.0); }
)";

// Writes the arguments of four column draws (plain and indexed) and a draw count of 2.
const char* kWriteArgs = R"(#version 450
layout(local_size_x = 4) in;
layout(std430, NLBT_SET_BINDING(0)) buffer Args { uvec4 draws[4]; };
layout(std430, NLBT_SET_BINDING(1)) buffer Indexed { uint indexed[20]; };
layout(std430, NLBT_SET_BINDING(2)) buffer Count { uint count; };
void main() {
    const uint k = gl_LocalInvocationID.x;
    draws[k] = uvec4(6u, 1u, 6u * k, 0u);  // vertex count, instances, first vertex, first instance
    indexed[5u * k] = 6u;                   // index count
    indexed[5u * k + 1u] = 1u;              // instances
    indexed[5u * k + 2u] = 6u * k;          // first index
    indexed[5u * k + 3u] = 0u;              // vertex offset
    indexed[5u * k + 4u] = 0u;              // first instance
    if (k == 0u) count = 2u;
}
)";

// The column quads in white (the shaders live as long as the pipeline).
struct ColumnPipeline {
    std::unique_ptr<Shader> vs, fs;
    std::unique_ptr<Pipeline> pipeline;
};

ColumnPipeline column_pipeline(Device& device) {
    ColumnPipeline out;
    auto vs = device.create_shader({ShaderStage::Vertex, "column.vert", kColumnVert});
    auto fs = device.create_shader({ShaderStage::Fragment, "white.frag", kWhiteFrag});
    REQUIRE(vs.has_value());
    REQUIRE(fs.has_value());
    out.vs = std::move(vs).value();
    out.fs = std::move(fs).value();
    GraphicsPipelineDesc pd;
    pd.vertex = out.vs.get();
    pd.fragment = out.fs.get();
    pd.color_formats = {Format::RGBA8Unorm};
    auto pipeline = device.create_pipeline(pd);
    REQUIRE_MESSAGE(pipeline.has_value(), (pipeline ? std::string() : pipeline.error().message));
    out.pipeline = std::move(pipeline).value();
    return out;
}

// Which of the four columns of a 32×8 RGBA8 target are white (checked on every pixel of the column).
std::vector<int> white_columns(Device& device, const Texture& target) {
    std::vector<uint8_t> px(32 * 8 * 4);
    device.read_texture(target, {0, 0, 32, 8}, px.data());
    std::vector<int> out;
    for (int k = 0; k < 4; ++k) {
        int white = 0;
        for (int y = 0; y < 8; ++y)
            for (int x = 8 * k; x < 8 * k + 8; ++x) white += px[size_t(y * 32 + x) * 4] == 255 ? 1 : 0;
        if (white == 64)
            out.push_back(k);
        else
            CHECK_MESSAGE(white == 0, "column ", k, " partly drawn: ", white, " of 64 pixels");
    }
    return out;
}

}  // namespace

TEST_CASE("draw_indirect: single, multi, indexed and GPU-counted draws from arguments a dispatch wrote") {
    auto device = test::create_test_device();
    const DeviceFeatures& f = device->info().features;
    auto writer = compute_pipeline(
        *device, "args.comp", kWriteArgs,
        {{0, BindingType::StorageBuffer}, {1, BindingType::StorageBuffer}, {2, BindingType::StorageBuffer}});
    const ColumnPipeline columns = column_pipeline(*device);
    const uint32_t indirect = BufferUsageStorage | BufferUsageIndirect;
    auto args = buffer(*device, 4 * sizeof(DrawIndirectArgs), indirect);
    auto indexed_args = buffer(*device, 4 * sizeof(DrawIndexedIndirectArgs), indirect);
    auto count = buffer(*device, 4, indirect);
    auto indices = buffer(*device, 24 * 4, BufferUsageIndex);
    std::vector<uint32_t> identity(24);
    std::iota(identity.begin(), identity.end(), 0u);
    device->write_buffer(*indices, 0, identity.data(), identity.size() * 4);

    struct Case {
        const char* name;
        IndirectDraw draw;
        bool needs_multi, needs_count;
        std::vector<int> expected;
    };
    const std::vector<Case> cases = {
        {"one draw, column 1", {args.get(), sizeof(DrawIndirectArgs), 1}, false, false, {1}},
        {"multi-draw of columns 2 and 3", {args.get(), 2 * sizeof(DrawIndirectArgs), 2}, true, false, {2, 3}},
        {"up to four draws, the GPU's count says 2", {args.get(), 0, 4, 0, count.get(), 0}, true, true, {0, 1}},
        {"indexed, column 3",
         {indexed_args.get(), 3 * sizeof(DrawIndexedIndirectArgs), 1, 0, nullptr, 0, true},
         false,
         false,
         {3}},
        {"indexed with a stride, columns 0 and 2",
         {indexed_args.get(), 0, 2, 2 * sizeof(DrawIndexedIndirectArgs), nullptr, 0, true},
         true,
         false,
         {0, 2}},
        {"indexed, GPU-counted", {indexed_args.get(), 0, 4, 0, count.get(), 0, true}, true, true, {0, 1}},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        if ((c.needs_multi && !f.multi_draw_indirect) || (c.needs_count && !f.draw_indirect_count)) {
            MESSAGE("skipped: the device lacks the feature");
            continue;
        }
        auto target = device->create_texture({32, 8, Format::RGBA8Unorm, TextureUsageColorTarget, "indirect target"});
        REQUIRE(target.has_value());
        auto cl = device->create_command_list();
        cl->fill_buffer(*args, 0, 0, 0u);
        cl->fill_buffer(*indexed_args, 0, 0, 0u);
        cl->fill_buffer(*count, 0, 0, 0u);
        cl->bind_compute_pipeline(*writer);
        cl->bind_buffer(0, *args);
        cl->bind_buffer(1, *indexed_args);
        cl->bind_buffer(2, *count);
        cl->dispatch(1);
        RenderPassDesc rp;
        rp.colors = {{target->get(), LoadOp::Clear}};
        cl->begin_render_pass(rp);
        cl->bind_pipeline(*columns.pipeline);
        if (c.draw.indexed) cl->bind_index_buffer(*indices);
        cl->draw_indirect(c.draw);
        cl->end_render_pass();
        device->wait(device->submit(*cl));
        CHECK(white_columns(*device, **target) == c.expected);
    }
}

TEST_CASE("timestamps: GPU times around work, in and outside render passes, in order and in nanoseconds") {
    auto device = test::create_test_device();
    if (!device->info().features.timestamps) {
        MESSAGE("skipped: " << device->info().device_name << " has no timestamps");
        return;
    }
    // Enough work to take a measurable time: 1M invocations of a short loop.
    const char* busy = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(0)) buffer Out { float values[]; };
void main() {
    float x = float(gl_GlobalInvocationID.x);
    for (int i = 0; i < 64; ++i) x = sin(x) * 1.0001 + 0.5;
    values[gl_GlobalInvocationID.x] = x;
}
)";
    auto work = compute_pipeline(*device, "busy.comp", busy, {{0, BindingType::StorageBuffer}});
    auto out = buffer(*device, (1u << 20) * 4);
    const ColumnPipeline columns = column_pipeline(*device);
    auto target = device->create_texture({32, 8, Format::RGBA8Unorm, TextureUsageColorTarget, "timestamp target"});
    REQUIRE(target.has_value());
    auto pool = device->create_query_pool({QueryType::Timestamp, 3});
    REQUIRE_MESSAGE(pool.has_value(), (pool ? std::string() : pool.error().message));

    auto cl = device->create_command_list();
    cl->reset_queries(**pool, 0, 3);
    cl->write_timestamp(**pool, 0);
    cl->bind_compute_pipeline(*work);
    cl->bind_buffer(0, *out);
    cl->dispatch((1u << 20) / 64);
    RenderPassDesc rp;
    rp.colors = {{target->get(), LoadOp::Clear}};
    cl->begin_render_pass(rp);
    cl->bind_pipeline(*columns.pipeline);
    cl->draw(24);
    cl->write_timestamp(**pool, 1);
    cl->end_render_pass();
    cl->write_timestamp(**pool, 2);
    const auto start = std::chrono::steady_clock::now();
    device->wait(device->submit(*cl));
    const double wall_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    uint64_t t[3] = {};
    device->read_queries(**pool, 0, 3, t);
    CHECK(t[0] > 0u);
    CHECK(t[0] <= t[1]);
    CHECK(t[1] <= t[2]);
    const double gpu_ns = double(t[2] - t[0]);
    MESSAGE("GPU time of the dispatch and the pass: " << gpu_ns / 1e6 << " ms (CPU wall for submit and wait: "
                                                      << wall_ns / 1e6 << " ms)");
    CHECK(gpu_ns > 0.0);
    // The same clock rate as the CPU's (nanoseconds): the GPU cannot take longer than the submission took, and
    // 1M invocations cannot take under a microsecond.
    CHECK(gpu_ns <= wall_ns * 1.05 + 1e6);
    CHECK(gpu_ns > 1e3);
    CHECK(white_columns(*device, **target) == std::vector<int>{0, 1, 2, 3});
}

TEST_CASE("deferred readbacks: buffers and queries come back without a wait, in order with the work before them") {
    auto device = test::create_test_device();
    const char* busy = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(0)) buffer Out { uint values[]; };
NLBT_PUSH_CONSTANTS Push { uvec4 add; } push;
void main() {
    float x = float(gl_GlobalInvocationID.x);
    for (int i = 0; i < 256; ++i) x = sin(x) * 1.0001 + 0.5;
    values[gl_GlobalInvocationID.x] = gl_GlobalInvocationID.x + push.add.x + (x > 100.0 ? 1u : 0u);
}
)";
    auto work = compute_pipeline(*device, "busy.comp", busy, {{0, BindingType::StorageBuffer}}, 16);
    const uint32_t n = 1u << 20;
    auto out = buffer(*device, n * 4);
    std::unique_ptr<QueryPool> stamps;
    if (device->info().features.timestamps) {
        auto pool = device->create_query_pool({QueryType::Timestamp, 2});
        REQUIRE(pool.has_value());
        stamps = std::move(pool).value();
    }
    const uint64_t waits0 = device->cpu_waits();
    // Two rounds into the same buffer: each readback sees the round recorded before it, not the later one.
    std::vector<Readback> reads, times;
    for (uint32_t round = 0; round < 2; ++round) {
        auto cl = device->create_command_list();
        if (stamps) {
            cl->reset_queries(*stamps, 0, 2);
            cl->write_timestamp(*stamps, 0);
        }
        cl->bind_compute_pipeline(*work);
        cl->bind_buffer(0, *out);
        const uint32_t push[4] = {round * 1000u, 0, 0, 0};
        cl->push_constants(push, sizeof push);
        cl->dispatch(n / 64);
        if (stamps) cl->write_timestamp(*stamps, 1);
        device->submit(*cl);
        reads.push_back(device->read_buffer_later(*out, 4 * 10, 8));
        if (stamps) times.push_back(device->read_queries_later(*stamps, 0, 2));
        CHECK(reads.back() != 0);
    }
    CHECK(device->cpu_waits() == waits0);  // nothing above waited
    // Polled without waiting until they are there (the device submits what it held back).
    uint32_t values[2][2] = {};
    bool done[2] = {false, false};
    for (int tries = 0; tries < 20000 && !(done[0] && done[1]); ++tries) {
        for (int r = 0; r < 2; ++r)
            if (!done[r]) done[r] = device->take_readback(reads[size_t(r)], values[r], false);
        if (!(done[0] && done[1])) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    REQUIRE(done[0]);
    REQUIRE(done[1]);
    CHECK(device->cpu_waits() == waits0);
    CHECK(values[0][0] == 10u);
    CHECK(values[0][1] == 11u);
    CHECK(values[1][0] == 1010u);
    CHECK(values[1][1] == 1011u);
    for (Readback t : times) {
        uint64_t ns[2] = {};
        REQUIRE(device->take_readback(t, ns, true));
        CHECK(ns[0] > 0u);
        CHECK(ns[1] > ns[0]);
        CHECK(double(ns[1] - ns[0]) < 60e9);  // nanoseconds, not raw ticks of another period
    }
    // Taken once; a second take is an error message, not a crash.
    test::clear_device_messages();
    uint32_t again[2];
    CHECK_FALSE(device->take_readback(reads[0], again, false));
    CHECK(test::device_messages().size() == 1);
    // A dropped readback is forgotten.
    const Readback dropped = device->read_buffer_later(*out, 0, 4);
    device->drop_readback(dropped);
    CHECK_FALSE(device->take_readback(dropped, again, true));
    test::clear_device_messages();
}
