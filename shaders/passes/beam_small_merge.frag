#version 450
#extension GL_GOOGLE_include_directive : require
// The compute-rasterized small boxes' hits (passes/beam_small.glsl) into the beam pass's hit target, one full-atlas
// triangle (passes/fullscreen.vert) through the depth test at the fragment stage's depth of t: texels without a
// compute hit keep what the triangles left, and where both hit the nearer stays (the rasterized one at equal t).
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_PAIR_WINNER)) readonly buffer Winner { uint winner[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SMALL_RECORDS)) readonly buffer Records { uvec2 records[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SMALL_UVS)) readonly buffer Uvs { uvec2 uvs[]; };

NLBT_PUSH_CONSTANTS Push { uvec4 p; } push;  // z: the atlas width

layout(location = 0) out uvec4 out_hit;

void main() {
    const uint texel = uint(gl_FragCoord.y) * push.p.z + uint(gl_FragCoord.x);
    if (winner[texel] == NLBT_PAIR_NO_HIT) discard;
    const uvec4 hit = uvec4(records[texel], uvs[texel]);
    gl_FragDepth = abs(uintBitsToFloat(hit.y)) * NLBT_BEAM_DEPTH_SCALE;
    out_hit = hit;
}
