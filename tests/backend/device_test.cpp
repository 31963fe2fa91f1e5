// Conformance of every backend to the device interface's conventions (run once per backend).
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cstring>

using namespace nlbt;
using namespace nlbt::gpu;

namespace {

constexpr uint32_t kSize = 64;

// Positions in NDC come from a storage buffer (vertex pulling); colour from push constants.
const char* kVert = R"(#version 450
layout(std430, NLBT_SET_BINDING(1)) readonly buffer Positions { vec4 positions[]; };
NLBT_PUSH_CONSTANTS Push { vec4 color; vec4 params; } push;
layout(location = 0) out vec2 v_uv;
void main() {
    vec4 p = positions[uint(NLBT_VERTEX_INDEX)];
    v_uv = p.xy * 0.5 + 0.5;
    gl_Position = vec4(p.xy, p.z, 1.0);
}
)";

// Green on front faces, red on back faces (pins the winding convention), tinted by push.color.
const char* kFacingFrag = R"(#version 450
NLBT_PUSH_CONSTANTS Push { vec4 color; vec4 params; } push;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;
void main() { out_color = gl_FrontFacing ? vec4(0.0, 1.0, 0.0, 1.0) : vec4(1.0, 0.0, 0.0, 1.0); }
)";

const char* kColorFrag = R"(#version 450
NLBT_PUSH_CONSTANTS Push { vec4 color; vec4 params; } push;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;
void main() { out_color = push.color; }
)";

const char* kTextureFrag = R"(#version 450
NLBT_PUSH_CONSTANTS Push { vec4 color; vec4 params; } push;
layout(NLBT_SET_BINDING(2)) uniform sampler2D tex;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;
void main() { out_color = texture(tex, v_uv); }
)";

const char* kUniformFrag = R"(#version 450
layout(std140, NLBT_SET_BINDING(0)) uniform Block { vec4 color; } block;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;
void main() { out_color = block.color; }
)";

const char* kUintFrag = R"(#version 450
NLBT_PUSH_CONSTANTS Push { vec4 color; vec4 params; } push;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out uvec4 out_id;
void main() { out_id = uvec4(uint(push.params.x), 7u, 0u, 1u); }
)";

struct Push {
    float color[4];
    float params[4];
};

struct Fixture {
    std::unique_ptr<Device> device = test::create_test_device();

    std::unique_ptr<Shader> shader(ShaderStage stage, const char* name, const char* source) {
        auto s = device->create_shader({stage, name, source});
        REQUIRE_MESSAGE(s.has_value(), (s ? std::string() : s.error().message));
        return std::move(s).value();
    }

    std::unique_ptr<Pipeline> pipeline(const char* frag_source, std::vector<BindingDesc> bindings, CullMode cull,
                                       Format format = Format::RGBA8Unorm, bool depth = false) {
        vert = shader(ShaderStage::Vertex, "test.vert", kVert);
        frag = shader(ShaderStage::Fragment, "test.frag", frag_source);
        GraphicsPipelineDesc desc;
        desc.vertex = vert.get();
        desc.fragment = frag.get();
        bindings.push_back({1, BindingType::StorageBuffer});
        desc.bindings = bindings;
        desc.push_constant_bytes = sizeof(Push);
        desc.cull = cull;
        desc.color_formats = {format};
        desc.has_depth = depth;
        desc.depth_test = depth;
        desc.depth_write = depth;
        auto p = device->create_pipeline(desc);
        REQUIRE_MESSAGE(p.has_value(), (p ? std::string() : p.error().message));
        return std::move(p).value();
    }

    std::unique_ptr<Buffer> positions(const std::vector<std::array<float, 4>>& points) {
        auto b = device->create_buffer({points.size() * 16, BufferUsageStorage, "positions"});
        REQUIRE(b.has_value());
        device->write_buffer(**b, 0, points.data(), points.size() * 16);
        return std::move(b).value();
    }

    std::unique_ptr<Texture> target(Format format = Format::RGBA8Unorm, uint32_t w = kSize, uint32_t h = kSize,
                                    uint32_t extra_usage = 0) {
        auto t = device->create_texture({w, h, format, TextureUsageColorTarget | extra_usage, "target"});
        REQUIRE(t.has_value());
        return std::move(t).value();
    }

