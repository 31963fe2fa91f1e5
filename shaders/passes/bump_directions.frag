#version 450
#extension GL_GOOGLE_include_directive : require
// Bump directions (§4.3.2, "C0 followed by standard bump mapping"): per atlas texel of a normal-mapped beam, the ray
// the beam pass casts there. The C0 ray, smooth normal, tangent and texture coordinate are interpolated over the BT
// triangle; the normal map is sampled there (level 0, filtered here from texelFetch exactly as
// engine/scene/normal_map.hpp's sample_texture does on the CPU, in float: a sampler filters at the device's own
// precision, which the CPU's δ of these rays could not follow) and the C0 ray turned to the reflection about the
// perturbed normal (shared/bump.glsl). δ of the beam (engine/bt/bt_bump.cpp, engine/render/bump_beams.cpp) bounds the
// turn from above.
#include "shared/bindings.h"
#include "shared/bump.glsl"
#include "shared/beam_ray.glsl"

layout(NLBT_SET_BINDING(NLBT_SLOT_NORMAL_MAP)) uniform sampler2D normal_map;

// x: the group's first beam (the vertex stage's); y, z: the map's wrap modes along u and v (WrapMode: 0 repeat, 1 clamp
// to edge, 2 mirrored repeat); w: 1 for bilinear, 0 for nearest (its mag filter)
NLBT_PUSH_CONSTANTS Push { uvec4 first; vec4 scale; } push;

// An integer texel coordinate after the wrap mode (normal_map.hpp's wrap). The remainder through a float quotient: an
// integer % is a scalar division per lane on llvmpipe.
int wrap_texel(int i, int size, uint mode) {
    if (mode == 1u) return clamp(i, 0, size - 1);
    const int period = mode == 2u ? 2 * size : size;
    int m = i - period * int(floor(float(i) / float(period)));
    m += m < 0 ? period : (m >= period ? -period : 0);  // a quotient rounded across an integer
    return mode == 2u && m >= size ? 2 * size - 1 - m : m;
}

vec3 fetch(int x, int y, ivec2 size) {
    return texelFetch(normal_map, ivec2(wrap_texel(x, size.x, push.first.y), wrap_texel(y, size.y, push.first.z)), 0)
        .rgb;
}

vec3 sample_map(vec2 uv) {
    const ivec2 size = textureSize(normal_map, 0);
    if (push.first.w == 0u) {
        const vec2 p = floor(uv * vec2(size));
        return fetch(int(p.x), int(p.y), size);
    }
    const vec2 p = uv * vec2(size) - 0.5;
    const vec2 p0 = floor(p);
    const vec2 a = p - p0;
    const int x = int(p0.x), y = int(p0.y);
    const vec3 top = mix(fetch(x, y, size), fetch(x + 1, y, size), a.x);
    const vec3 bottom = mix(fetch(x, y + 1, size), fetch(x + 1, y + 1, size), a.x);
    return mix(top, bottom, a.y);
}

// The beam's values interpolated by the rasterizer (the vertex stage gives each grown corner the linear extension of
// the triangle's): the same as the CPU's at the texel centre's ω up to rounding, which the CPU's δ margin holds. One
// load of the beam per corner instead of per texel.
layout(location = 0) in vec3 v_omega;
layout(location = 1) in vec3 v_dir;
layout(location = 2) in vec3 v_normal;
layout(location = 3) in vec3 v_tangent;
layout(location = 4) in vec2 v_uv;
layout(location = 5) flat in vec3 v_beam;  // x: handedness, y: normal scale, z: owner
layout(location = 0) out vec4 out_direction;

void main() {
    // The texels whose centres lie in the triangle (a hair of tolerance: on a shared edge the later draw owns it).
    if (min(min(v_omega.x, v_omega.y), v_omega.z) < -1e-4) discard;
    const vec3 n = normalize(v_normal);
    const vec3 ts = bump_decode(sample_map(v_uv), v_beam.y);
    const vec3 np = bump_perturb_normal(n, vec4(v_tangent, v_beam.x), ts);
    out_direction = vec4(bump_reflect(v_dir, n, np), v_beam.z);
}
