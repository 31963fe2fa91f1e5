// GL backend lifetimes and degraded drivers: several devices on one thread, objects outliving
// their device, reused GL names, and drivers without the optional extensions.
#include "gl_test_helpers.hpp"

#include <array>
#include <cstdlib>

using namespace nlbt;
using namespace nlbt::test::gl;
using gpu::ShaderStage;

namespace {

constexpr uint32_t kColorTarget = gpu::TextureUsageSampled | gpu::TextureUsageColorTarget;

// Clears `target` to (r, g, b) and returns its top-left pixel.
std::array<uint8_t, 4> clear_pixel(gpu::Device& device, gpu::Texture& target, float r, float g, float b) {
    auto list = device.create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{&target, gpu::LoadOp::Clear, {r, g, b, 1}}};
    list->begin_render_pass(pass);
    list->end_render_pass();
    device.wait(device.submit(*list));
    std::array<uint8_t, 4> px{};
    device.read_texture(target, {0, 0, 1, 1}, px.data());
    return px;
}

}  // namespace

TEST_CASE("gl: two owned devices on one thread each render into their own context") {
    auto a = make_gl_device();
    auto b = make_gl_device();  // now current: a must make its own context current again
    auto ta = must(a->create_texture({8, 8, gpu::Format::RGBA8Unorm, kColorTarget, "a"}));
    auto tb = must(b->create_texture({8, 8, gpu::Format::RGBA8Unorm, kColorTarget, "b"}));
    for (int round = 0; round < 2; ++round) {
        CHECK(int(clear_pixel(*a, *ta, 1, 0, 0)[0]) == 255);
        CHECK(int(clear_pixel(*b, *tb, 0, 1, 0)[1]) == 255);
    }
    tb.reset();  // deleted in b's context while a's was current
    CHECK(int(clear_pixel(*a, *ta, 0, 0, 1)[2]) == 255);
    test::check_no_messages();
}

TEST_CASE("gl: a texture name reused by GL gets a fresh framebuffer") {
    auto device = make_gl_device();
    auto first = must(device->create_texture({8, 8, gpu::Format::RGBA8Unorm, kColorTarget, "first"}));
    CHECK(int(clear_pixel(*device, *first, 1, 0, 0)[0]) == 255);
    first.reset();
    // GL hands out the freed name again; a stale cached FBO would still point at the deleted texture.
    auto second = must(device->create_texture({16, 16, gpu::Format::RGBA8Unorm, kColorTarget, "second"}));
    const auto px = clear_pixel(*device, *second, 0, 1, 0);
    CHECK(int(px[0]) == 0);
    CHECK(int(px[1]) == 255);
    test::check_no_messages();
}

TEST_CASE("gl: objects that outlive their device are released without touching GL") {
    std::unique_ptr<gpu::Texture> texture;
    std::unique_ptr<gpu::Buffer> buffer;
    std::unique_ptr<gpu::Shader> shader;
    {
        auto device = make_gl_device();
        texture = must(device->create_texture({8, 8, gpu::Format::RGBA8Unorm, kColorTarget, "orphan"}));
        buffer = must(device->create_buffer({64, gpu::BufferUsageStorage, "orphan"}));
        shader = make_shader(*device, ShaderStage::Fragment, "color.frag", kColorFragment);
    }
    texture.reset();  // its context is gone: must neither crash nor call GL
    buffer.reset();
    shader.reset();
    CHECK(true);
    test::check_no_messages();
}

TEST_CASE("gl: invalid resource requests come back as errors") {
    auto device = make_gl_device();
    auto zero = device->create_texture({0, 4, gpu::Format::RGBA8Unorm, kColorTarget, "zero"});
    REQUIRE_FALSE(zero.has_value());
    CHECK(zero.error().message.find("'zero'") != std::string::npos);
    auto huge = device->create_texture({1u << 20, 4, gpu::Format::RGBA8Unorm, kColorTarget, "huge"});
    REQUIRE_FALSE(huge.has_value());
    CHECK(huge.error().message.find("outside 1..") != std::string::npos);
    auto empty = device->create_buffer({0, gpu::BufferUsageStorage, "empty"});
    REQUIRE_FALSE(empty.has_value());
    auto queries = device->create_query_pool({gpu::QueryType::Occlusion, 0});
    REQUIRE_FALSE(queries.has_value());
    auto missing = device->create_shader({ShaderStage::Vertex, "passes/none.vert", ""});
    REQUIRE_FALSE(missing.has_value());
    CHECK(missing.error().message.find("passes/none.vert") != std::string::npos);
    test::check_no_messages();
}

// Run by ctest as test_gl_device.without_extensions, with MESA_EXTENSION_OVERRIDE removing them.
TEST_CASE("gl: without GL_ARB_gl_spirv and pipeline statistics: GLSL shaders, a clear query error" * doctest::skip()) {
    const char* override_list = std::getenv("MESA_EXTENSION_OVERRIDE");
    REQUIRE(override_list != nullptr);
    auto device = make_gl_device(true);
    CHECK_FALSE(device->info().spirv_shaders);  // asked for SPIR-V, fell back to the driver's GLSL
    auto vs = make_shader(*device, ShaderStage::Vertex, "pulled.vert", kPulledVertex);
    auto fs = make_shader(*device, ShaderStage::Fragment, "color.frag", kColorFragment);
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = vs.get();
    desc.fragment = fs.get();
    desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = 32;
    desc.color_formats = {gpu::Format::RGBA8Unorm};
    CHECK(device->create_pipeline(desc).has_value());
    auto invocations = device->create_query_pool({gpu::QueryType::FragmentInvocations, 1});
    REQUIRE_FALSE(invocations.has_value());
    CHECK(invocations.error().message.find("GL_ARB_pipeline_statistics_query") != std::string::npos);
    CHECK(invocations.error().kind == ErrorKind::Runtime);
    CHECK(device->create_query_pool({gpu::QueryType::Occlusion, 1}).has_value());
    test::check_no_messages();
}
