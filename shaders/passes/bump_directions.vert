#version 450
#extension GL_GOOGLE_include_directive : require
// Bump directions: one triangle per normal-mapped beam, its atlas triangle grown about the incentre so that every
// pixel whose centre lies in it (edges included, whatever the rasterizer's tie rule) is covered.
#include "shared/bindings.h"
#include "shared/bump.glsl"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BUMP_BEAMS)) readonly buffer Beams { BumpBeam beams[]; };

// x: the group's first beam (yzw: the fragment stage's); zw: 2 / atlas width, 2 / atlas height
NLBT_PUSH_CONSTANTS Push { uvec4 first; vec4 scale; } push;

layout(location = 0) flat out uint v_beam;

void main() {
    const uint vid = uint(NLBT_VERTEX_INDEX);
    const uint beam = push.first.x + vid / 3u;
    const BumpBeam b = beams[beam];
    const vec2 p[3] = vec2[3](b.p12.xy, b.p12.zw, b.p3.xy);
    const float la = length(p[2] - p[1]), lb = length(p[0] - p[2]), lc = length(p[1] - p[0]);
    const float perimeter = max(la + lb + lc, 1e-6);
    const vec2 incentre = (la * p[0] + lb * p[1] + lc * p[2]) / perimeter;
    const float area2 = abs((p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x));
    const float inradius = max(area2 / perimeter, 1e-6);
    // Every edge moves out by 0.75 pixel; the other regions lie two guard texels away.
    const vec2 px = incentre + (p[vid % 3u] - incentre) * ((inradius + 0.75) / inradius);
    gl_Position = vec4(px * push.scale.zw - 1.0, 0.5, 1.0);
    v_beam = beam;
}
