// The Vulkan backend's core use case: many small passes into regions of one atlas, then sampling it;
// and exact query counts. Also times device creation and 1000 tiny passes into a 1024² atlas.
#include "test_support.hpp"
#include "vulkan_test_kit.hpp"

#include <doctest/doctest.h>

#include <chrono>

using namespace nlbt;
using namespace nlbt::test::vulkan_kit;
using gpu::Format;
using gpu::ShaderStage;

namespace {

struct Quadrant {
    gpu::Rect rect;
    float clear[4];
    float fill[4];
};

// Clears `q.rect` of the atlas and fills the upper-left half of it with a triangle.
void draw_region(gpu::CommandList& list, gpu::Texture& atlas, const gpu::Pipeline& pipe, const Quadrant& q) {
    gpu::RenderPassDesc pass;
    pass.colors = {{&atlas, gpu::LoadOp::Clear, {q.clear[0], q.clear[1], q.clear[2], q.clear[3]}}};
    pass.area = q.rect;
    list.begin_render_pass(pass);
    list.bind_pipeline(pipe);
    list.set_viewport({float(q.rect.x), float(q.rect.y), float(q.rect.width), float(q.rect.height)});
    const Push push{{q.fill[0], q.fill[1], q.fill[2], q.fill[3]}, {0.5f}};
    list.push_constants(&push, sizeof(push));
    // The full-screen triangle covers the viewport; a scissor keeps it to the upper half of the region.
    list.set_scissor({q.rect.x, q.rect.y, q.rect.width, q.rect.height / 2});
    list.draw(3);
    list.end_render_pass();
}

std::array<int, 4> to8(const float c[4]) {
    return {int(c[0] * 255 + 0.5f), int(c[1] * 255 + 0.5f), int(c[2] * 255 + 0.5f), int(c[3] * 255 + 0.5f)};
}

}  // namespace

TEST_CASE("vulkan: four passes into regions of one atlas, then sampled; twice, so layouts go back and forth") {
    test::clear_device_messages();
    auto device = test::create_test_device();
    REQUIRE(device);
    auto vert = shader(*device, ShaderStage::Vertex, "fullscreen.vert", kFullscreenVert);
    auto uv_vert = shader(*device, ShaderStage::Vertex, "fullscreen_uv.vert", kFullscreenUvVert);
    auto color = shader(*device, ShaderStage::Fragment, "color.frag", kColorFrag);
    auto sample = shader(*device, ShaderStage::Fragment, "sample.frag", kSampleFrag);
    auto fill = pipeline(*device, fullscreen_color(*vert, *color, false));
    auto sample_desc = fullscreen_color(*uv_vert, *sample, false);
    sample_desc.bindings = {{1, gpu::BindingType::SampledTexture}};
    auto show = pipeline(*device, sample_desc);
    auto sampler = device->create_sampler(
        {gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge, gpu::AddressMode::ClampToEdge});
    REQUIRE(sampler.has_value());

    auto atlas = texture(*device, 128, 128, Format::RGBA8Unorm, gpu::TextureUsageColorTarget | gpu::TextureUsageSampled,
                         "atlas");
    auto view = texture(*device, 64, 64, Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "view");
    const Quadrant quads[4] = {
        {{0, 0, 64, 64}, {1, 0, 0, 1}, {0, 1, 1, 1}},
        {{64, 0, 64, 64}, {0, 1, 0, 1}, {1, 0, 1, 1}},
        {{0, 64, 64, 64}, {0, 0, 1, 1}, {1, 1, 0, 1}},
        {{64, 64, 64, 64}, {1, 1, 1, 1}, {0, 0, 0, 1}},
    };
    for (int round = 0; round < 2; ++round) {
        auto list = device->create_command_list();
        for (int i = 0; i < 4; ++i) {
            Quadrant q = quads[(i + round) % 4];
            q.rect = quads[i].rect;
            draw_region(*list, *atlas, *fill, q);
        }
        gpu::RenderPassDesc pass;
        pass.colors = {{view.get(), gpu::LoadOp::DontCare}};
        list->begin_render_pass(pass);
        list->bind_pipeline(*show);
        list->bind_texture(1, *atlas, **sampler);
        const Push push{{}, {0.5f}};
        list->push_constants(&push, sizeof(push));
        list->draw(3);
        list->end_render_pass();
        device->submit(*list);

        const auto rgba = read_rgba8(*device, *view);
        Image8 picture(64, 64);
        picture.rgba = rgba;
        (void)write_png(test::artifact_dir() + "/vulkan_atlas_view" + std::to_string(round) + ".png", picture);
        for (int i = 0; i < 4; ++i) {
            const Quadrant& q = quads[(i + round) % 4];
            const uint32_t x = uint32_t(quads[i].rect.x / 2), y = uint32_t(quads[i].rect.y / 2);
            INFO("round " << round << " region " << i);
            CHECK(near(pixel(rgba, 64, x + 16, y + 8), to8(q.fill)));    // upper half: the triangle
            CHECK(near(pixel(rgba, 64, x + 16, y + 24), to8(q.clear)));  // lower half: the clear
        }
    }
    test::check_no_messages();
}

