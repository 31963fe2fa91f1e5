// GL backend smoke tests: clears, orientation and winding, vertex pulling, sampling, formats, shader paths, errors.
#include "gl/gl_objects.hpp"
#include "gl_test_helpers.hpp"
#include "shader/shader_compiler.hpp"

#include <cmath>
#include <cstdlib>

using namespace nlbt;
using namespace nlbt::test::gl;
using gpu::ShaderStage;

namespace {

// Artifacts of these tests are named *.gl.*, whatever ctest set.
const bool g_label_gl = [] { return setenv("NLBT_TEST_BACKEND", "gl", 1) == 0; }();

constexpr uint32_t kColorTarget = gpu::TextureUsageSampled | gpu::TextureUsageColorTarget;

struct ColorPipeline {
    std::unique_ptr<gpu::Shader> vs, fs;
    std::unique_ptr<gpu::Pipeline> pipeline;
};

ColorPipeline color_pipeline(gpu::Device& device, gpu::CullMode cull = gpu::CullMode::None,
                             const char* fragment = kColorFragment) {
    ColorPipeline p;
    p.vs = make_shader(device, ShaderStage::Vertex, "pulled.vert", kPulledVertex);
    p.fs = make_shader(device, ShaderStage::Fragment, "color.frag", fragment);
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = p.vs.get();
    desc.fragment = p.fs.get();
    desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = 32;
    desc.cull = cull;
    desc.color_formats = {gpu::Format::RGBA8Unorm};
    desc.debug_name = "color";
    p.pipeline = must(device.create_pipeline(desc));
    return p;
}

struct Push {
    float tint[4] = {1, 1, 1, 1};
    float offset[4] = {0, 0, 0, 0};
};

// Draws `vertices` into a fresh size x size RGBA8 target cleared to black; returns the picture.
Image8 render(gpu::Device& device, const ColorPipeline& p, const std::vector<Vertex>& vertices, uint32_t size = 32) {
    auto target = must(device.create_texture({size, size, gpu::Format::RGBA8Unorm, kColorTarget, "target"}));
    auto buffer = storage_buffer(device, vertices.data(), vertices.size() * sizeof(Vertex));
    auto list = device.create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{target.get(), gpu::LoadOp::Clear, {0, 0, 0, 1}}};
    list->begin_render_pass(pass);
    list->bind_pipeline(*p.pipeline);
    list->bind_buffer(0, *buffer);
    Push push;
    list->push_constants(&push, sizeof push);
    list->draw(uint32_t(vertices.size()));
    list->end_render_pass();
    device.wait(device.submit(*list));
    return read_rgba8(device, *target);
}

const float kRed[4] = {1, 0, 0, 1};
const float kGreen[4] = {0, 1, 0, 1};

}  // namespace

TEST_CASE("gl: device info and a clear limited to the pass area") {
    auto device = make_gl_device();
    CHECK(device->info().backend == gpu::BackendType::OpenGL);
    CHECK(device->info().owns_context);
    CHECK(device->info().api_version.find("OpenGL 4.") == 0);
    CHECK(device->info().max_texture_size >= 1024);
    MESSAGE("GL device: " << device->info().device_name << ", " << device->info().api_version
                          << std::string(device->info().spirv_shaders ? ", SPIR-V shaders" : ", GLSL shaders"));

    auto target = must(device->create_texture({32, 16, gpu::Format::RGBA8Unorm, kColorTarget, "clear"}));
    auto list = device->create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{target.get(), gpu::LoadOp::Clear, {1, 0, 0, 1}}};
    list->begin_render_pass(pass);
    list->end_render_pass();
    pass.colors[0].clear_color[0] = 0;
    pass.colors[0].clear_color[1] = 1;
    pass.area = {8, 4, 10, 6};
    list->begin_render_pass(pass);
    list->end_render_pass();
    device->wait(device->submit(*list));

    Image8 expected(32, 16);
    const uint8_t red[4] = {255, 0, 0, 255}, green[4] = {0, 255, 0, 255};
    fill_rect(expected, 0, 0, 32, 16, red);
    fill_rect(expected, 8, 4, 18, 10, green);
    CHECK(test::expect_images_close("gl_area_clear", read_rgba8(*device, *target), expected, 0, 0.0));
    test::check_no_messages();
}

