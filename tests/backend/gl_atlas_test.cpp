// GL backend: many small passes into one atlas, sampling it (also from within), queries, storage writes, timings.
#include "gl_test_helpers.hpp"

#include <algorithm>
#include <chrono>

using namespace nlbt;
using namespace nlbt::test::gl;
using gpu::ShaderStage;

namespace {

constexpr uint32_t kColorTarget = gpu::TextureUsageSampled | gpu::TextureUsageColorTarget;

struct Programs {
    std::unique_ptr<gpu::Shader> pulled_vs, color_fs, fullscreen_vs, sample_fs;
    std::unique_ptr<gpu::Pipeline> color, sample;
    std::unique_ptr<gpu::Sampler> nearest;
    std::unique_ptr<gpu::Buffer> unit_quad;  // NDC [-0.5, 0.5]^2, white

    explicit Programs(gpu::Device& device) {
        pulled_vs = make_shader(device, ShaderStage::Vertex, "pulled.vert", kPulledVertex);
        color_fs = make_shader(device, ShaderStage::Fragment, "color.frag", kColorFragment);
        fullscreen_vs = make_shader(device, ShaderStage::Vertex, "fullscreen.vert", kFullscreenVertex);
        sample_fs = make_shader(device, ShaderStage::Fragment, "sample.frag", kSampleFragment);
        gpu::GraphicsPipelineDesc desc;
        desc.vertex = pulled_vs.get();
        desc.fragment = color_fs.get();
        desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
        desc.push_constant_bytes = 32;
        desc.color_formats = {gpu::Format::RGBA8Unorm};
        desc.debug_name = "atlas color";
        color = must(device.create_pipeline(desc));
        desc.vertex = fullscreen_vs.get();
        desc.fragment = sample_fs.get();
        desc.bindings = {{1, gpu::BindingType::SampledTexture}};
        desc.push_constant_bytes = 16;
        desc.debug_name = "atlas sample";
        sample = must(device.create_pipeline(desc));
        nearest = must(device.create_sampler({gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge,
                                              gpu::AddressMode::ClampToEdge}));
        const float white[4] = {1, 1, 1, 1};
        const auto v = quad(-0.5f, -0.5f, 0.5f, 0.5f, white);
        unit_quad = storage_buffer(device, v.data(), v.size() * sizeof(Vertex));
    }

    // One atlas region: cleared to `clear`, its middle half filled with `inner`.
    void region(gpu::CommandList& list, gpu::Texture& atlas, gpu::Rect area, const float clear[4],
                const float inner[4]) {
        gpu::RenderPassDesc pass;
        pass.colors = {{&atlas, gpu::LoadOp::Clear, {clear[0], clear[1], clear[2], clear[3]}}};
        pass.area = area;
        list.begin_render_pass(pass);
        list.bind_pipeline(*color);
        list.bind_buffer(0, *unit_quad);
        const float push[8] = {inner[0], inner[1], inner[2], inner[3], 0, 0, 0, 0};
        list.push_constants(push, sizeof push);
        list.draw(6);
        list.end_render_pass();
    }

    // Copies the part uv * scale + bias of `source` into `area` of `target`.
    void copy(gpu::CommandList& list, gpu::Texture& target, gpu::Rect area, const gpu::Texture& source,
              const float scale_bias[4]) {
        gpu::RenderPassDesc pass;
        pass.colors = {{&target, gpu::LoadOp::Load}};
        pass.area = area;
        list.begin_render_pass(pass);
        list.bind_pipeline(*sample);
        list.bind_texture(1, source, *nearest);
        list.push_constants(scale_bias, 16);
        list.draw(3);
        list.end_render_pass();
    }
};

const float kClears[4][4] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 0, 1}};
const float kInners[4][4] = {{0, 1, 1, 1}, {1, 0, 1, 1}, {1, 1, 1, 1}, {0, 0, 0, 1}};

uint8_t unorm(float v) {
    return uint8_t(v * 255.0f + 0.5f);
}

// The 128x128 atlas of four 64x64 regions as Programs::region draws them.
Image8 expected_atlas() {
    Image8 image(128, 128);
    for (int i = 0; i < 4; ++i) {
        const int x = (i % 2) * 64, y = (i / 2) * 64;
        const uint8_t c[4] = {unorm(kClears[i][0]), unorm(kClears[i][1]), unorm(kClears[i][2]), 255};
        const uint8_t d[4] = {unorm(kInners[i][0]), unorm(kInners[i][1]), unorm(kInners[i][2]), 255};
        fill_rect(image, x, y, x + 64, y + 64, c);
        fill_rect(image, x + 16, y + 16, x + 48, y + 48, d);
    }
    return image;
}

gpu::Rect region_rect(int i) {
    return {(i % 2) * 64, (i / 2) * 64, 64, 64};
}

}  // namespace

