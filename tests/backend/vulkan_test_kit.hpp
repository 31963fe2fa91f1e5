// Small shaders and helpers shared by the Vulkan backend's own tests (device interface only).
#pragma once

#include "device/device.hpp"

#include <doctest/doctest.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace nlbt::test::vulkan_kit {

// Positions pulled from a storage buffer at slot 0.
inline const char* kPulledVert = R"(#version 450
layout(std430, NLBT_SET_BINDING(0)) readonly buffer Positions { vec4 positions[]; };
void main() { gl_Position = positions[NLBT_VERTEX_INDEX]; }
)";

// A triangle covering the whole viewport; depth from push.
inline const char* kFullscreenVert = R"(#version 450
NLBT_PUSH_CONSTANTS Push { vec4 color; vec4 depth; } push;
void main() {
    vec2 p = vec2((NLBT_VERTEX_INDEX << 1) & 2, NLBT_VERTEX_INDEX & 2);
    gl_Position = vec4(p * 2.0 - 1.0, push.depth.x, 1.0);
}
)";

// The same with uv (0,0) at NDC (-1,-1), the top-left of the viewport, for sampling.
inline const char* kFullscreenUvVert = R"(#version 450
NLBT_PUSH_CONSTANTS Push { vec4 color; vec4 depth; } push;
layout(location = 0) out vec2 v_uv;
void main() {
    vec2 p = vec2((NLBT_VERTEX_INDEX << 1) & 2, NLBT_VERTEX_INDEX & 2);
    v_uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, push.depth.x, 1.0);
}
)";

inline const char* kColorFrag = R"(#version 450
NLBT_PUSH_CONSTANTS Push { vec4 color; vec4 depth; } push;
layout(location = 0) out vec4 out_color;
void main() { out_color = push.color; }
)";

inline const char* kSampleFrag = R"(#version 450
layout(NLBT_SET_BINDING(1)) uniform sampler2D tex;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;
void main() { out_color = texture(tex, v_uv); }
)";

struct Push {
    float color[4];
    float depth[4];
};

inline std::unique_ptr<gpu::Shader> shader(gpu::Device& d, gpu::ShaderStage stage, const std::string& name,
                                           const char* source) {
    auto s = d.create_shader({stage, name, source});
    REQUIRE_MESSAGE(s.has_value(), (s ? std::string() : s.error().message));
    return std::move(s).value();
}

inline std::unique_ptr<gpu::Texture> texture(gpu::Device& d, uint32_t w, uint32_t h, gpu::Format format, uint32_t usage,
                                             const std::string& name = "") {
    auto t = d.create_texture({w, h, format, usage, name});
    REQUIRE_MESSAGE(t.has_value(), (t ? std::string() : t.error().message));
    return std::move(t).value();
}

inline std::unique_ptr<gpu::Buffer> buffer(gpu::Device& d, uint64_t size, uint32_t usage, const void* data) {
    auto b = d.create_buffer({size, usage, "test buffer"});
    REQUIRE_MESSAGE(b.has_value(), (b ? std::string() : b.error().message));
    if (data) d.write_buffer(**b, 0, data, size);
    return std::move(b).value();
}

inline std::unique_ptr<gpu::Pipeline> pipeline(gpu::Device& d, gpu::GraphicsPipelineDesc desc) {
    auto p = d.create_pipeline(desc);
    REQUIRE_MESSAGE(p.has_value(), (p ? std::string() : p.error().message));
    return std::move(p).value();
}

// A colour pipeline over the full-screen triangle, one RGBA8 target, optional depth.
inline gpu::GraphicsPipelineDesc fullscreen_color(const gpu::Shader& vert, const gpu::Shader& frag, bool depth) {
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = &vert;
    desc.fragment = &frag;
    desc.push_constant_bytes = sizeof(Push);
    desc.color_formats = {gpu::Format::RGBA8Unorm};
    desc.has_depth = depth;
    desc.depth_test = depth;
    desc.depth_write = depth;
    desc.debug_name = "fullscreen colour";
    return desc;
}

inline std::vector<uint8_t> read_rgba8(gpu::Device& d, const gpu::Texture& t, gpu::Rect rect = {}) {
    if (rect.width == 0) rect = {0, 0, t.desc().width, t.desc().height};
    std::vector<uint8_t> out(size_t(rect.width) * rect.height * 4);
    d.read_texture(t, rect, out.data());
    return out;
}

inline std::array<int, 4> pixel(const std::vector<uint8_t>& rgba, uint32_t width, uint32_t x, uint32_t y) {
    const uint8_t* p = &rgba[(size_t(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
}

inline bool near(const std::array<int, 4>& a, const std::array<int, 4>& b, int tolerance = 1) {
    for (int i = 0; i < 4; ++i)
        if (std::abs(a[i] - b[i]) > tolerance) return false;
    return true;
}

}  // namespace nlbt::test::vulkan_kit
