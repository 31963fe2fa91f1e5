#version 450
#extension GL_GOOGLE_include_directive : require
// Pair pipeline, stage 3: the bounding polygon of every large pair (beam_bound in the chosen mode; for
// `tight` the full bound, refinement included), stored for the large-pair raster with its pixel box.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/beam_bounds.glsl"

layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_POLYS)) buffer Polys { BeamPairPoly polys[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_COUNTS)) readonly buffer Counts { uint counts[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_LARGE)) buffer Large { uvec4 large[]; };

#include "passes/pair_common.glsl"

NLBT_PUSH_CONSTANTS Push { PairPush p; } push;

void main() {
    const uint index = pair_group() * NLBT_PAIR_GROUP + gl_LocalInvocationIndex;
    if (index >= min(counts[NLBT_PAIR_COUNT_LARGE], push.p.sizes.w)) return;
    const uint beam = large[index].x, tri = large[index].y;
    BeamBound bound;
    if (large[index].z == NLBT_PAIR_POLY_READY) {
        // The small stage stored the quick bound's hexagon.
        const BeamPairPoly rec = polys[index];
        bound.poly.count = int(rec.info.x);
        for (int k = 0; k < bound.poly.count; ++k) bound.poly.v[k] = (k % 2 == 0) ? rec.v[k / 2].xy : rec.v[k / 2].zw;
        bound.table2_case = int(rec.info.y);
        bound.planes = int(rec.info.z);
        bound.flags = int(rec.info.w);
    } else {
        bound = beam_bound(beams[beam], corners[3u * tri].xyz, corners[3u * tri + 1u].xyz, corners[3u * tri + 2u].xyz,
                           push.p.mode.x);
    }
    BeamPoly poly = bound.poly;
    // Test hook: a deliberately broken bound, shrunk about the mean of its corners.
    if (push.p.raster.y != 1.0 && poly.count >= 3) {
        vec2 c = vec2(0.0);
        for (int k = 0; k < poly.count; ++k) c += poly.v[k];
        c /= float(poly.count);
        for (int k = 0; k < poly.count; ++k) poly.v[k] = c + push.p.raster.y * (poly.v[k] - c);
    }
    BeamPairPoly rec;
    for (int k = 0; k < 5; ++k) {
        const int a = min(2 * k, NLBT_BEAM_POLY_WORK - 1), c = min(2 * k + 1, NLBT_BEAM_POLY_WORK - 1);
        rec.v[k] = vec4(poly.v[a], poly.v[c]);
    }
    rec.info = uvec4(uint(max(poly.count, 0)), uint(bound.table2_case), uint(bound.planes), uint(bound.flags));
    polys[index] = rec;
    // The pixel box of the polygon grown by the margin, inside the region's box; empty: x1 < x0.
    const BeamRegion r = regions[beam];
    const float margin = push.p.raster.x;
    vec2 pmin = vec2(3.0e38), pmax = vec2(-3.0e38);
    for (int k = 0; k < poly.count; ++k) {
        const vec3 w = beam_omega(poly.v[k]);
        const vec2 q = w.x * r.p12.xy + w.y * r.p12.zw + w.z * r.p3.xy;
        pmin = min(pmin, q);
        pmax = max(pmax, q);
    }
    const ivec4 rb = pair_region_box(r, push.p.mode.y);
    const ivec2 org = max(ivec2(floor(pmin - margin - 0.5)), rb.xy);
    const ivec2 last = min(ivec2(ceil(pmax + margin - 0.5)), rb.zw);
    const bool empty = poly.count < 3 || any(lessThan(last, org));
    large[index].zw = empty ? uvec2(1u, 0u) : uvec2(uint(org.x) | (uint(org.y) << 16u), uint(last.x) | (uint(last.y) << 16u));
}