    std::vector<uint8_t> read_rgba8(const Texture& t) {
        std::vector<uint8_t> px(size_t(t.desc().width) * t.desc().height * 4);
        device->read_texture(t, {0, 0, t.desc().width, t.desc().height}, px.data());
        return px;
    }

    std::unique_ptr<Shader> vert, frag;
};

RenderPassDesc clear_pass(Texture& t, float r, float g, float b, float a = 1.0f) {
    RenderPassDesc pass;
    ColorAttachment c;
    c.texture = &t;
    c.load = LoadOp::Clear;
    c.clear_color[0] = r, c.clear_color[1] = g, c.clear_color[2] = b, c.clear_color[3] = a;
    pass.colors = {c};
    return pass;
}

const uint8_t* px(const std::vector<uint8_t>& image, uint32_t x, uint32_t y, uint32_t w = kSize) {
    return &image[(size_t(y) * w + x) * 4];
}

bool is_rgb(const uint8_t* p, int r, int g, int b) { return p[0] == r && p[1] == g && p[2] == b; }

}  // namespace

TEST_CASE("a cleared region stays inside its rect and reads back in place") {
    Fixture f;
    REQUIRE(f.device);
    auto t = f.target();
    auto cmd = f.device->create_command_list();
    cmd->begin_render_pass(clear_pass(*t, 0, 0, 1));
    cmd->end_render_pass();
    RenderPassDesc region = clear_pass(*t, 1, 1, 0);
    region.area = {8, 4, 16, 8};  // x 8..23, y 4..11 from the top row
    cmd->begin_render_pass(region);
    cmd->end_render_pass();
    f.device->wait(f.device->submit(*cmd));
    auto image = f.read_rgba8(*t);
    CHECK(is_rgb(px(image, 8, 4), 255, 255, 0));
    CHECK(is_rgb(px(image, 23, 11), 255, 255, 0));
    CHECK(is_rgb(px(image, 7, 4), 0, 0, 255));
    CHECK(is_rgb(px(image, 8, 3), 0, 0, 255));
    CHECK(is_rgb(px(image, 24, 11), 0, 0, 255));
    CHECK(is_rgb(px(image, 8, 12), 0, 0, 255));
    // A sub-rectangle readback returns exactly that rectangle, top row first.
    std::vector<uint8_t> sub(size_t(4) * 2 * 4);
    f.device->read_texture(*t, {6, 3, 4, 2}, sub.data());
    CHECK(is_rgb(&sub[0], 0, 0, 255));          // (6,3)
    CHECK(is_rgb(&sub[(4 + 2) * 4], 255, 255, 0));  // (8,4)
    test::check_no_messages();
}

TEST_CASE("an asymmetric triangle pins orientation, winding, culling and row order") {
    Fixture f;
    REQUIRE(f.device);
    // Right angle at the picture's top-left corner (NDC y = -1 is the top row), listed counter-clockwise
    // as seen on the picture: top-left, lower-left, top-middle.
    auto ccw = f.positions({{-1, -1, 0.5f, 1}, {-1, 0, 0.5f, 1}, {0, -1, 0.5f, 1}});
    auto cw = f.positions({{-1, -1, 0.5f, 1}, {0, -1, 0.5f, 1}, {-1, 0, 0.5f, 1}});
    for (CullMode cull : {CullMode::None, CullMode::Back, CullMode::Front}) {
        for (int winding = 0; winding < 2; ++winding) {
            CAPTURE(int(cull));
            CAPTURE(winding);
            auto pipe = f.pipeline(kFacingFrag, {}, cull);
            auto t = f.target();
            auto cmd = f.device->create_command_list();
            cmd->begin_render_pass(clear_pass(*t, 0, 0, 0));
            cmd->bind_pipeline(*pipe);
            cmd->bind_buffer(1, winding == 0 ? *ccw : *cw);
            Push push{};
            cmd->push_constants(&push, sizeof(push));
            cmd->draw(3);
            cmd->end_render_pass();
            f.device->wait(f.device->submit(*cmd));
            auto image = f.read_rgba8(*t);
            const bool front = winding == 0;
            const bool drawn = cull == CullMode::None || (cull == CullMode::Back) == front;
            const uint8_t* corner = px(image, 2, 2);
            if (!drawn) {
                CHECK(is_rgb(corner, 0, 0, 0));
            } else if (front) {
                CHECK(is_rgb(corner, 0, 255, 0));
            } else {
                CHECK(is_rgb(corner, 255, 0, 0));
            }
            // Asymmetry: nothing at the other three corners, the hypotenuse cuts the centre off.
            CHECK(is_rgb(px(image, kSize - 3, 2), 0, 0, 0));
            CHECK(is_rgb(px(image, 2, kSize - 3), 0, 0, 0));
            CHECK(is_rgb(px(image, kSize - 3, kSize - 3), 0, 0, 0));
            CHECK(is_rgb(px(image, kSize / 2 - 2, kSize / 2 - 2), 0, 0, 0));
            if (drawn) {
                // Inside the hypotenuse x + y = kSize / 2 (pixel centres): along the top and left edges.
                CHECK_FALSE(is_rgb(px(image, kSize / 2 - 8, 2), 0, 0, 0));
                CHECK_FALSE(is_rgb(px(image, 2, kSize / 2 - 8), 0, 0, 0));
            }
        }
    }
    test::check_no_messages();
}

