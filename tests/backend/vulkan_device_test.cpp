// Smoke tests of the Vulkan backend: clears, vertex pulling, winding and row order, sampling, indexed
// draws, upload ordering, deferred destruction, errors. Every test runs with the validation layer on.
#include "vulkan/vulkan_device.hpp"
#include "test_support.hpp"
#include "vulkan_test_kit.hpp"

#include <doctest/doctest.h>

using namespace nlbt;
using namespace nlbt::test::vulkan_kit;
using gpu::Format;
using gpu::ShaderStage;

namespace {

// The expected picture of the test triangle: its vertices in NDC are (-1,-1) (top-left), (-1,1)
// (bottom-left), (1,-1) (top-right), so it covers the upper-left half.
Image8 expected_triangle(int w, int h, const uint8_t fg[4], const uint8_t bg[4]) {
    Image8 img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float nx = (x + 0.5f) / w * 2 - 1, ny = (y + 0.5f) / h * 2 - 1;
            std::copy(nx + ny < 0 ? fg : bg, (nx + ny < 0 ? fg : bg) + 4, img.pixel(x, y));
        }
    return img;
}

Image8 as_image(const std::vector<uint8_t>& rgba, int w, int h) {
    Image8 img(w, h);
    img.rgba = rgba;
    return img;
}

}  // namespace

TEST_CASE("vulkan: device info and clear + readback of the whole target and of a rect") {
    test::clear_device_messages();
    auto device = test::create_test_device();
    REQUIRE(device);
    CHECK(device->info().backend == gpu::BackendType::Vulkan);
    CHECK(device->info().api_version.rfind("Vulkan 1.", 0) == 0);
    CHECK(device->info().owns_context);
    MESSAGE("device: " << device->info().device_name << ", " << device->info().api_version);

    auto target = texture(*device, 64, 48, Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "clear target");
    auto list = device->create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{target.get(), gpu::LoadOp::Clear, {0.25f, 0.5f, 0.75f, 1.0f}}};
    list->begin_render_pass(pass);
    list->end_render_pass();
    // A second pass clears only a region: the area bounds the clear.
    pass.colors[0] = {target.get(), gpu::LoadOp::Clear, {1, 0, 0, 1}};
    pass.area = {8, 4, 16, 8};
    list->begin_render_pass(pass);
    list->end_render_pass();
    device->wait(device->submit(*list));

    const auto rgba = read_rgba8(*device, *target);
    int wrong = 0;
    for (uint32_t y = 0; y < 48; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            const bool red = x >= 8 && x < 24 && y >= 4 && y < 12;
            wrong += !near(pixel(rgba, 64, x, y), red ? std::array{255, 0, 0, 255} : std::array{64, 128, 191, 255});
        }
    CHECK(wrong == 0);
    const auto part = read_rgba8(*device, *target, {20, 10, 8, 4});
    CHECK(near(pixel(part, 8, 0, 0), {255, 0, 0, 255}));     // (20,10): inside the red rect
    CHECK(near(pixel(part, 8, 4, 0), {64, 128, 191, 255}));  // (24,10): right of it
    CHECK(near(pixel(part, 8, 0, 2), {64, 128, 191, 255}));  // (20,12): below it
    test::check_no_messages();
}

