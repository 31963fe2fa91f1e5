#version 450
#extension GL_GOOGLE_include_directive : require
// Pair pipeline, the raster stage (visibility-buffer style): every rasterization is a tile of at most
// NLBT_PAIR_SMALL_BOX² pixels tested by one invocation, in three passes (PairPush.mode.w):
// - PAIRS, one invocation per kept pair: `tight` pairs get the quick bound (beam_bound_quick); when its pixel
//   box fits one tile the invocation rasterizes it — per pixel inside the hexagon: owned by the beam, the
//   pixel's ray hits — keeping the nearest t per texel by atomicMin on its bits (t > 0 orders like its bits);
//   every other pair goes to the large list (with the hexagon as its polygon where large pairs are not refined);
// - TILES, one invocation per tile of a large pair's polygon box (pair_bound.comp made them): the same, with
//   the polygon grown by the margin as the inside test;
// - IDS, one invocation per recorded tile that hit: where the texel's nearest t is this pair's, atomicMin of the
//   triangle index (ties: the lowest index, the hardware path's draw order within a draw), owner = beam.
// One call site of pair_hit serves all three, so every pass computes bit-identical t.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"
#include "shared/beam_bounds.glsl"

layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_COUNTERS)) buffer Fragments { uint fragments[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_POLYS)) buffer Polys { BeamPairPoly polys[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_LIST)) readonly buffer Pairs { uvec2 pairs[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_COUNTS)) buffer Counts { uint counts[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_SMALL)) buffer Small { PairHit small[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_LARGE)) buffer Large { uvec4 large[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_TILES)) readonly buffer Tiles { uvec2 tiles[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_DEPTH)) buffer Depth { uint depth[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_WINNER)) buffer Winner { uint winner[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_OWNER)) buffer Owner { uint owner[]; };

#include "passes/pair_common.glsl"

NLBT_PUSH_CONSTANTS Push { PairPush p; } push;

// A pair for the large-pair stages; with `poly` (count ≥ 3) its polygon is already known.
void to_large(uint beam, uint tri, BeamPoly poly) {
    const uint at = atomicAdd(counts[NLBT_PAIR_COUNT_LARGE], 1u);
    if (at >= push.p.sizes.w) return;
    large[at] = uvec4(beam, tri, poly.count >= 3 ? NLBT_PAIR_POLY_READY : 0u, 0u);
    if (poly.count >= 3) polys[at] = beam_pair_poly(poly, NLBT_CASE_GENERAL, 1, 0);
    PAIR_GROW_ARGS(counts, NLBT_PAIR_ARGS_LARGE_BOUND, at / NLBT_PAIR_GROUP + 1u)
}

void main() {
    const uint index = pair_group() * NLBT_PAIR_GROUP + gl_LocalInvocationIndex;
    const uint pass = push.p.mode.w;
    const uint width = push.p.mode.y;
    uint beam, tri;
    ivec2 org, size;
    uvec2 mask = uvec2(0u);
    vec3 lo = vec3(-1.0), hi = vec3(2.0);
    vec3 edges[NLBT_BEAM_POLY_MAX];  // TILES: inward unit normal (xy), inside when dot(normal, centre) ≥ z
    int edge_count = 0;
    if (pass == NLBT_PAIR_PASS_PAIRS) {
        if (index >= min(counts[NLBT_PAIR_COUNT_PAIRS], push.p.sizes.y)) return;
        beam = pairs[index].x;
        tri = pairs[index].y;
        if (push.p.mode.z == 0u) {
            to_large(beam, tri, beam_poly_empty());
            return;
        }
        const uint t = tri & NLBT_PAIR_TRIANGLE_MASK;
        const BeamQuick q = beam_bound_quick(beams[beam], corners[3u * t].xyz, corners[3u * t + 1u].xyz,
                                             corners[3u * t + 2u].xyz);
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
        const ivec4 box = pair_poly_box(hex, regions[beam], 0.0);
        org = box.xy;
        size = box.zw - box.xy + 1;
        if (size.x <= 0 || size.y <= 0) return;
        if (size.x > int(NLBT_PAIR_SMALL_BOX) || size.y > int(NLBT_PAIR_SMALL_BOX)) {
            // Large: tiles of the quick hexagon, or of tight's full polygon when large projections are refined.
            to_large(beam, tri, push.p.raster.z != 0.0 ? beam_poly_empty() : hex);
            return;
        }
        atomicAdd(counts[NLBT_PAIR_COUNT_QUICK], 1u);
    } else if (pass == NLBT_PAIR_PASS_TILES) {
        if (index >= min(counts[NLBT_PAIR_COUNT_TILES], push.p.tiles.x)) return;
        const uvec2 tile = tiles[index];
        const uvec4 e = large[tile.x];
        beam = e.x;
        tri = e.y;
        org = ivec2(int(tile.y & 0xffffu), int(tile.y >> 16u));
        const ivec2 last = ivec2(int(e.w & 0xffffu), int(e.w >> 16u));
        size = min(last - org + 1, ivec2(int(NLBT_PAIR_SMALL_BOX)));
        const BeamPoly poly = beam_pair_poly_read(polys[tile.x]);
        edge_count = pair_poly_edges(poly, regions[beam], push.p.raster.x, edges);
        if (edge_count < 0) return;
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
            const vec2 centre = vec2(px) + vec2(0.5);
            if (pass == NLBT_PAIR_PASS_IDS) {
                if (((word == 0u ? mask.x : mask.y) & m) == 0u) continue;
            } else if (pass == NLBT_PAIR_PASS_PAIRS) {
                const vec3 w = beam_omega_2d(centre, r.p12.xy, r.p12.zw, r.p3.xy);
                if (any(lessThan(w, lo - 2e-6)) || any(greaterThan(w, hi + 2e-6))) continue;
                tested += 1u;
            } else {
                bool inside = true;
                for (int k = 0; k < edge_count; ++k) inside = inside && dot(edges[k].xy, centre) >= edges[k].z;
                if (!inside) continue;
                tested += 1u;
            }
            BeamHit h;
            if (!pair_hit(b, r, tri, px, h)) continue;
            const uint texel = px.y * width + px.x;
            const uint bits = floatBitsToUint(abs(h.t));
            if (pass != NLBT_PAIR_PASS_IDS) {
                atomicMin(depth[texel], bits);
                if (word == 0u) hits.x |= m; else hits.y |= m;
            } else if (depth[texel] == bits) {
                atomicMin(winner[texel], tri & NLBT_PAIR_TRIANGLE_MASK);
                owner[texel] = beam;
            }
        }
    }
    if (pass == NLBT_PAIR_PASS_IDS) return;
    if (tested != 0u) atomicAdd(fragments[beam], tested);
    if (hits.x == 0u && hits.y == 0u) return;
    const uint at = atomicAdd(counts[NLBT_PAIR_COUNT_SMALL], 1u);
    if (at >= push.p.sizes.z) return;
    small[at] = PairHit(uvec4(beam, tri, uint(org.x) | (uint(org.y) << 16u), uint(size.x) | (uint(size.y) << 8u)),
                        uvec4(hits, 0u, 0u));
    PAIR_GROW_ARGS(counts, NLBT_PAIR_ARGS_SMALL, at / NLBT_PAIR_GROUP + 1u)
}