TEST_CASE("a texture uploaded row 0 first samples upright (v = 0 at the top)") {
    Fixture f;
    REQUIRE(f.device);
    auto tex = f.device->create_texture({2, 2, Format::RGBA8Unorm, TextureUsageSampled, "checker"});
    REQUIRE(tex.has_value());
    const uint8_t texels[16] = {255, 0, 0, 255, 0, 255, 0, 255,  // row 0: red, green
                                0, 0, 255, 255, 255, 255, 255, 255};  // row 1: blue, white
    f.device->write_texture(**tex, texels);
    auto sampler = f.device->create_sampler({Filter::Nearest, Filter::Nearest, AddressMode::ClampToEdge,
                                             AddressMode::ClampToEdge});
    REQUIRE(sampler.has_value());
    auto pipe = f.pipeline(kTextureFrag, {{2, BindingType::SampledTexture}}, CullMode::None);
    auto tri = f.positions({{-1, -1, 0, 1}, {-1, 3, 0, 1}, {3, -1, 0, 1}});  // covers the whole target
    auto t = f.target();
    auto cmd = f.device->create_command_list();
    cmd->begin_render_pass(clear_pass(*t, 0, 0, 0));
    cmd->bind_pipeline(*pipe);
    cmd->bind_buffer(1, *tri);
    cmd->bind_texture(2, **tex, **sampler);
    Push push{};
    cmd->push_constants(&push, sizeof(push));
    cmd->draw(3);
    cmd->end_render_pass();
    f.device->wait(f.device->submit(*cmd));
    auto image = f.read_rgba8(*t);
    CHECK(is_rgb(px(image, 5, 5), 255, 0, 0));
    CHECK(is_rgb(px(image, kSize - 5, 5), 0, 255, 0));
    CHECK(is_rgb(px(image, 5, kSize - 5), 0, 0, 255));
    CHECK(is_rgb(px(image, kSize - 5, kSize - 5), 255, 255, 255));
    test::check_no_messages();
}

