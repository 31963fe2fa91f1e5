#version 450
#extension GL_GOOGLE_include_directive : require
// Pair pipeline, stage 2: small projections rasterized in compute (visibility-buffer style). Pass 0, one
// invocation per kept pair: `tight` pairs get the quick bound (beam_bound_quick); when its pixel box is at
// most NLBT_PAIR_SMALL_BOX square, the invocation tests each of the box's pixels itself — inside the bound,
// owned by the beam, the pixel's ray hits — keeps the nearest t per texel by atomicMin on its bits (t > 0, so
// its bits order like t) and records which pixels hit; every other pair goes to the large-pair stages.
// Pass 1, one invocation per recorded small pair: the same pixels again, and where the texel's nearest t is
// this pair's, atomicMin of the triangle index (ties: the lowest index, as the draw order of the hardware
// path). One call site of pair_hit for both passes, so both compute bit-identical t.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/beam_bounds.glsl"

layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_COUNTERS)) buffer Fragments { uint fragments[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_LIST)) readonly buffer Pairs { uvec2 pairs[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_COUNTS)) buffer Counts { uint counts[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_SMALL)) buffer Small { PairHit small[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_LARGE)) buffer Large { uvec4 large[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_DEPTH)) buffer Depth { uint depth[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_WINNER)) buffer Winner { uint winner[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_OWNER)) buffer Owner { uint owner[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_POLYS)) writeonly buffer Polys { BeamPairPoly polys[]; };

#include "passes/pair_common.glsl"

NLBT_PUSH_CONSTANTS Push { PairPush p; } push;

// A pair for the large-pair stages; with `poly` (count ≥ 3) its polygon is already known.
void to_large(uint beam, uint tri, BeamPoly poly) {
    const uint at = atomicAdd(counts[NLBT_PAIR_COUNT_LARGE], 1u);
    if (at >= push.p.sizes.w) return;
    large[at] = uvec4(beam, tri, poly.count >= 3 ? NLBT_PAIR_POLY_READY : 0u, 0u);
    if (poly.count >= 3) {
        BeamPairPoly rec;
        for (int k = 0; k < 5; ++k) {
            const int a = min(2 * k, NLBT_BEAM_POLY_WORK - 1), c = min(2 * k + 1, NLBT_BEAM_POLY_WORK - 1);
            rec.v[k] = vec4(poly.v[a], poly.v[c]);
        }
        rec.info = uvec4(uint(poly.count), uint(NLBT_CASE_GENERAL), 1u, 0u);
        polys[at] = rec;
    }
    PAIR_GROW_ARGS(counts, NLBT_PAIR_ARGS_LARGE_BOUND, at / NLBT_PAIR_GROUP + 1u)
    PAIR_GROW_ARGS(counts, NLBT_PAIR_ARGS_LARGE, at + 1u)
}