TEST_CASE("gl: NDC y = -1 is row 0, counter-clockwise on the picture is front") {
    auto device = make_gl_device();
    const uint8_t red[4] = {255, 0, 0, 255}, green[4] = {0, 255, 0, 255}, black[4] = {0, 0, 0, 255};
    SUBCASE("orientation and back-face culling") {
        auto p = color_pipeline(*device, gpu::CullMode::Back);
        auto vertices = quad(-1, -1, 1, 0, kRed);  // the top half, counter-clockwise on the picture
        auto clockwise = quad(-1, 0, 1, 1, kGreen);
        std::swap(clockwise[1], clockwise[2]);
        std::swap(clockwise[4], clockwise[5]);
        vertices.insert(vertices.end(), clockwise.begin(), clockwise.end());
        Image8 expected(32, 32);
        fill_rect(expected, 0, 0, 32, 16, red);
        fill_rect(expected, 0, 16, 32, 32, black);
        CHECK(test::expect_images_close("gl_orientation", render(*device, p, vertices), expected, 0, 0.0));
    }
    SUBCASE("gl_FrontFacing and gl_FragCoord") {
        // Red channel: front facing; green: gl_FragCoord.y / 32 (row 0 has y = 0.5).
        const char* fs = R"(#version 450
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(gl_FrontFacing ? 1.0 : 0.0, gl_FragCoord.y / 32.0, 0.0, 1.0); }
)";
        auto p = color_pipeline(*device, gpu::CullMode::None, fs);
        auto vertices = quad(-1, -1, 0, 1, kRed);  // left half counter-clockwise
        auto clockwise = quad(0, -1, 1, 1, kRed);
        std::swap(clockwise[1], clockwise[2]);
        std::swap(clockwise[4], clockwise[5]);
        vertices.insert(vertices.end(), clockwise.begin(), clockwise.end());
        Image8 image = render(*device, p, vertices);
        for (int y : {0, 31}) {
            const uint8_t expected_g = uint8_t(std::lround((y + 0.5) / 32.0 * 255.0));
            CHECK(int(image.pixel(3, y)[0]) == 255);
            CHECK(int(image.pixel(28, y)[0]) == 0);
            CHECK(std::abs(int(image.pixel(3, y)[1]) - int(expected_g)) <= 1);
        }
    }
    (void)green;
    test::check_no_messages();
}

TEST_CASE("gl: vertex pulling, indices with vertex_offset, push constants per draw") {
    auto device = make_gl_device();
    auto p = color_pipeline(*device);
    const float white[4] = {1, 1, 1, 1};
    // Four unused vertices first: vertex_offset 4 skips them.
    std::vector<Vertex> vertices(4, Vertex{{9, 9, 9, 1}, {1, 0, 1, 1}});
    for (const Vertex& v : quad(-1, -1, 0, 0, white)) vertices.push_back(v);  // top-left quarter, 6 vertices
    const uint32_t indices[] = {7, 7, 7, 0, 1, 2, 3, 4, 5};                   // first_index 3 skips three
    auto vbuf = storage_buffer(*device, vertices.data(), vertices.size() * sizeof(Vertex));
    auto ibuf = storage_buffer(*device, indices, sizeof indices, gpu::BufferUsageIndex);
    auto target = must(device->create_texture({32, 32, gpu::Format::RGBA8Unorm, kColorTarget, "target"}));

    auto list = device->create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{target.get(), gpu::LoadOp::Clear, {0, 0, 0, 1}}};
    list->begin_render_pass(pass);
    list->bind_pipeline(*p.pipeline);
    list->bind_buffer(0, *vbuf);
    list->bind_index_buffer(*ibuf);
    Push push;
    push.tint[1] = push.tint[2] = 0;  // red, top-left
    list->push_constants(&push, sizeof push);
    list->draw_indexed(6, 1, 3, 4);
    push = Push{};
    push.tint[0] = push.tint[2] = 0;  // green, moved to the bottom-right
    push.offset[0] = push.offset[1] = 1;
    list->push_constants(&push, sizeof push);
    list->draw_indexed(6, 1, 3, 4);
    list->end_render_pass();
    device->wait(device->submit(*list));

    Image8 expected(32, 32);
    const uint8_t black[4] = {0, 0, 0, 255}, red[4] = {255, 0, 0, 255}, green[4] = {0, 255, 0, 255};
    fill_rect(expected, 0, 0, 32, 32, black);
    fill_rect(expected, 0, 0, 16, 16, red);
    fill_rect(expected, 16, 16, 32, 32, green);
    CHECK(test::expect_images_close("gl_vertex_pulling", read_rgba8(*device, *target), expected, 0, 0.0));
    test::check_no_messages();
}

