// Compute rasterization of small projections beside the hardware path (BeamDraw::compute_small): the CPU's tight
// bounds give each pair whose polygon's box spans a few pixels boxes of at most NLBT_PAIR_SMALL_BOX² pixels, and one
// invocation tests every pixel centre of a box with the pixel's ray exactly as the beam pass's fragment stage
// (passes/beam_fragment.glsl) does — ownership, the ray of the beam's kind (NLBT_BEAM_PARAM: one variant per kind;
// NLBT_BEAM_MAPPED_ONLY: a normal-mapped bump beam's from the direction atlas), the hit, the side rules — so a hit
// has the very (t, u, v) the rasterized triangle would have given. Two passes, two variants of this file (not a
// branch on a push constant: llvmpipe runs every branch of a shader, taken or not):
// - depth: the nearest t per texel by atomicMin on its bits (t > 0 orders like its bits), and as the box's mask
//   its pixels whose hit lowered (or met) the texel's t when it came: the others are behind an earlier hit;
// - ids (NLBT_SMALL_IDS): where the texel's nearest t is this pair's, atomicMin of the triangle, and the hit record
//   of the triangle that lowered it (of hits at exactly equal t, not always the lowest triangle's).
// passes/beam_small_merge.frag then writes the records into the hit target through the depth test, so the nearer of
// a texel's compute hit and its rasterized hit stays.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/pair_pass.h"

layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLE_IDS)) readonly buffer TriangleIds { uint triangle_ids[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SMALL_BOXES)) readonly buffer Boxes { uvec4 boxes[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SMALL_MASKS)) buffer Masks { uvec2 masks[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_DEPTH)) buffer Depth { uint depth[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_WINNER)) buffer Winner { uint winner[]; };
// The hit record in two halves: each buffer stays within a storage binding's range at a 4096² atlas on lavapipe.
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SMALL_RECORDS)) buffer Records { uvec2 records[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SMALL_UVS)) buffer Uvs { uvec2 uvs[]; };

#ifdef NLBT_BEAM_MAPPED_ONLY
// Normal-mapped bump beams (NLBT_BEAM_FLAG_MAPPED): their rays per texel, as the fragment stage reads them.
layout(NLBT_SET_BINDING(NLBT_SLOT_BEAM_DIRECTIONS)) uniform sampler2D directions;
#endif

// x: first box, y: box count, z: the atlas width, w: unused.
NLBT_PUSH_CONSTANTS Push { uvec4 p; } push;

// beam_fragment.glsl's test of one pixel centre (the same ownership and ray, and beam_pass_hit): the hit record
// (id + 1, t negated on the back side, u, v), x = 0 for none.
uvec4 small_hit(BeamInfo b, BeamRegion r, uint beam, uint pair_triangle, vec2 centre) {
    const vec3 w = beam_omega_2d(centre, r.p12.xy, r.p12.zw, r.p3.xy);
#ifdef NLBT_BEAM_MAPPED_ONLY
    // Normal-mapped bump beams: the owner and the ray from the direction atlas, the origin alone computed.
    const vec4 given = texelFetch(directions, ivec2(centre), 0);
    if (given.w != float(beam)) return uvec4(0u);
    BeamRay ray;
    ray.origin = beam_origin_as(b, w, NLBT_BEAM_PARAM);
    ray.dir = given.xyz;
#else
    if (w.x < 0.0 || w.y < 0.0 || w.z < 0.0) return uvec4(0u);
    const BeamRay ray = beam_ray_as(b, w, NLBT_BEAM_PARAM);
#endif
    const uint tri = pair_triangle & NLBT_PAIR_TRIANGLE_MASK;
    const vec3 q1 = corners[3u * tri].xyz, q2 = corners[3u * tri + 1u].xyz, q3 = corners[3u * tri + 2u].xyz;
    const float sides = corners[3u * tri].w;
    const BeamHit h = beam_pass_hit(ray, q1, q2, q3, sides, (pair_triangle & NLBT_PAIR_TRIANGLE_CCW_ONLY) != 0u,
                                    (pair_triangle & NLBT_PAIR_TRIANGLE_CW_ONLY) != 0u);
    if (!h.hit) return uvec4(0u);
    return uvec4(triangle_ids[tri] + 1u, floatBitsToUint(h.t), floatBitsToUint(h.uv.x), floatBitsToUint(h.uv.y));
}

void main() {
    const uint index = gl_WorkGroupID.y * gl_NumWorkGroups.x * 64u + gl_GlobalInvocationID.x;
    if (index >= push.p.y) return;
    const uint at = push.p.x + index;
    const uvec4 e = boxes[at];
    const uint beam = e.x;
    const ivec2 org = ivec2(int(e.z & 0xffffu), int(e.z >> 16u));
    const ivec2 size = ivec2(int(e.w & 0xffu), int((e.w >> 8u) & 0xffu));
    const BeamInfo b = beams[beam];
    const BeamRegion r = regions[beam];
#ifdef NLBT_SMALL_IDS
    const uvec2 mask = masks[at];
    if (mask.x == 0u && mask.y == 0u) return;
    const uint tri = e.y & NLBT_PAIR_TRIANGLE_MASK;
#else
    uvec2 mask = uvec2(0u);
#endif
    for (int j = 0; j < size.y; ++j) {
        for (int i = 0; i < size.x; ++i) {
            const uint bit = uint(j * int(NLBT_PAIR_SMALL_BOX) + i);
            const uint word = bit >> 5u, m = 1u << (bit & 31u);
#ifdef NLBT_SMALL_IDS
            if (((word == 0u ? mask.x : mask.y) & m) == 0u) continue;
#endif
            const uvec2 px = uvec2(org + ivec2(i, j));
            const uvec4 hit = small_hit(b, r, beam, e.y, vec2(px) + vec2(0.5));
            if (hit.x == 0u) continue;
            const uint texel = px.y * push.p.z + px.x;
            const uint bits = hit.y & 0x7fffffffu;  // |t|
#ifdef NLBT_SMALL_IDS
            if (depth[texel] == bits && tri <= atomicMin(winner[texel], tri)) {
                records[texel] = hit.xy;
                uvs[texel] = hit.zw;
            }
#else
            // Only a hit that lowered the texel's depth (or met it) can be its nearest at the end: depth only falls.
            if (atomicMin(depth[texel], bits) >= bits) {
                if (word == 0u) mask.x |= m; else mask.y |= m;
            }
#endif
        }
    }
#ifndef NLBT_SMALL_IDS
    masks[at] = mask;
#endif
}