void main() {
    const uint index = pair_group() * NLBT_PAIR_GROUP + gl_LocalInvocationIndex;
    const bool id_pass = push.p.mode.w != 0u;
    const uint width = push.p.mode.y;
    uint beam, tri;
    ivec2 org, size;
    uvec2 mask = uvec2(0u);
    vec3 lo = vec3(0.0), hi = vec3(1.0);
    if (!id_pass) {
        if (index >= min(counts[NLBT_PAIR_COUNT_PAIRS], push.p.sizes.y)) return;
        beam = pairs[index].x;
        tri = pairs[index].y;
        if (push.p.mode.z == 0u) {
            to_large(beam, tri, beam_poly_empty());
            return;
        }
        const BeamInfo b = beams[beam];
        const BeamQuick q = beam_bound_quick(b, corners[3u * tri].xyz, corners[3u * tri + 1u].xyz,
                                             corners[3u * tri + 2u].xyz);
        if (q.state == NLBT_QUICK_EMPTY) return;
        if (q.state == NLBT_QUICK_UNKNOWN) {
            to_large(beam, tri, beam_poly_empty());
            return;
        }
        lo = q.lo;
        hi = q.hi;
        // The pixel box of the hexagon lo ≤ ω ≤ hi (beam_poly_box takes ω3's bounds as −ω1 − ω2).
        const BeamPoly hex = beam_poly_box(vec3(lo.x, lo.y, lo.z - 1.0), vec3(hi.x, hi.y, hi.z - 1.0));
        if (hex.count < 3) return;
        const BeamRegion r = regions[beam];
        vec2 pmin = vec2(3.0e38), pmax = vec2(-3.0e38);
        for (int k = 0; k < hex.count; ++k) {
            const vec3 w = beam_omega(hex.v[k]);
            const vec2 p = w.x * r.p12.xy + w.y * r.p12.zw + w.z * r.p3.xy;
            pmin = min(pmin, p);
            pmax = max(pmax, p);
        }
        const ivec4 rb = pair_region_box(r, width);
        org = max(ivec2(floor(pmin - 0.5)), rb.xy);
        const ivec2 last = min(ivec2(ceil(pmax - 0.5)), rb.zw);
        size = last - org + 1;
        if (size.x <= 0 || size.y <= 0) return;
        if (size.x > int(NLBT_PAIR_SMALL_BOX) || size.y > int(NLBT_PAIR_SMALL_BOX)) {
            // Large: rasterized by a workgroup from the quick hexagon, or from the full tight polygon when
            // large projections are to be refined (raster.z).
            to_large(beam, tri, push.p.raster.z != 0.0 ? beam_poly_empty() : hex);
            return;
        }
        atomicAdd(counts[NLBT_PAIR_COUNT_QUICK], 1u);
    } else {
        if (index >= min(counts[NLBT_PAIR_COUNT_SMALL], push.p.sizes.z)) return;
        const PairHit h = small[index];
        beam = h.pair.x;
        tri = h.pair.y;
        org = ivec2(int(h.pair.z & 0xffffu), int(h.pair.z >> 16u));
        size = ivec2(int(h.pair.w & 0xffu), int((h.pair.w >> 8u) & 0xffu));
        mask = h.mask.xy;
    }
    const BeamInfo b = beams[beam];
    const BeamRegion r = regions[beam];
    uint tested = 0u;
    uvec2 hits = uvec2(0u);
    for (int j = 0; j < size.y; ++j) {
        for (int i = 0; i < size.x; ++i) {
            const uint bit = uint(j * int(NLBT_PAIR_SMALL_BOX) + i);
            const uint word = bit >> 5u, m = 1u << (bit & 31u);
            const uvec2 px = uvec2(org + ivec2(i, j));
            if (id_pass) {
                if (((word == 0u ? mask.x : mask.y) & m) == 0u) continue;
            } else {
                const vec3 w = beam_omega_2d(vec2(px) + vec2(0.5), r.p12.xy, r.p12.zw, r.p3.xy);
                if (any(lessThan(w, lo - 2e-6)) || any(greaterThan(w, hi + 2e-6))) continue;
                tested += 1u;
            }
            BeamHit h;
            bool back;
            if (!pair_hit(b, r, tri, px, h, back)) continue;
            const uint texel = px.y * width + px.x;
            const uint bits = floatBitsToUint(h.t);
            if (!id_pass) {
                atomicMin(depth[texel], bits);
                if (word == 0u) hits.x |= m; else hits.y |= m;
            } else if (depth[texel] == bits) {
                atomicMin(winner[texel], tri);
                owner[texel] = beam;
            }
        }
    }
    if (id_pass) return;
    if (tested != 0u) atomicAdd(fragments[beam], tested);
    if (hits.x == 0u && hits.y == 0u) return;
    const uint at = atomicAdd(counts[NLBT_PAIR_COUNT_SMALL], 1u);
    if (at >= push.p.sizes.z) return;
    small[at] = PairHit(uvec4(beam, tri, uint(org.x) | (uint(org.y) << 16u), uint(size.x) | (uint(size.y) << 8u)),
                        uvec4(hits, 0u, 0u));
    PAIR_GROW_ARGS(counts, NLBT_PAIR_ARGS_SMALL, at / NLBT_PAIR_GROUP + 1u)
}