TEST_CASE("passes into regions of one atlas, then the atlas sampled by a later pass") {
    Fixture f;
    REQUIRE(f.device);
    auto atlas = f.target(Format::RGBA8Unorm, 32, 32, TextureUsageSampled);
    auto color_pipe = f.pipeline(kColorFrag, {}, CullMode::None);
    auto full = f.positions({{-1, -1, 0, 1}, {-1, 3, 0, 1}, {3, -1, 0, 1}});
    const float colors[4][4] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 1, 1}};
    auto cmd = f.device->create_command_list();
    cmd->begin_render_pass(clear_pass(*atlas, 0, 0, 0));
    cmd->end_render_pass();
    for (int i = 0; i < 4; ++i) {
        RenderPassDesc pass;
        pass.colors = {ColorAttachment{atlas.get(), LoadOp::Load}};
        pass.area = {int32_t((i % 2) * 16), int32_t((i / 2) * 16), 16, 16};
        cmd->begin_render_pass(pass);
        cmd->set_viewport({float(pass.area.x), float(pass.area.y), 16, 16});
        cmd->bind_pipeline(*color_pipe);
        cmd->bind_buffer(1, *full);
        Push push{};
        std::memcpy(push.color, colors[i], sizeof(push.color));
        cmd->push_constants(&push, sizeof(push));
        cmd->draw(3);
        cmd->end_render_pass();
    }
    auto sampler = f.device->create_sampler({Filter::Nearest, Filter::Nearest, AddressMode::ClampToEdge,
                                             AddressMode::ClampToEdge});
    REQUIRE(sampler.has_value());
    auto tex_pipe = f.pipeline(kTextureFrag, {{2, BindingType::SampledTexture}}, CullMode::None);
    auto t = f.target();
    cmd->begin_render_pass(clear_pass(*t, 0, 0, 0));
    cmd->bind_pipeline(*tex_pipe);
    cmd->bind_buffer(1, *full);
    cmd->bind_texture(2, *atlas, **sampler);
    Push push{};
    cmd->push_constants(&push, sizeof(push));
    cmd->draw(3);
    cmd->end_render_pass();
    f.device->wait(f.device->submit(*cmd));
    auto image = f.read_rgba8(*t);
    CHECK(is_rgb(px(image, 5, 5), 255, 0, 0));                   // region 0: top-left
    CHECK(is_rgb(px(image, kSize - 5, 5), 0, 255, 0));           // region 1: top-right
    CHECK(is_rgb(px(image, 5, kSize - 5), 0, 0, 255));           // region 2: bottom-left
    CHECK(is_rgb(px(image, kSize - 5, kSize - 5), 255, 255, 255));
    test::check_no_messages();
}

TEST_CASE("depth test keeps the nearest whatever the draw order") {
    Fixture f;
    REQUIRE(f.device);
    auto pipe = f.pipeline(kColorFrag, {}, CullMode::None, Format::RGBA8Unorm, true);
    auto near_tri = f.positions({{-1, -1, 0.25f, 1}, {-1, 3, 0.25f, 1}, {3, -1, 0.25f, 1}});
    auto far_tri = f.positions({{-1, -1, 0.75f, 1}, {-1, 3, 0.75f, 1}, {3, -1, 0.75f, 1}});
    auto depth = f.device->create_texture({kSize, kSize, Format::D32Float, TextureUsageDepthTarget, "depth"});
    REQUIRE(depth.has_value());
    for (int order = 0; order < 2; ++order) {
        auto t = f.target();
        auto cmd = f.device->create_command_list();
        RenderPassDesc pass = clear_pass(*t, 0, 0, 0);
        pass.depth = depth->get();
        pass.depth_load = LoadOp::Clear;
        pass.clear_depth = 1.0f;
        cmd->begin_render_pass(pass);
        cmd->bind_pipeline(*pipe);
        for (int k = 0; k < 2; ++k) {
            const bool near_now = (k == order);
            cmd->bind_buffer(1, near_now ? *near_tri : *far_tri);
            Push push{{near_now ? 0.0f : 1.0f, near_now ? 1.0f : 0.0f, 0, 1}, {}};
            cmd->push_constants(&push, sizeof(push));
            cmd->draw(3);
        }
        cmd->end_render_pass();
        f.device->wait(f.device->submit(*cmd));
        auto image = f.read_rgba8(*t);
        CHECK(is_rgb(px(image, 10, 10), 0, 255, 0));
    }
    // Depth beyond 1 (z > w) is clipped: clip space is [0, 1] on every backend.
    auto beyond = f.positions({{-1, -1, 1.5f, 1}, {-1, 3, 1.5f, 1}, {3, -1, 1.5f, 1}});
    auto below = f.positions({{-1, -1, -0.25f, 1}, {-1, 3, -0.25f, 1}, {3, -1, -0.25f, 1}});
    for (Buffer* b : {beyond.get(), below.get()}) {
        auto t = f.target();
        auto cmd = f.device->create_command_list();
        cmd->begin_render_pass(clear_pass(*t, 0, 0, 0));
        auto flat = f.pipeline(kColorFrag, {}, CullMode::None);
        cmd->bind_pipeline(*flat);
        cmd->bind_buffer(1, *b);
        Push push{{1, 1, 1, 1}, {}};
        cmd->push_constants(&push, sizeof(push));
        cmd->draw(3);
        cmd->end_render_pass();
        f.device->wait(f.device->submit(*cmd));
        auto image = f.read_rgba8(*t);
        CHECK(is_rgb(px(image, 10, 10), 0, 0, 0));
    }
    test::check_no_messages();
}

