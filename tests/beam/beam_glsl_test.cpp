// The shared beam math compiles as GLSL too: small vertex and fragment shaders that include every beam file
// and call its entry points compile for Vulkan and GL SPIR-V (and GL GLSL) through nlbt::shader::compile.
#include "shader/shader_compiler.hpp"
#include "shared/beam_bounds.glsl"
#include "shared/beam_ray.glsl"

#include <doctest/doctest.h>

#include <cstddef>

using namespace nlbt;

// BeamInfo travels in a std430 buffer: vec4 and uvec4 members only, so C++ and GLSL agree on every offset.
static_assert(sizeof(glsl::BeamInfo) == 38 * 16);
static_assert(offsetof(glsl::BeamInfo, ctrl_pos) == 14 * 16);
static_assert(offsetof(glsl::BeamInfo, sides) == 34 * 16);
static_assert(offsetof(glsl::BeamInfo, info) == 37 * 16);
static_assert(sizeof(glsl::Beam) == 11 * 16);

namespace {

const char* kVertex = R"(#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared/beam_bounds.glsl"
#include "shared/beam_ray.glsl"

layout(std430, NLBT_SET_BINDING(1)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(2)) readonly buffer Inputs { Beam inputs[]; };
layout(std430, NLBT_SET_BINDING(3)) readonly buffer Triangles { vec4 corners[]; };
NLBT_PUSH_CONSTANTS Push { uvec4 mode; } push;

layout(location = 0) out vec3 v_omega;
layout(location = 1) flat out int v_case;

void main() {
    const int corner = int(NLBT_VERTEX_INDEX) % NLBT_BEAM_POLY_MAX;
    const int tri = int(NLBT_VERTEX_INDEX) / NLBT_BEAM_POLY_MAX;
    BeamInfo b = beams[push.mode.z];
    if (push.mode.y != 0u) b = beam_prepare(inputs[push.mode.z]);
    const vec3 q1 = corners[3 * tri].xyz, q2 = corners[3 * tri + 1].xyz, q3 = corners[3 * tri + 2].xyz;
    const bool seen = beam_cone_meets_sphere(b, (q1 + q2 + q3) / 3.0, length(q1 - q2) + length(q1 - q3));
    const BeamBound r = beam_bound(b, q1, q2, q3, push.mode.x);
    const int n = seen ? r.poly.count : 0;
    v_omega = beam_omega(r.poly.v[min(corner, max(n - 1, 0))]);
    v_case = r.table2_case;
    gl_Position = vec4(v_omega.xy * 2.0 - 1.0, 0.0, corner < n ? 1.0 : 0.0);
}
)";

const char* kFragment = R"(#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared/beam_ray.glsl"

layout(std430, NLBT_SET_BINDING(1)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(3)) readonly buffer Triangles { vec4 corners[]; };
layout(location = 0) in vec3 v_omega;
layout(location = 1) flat in int v_case;
layout(location = 0) out vec4 color;

void main() {
    const BeamInfo b = beams[0];
    const vec3 w = beam_omega_2d(gl_FragCoord.xy, vec2(0.0), vec2(256.0, 0.0), vec2(0.0, 256.0));
    const BeamHit h = beam_intersect(beam_ray(b, w), corners[0].xyz, corners[1].xyz, corners[2].xyz);
    if (!h.hit || v_omega.x < 0.0) discard;
    gl_FragDepth = h.t / (1.0 + h.t);
    color = vec4(h.uv, float(v_case), 1.0);
}
)";

}  // namespace

TEST_CASE("the beam math compiles as GLSL for every target") {
    for (auto target : {shader::Target::Vulkan, shader::Target::OpenGLSpirv, shader::Target::OpenGLGlsl}) {
        INFO("target " << int(target));
        auto v = shader::compile(gpu::ShaderStage::Vertex, "beam_check.vert", kVertex, target);
        REQUIRE_MESSAGE(v.has_value(), (v ? std::string() : v.error().message));
        auto f = shader::compile(gpu::ShaderStage::Fragment, "beam_check.frag", kFragment, target);
        REQUIRE_MESSAGE(f.has_value(), (f ? std::string() : f.error().message));
        if (target == shader::Target::OpenGLGlsl) {
            CHECK(v->glsl.find("beam_bound") != std::string::npos);
        } else {
            CHECK(v->spirv.size() > 1000);  // the bounding code really is in there
            CHECK(f->spirv[0] == 0x07230203u);
        }
    }
}

TEST_CASE("a GLSL error in a beam file names the file") {
    const std::string src =
        "#version 450\n#extension GL_GOOGLE_include_directive : require\n"
        "#include \"shared/beam_ray.glsl\"\nvoid main() { BeamRay r = beam_ray(1.0); }\n";
    auto r = shader::compile(gpu::ShaderStage::Fragment, "bad_beam.frag", src, shader::Target::Vulkan);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().message.find("bad_beam.frag:4") != std::string::npos);
}
