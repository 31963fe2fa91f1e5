#version 450
#extension GL_GOOGLE_include_directive : require
// Beam pass prepass (vertex stage only): one invocation per (beam, scene triangle) pair computes its
// bounding polygon once and stores it, so that the 21 fan vertices of the main pass only read it.
// Nothing is rasterized: every vertex lies outside the clip volume.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/beam_bounds.glsl"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_POLYS)) writeonly buffer Polys { BeamPairPoly polys[]; };

NLBT_PUSH_CONSTANTS Push { BeamPush p; } push;

void main() {
    const uint pair = uint(NLBT_VERTEX_INDEX);
    gl_Position = vec4(4.0, 0.0, 0.5, 1.0);
    if (pair >= push.p.draw.z) return;  // padding up to a whole triangle
    const uint tri = push.p.draw.y + pair;
    const BeamBound r = beam_bound(beams[push.p.draw.x], corners[3u * tri].xyz, corners[3u * tri + 1u].xyz,
                                   corners[3u * tri + 2u].xyz, push.p.draw.w);
    polys[push.p.select.z + pair] = beam_pair_poly(r.poly, r.table2_case, r.planes, r.flags);
}