TEST_CASE("gl: four passes into regions of one atlas, then sampled by a later pass") {
    auto device = make_gl_device();
    Programs programs(*device);
    auto atlas = must(device->create_texture({128, 128, gpu::Format::RGBA8Unorm, kColorTarget, "atlas"}));
    auto copy = must(device->create_texture({128, 128, gpu::Format::RGBA8Unorm, kColorTarget, "copy"}));

    auto list = device->create_command_list();
    for (int i = 0; i < 4; ++i) programs.region(*list, *atlas, region_rect(i), kClears[i], kInners[i]);
    const float whole[4] = {1, 1, 0, 0};
    programs.copy(*list, *copy, {}, *atlas, whole);
    device->wait(device->submit(*list));

    const Image8 expected = expected_atlas();
    CHECK(test::expect_images_close("gl_atlas", read_rgba8(*device, *atlas), expected, 0, 0.0));
    CHECK(test::expect_images_close("gl_atlas_sampled", read_rgba8(*device, *copy), expected, 0, 0.0));
    test::check_no_messages();
}

TEST_CASE("gl: a pass samples one atlas region while rendering another (texture barrier)") {
    auto device = make_gl_device();
    Programs programs(*device);
    auto atlas = must(device->create_texture({128, 128, gpu::Format::RGBA8Unorm, kColorTarget, "atlas"}));
    auto list = device->create_command_list();
    for (int i = 0; i < 4; ++i) programs.region(*list, *atlas, region_rect(i), kClears[i], kInners[i]);
    const float region0[4] = {0.5f, 0.5f, 0, 0};
    programs.copy(*list, *atlas, region_rect(3), *atlas, region0);
    device->wait(device->submit(*list));

    Image8 expected = expected_atlas();
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) std::memcpy(expected.pixel(64 + x, 64 + y), expected.pixel(x, y), 4);
    CHECK(test::expect_images_close("gl_atlas_feedback", read_rgba8(*device, *atlas), expected, 0, 0.0));
    test::check_no_messages();
}

TEST_CASE("gl: occlusion queries count a known rectangle exactly, invocation queries to the 4x4 block") {
    auto device = make_gl_device();
    Programs programs(*device);
    auto color = must(device->create_texture({64, 64, gpu::Format::RGBA8Unorm, kColorTarget, "color"}));
    auto depth = must(device->create_texture({64, 64, gpu::Format::D32Float, gpu::TextureUsageDepthTarget, "depth"}));
    gpu::GraphicsPipelineDesc desc = programs.color->desc();
    desc.has_depth = desc.depth_test = desc.depth_write = true;
    desc.depth_compare = gpu::CompareOp::Less;
    auto pipeline = must(device->create_pipeline(desc));
    auto occlusion = must(device->create_query_pool({gpu::QueryType::Occlusion, 2}));
    auto invocations = must(device->create_query_pool({gpu::QueryType::FragmentInvocations, 2}));

    // One triangle over the whole target per depth; the scissor cuts the rectangles out of it, so that
    // no 4x4 block is partly covered (llvmpipe counts the invocations of such blocks whole).
    std::vector<Vertex> v;
    for (float z : {0.2f, 0.6f, 0.1f}) {
        v.push_back({{-1, -1, z, 1}, {1, 1, 1, 1}});
        v.push_back({{-1, 3, z, 1}, {1, 1, 1, 1}});
        v.push_back({{3, -1, z, 1}, {1, 1, 1, 1}});
    }
    auto vbuf = storage_buffer(*device, v.data(), v.size() * sizeof(Vertex));

    auto list = device->create_command_list();
    list->reset_queries(*occlusion, 0, 2);
    list->reset_queries(*invocations, 0, 2);
    gpu::RenderPassDesc pass;
    pass.colors = {{color.get(), gpu::LoadOp::Clear}};
    pass.depth = depth.get();
    list->begin_render_pass(pass);
    list->bind_pipeline(*pipeline);
    list->bind_buffer(0, *vbuf);
    const float push[8] = {1, 1, 1, 1, 0, 0, 0, 0};
    list->push_constants(push, sizeof push);
    list->set_scissor({0, 0, 32, 64});  // the left half, in front at depth 0.2
    list->draw(3, 1, 0);
    list->set_scissor({16, 16, 32, 32});
    for (uint32_t q = 0; q < 2; ++q) {  // depth 0.6 (its left half hidden), then 0.1 (in front)
        list->begin_query(*occlusion, q);
        list->begin_query(*invocations, q);
        list->draw(3, 1, 3 + 3 * q);
        list->end_query(*invocations, q);
        list->end_query(*occlusion, q);
    }
    list->end_render_pass();
    device->submit(*list);

    uint64_t samples[2] = {}, shaded[2] = {};
    device->read_queries(*occlusion, 0, 2, samples);
    device->read_queries(*invocations, 0, 2, shaded);
    CHECK(samples[0] == 16 * 32);
    CHECK(samples[1] == 32 * 32);
    // Invocations are counted per shaded 4x4 block: llvmpipe adds one empty block column at the
    // right edge (w*h + 4*h for every scissored rectangle); a driver may add no more than that.
    MESSAGE("fragment invocations of the 32x32 rectangle: " << shaded[1] << ", of the half-hidden one: " << shaded[0]);
    CHECK(shaded[1] >= 32 * 32);
    CHECK(shaded[1] <= 32 * 32 + 4 * 32);
    CHECK(shaded[0] >= 16 * 32);  // 512 with early depth testing, 1024 (+ blocks) without
    CHECK(shaded[0] <= shaded[1]);
    test::check_no_messages();
}