TEST_CASE("gl: a sampled texture reads v = 0 at row 0; sRGB decodes and encodes") {
    auto device = make_gl_device();
    auto vs = make_shader(*device, ShaderStage::Vertex, "fullscreen.vert", kFullscreenVertex);
    auto fs = make_shader(*device, ShaderStage::Fragment, "sample.frag", kSampleFragment);
    auto sampler = must(device->create_sampler(
        {gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge, gpu::AddressMode::ClampToEdge}));
    for (gpu::Format format : {gpu::Format::RGBA8Unorm, gpu::Format::RGBA8Srgb}) {
        CAPTURE(int(format));
        Image8 pattern(16, 16);
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                uint8_t* px = pattern.pixel(x, y);
                px[0] = uint8_t(x * 16), px[1] = uint8_t(y * 16), px[2] = uint8_t((x ^ y) * 8), px[3] = 255;
            }
        auto source = must(device->create_texture({16, 16, format, gpu::TextureUsageSampled, "pattern"}));
        device->write_texture(*source, pattern.rgba.data());
        auto target = must(device->create_texture({16, 16, format, kColorTarget, "copy"}));
        gpu::GraphicsPipelineDesc desc;
        desc.vertex = vs.get();
        desc.fragment = fs.get();
        desc.bindings = {{1, gpu::BindingType::SampledTexture}};
        desc.push_constant_bytes = 16;
        desc.color_formats = {format};
        auto pipeline = must(device->create_pipeline(desc));

        auto list = device->create_command_list();
        gpu::RenderPassDesc pass;
        pass.colors = {{target.get(), gpu::LoadOp::DontCare}};
        list->begin_render_pass(pass);
        list->bind_pipeline(*pipeline);
        list->bind_texture(1, *source, *sampler);
        const float scale_bias[4] = {1, 1, 0, 0};
        list->push_constants(scale_bias, sizeof scale_bias);
        list->draw(3);
        list->end_render_pass();
        device->wait(device->submit(*list));
        // sRGB → linear → sRGB may move a code value by one.
        const int tolerance = format == gpu::Format::RGBA8Srgb ? 1 : 0;
        CHECK(test::expect_images_close("gl_sampled_copy", read_rgba8(*device, *target), pattern, tolerance, 0.0));
    }
    test::check_no_messages();
}

TEST_CASE("gl: every format clears and reads back") {
    auto device = make_gl_device();
    auto clear_and_read = [&](gpu::Format format, const float color[4], const uint32_t ucolor[4], void* out) {
        const bool depth = gpu::is_depth_format(format);
        const uint32_t usage = depth ? gpu::TextureUsageDepthTarget : gpu::TextureUsageColorTarget;
        auto t = must(device->create_texture({4, 4, format, usage | gpu::TextureUsageSampled, "format"}));
        gpu::RenderPassDesc pass;
        if (depth) {
            pass.depth = t.get();
            pass.clear_depth = color[0];
        } else {
            gpu::ColorAttachment c{t.get(), gpu::LoadOp::Clear};
            std::memcpy(c.clear_color, color, sizeof c.clear_color);
            std::memcpy(c.clear_uint, ucolor, sizeof c.clear_uint);
            pass.colors = {c};
        }
        auto list = device->create_command_list();
        list->begin_render_pass(pass);
        list->end_render_pass();
        device->submit(*list);
        device->read_texture(*t, {1, 2, 2, 2}, out);  // waits for the work
    };
    const float color[4] = {0.5f, 0.25f, 1.0f, 0.75f};
    const uint32_t ucolor[4] = {7, 0xFFFFFFFFu, 123456, 42};
    uint8_t u8[16];
    clear_and_read(gpu::Format::RGBA8Unorm, color, ucolor, u8);
    CHECK(int(u8[12]) == 128);
    CHECK(int(u8[13]) == 64);
    CHECK(int(u8[15]) == 191);
    clear_and_read(gpu::Format::RGBA8Srgb, color, ucolor, u8);
    CHECK(int(u8[0]) == 188);  // linear 0.5 encoded
    CHECK(int(u8[2]) == 255);
    CHECK(int(u8[3]) == 191);  // alpha stays linear
    uint16_t f16[16];
    clear_and_read(gpu::Format::RGBA16Float, color, ucolor, f16);
    CHECK(f16[0] == 0x3800);   // 0.5
    CHECK(f16[13] == 0x3400);  // 0.25
    float f32[16];
    clear_and_read(gpu::Format::RGBA32Float, color, ucolor, f32);
    CHECK(f32[15] == 0.75f);
    uint32_t u32[16];
    clear_and_read(gpu::Format::R32Uint, color, ucolor, u32);
    CHECK(u32[3] == 7);
    clear_and_read(gpu::Format::RGBA32Uint, color, ucolor, u32);
    CHECK(u32[13] == 0xFFFFFFFFu);
    CHECK(u32[14] == 123456);
    const float depth[4] = {0.25f, 0, 0, 0};
    clear_and_read(gpu::Format::D32Float, depth, ucolor, f32);
    CHECK(f32[3] == 0.25f);
    test::check_no_messages();
}