TEST_CASE("indexed draws see index plus vertex offset; uniform buffers bind with offsets") {
    Fixture f;
    REQUIRE(f.device);
    // Vertices 0-2 are off screen; 3-5 are the full-target triangle.
    auto verts = f.positions({{5, 5, 0, 1}, {5, 6, 0, 1}, {6, 5, 0, 1}, {-1, -1, 0, 1}, {-1, 3, 0, 1}, {3, -1, 0, 1}});
    const uint32_t indices[3] = {0, 1, 2};
    auto ib = f.device->create_buffer({sizeof(indices), BufferUsageIndex, "indices"});
    REQUIRE(ib.has_value());
    f.device->write_buffer(**ib, 0, indices, sizeof(indices));
    // Two colours 256 bytes apart (a safe uniform-offset alignment everywhere).
    std::vector<float> ubo_data(128, 0.0f);
    ubo_data[0] = 1, ubo_data[3] = 1;        // red at 0
    ubo_data[64 + 2] = 1, ubo_data[64 + 3] = 1;  // blue at 256
    auto ubo = f.device->create_buffer({ubo_data.size() * 4, BufferUsageUniform, "ubo"});
    REQUIRE(ubo.has_value());
    f.device->write_buffer(**ubo, 0, ubo_data.data(), ubo_data.size() * 4);
    auto pipe = f.pipeline(kUniformFrag, {{0, BindingType::UniformBuffer}}, CullMode::None);
    auto t = f.target();
    auto cmd = f.device->create_command_list();
    cmd->begin_render_pass(clear_pass(*t, 0, 0, 0));
    cmd->bind_pipeline(*pipe);
    cmd->bind_buffer(1, *verts);
    cmd->bind_buffer(0, **ubo, 256, 16);
    cmd->bind_index_buffer(**ib);
    cmd->draw_indexed(3, 1, 0, 3);
    cmd->end_render_pass();
    f.device->wait(f.device->submit(*cmd));
    auto image = f.read_rgba8(*t);
    CHECK(is_rgb(px(image, 10, 10), 0, 0, 255));
    test::check_no_messages();
}

TEST_CASE("occlusion and fragment-invocation queries count a known rectangle") {
    Fixture f;
    REQUIRE(f.device);
    // A 10 x 20 pixel rectangle with edges on pixel boundaries: x 8..18, y 16..36 of 64.
    auto to_ndc = [](float pixel) { return pixel / float(kSize) * 2.0f - 1.0f; };
    const float x0 = to_ndc(8), x1 = to_ndc(18), y0 = to_ndc(16), y1 = to_ndc(36);
    auto rect = f.positions({{x0, y0, 0, 1}, {x0, y1, 0, 1}, {x1, y0, 0, 1}, {x1, y0, 0, 1}, {x0, y1, 0, 1}, {x1, y1, 0, 1}});
    auto pipe = f.pipeline(kColorFrag, {}, CullMode::None, Format::RGBA8Unorm, true);
    auto depth = f.device->create_texture({kSize, kSize, Format::D32Float, TextureUsageDepthTarget, "depth"});
    REQUIRE(depth.has_value());
    auto occlusion = f.device->create_query_pool({QueryType::Occlusion, 2});
    REQUIRE_MESSAGE(occlusion.has_value(), (occlusion ? std::string() : occlusion.error().message));
    auto invocations = f.device->create_query_pool({QueryType::FragmentInvocations, 1});
    REQUIRE_MESSAGE(invocations.has_value(), (invocations ? std::string() : invocations.error().message));
    auto t = f.target();
    auto cmd = f.device->create_command_list();
    cmd->reset_queries(**occlusion, 0, 2);
    cmd->reset_queries(**invocations, 0, 1);
    RenderPassDesc pass = clear_pass(*t, 0, 0, 0);
    pass.depth = depth->get();
    cmd->begin_render_pass(pass);
    cmd->bind_pipeline(*pipe);
    cmd->bind_buffer(1, *rect);
    Push push{{1, 1, 1, 1}, {}};
    cmd->push_constants(&push, sizeof(push));
    cmd->begin_query(**occlusion, 0);
    cmd->begin_query(**invocations, 0);
    cmd->draw(6);
    cmd->end_query(**invocations, 0);
    cmd->end_query(**occlusion, 0);
    cmd->begin_query(**occlusion, 1);  // the same rectangle again fails the depth test (Less)
    cmd->draw(6);
    cmd->end_query(**occlusion, 1);
    cmd->end_render_pass();
    f.device->wait(f.device->submit(*cmd));
    uint64_t samples[2] = {0, 0}, frags = 0;
    f.device->read_queries(**occlusion, 0, 2, samples);
    f.device->read_queries(**invocations, 0, 1, &frags);
    CHECK(samples[0] == 200);
    CHECK(samples[1] == 0);
    CHECK(frags >= 200);
    CHECK(frags <= 400);  // helper invocations of partial quads may count; never fewer than the pixels
    MESSAGE(test::backend_label() << ": fragment invocations for a 200-pixel rectangle: " << frags);
    test::check_no_messages();
}

