#version 450
#extension GL_GOOGLE_include_directive : require
// Atlas shading (deferred, §4.2's "shade from the hit"): each texel's hit record → the shared shading model at
// the hit point. One draw per base-colour texture (push.group: 0 = untextured materials, k + 1 = texture k),
// after atlas_classify.frag wrote each texel's group as depth: the depth test EQUAL runs before this shader, so
// it sees only texels with a hit of its own group (no per-texel branch on the material, no counter: the
// occlusion query counts the texels).
#include "shared/bindings.h"
#include "shared/composite_data.h"
#include "shared/frame_data.h"
#include "shared/shading.glsl"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MATERIALS)) readonly buffer Materials { MaterialData materials[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SHADE_TRIANGLES)) readonly buffer Triangles { ShadeTriangle tris[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_BASE_COLOR)) uniform sampler2D base_color_texture;
layout(NLBT_SET_BINDING(NLBT_SLOT_ATLAS_HITS)) uniform usampler2D hits;

NLBT_PUSH_CONSTANTS Push { uvec4 group; } push;  // x: texture group

layout(early_fragment_tests) in;
layout(location = 0) out vec4 out_color;

void main() {
    const uvec4 h = texelFetch(hits, ivec2(gl_FragCoord.xy), 0);
    const ShadeTriangle tri = tris[h.x - 1u];
    const MaterialData m = materials[tri.info.x];
    const float t = uintBitsToFloat(h.y);
    const float u = uintBitsToFloat(h.z), v = uintBitsToFloat(h.w);
    const vec3 b = vec3(1.0 - u - v, u, v);
    const vec3 p = b.x * tri.p[0].xyz + b.y * tri.p[1].xyz + b.z * tri.p[2].xyz;
    vec3 n = normalize(b.x * tri.n[0].xyz + b.y * tri.n[1].xyz + b.z * tri.n[2].xyz);
    // The ray met the side the winding faces away from: the side the normals point to unless the draw's
    // transform mirrors (the eye pass's rule).
    if ((t < 0.0) != (tri.info.z != 0u)) n = -n;
    const vec2 uv = b.x * tri.uv01.xy + b.y * tri.uv01.zw + b.z * tri.uv2.xy;
    vec4 base = m.base_color;
    if (m.flags.y != 0u) base *= textureLod(base_color_texture, uv, 0.0);  // neighbours are other triangles: no derivatives
    const uint kind = m.flags.x;
    vec3 color;
    if (kind == NLBT_KIND_UNLIT) {
        color = base.rgb;
    } else if (kind == NLBT_KIND_MIRROR || kind == NLBT_KIND_REFRACTOR) {
        color = placeholder_color(kind);  // a mirror seen in a mirror: one bounce for now
    } else {
        color = base.rgb * frame.ambient.rgb;
        for (uint k = 0u; k < frame.counts.x; ++k) {
            vec3 l;
            const vec3 e = light_incident(frame.lights[k], p, l);
            color += lambert(base.rgb, n, l, e);
        }
    }
    out_color = vec4(color, 1.0);
}
