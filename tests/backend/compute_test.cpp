// Conformance of every backend's compute: dispatch, indirect dispatch from GPU-written arguments,
// atomics, fills, and ordering between dispatches and draws (run once per backend, as test_device).
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <numeric>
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
    auto append = compute_pipeline(*device, "append.comp", kAppend,
                                   {{0, BindingType::StorageBuffer}, {1, BindingType::StorageBuffer},
                                    {2, BindingType::StorageBuffer}},
                                   16);
    auto sum = compute_pipeline(*device, "sum.comp", kSum,
                                {{1, BindingType::StorageBuffer}, {3, BindingType::StorageBuffer}});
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
