#version 450
#extension GL_GOOGLE_include_directive : require
// Pair pipeline, stage 1 (§4.7.1 per triangle): one workgroup per chunk of a beam's draw; each invocation
// cone-culls one scene triangle (beam_may_reach on its bounding sphere, the CPU tree's test, and beam_may_face
// for single-sided ones) and leaves out
// the beam's own base's fine triangles; survivors are appended to the pair list, and the next stage's
// dispatch arguments grow with it.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/beam_prepare.glsl"

layout(local_size_x = 64) in;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_CHUNKS)) readonly buffer Chunks { PairChunk chunks[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_LIST)) writeonly buffer Pairs { uvec2 pairs[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_COUNTS)) buffer Counts { uint counts[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_EXCLUDE)) readonly buffer Exclude { uint candidates[]; };

#include "passes/pair_common.glsl"

NLBT_PUSH_CONSTANTS Push { PairPush p; } push;

bool excluded(PairChunk c, uint tri) {
    if ((c.draw.w & NLBT_PAIR_CHUNK_EXCLUDE) == 0u) return false;
    const uint f = c.exclude.y + (tri - c.exclude.z);
    for (uint k = candidates[f]; k < candidates[f + 1u]; ++k)
        if (candidates[k] == c.exclude.x) return true;
    return false;
}

void main() {
    const uint chunk = pair_group();
    if (chunk >= push.p.sizes.x) return;
    const PairChunk c = chunks[chunk];
    if (gl_LocalInvocationIndex >= c.draw.z) return;
    const uint tri = c.draw.y + gl_LocalInvocationIndex;
    if ((c.draw.w & NLBT_PAIR_CHUNK_CULL) != 0u) {
        const vec4 sphere = beam_triangle_sphere(corners[3u * tri].xyz, corners[3u * tri + 1u].xyz,
                                                 corners[3u * tri + 2u].xyz);
        if (!beam_may_reach(beams[c.draw.x], sphere.xyz, sphere.w)) return;
        // Single-sided triangles facing away from every ray of the beam (the CPU culling's beam_may_face).
        const vec3 n = cross(corners[3u * tri + 1u].xyz - corners[3u * tri].xyz,
                             corners[3u * tri + 2u].xyz - corners[3u * tri].xyz);
        if (!beam_may_face(beams[c.draw.x], n, corners[3u * tri].w)) return;
    }
    if (excluded(c, tri)) return;
    const uint at = atomicAdd(counts[NLBT_PAIR_COUNT_PAIRS], 1u);
    const uint sides = ((c.draw.w & NLBT_PAIR_CHUNK_CCW_ONLY) != 0u ? NLBT_PAIR_TRIANGLE_CCW_ONLY : 0u) |
                       ((c.draw.w & NLBT_PAIR_CHUNK_CW_ONLY) != 0u ? NLBT_PAIR_TRIANGLE_CW_ONLY : 0u);
    if (at < push.p.sizes.y) pairs[at] = uvec2(c.draw.x, tri | sides);
    PAIR_GROW_ARGS(counts, NLBT_PAIR_ARGS_PAIRS, min(at + 1u, push.p.sizes.y) / NLBT_PAIR_GROUP + 1u)
}