TEST_CASE("gl: SPIR-V and GLSL shader paths give the same image") {
    std::vector<Vertex> vertices = {{{-0.9f, -0.8f, 0.5f, 1}, {1, 0, 0, 1}},
                                    {{-0.3f, 0.9f, 0.5f, 1}, {0, 1, 0, 1}},
                                    {{0.95f, 0.2f, 0.5f, 1}, {0, 0, 1, 1}}};
    Image8 images[2];
    for (int i = 0; i < 2; ++i) {
        const bool spirv = i == 0;
        auto device = make_gl_device(spirv);
        REQUIRE(device->info().spirv_shaders == spirv);
        auto p = color_pipeline(*device);
        images[i] = render(*device, p, vertices, 64);
        test::check_no_messages();
    }
    // Not empty, and the same interpolated colours on both paths.
    CHECK(images[0].pixel(20, 40)[0] + images[0].pixel(20, 40)[1] + images[0].pixel(20, 40)[2] > 0);
    CHECK(test::expect_images_close("gl_spirv_vs_glsl", images[1], images[0], 1, 0.0));
}

TEST_CASE("gl: shader and pipeline errors name the file, line and shaders") {
    for (bool spirv : {true, false}) {
        CAPTURE(spirv);
        auto device = make_gl_device(spirv);
        auto bad = device->create_shader({ShaderStage::Fragment, "tests/broken.frag",
                                          "#version 450\nlayout(location = 0) out vec4 o;\n"
                                          "void main() {\n  o = vec4(1.0) +;\n}\n"});
        REQUIRE_FALSE(bad.has_value());
        CHECK(bad.error().message.find("tests/broken.frag:4") != std::string::npos);

        // A storage buffer that the pipeline declares as a uniform buffer.
        auto vs = make_shader(*device, ShaderStage::Vertex, "pulled.vert", kPulledVertex);
        auto fs = make_shader(*device, ShaderStage::Fragment, "color.frag", kColorFragment);
        gpu::GraphicsPipelineDesc desc;
        desc.vertex = vs.get();
        desc.fragment = fs.get();
        desc.bindings = {{0, gpu::BindingType::UniformBuffer}};
        desc.push_constant_bytes = 32;
        desc.color_formats = {gpu::Format::RGBA8Unorm};
        desc.debug_name = "mismatch";
        auto mismatch = device->create_pipeline(desc);
        REQUIRE_FALSE(mismatch.has_value());
        CHECK(mismatch.error().message.find("storage buffer at slot 0") != std::string::npos);
        CHECK(mismatch.error().message.find("pulled.vert + color.frag") != std::string::npos);

        desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
        desc.push_constant_bytes = 0;
        auto no_push = device->create_pipeline(desc);
        REQUIRE_FALSE(no_push.has_value());
        CHECK(no_push.error().message.find("push constants") != std::string::npos);

        desc.push_constant_bytes = 32;
        desc.bindings = {{0, gpu::BindingType::StorageBuffer}, {15, gpu::BindingType::UniformBuffer}};
        auto bad_slot = device->create_pipeline(desc);
        REQUIRE_FALSE(bad_slot.has_value());
        CHECK(bad_slot.error().message.find("slot 15") != std::string::npos);
        test::check_no_messages();
    }
}

