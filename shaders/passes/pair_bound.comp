#version 450
#extension GL_GOOGLE_include_directive : require
// Pair pipeline, the bound stage: the polygon of every large pair — the mode's beam_bound (for `tight` the full
// bound, refinement included), or the quick hexagon the raster stage stored — and its pixel box cut into
// tiles of NLBT_PAIR_SMALL_BOX² pixels for the raster stage's TILES pass.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"
#include "shared/beam_bounds.glsl"

layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_POLYS)) buffer Polys { BeamPairPoly polys[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_COUNTS)) buffer Counts { uint counts[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_LARGE)) buffer Large { uvec4 large[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_TILES)) writeonly buffer Tiles { uvec2 tiles[]; };

#include "passes/pair_common.glsl"

NLBT_PUSH_CONSTANTS Push { PairPush p; } push;

void main() {
    const uint index = pair_group() * NLBT_PAIR_GROUP + gl_LocalInvocationIndex;
    if (index >= min(counts[NLBT_PAIR_COUNT_LARGE], push.p.sizes.w)) return;
    const uint beam = large[index].x, tri = large[index].y & NLBT_PAIR_TRIANGLE_MASK;
    BeamPoly poly;
    if (large[index].z == NLBT_PAIR_POLY_READY) {
        poly = beam_pair_poly_read(polys[index]);
    } else {
        const BeamBound bound = beam_bound(beams[beam], corners[3u * tri].xyz, corners[3u * tri + 1u].xyz,
                                           corners[3u * tri + 2u].xyz, push.p.mode.x);
        poly = bound.poly;
        // Test hook: a deliberately broken bound, shrunk about the mean of its corners.
        if (push.p.raster.y != 1.0 && poly.count >= 3) {
            vec2 c = vec2(0.0);
            for (int k = 0; k < poly.count; ++k) c += poly.v[k];
            c /= float(poly.count);
            for (int k = 0; k < poly.count; ++k) poly.v[k] = c + push.p.raster.y * (poly.v[k] - c);
        }
        polys[index] = beam_pair_poly(poly, bound.table2_case, bound.planes, bound.flags);
    }
    if (poly.count < 3) return;
    const ivec4 box = pair_poly_box(poly, regions[beam], push.p.raster.x);
    if (box.z < box.x || box.w < box.y) return;
    large[index].zw = uvec2(uint(box.x) | (uint(box.y) << 16u), uint(box.z) | (uint(box.w) << 16u));
    const ivec2 n = (box.zw - box.xy + int(NLBT_PAIR_SMALL_BOX)) / int(NLBT_PAIR_SMALL_BOX);
    const uint first = atomicAdd(counts[NLBT_PAIR_COUNT_TILES], uint(n.x * n.y));
    for (int j = 0; j < n.y; ++j)
        for (int i = 0; i < n.x; ++i) {
            const uint at = first + uint(j * n.x + i);
            if (at >= push.p.tiles.x) continue;
            const ivec2 o = box.xy + int(NLBT_PAIR_SMALL_BOX) * ivec2(i, j);
            tiles[at] = uvec2(index, uint(o.x) | (uint(o.y) << 16u));
        }
    PAIR_GROW_ARGS(counts, NLBT_PAIR_ARGS_TILES, min(first + uint(n.x * n.y), push.p.tiles.x) / NLBT_PAIR_GROUP + 1u)
}