TEST_CASE("float and uint render targets read back exactly") {
    Fixture f;
    REQUIRE(f.device);
    auto full = f.positions({{-1, -1, 0, 1}, {-1, 3, 0, 1}, {3, -1, 0, 1}});
    {
        auto pipe = f.pipeline(kColorFrag, {}, CullMode::None, Format::RGBA32Float);
        auto t = f.target(Format::RGBA32Float, 8, 8);
        auto cmd = f.device->create_command_list();
        cmd->begin_render_pass(clear_pass(*t, 0, 0, 0, 0));
        cmd->bind_pipeline(*pipe);
        cmd->bind_buffer(1, *full);
        Push push{{0.125f, 2.5f, -1.0f, 0.75f}, {}};
        cmd->push_constants(&push, sizeof(push));
        cmd->draw(3);
        cmd->end_render_pass();
        f.device->wait(f.device->submit(*cmd));
        std::vector<float> out(8 * 8 * 4);
        f.device->read_texture(*t, {0, 0, 8, 8}, out.data());
        CHECK(out[0] == 0.125f);
        CHECK(out[1] == 2.5f);
        CHECK(out[2] == -1.0f);
        CHECK(out[3] == 0.75f);
    }
    {
        auto pipe = f.pipeline(kUintFrag, {}, CullMode::None, Format::RGBA32Uint);
        auto t = f.target(Format::RGBA32Uint, 8, 8);
        auto cmd = f.device->create_command_list();
        RenderPassDesc pass;
        ColorAttachment c;
        c.texture = t.get();
        c.load = LoadOp::Clear;
        c.clear_uint[0] = 99;
        pass.colors = {c};
        cmd->begin_render_pass(pass);
        cmd->bind_pipeline(*pipe);
        cmd->bind_buffer(1, *full);
        Push push{{}, {123456.0f, 0, 0, 0}};
        cmd->push_constants(&push, sizeof(push));
        cmd->draw(3);
        cmd->end_render_pass();
        f.device->wait(f.device->submit(*cmd));
        std::vector<uint32_t> out(8 * 8 * 4);
        f.device->read_texture(*t, {0, 0, 8, 8}, out.data());
        CHECK(out[0] == 123456u);
        CHECK(out[1] == 7u);
    }
    test::check_no_messages();
}

TEST_CASE("a shader error comes back as a message with the file and line") {
    Fixture f;
    REQUIRE(f.device);
    auto s = f.device->create_shader({ShaderStage::Fragment, "mine/broken.frag",
                                      "#version 450\nlayout(location = 0) out vec4 c;\nvoid main() { c = nonsense; }\n"});
    REQUIRE_FALSE(s.has_value());
    CHECK(s.error().message.find("mine/broken.frag:3") != std::string::npos);
    // Built-in shaders by name.
    auto eye = f.device->create_shader({ShaderStage::Vertex, "passes/eye.vert", ""});
    CHECK_MESSAGE(eye.has_value(), (eye ? std::string() : eye.error().message));
    test::check_no_messages();
}
