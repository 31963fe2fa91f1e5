#version 450
#extension GL_GOOGLE_include_directive : require
// Pair pipeline, stage 4: large pairs, one workgroup each, its invocations striding over the polygon's pixel
// box. A pixel is tested when its centre lies inside the polygon grown by the margin (the hardware path's
// fragments, without its sub-pixel snapping). Pass 0 keeps the nearest t per texel (atomicMin), pass 1 the
// triangle of that t, as in pair_small.comp: one call site of pair_hit for both passes.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/beam_bounds.glsl"

layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_POLYS)) readonly buffer Polys { BeamPairPoly polys[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_COUNTERS)) buffer Fragments { uint fragments[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_COUNTS)) readonly buffer Counts { uint counts[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_LARGE)) readonly buffer Large { uvec4 large[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_DEPTH)) buffer Depth { uint depth[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_WINNER)) buffer Winner { uint winner[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_OWNER)) buffer Owner { uint owner[]; };

#include "passes/pair_common.glsl"

NLBT_PUSH_CONSTANTS Push { PairPush p; } push;

shared vec2 s_corner[NLBT_BEAM_POLY_MAX];
shared vec3 s_edge[NLBT_BEAM_POLY_MAX];  // inward unit normal (xy) and offset: inside when dot ≥ z
shared int s_count;

void main() {
    const uint index = pair_group();
    if (index >= min(counts[NLBT_PAIR_COUNT_LARGE], push.p.sizes.w)) return;
    const uvec4 e = large[index];
    const ivec2 org = ivec2(int(e.z & 0xffffu), int(e.z >> 16u)), last = ivec2(int(e.w & 0xffffu), int(e.w >> 16u));
    if (any(lessThan(last, org))) return;
    const uint beam = e.x, tri = e.y;
    const BeamRegion r = regions[beam];
    if (gl_LocalInvocationIndex == 0u) {
        const BeamPairPoly rec = polys[index];
        const int n = min(int(rec.info.x), int(NLBT_BEAM_POLY_MAX));
        for (int k = 0; k < n; ++k) {
            const vec2 w12 = (k % 2 == 0) ? rec.v[k / 2].xy : rec.v[k / 2].zw;
            const vec3 w = beam_omega(w12);
            s_corner[k] = w.x * r.p12.xy + w.y * r.p12.zw + w.z * r.p3.xy;
        }
        // Corners are counter-clockwise in (ω1, ω2); the atlas map may mirror them.
        const float area = (r.p12.z - r.p12.x) * (r.p3.y - r.p12.y) - (r.p12.w - r.p12.y) * (r.p3.x - r.p12.x);
        const float side = area >= 0.0 ? 1.0 : -1.0;
        int m = 0;
        for (int k = 0; k < n; ++k) {
            const vec2 a = s_corner[k], d = s_corner[(k + 1) % n] - a;
            const float len = length(d);
            if (len <= 0.0) continue;
            const vec2 inward = side * vec2(-d.y, d.x) / len;
            s_edge[m] = vec3(inward, dot(inward, a) - push.p.raster.x);
            m += 1;
        }
        s_count = n >= 3 ? m : 0;
    }
    barrier();
    const bool id_pass = push.p.mode.w != 0u;
    const uint width = push.p.mode.y;
    const BeamInfo b = beams[beam];
    const ivec2 size = last - org + 1;
    const int count = s_count;
    uint tested = 0u;
    for (int k = int(gl_LocalInvocationIndex); k < size.x * size.y && count > 0; k += int(NLBT_PAIR_GROUP)) {
        const uvec2 px = uvec2(org + ivec2(k % size.x, k / size.x));
        const vec2 c = vec2(px) + vec2(0.5);
        bool inside = true;
        for (int i = 0; i < count; ++i) inside = inside && dot(s_edge[i].xy, c) >= s_edge[i].z;
        if (!inside) continue;
        tested += 1u;
        BeamHit h;
        bool back;
        if (!pair_hit(b, r, tri, px, h, back)) continue;
        const uint texel = px.y * width + px.x;
        const uint bits = floatBitsToUint(h.t);
        if (!id_pass) {
            atomicMin(depth[texel], bits);
        } else if (depth[texel] == bits) {
            atomicMin(winner[texel], tri);
            owner[texel] = beam;
        }
    }
    if (!id_pass && tested != 0u) atomicAdd(fragments[beam], tested);
}
