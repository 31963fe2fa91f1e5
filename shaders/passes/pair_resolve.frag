#version 450
#extension GL_GOOGLE_include_directive : require
// Pair pipeline, last stage: the visibility buffer (nearest t's bits, its triangle, the owning beam) into the
// hit target the rest of the frame reads (RGBA32Uint: id + 1, t negated on the back side, u, v; zero where
// nothing was hit), one full-atlas triangle (passes/fullscreen.vert). t is the stored one, exactly the
// rasterizer's; the barycentrics come from the winner's ray once more.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"
#include "shared/beam_ray.glsl"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLE_IDS)) readonly buffer TriangleIds { uint triangle_ids[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_DEPTH)) readonly buffer Depth { uint depth[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_WINNER)) readonly buffer Winner { uint winner[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_OWNER)) readonly buffer Owner { uint owner[]; };

NLBT_PUSH_CONSTANTS Push { PairPush p; } push;

layout(location = 0) out uvec4 out_hit;

void main() {
    const uvec2 px = uvec2(gl_FragCoord.xy);
    const uint texel = px.y * push.p.mode.y + px.x;
    const uint tri = winner[texel];
    if (tri == NLBT_PAIR_NO_HIT) {
        out_hit = uvec4(0u);
        return;
    }
    const uint beam = owner[texel];
    const BeamRegion r = regions[beam];
    const vec3 w = beam_omega_2d(vec2(px) + vec2(0.5), r.p12.xy, r.p12.zw, r.p3.xy);
    const BeamRay ray = beam_ray(beams[beam], w);
    const vec3 q1 = corners[3u * tri].xyz, q2 = corners[3u * tri + 1u].xyz, q3 = corners[3u * tri + 2u].xyz;
    // Möller–Trumbore's barycentrics without its early-outs: this ray hit the triangle in the raster stage.
    const vec3 e1 = q2 - q1, e2 = q3 - q1;
    const vec3 pv = cross(ray.dir, e2);
    const float inv = 1.0 / dot(e1, pv);
    const vec3 tv = ray.origin - q1;
    const float u = clamp(dot(tv, pv) * inv, 0.0, 1.0);
    const float v = clamp(dot(ray.dir, cross(tv, e1)) * inv, 0.0, 1.0 - u);
    const bool back = dot(cross(e1, e2), ray.dir) > 0.0;
    const float t = uintBitsToFloat(depth[texel]);
    out_hit = uvec4(triangle_ids[tri] + 1u, floatBitsToUint(back ? -t : t), floatBitsToUint(u), floatBitsToUint(v));
}