TEST_CASE("gl: fragment shader storage writes are visible to read_buffer") {
    auto device = make_gl_device();
    Programs programs(*device);
    auto fs = make_shader(*device, ShaderStage::Fragment, "count.frag", R"(#version 450
layout(std430, NLBT_SET_BINDING(2)) buffer Counter { uint fragments; };
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() { atomicAdd(fragments, 1u); o_color = v_color; }
)");
    gpu::GraphicsPipelineDesc desc = programs.color->desc();
    desc.fragment = fs.get();
    desc.bindings.push_back({2, gpu::BindingType::StorageBuffer});
    auto pipeline = must(device->create_pipeline(desc));
    const uint32_t zero = 0;
    auto counter = storage_buffer(*device, &zero, 4);
    auto target = must(device->create_texture({64, 64, gpu::Format::RGBA8Unorm, kColorTarget, "target"}));

    auto list = device->create_command_list();
    for (int pass_index = 0; pass_index < 2; ++pass_index) {
        gpu::RenderPassDesc pass;
        pass.colors = {{target.get(), gpu::LoadOp::Clear}};
        list->begin_render_pass(pass);
        list->bind_pipeline(*pipeline);
        list->bind_buffer(0, *programs.unit_quad);
        list->bind_buffer(2, *counter);
        const float push[8] = {1, 1, 1, 1, 0, 0, 0, 0};
        list->push_constants(push, sizeof push);
        list->draw(6);
        list->end_render_pass();
    }
    device->wait(device->submit(*list));
    uint32_t fragments = 0;
    device->read_buffer(*counter, 0, 4, &fragments);
    CHECK(fragments == 2 * 32 * 32);
    test::check_no_messages();
}

TEST_CASE("gl: timings of device creation and 1000 tiny passes into a 1024^2 atlas") {
    using Clock = std::chrono::steady_clock;
    auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
    // The first device of a process also loads the driver; later ones show the device's own cost.
    for (const char* which : {"first", "second"}) {
        const auto t0 = Clock::now();
        auto device = make_gl_device();
        const auto t1 = Clock::now();
        device.reset();
        MESSAGE(std::string(which) << " GL device in this process: creation " << ms(t1 - t0) << " ms, destruction "
                                   << ms(Clock::now() - t1) << " ms");
    }
    auto device = make_gl_device();
    Programs programs(*device);
    auto atlas = must(device->create_texture({1024, 1024, gpu::Format::RGBA8Unorm, kColorTarget, "big atlas"}));
    // 32x32 regions, row-major; pass i clears region i to grey i and fills its middle with colour i.
    auto grey = [](int i) { return float(i % 251) / 255.0f; };
    auto run = [&](int passes, bool submit_each) {
        const auto t0 = Clock::now();
        auto list = device->create_command_list();
        for (int i = 0; i < passes; ++i) {
            const float clear[4] = {grey(i), grey(i), grey(i), 1};
            const float inner[4] = {float(i % 2), float(i % 3 == 0), float(i % 5 == 0), 1};
            programs.region(*list, *atlas, {(i % 32) * 32, (i / 32) * 32, 32, 32}, clear, inner);
            if (submit_each) {
                device->submit(*list);
                list = device->create_command_list();
            }
        }
        device->wait(device->submit(*list));
        return ms(Clock::now() - t0);
    };
    run(32, false);  // warm-up: shader variants, first framebuffer
    double one_list = 1e30, each = 1e30;
    for (int repeat = 0; repeat < 3; ++repeat) {  // the best of three: the machine is shared
        one_list = std::min(one_list, run(1000, false));
        each = std::min(each, run(1000, true));
    }
    MESSAGE("1000 passes (clear + draw) into 32x32 regions of a 1024^2 atlas: "
            << one_list << " ms in one submission, " << each << " ms submitting each pass (best of 3)");
    for (int i : {0, 1, 517, 999}) {
        uint8_t region[32 * 32 * 4];
        device->read_texture(*atlas, {(i % 32) * 32, (i / 32) * 32, 32, 32}, region);
        CAPTURE(i);
        CHECK(int(region[0]) == int(unorm(grey(i))));      // corner: the clear
        const uint8_t* mid = region + (16 * 32 + 16) * 4;  // middle: the quad
        CHECK(int(mid[0]) == (i % 2) * 255);
        CHECK(int(mid[1]) == (i % 3 == 0) * 255);
        CHECK(int(mid[2]) == (i % 5 == 0) * 255);
    }
    CHECK(one_list < 10000.0);
    test::check_no_messages();
}