TEST_CASE("vulkan: occlusion and fragment-invocation queries count a known rectangle exactly") {
    test::clear_device_messages();
    auto device = test::create_test_device();
    REQUIRE(device);
    auto vert = shader(*device, ShaderStage::Vertex, "fullscreen.vert", kFullscreenVert);
    auto frag = shader(*device, ShaderStage::Fragment, "color.frag", kColorFrag);
    auto pipe = pipeline(*device, fullscreen_color(*vert, *frag, true));
    auto occlusion = device->create_query_pool({gpu::QueryType::Occlusion, 4});
    REQUIRE_MESSAGE(occlusion.has_value(), (occlusion ? std::string() : occlusion.error().message));
    auto invocations = device->create_query_pool({gpu::QueryType::FragmentInvocations, 1});
    REQUIRE_MESSAGE(invocations.has_value(), (invocations ? std::string() : invocations.error().message));

    // Fragment invocations: one unclipped triangle (the upper-left half of the target) scissored to a
    // rectangle inside it, aligned to 4 pixels. Shaders may run helper invocations and lavapipe counts
    // whole 4x4 blocks once per triangle touching them, so only such a rectangle has one exact count
    // everywhere; the occlusion query counts samples and is exact for any shape.
    const float positions[] = {-1, -1, 0.5f, 1, -1, 1, 0.5f, 1, 1, -1, 0.5f, 1};
    auto vbuf = buffer(*device, sizeof(positions), gpu::BufferUsageStorage, positions);
    auto pulled = shader(*device, ShaderStage::Vertex, "pulled.vert", kPulledVert);
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = pulled.get();
    desc.fragment = frag.get();
    desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = sizeof(Push);
    desc.color_formats = {Format::RGBA8Unorm};
    auto triangle = pipeline(*device, desc);

    auto target = texture(*device, 64, 64, Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "query colour");
    auto depth = texture(*device, 64, 64, Format::D32Float, gpu::TextureUsageDepthTarget, "query depth");
    const gpu::Rect rect{8, 16, 32, 16};         // 512 pixels
    const gpu::Rect in_triangle{8, 16, 16, 16};  // 256 pixels, all with x + y < 64
    for (int round = 0; round < 2; ++round) {    // twice: queries are reused after a reset
        auto list = device->create_command_list();
        list->reset_queries(**occlusion, 0, 4);
        list->reset_queries(**invocations, 0, 1);
        gpu::RenderPassDesc pass;
        pass.colors = {{target.get(), gpu::LoadOp::Clear}};
        pass.depth = depth.get();
        pass.depth_load = gpu::LoadOp::Clear;
        pass.clear_depth = 1.0f;
        list->begin_render_pass(pass);
        list->bind_pipeline(*pipe);
        list->set_scissor(rect);
        Push push{{1, 1, 1, 1}, {0.5f}};
        list->push_constants(&push, sizeof(push));
        list->begin_query(**occlusion, 0);
        list->draw(3);  // in front of the cleared depth: every sample passes
        list->end_query(**occlusion, 0);
        push.depth[0] = 0.75f;
        list->push_constants(&push, sizeof(push));
        list->begin_query(**occlusion, 1);
        list->draw(3);  // behind the first: none pass
        list->end_query(**occlusion, 1);
        list->set_scissor({0, 0, 64, 64});
        list->begin_query(**occlusion, 2);
        list->draw(3);  // everywhere but the rectangle
        list->end_query(**occlusion, 2);
        list->end_render_pass();

        gpu::RenderPassDesc plain;
        plain.colors = {{target.get(), gpu::LoadOp::Load}};
        list->begin_render_pass(plain);
        list->bind_pipeline(*triangle);
        list->bind_buffer(0, *vbuf);
        list->push_constants(&push, sizeof(push));
        list->set_scissor(in_triangle);
        list->begin_query(**occlusion, 3);
        list->begin_query(**invocations, 0);
        list->draw(3);
        list->end_query(**invocations, 0);
        list->end_query(**occlusion, 3);
        list->end_render_pass();
        device->submit(*list);

        uint64_t counts[4] = {99, 99, 99, 99}, shaded = 99;
        device->read_queries(**occlusion, 0, 4, counts);
        device->read_queries(**invocations, 0, 1, &shaded);
        INFO("round " << round);
        CHECK(counts[0] == 512);
        CHECK(counts[1] == 0);
        CHECK(counts[2] == 64 * 64 - 512);
        CHECK(counts[3] == 256);
        CHECK(shaded == 256);
    }
    test::check_no_messages();
}

