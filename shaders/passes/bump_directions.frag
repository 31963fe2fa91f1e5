#version 450
#extension GL_GOOGLE_include_directive : require
// Bump directions (§4.3.2, "C0 followed by standard bump mapping"): per atlas texel of a normal-mapped beam, the ray
// the beam pass casts there. ω comes from the pixel centre exactly as beam_fragment.glsl computes it; the C0 ray,
// smooth normal, tangent and texture coordinate are interpolated over the BT triangle with it; the normal map is
// sampled there (level 0, the texture's own sampler) and the C0 ray turned to the reflection about the perturbed
// normal (shared/bump.glsl). δ of the beam (engine/bt/bt_bump.cpp) bounds the turn from above.
#include "shared/bindings.h"
#include "shared/bump.glsl"
#include "shared/beam_ray.glsl"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BUMP_BEAMS)) readonly buffer Beams { BumpBeam beams[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_NORMAL_MAP)) uniform sampler2D normal_map;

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
    const vec3 ts = bump_decode(textureLod(normal_map, uv, 0.0).rgb, b.p3.z);
    const vec4 frame_t = vec4(t, b.tangents[0].w);
    const vec3 np = bump_perturb_normal(n, frame_t, ts);
    // The normal the beam's C0 field reflected about: the smooth one, or a sub-beam's cone axis in this frame.
    const vec3 na = bump_perturb_normal(n, frame_t, b.axis.xyz);
    out_direction = vec4(bump_reflect(d, na, np), b.axis.w);
}