TEST_CASE("vulkan: a vertex-pulled triangle lands top-left, counter-clockwise is front") {
    test::clear_device_messages();
    auto device = test::create_test_device();
    REQUIRE(device);
    const float positions[] = {-1, -1, 0.5f, 1, -1, 1, 0.5f, 1, 1, -1, 0.5f, 1};
    auto vbuf = buffer(*device, sizeof(positions), gpu::BufferUsageStorage, positions);
    auto vert = shader(*device, ShaderStage::Vertex, "pulled.vert", kPulledVert);
    auto frag = shader(*device, ShaderStage::Fragment, "color.frag", kColorFrag);
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = vert.get();
    desc.fragment = frag.get();
    desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = sizeof(Push);
    desc.color_formats = {Format::RGBA8Unorm};
    desc.cull = gpu::CullMode::Back;
    auto keep_front = pipeline(*device, desc);
    desc.cull = gpu::CullMode::Front;
    auto keep_back = pipeline(*device, desc);

    const int w = 64, h = 32;
    auto target =
        texture(*device, w, h, Format::RGBA8Unorm, gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "triangle");
    auto culled = texture(*device, w, h, Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "culled");
    auto list = device->create_command_list();
    const Push push{{1, 0.5f, 0, 1}, {}};
    for (auto [t, p] : {std::pair{target.get(), keep_front.get()}, std::pair{culled.get(), keep_back.get()}}) {
        gpu::RenderPassDesc pass;
        pass.colors = {{t, gpu::LoadOp::Clear, {0, 0, 0.25f, 1}}};
        list->begin_render_pass(pass);
        list->bind_pipeline(*p);
        list->bind_buffer(0, *vbuf);
        list->push_constants(&push, sizeof(push));
        list->draw(3);
        list->end_render_pass();
    }
    device->submit(*list);

    const uint8_t fg[4] = {255, 128, 0, 255}, bg[4] = {0, 0, 64, 255};
    const Image8 actual = as_image(read_rgba8(*device, *target), w, h);
    (void)write_png(test::artifact_dir() + "/vulkan_triangle.png", actual);
    // Only pixels on the diagonal edge may differ.
    CHECK(test::expect_images_close("vulkan_triangle", actual, expected_triangle(w, h, fg, bg), 1, 0.02));
    CHECK(test::expect_images_close("vulkan_triangle_culled", as_image(read_rgba8(*device, *culled), w, h),
                                    expected_triangle(w, h, bg, bg), 1, 0.0));
    test::check_no_messages();
}

TEST_CASE("vulkan: a sampled texture reads v = 0 at row 0, texels exact with nearest filtering") {
    test::clear_device_messages();
    auto device = test::create_test_device();
    REQUIRE(device);
    auto vert = shader(*device, ShaderStage::Vertex, "fullscreen_uv.vert", kFullscreenUvVert);
    auto frag = shader(*device, ShaderStage::Fragment, "sample.frag", kSampleFrag);
    auto desc = fullscreen_color(*vert, *frag, false);
    desc.bindings = {{1, gpu::BindingType::SampledTexture}};
    auto pipe = pipeline(*device, desc);
    auto sampler = device->create_sampler({gpu::Filter::Nearest, gpu::Filter::Nearest});
    REQUIRE(sampler.has_value());

    // 4x4 texels, each a different colour.
    std::vector<uint8_t> texels(4 * 4 * 4);
    for (int i = 0; i < 16; ++i) {
        texels[i * 4 + 0] = uint8_t(i * 16);
        texels[i * 4 + 1] = uint8_t(255 - i * 16);
        texels[i * 4 + 2] = uint8_t((i % 4) * 60);
        texels[i * 4 + 3] = 255;
    }
    auto tex = texture(*device, 4, 4, Format::RGBA8Unorm, gpu::TextureUsageSampled, "texels");
    device->write_texture(*tex, texels.data());
    auto target = texture(*device, 32, 32, Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "sampled");
    auto list = device->create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{target.get(), gpu::LoadOp::DontCare}};
    list->begin_render_pass(pass);
    list->bind_pipeline(*pipe);
    list->bind_texture(1, *tex, **sampler);
    const Push push{{}, {0.5f}};
    list->push_constants(&push, sizeof(push));
    list->draw(3);
    list->end_render_pass();
    device->submit(*list);

    const auto rgba = read_rgba8(*device, *target);
    int wrong = 0;
    for (uint32_t y = 0; y < 32; ++y)
        for (uint32_t x = 0; x < 32; ++x) {
            const int i = int(y / 8) * 4 + int(x / 8);
            const std::array<int, 4> want{texels[i * 4], texels[i * 4 + 1], texels[i * 4 + 2], 255};
            wrong += pixel(rgba, 32, x, y) != want;
        }
    CHECK(wrong == 0);
    // The texture itself reads back as written.
    CHECK(read_rgba8(*device, *tex) == texels);
    test::check_no_messages();
}

