// Helpers of the GL backend's own tests: a GL device with debug output recorded, small shaders.
#pragma once

#include "gl/gl_device.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace nlbt::test::gl {

// A GL device with KHR_debug messages recorded for check_no_messages().
inline std::unique_ptr<gpu::Device> make_gl_device(bool use_spirv = true) {
    gpu::GlDeviceOptions options;
    options.debug_output = true;
    options.on_message = test_device_options().on_message;
    options.use_spirv = use_spirv;
    auto device = gpu::create_gl_device(options);
    REQUIRE_MESSAGE(device.has_value(), (device ? std::string() : device.error().message));
    return std::move(device).value();
}

// Vertex pulling: a storage buffer of {vec4 position; vec4 colour} at slot 0, optional tint push constant.
inline const char* kPulledVertex = R"(#version 450
struct Vertex { vec4 position; vec4 color; };
layout(std430, NLBT_SET_BINDING(0)) readonly buffer Vertices { Vertex vertices[]; };
NLBT_PUSH_CONSTANTS Push { vec4 tint; vec4 offset; } push;
layout(location = 0) out vec4 v_color;
void main() {
    const Vertex v = vertices[NLBT_VERTEX_INDEX];
    v_color = v.color * push.tint;
    gl_Position = vec4(v.position.xy + push.offset.xy, v.position.z, 1.0);
}
)";

inline const char* kColorFragment = R"(#version 450
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = v_color; }
)";

// A triangle over the whole target with uv = 0 at NDC -1 (row 0): samples slot 1 at uv * scale + bias.
inline const char* kFullscreenVertex = R"(#version 450
layout(location = 0) out vec2 v_uv;
NLBT_PUSH_CONSTANTS Push { vec4 scale_bias; } push;
void main() {
    const vec2 p = vec2(float((NLBT_VERTEX_INDEX & 1) * 4 - 1), float((NLBT_VERTEX_INDEX & 2) * 2 - 1));
    v_uv = (p * 0.5 + 0.5) * push.scale_bias.xy + push.scale_bias.zw;
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

inline const char* kSampleFragment = R"(#version 450
layout(NLBT_SET_BINDING(1)) uniform sampler2D u_texture;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() { o_color = texture(u_texture, v_uv); }
)";

struct Vertex {
    float position[4];
    float color[4];
};

// Two triangles covering [x0, x1] x [y0, y1] in NDC, counter-clockwise as seen on the picture.
inline std::vector<Vertex> quad(float x0, float y0, float x1, float y1, const float color[4], float z = 0.5f) {
    auto v = [&](float x, float y) {
        Vertex out{{x, y, z, 1.0f}, {color[0], color[1], color[2], color[3]}};
        return out;
    };
    return {v(x0, y0), v(x0, y1), v(x1, y1), v(x0, y0), v(x1, y1), v(x1, y0)};
}

inline std::unique_ptr<gpu::Shader> make_shader(gpu::Device& device, gpu::ShaderStage stage, const char* name,
                                                const char* source) {
    auto s = device.create_shader({stage, name, source});
    REQUIRE_MESSAGE(s.has_value(), (s ? std::string() : s.error().message));
    return std::move(s).value();
}

template <typename T>
std::unique_ptr<T> must(Result<std::unique_ptr<T>> r) {
    REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
    return std::move(r).value();
}

inline std::unique_ptr<gpu::Buffer> storage_buffer(gpu::Device& device, const void* data, uint64_t bytes,
                                                   uint32_t usage = gpu::BufferUsageStorage) {
    auto buffer = must(device.create_buffer({bytes, usage, "test buffer"}));
    device.write_buffer(*buffer, 0, data, bytes);
    return buffer;
}

inline Image8 read_rgba8(gpu::Device& device, const gpu::Texture& texture) {
    Image8 image(int(texture.desc().width), int(texture.desc().height));
    device.read_texture(texture, {0, 0, texture.desc().width, texture.desc().height}, image.rgba.data());
    return image;
}

inline void fill_rect(Image8& image, int x0, int y0, int x1, int y1, const uint8_t rgba[4]) {
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) std::memcpy(image.pixel(x, y), rgba, 4);
}

}  // namespace nlbt::test::gl
