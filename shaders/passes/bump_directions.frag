#version 450
#extension GL_GOOGLE_include_directive : require
// Bump directions (§4.3.2, "C0 followed by standard bump mapping"): per atlas texel of a normal-mapped beam, the ray
// the beam pass casts there. ω comes from the pixel centre exactly as beam_fragment.glsl computes it; the C0 ray,
// smooth normal, tangent and texture coordinate are interpolated over the BT triangle with it; the normal map is
// sampled there (level 0, filtered here from texelFetch exactly as engine/scene/normal_map.cpp's sample_texture does
// on the CPU, in float: a sampler filters at the device's own precision, which the CPU's δ of these rays could
// not follow) and the C0 ray turned to the reflection about the perturbed normal (shared/bump.glsl). δ of the
// beam (engine/bt/bt_bump.cpp, engine/render/bump_beams.cpp) bounds the turn from above.
#include "shared/bindings.h"
#include "shared/bump.glsl"
#include "shared/beam_ray.glsl"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BUMP_BEAMS)) readonly buffer Beams { BumpBeam beams[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_NORMAL_MAP)) uniform sampler2D normal_map;

// x: the group's first beam (the vertex stage's); y, z: the map's wrap modes along u and v (WrapMode: 0 repeat, 1 clamp
// to edge, 2 mirrored repeat); w: 1 for bilinear, 0 for nearest (its mag filter)
NLBT_PUSH_CONSTANTS Push { uvec4 first; vec4 scale; } push;

// An integer texel coordinate after the wrap mode (normal_map.cpp's wrap).
int wrap_texel(int i, int size, uint mode) {
    if (mode == 1u) return clamp(i, 0, size - 1);
    if (mode == 2u) {
        int m = i % (2 * size);
        if (m < 0) m += 2 * size;
        return m < size ? m : 2 * size - 1 - m;
    }
    const int m = i % size;
    return m < 0 ? m + size : m;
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

layout(location = 0) flat in uint v_beam;
layout(location = 0) out vec4 out_direction;

void main() {
    const BumpBeam b = beams[v_beam];
    const vec3 w = beam_omega_2d(gl_FragCoord.xy, b.p12.xy, b.p12.zw, b.p3.xy);
    // The texels whose centres lie in the triangle (a hair of tolerance: on a shared edge the later draw owns it).
    if (min(min(w.x, w.y), w.z) < -1e-4) discard;
    const vec3 d = w.x * b.dirs[0].xyz + w.y * b.dirs[1].xyz + w.z * b.dirs[2].xyz;
    const vec3 n = normalize(w.x * b.normals[0].xyz + w.y * b.normals[1].xyz + w.z * b.normals[2].xyz);
    const vec3 t = w.x * b.tangents[0].xyz + w.y * b.tangents[1].xyz + w.z * b.tangents[2].xyz;
    const vec2 uv = w.x * b.uv01.xy + w.y * b.uv01.zw + w.z * b.uv2.xy;
    const vec3 ts = bump_decode(sample_map(uv), b.p3.z);
    const vec4 frame_t = vec4(t, b.tangents[0].w);
    const vec3 np = bump_perturb_normal(n, frame_t, ts);
    out_direction = vec4(bump_reflect(d, n, np), b.owner.x);
}