TEST_CASE("vulkan: indexed draw, uploads ordered with submissions, deferred destruction") {
    test::clear_device_messages();
    auto device = test::create_test_device();
    REQUIRE(device);
    // A quad from 4 pulled vertices and 6 indices, covering the left half of the target.
    const float positions[] = {-1, -1, 0, 1, 0, -1, 0, 1, 0, 1, 0, 1, -1, 1, 0, 1};
    const uint32_t indices[] = {0, 3, 1, 1, 3, 2};
    auto vbuf = buffer(*device, sizeof(positions), gpu::BufferUsageStorage, positions);
    auto ibuf = buffer(*device, sizeof(indices), gpu::BufferUsageIndex, indices);
    auto vert = shader(*device, ShaderStage::Vertex, "pulled.vert", kPulledVert);
    const char* uniform_frag = R"(#version 450
layout(std140, NLBT_SET_BINDING(2)) uniform Color { vec4 color; } u;
layout(location = 0) out vec4 out_color;
void main() { out_color = u.color; }
)";
    auto frag = shader(*device, ShaderStage::Fragment, "uniform.frag", uniform_frag);
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = vert.get();
    desc.fragment = frag.get();
    desc.bindings = {{0, gpu::BindingType::StorageBuffer}, {2, gpu::BindingType::UniformBuffer}};
    desc.color_formats = {Format::RGBA8Unorm};
    desc.cull = gpu::CullMode::Back;
    auto pipe = pipeline(*device, desc);

    const float red[4] = {1, 0, 0, 1}, green[4] = {0, 1, 0, 1};
    auto color = buffer(*device, 16, gpu::BufferUsageUniform, red);
    auto first = texture(*device, 16, 16, Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "first");
    auto second = texture(*device, 16, 16, Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "second");
    auto draw_into = [&](gpu::Texture& t) {
        auto list = device->create_command_list();
        gpu::RenderPassDesc pass;
        pass.colors = {{&t, gpu::LoadOp::Clear, {0, 0, 0, 1}}};
        list->begin_render_pass(pass);
        list->bind_pipeline(*pipe);
        list->bind_buffer(0, *vbuf);
        list->bind_buffer(2, *color);
        list->bind_index_buffer(*ibuf);
        list->draw_indexed(6);
        list->end_render_pass();
        return device->submit(*list);
    };
    draw_into(*first);
    // This upload must not reach the submission before it, and must reach the one after it.
    device->write_buffer(*color, 0, green, sizeof(green));
    const gpu::Fence last = draw_into(*second);
    // Destroyed while the GPU may still use them: kept alive until the fence.
    vbuf.reset();
    ibuf.reset();
    color.reset();
    pipe.reset();
    device->wait(last);

    const auto a = read_rgba8(*device, *first), b = read_rgba8(*device, *second);
    CHECK(pixel(a, 16, 3, 8) == std::array{255, 0, 0, 255});
    CHECK(pixel(a, 16, 12, 8) == std::array{0, 0, 0, 255});
    CHECK(pixel(b, 16, 3, 8) == std::array{0, 255, 0, 255});
    CHECK(pixel(b, 16, 12, 8) == std::array{0, 0, 0, 255});
    test::check_no_messages();
}