TEST_CASE("vulkan: timing of device creation and of 1000 tiny passes into a 1024x1024 atlas") {
    test::clear_device_messages();
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto device = test::create_test_device();
    const double create_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    REQUIRE(device);
    auto vert = shader(*device, ShaderStage::Vertex, "fullscreen.vert", kFullscreenVert);
    auto frag = shader(*device, ShaderStage::Fragment, "color.frag", kColorFrag);
    auto fill = pipeline(*device, fullscreen_color(*vert, *frag, false));
    auto atlas = texture(*device, 1024, 1024, Format::RGBA8Unorm,
                         gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "big atlas");

    // A 32x32 grid of 32x32 regions; pass i clears region i and fills its upper half.
    auto region = [](int i) { return gpu::Rect{(i % 32) * 32, (i / 32) * 32, 32, 32}; };
    auto colour = [](int i, int salt) {
        return std::array<float, 4>{float((i * 7 + salt) % 256) / 255.0f, float((i * 13) % 256) / 255.0f,
                                    float((i * 29 + salt) % 256) / 255.0f, 1.0f};
    };
    double record_ms = 0, total_ms = 0;
    for (int run = 0; run < 2; ++run) {  // the first run warms up (pipeline, staging, command buffers)
        const auto start = Clock::now();
        auto list = device->create_command_list();
        for (int i = 0; i < 1000; ++i) {
            Quadrant q{region(i), {}, {}};
            const auto c = colour(i, 0), f = colour(i, 100);
            std::copy(c.begin(), c.end(), q.clear);
            std::copy(f.begin(), f.end(), q.fill);
            draw_region(*list, *atlas, *fill, q);
        }
        const auto recorded = Clock::now();
        device->wait(device->submit(*list));
        record_ms = std::chrono::duration<double, std::milli>(recorded - start).count();
        total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    }
    MESSAGE("device creation (validation on): " << create_ms << " ms; 1000 passes into a 1024x1024 atlas: " << total_ms
                                                << " ms (recording " << record_ms << " ms)");
    const auto rgba = read_rgba8(*device, *atlas);
    int wrong = 0;
    for (int i = 0; i < 1000; ++i) {
        const gpu::Rect r = region(i);
        const auto c = colour(i, 0), f = colour(i, 100);
        wrong += !near(pixel(rgba, 1024, uint32_t(r.x + 5), uint32_t(r.y + 5)), to8(f.data()));
        wrong += !near(pixel(rgba, 1024, uint32_t(r.x + 5), uint32_t(r.y + 25)), to8(c.data()));
    }
    CHECK(wrong == 0);
    test::check_no_messages();
}