TEST_CASE("gl: a stage-interface mismatch is a link error naming both shaders, on both paths") {
    const char* vs =
        "#version 450\nlayout(location = 0) out vec4 v;\nvoid main() { v = vec4(1); gl_Position = vec4(0); }\n";
    const char* type_mismatch =
        "#version 450\nlayout(location = 0) in vec3 v;\nlayout(location = 0) out vec4 o;\nvoid main() { o = vec4(v, "
        "1); }\n";
    const char* missing =
        "#version 450\nlayout(location = 1) in vec4 w;\nlayout(location = 0) out vec4 o;\nvoid main() { o = w; }\n";
    for (bool spirv : {true, false}) {
        CAPTURE(spirv);
        auto device = make_gl_device(spirv);
        auto v = make_shader(*device, ShaderStage::Vertex, "app/a.vert", vs);
        for (const char* fs_source : {type_mismatch, missing}) {
            auto f = make_shader(*device, ShaderStage::Fragment, "app/b.frag", fs_source);
            gpu::GraphicsPipelineDesc desc;
            desc.vertex = v.get();
            desc.fragment = f.get();
            desc.color_formats = {gpu::Format::RGBA8Unorm};
            desc.debug_name = "interface";
            auto p = device->create_pipeline(desc);
            REQUIRE_FALSE(p.has_value());
            MESSAGE(p.error().message);
            CHECK(p.error().message.find("'interface' (app/a.vert + app/b.frag): link failed") != std::string::npos);
        }
        test::check_no_messages();
    }
}

TEST_CASE("gl: the built-in eye shaders link with the eye pass's bindings on both paths") {
    for (bool spirv : {true, false}) {
        CAPTURE(spirv);
        auto device = make_gl_device(spirv);
        auto v = must(device->create_shader({ShaderStage::Vertex, "passes/eye.vert", ""}));
        auto f = must(device->create_shader({ShaderStage::Fragment, "passes/eye_light_maps.frag",
                                             shader::variant_source("passes/eye.glsl", {"NLBT_LIGHT_MAPS 1"})}));
        gpu::GraphicsPipelineDesc desc;
        desc.vertex = v.get();
        desc.fragment = f.get();
        desc.bindings = {{0, gpu::BindingType::UniformBuffer},  {1, gpu::BindingType::StorageBuffer},
                         {2, gpu::BindingType::StorageBuffer},  {3, gpu::BindingType::StorageBuffer},
                         {4, gpu::BindingType::StorageBuffer},  {5, gpu::BindingType::StorageBuffer},
                         {6, gpu::BindingType::SampledTexture}, {7, gpu::BindingType::SampledTexture},
                         {8, gpu::BindingType::StorageBuffer}};
        desc.push_constant_bytes = 16;
        desc.has_depth = desc.depth_test = desc.depth_write = true;
        desc.color_formats = {gpu::Format::RGBA32Float};
        auto p = device->create_pipeline(desc);
        CHECK_MESSAGE(p.has_value(), (p ? std::string() : p.error().message));
        test::check_no_messages();
    }
}

TEST_CASE("gl: SPIR-V reflection tells written storage buffers from read-only ones") {
    auto facts = [](const char* source) {
        auto c = shader::compile(ShaderStage::Fragment, "reflect.frag", source, shader::Target::OpenGLSpirv);
        REQUIRE_MESSAGE(c.has_value(), (c ? std::string() : c.error().message));
        return gpu::gl::reflect_spirv(c->spirv);
    };
    const auto read_only = facts(
        "#version 450\nlayout(std430, binding = 1) readonly buffer B { vec4 x[]; };\n"
        "layout(std140, binding = 2) uniform U { vec4 y; };\n"
        "layout(location = 2) in vec2 uv;\nlayout(location = 0) out vec4 o;\n"
        "void main() { o = x[0] + y + uv.xyxy; }\n");
    CHECK_FALSE(read_only.writes_storage);
    REQUIRE(read_only.has_interface);
    CHECK(read_only.inputs.at(2) == "vec2");
    CHECK(read_only.outputs.at(0) == "vec4");
    const auto writing = facts(
        "#version 450\nlayout(std430, binding = 1) buffer B { uint n; };\n"
        "layout(location = 0) out vec4 o;\nvoid main() { atomicAdd(n, 1u); o = vec4(1); }\n");
    CHECK(writing.writes_storage);
    CHECK(gpu::gl::reflect_spirv({1, 2, 3}).writes_storage);  // not SPIR-V: assume the worst
}