TEST_CASE("vulkan: errors name the shader, the line and the slot") {
    test::clear_device_messages();
    auto device = test::create_test_device();
    REQUIRE(device);
    auto broken = device->create_shader(
        {ShaderStage::Fragment, "broken.frag", "#version 450\nvoid main() {\n  vec4 c = nonsense(;\n}\n"});
    REQUIRE_FALSE(broken.has_value());
    CHECK(broken.error().message.find("broken.frag:3") != std::string::npos);
    MESSAGE("syntax error: " << broken.error().message);
    CHECK_FALSE(device->create_shader({ShaderStage::Vertex, "passes/none.vert", ""}).has_value());

    // The shader reads slot 0; the pipeline declares slot 1 only.
    auto vert = shader(*device, ShaderStage::Vertex, "pulled.vert", kPulledVert);
    auto frag = shader(*device, ShaderStage::Fragment, "color.frag", kColorFrag);
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = vert.get();
    desc.fragment = frag.get();
    desc.bindings = {{1, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = sizeof(Push);
    desc.color_formats = {Format::RGBA8Unorm};
    auto p = device->create_pipeline(desc);
    REQUIRE_FALSE(p.has_value());
    CHECK(p.error().message.find("binding 0") != std::string::npos);
    desc.bindings = {{0, gpu::BindingType::UniformBuffer}};
    p = device->create_pipeline(desc);
    REQUIRE_FALSE(p.has_value());
    CHECK(p.error().message.find("storage buffer in the shader") != std::string::npos);
    desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = 0;
    CHECK_FALSE(device->create_pipeline(desc).has_value());
    desc.push_constant_bytes = 132;
    CHECK_FALSE(device->create_pipeline(desc).has_value());

    CHECK_FALSE(device->create_texture({0, 4, Format::RGBA8Unorm, gpu::TextureUsageSampled}).has_value());
    CHECK_FALSE(device->create_texture({4, 4, Format::RGBA8Unorm, gpu::TextureUsageDepthTarget}).has_value());
    CHECK_FALSE(device->create_buffer({0, gpu::BufferUsageStorage}).has_value());
    test::check_no_messages();
}

TEST_CASE("vulkan: draws the interface cannot refuse are reported and skipped, not handed to the driver") {
    std::vector<std::string> messages;
    gpu::VulkanDeviceOptions options;
    options.validation = true;
    options.on_message = [&](gpu::MessageSeverity, const std::string& text) { messages.push_back(text); };
    auto created = gpu::create_vulkan_device(options);
    REQUIRE_MESSAGE(created.has_value(), (created ? std::string() : created.error().message));
    auto& device = **created;
    auto vert = shader(device, ShaderStage::Vertex, "fullscreen.vert", kFullscreenVert);
    auto frag = shader(device, ShaderStage::Fragment, "sample.frag", kSampleFrag);
    auto uv_vert = shader(device, ShaderStage::Vertex, "fullscreen_uv.vert", kFullscreenUvVert);
    auto color = shader(device, ShaderStage::Fragment, "color.frag", kColorFrag);
    auto desc = fullscreen_color(*uv_vert, *frag, false);
    desc.bindings = {{1, gpu::BindingType::SampledTexture}};
    auto sampling = pipeline(device, desc);
    auto rgba8 = pipeline(device, fullscreen_color(*vert, *color, false));
    auto target = texture(device, 8, 8, Format::RGBA16Float, gpu::TextureUsageColorTarget, "half float");
    auto other = texture(device, 8, 8, Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "unorm");
    auto list = device.create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{target.get(), gpu::LoadOp::Clear, {0, 1, 0, 1}}};
    list->begin_render_pass(pass);
    list->bind_pipeline(*rgba8);  // made for RGBA8, the pass renders to RGBA16F
    list->draw(3);
    list->end_render_pass();
    pass.colors = {{other.get(), gpu::LoadOp::Clear, {0, 1, 0, 1}}};
    list->begin_render_pass(pass);
    list->bind_pipeline(*sampling);
    const Push push{{}, {0.5f}};
    list->push_constants(&push, sizeof(push));
    list->draw(3);  // slot 1 was never bound
    list->end_render_pass();
    device.submit(*list);
    const auto rgba = read_rgba8(device, *other);
    CHECK(pixel(rgba, 8, 4, 4) == std::array{0, 255, 0, 255});  // the clear happened, the draw did not
    REQUIRE(messages.size() == 2);
    CHECK(messages[0].find("other target formats") != std::string::npos);
    CHECK(messages[1].find("no texture bound at slot 1") != std::string::npos);
}

TEST_CASE("vulkan: a missing physical device index is an error, not a crash") {
    test::clear_device_messages();
    gpu::VulkanDeviceOptions options;
    options.validation = true;
    options.on_message = test::test_device_options().on_message;
    options.physical_device_index = 99;
    auto device = gpu::create_vulkan_device(options);
    REQUIRE_FALSE(device.has_value());
    CHECK(device.error().message.find("99") != std::string::npos);
    test::check_no_messages();
}
