#version 450
#extension GL_GOOGLE_include_directive : require
// Bump directions: one triangle per normal-mapped beam, its atlas triangle grown about the incentre so that every
// pixel whose centre lies in it (edges included, whatever the rasterizer's tie rule) is covered.
#include "shared/bindings.h"
#include "shared/bump.glsl"
#include "shared/beam_ray.glsl"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BUMP_BEAMS)) readonly buffer Beams { BumpBeam beams[]; };

// x: the group's first beam (yzw: the fragment stage's); zw: 2 / atlas width, 2 / atlas height
NLBT_PUSH_CONSTANTS Push { uvec4 first; vec4 scale; } push;

layout(location = 0) out vec3 v_omega;
layout(location = 1) out vec3 v_dir;
layout(location = 2) out vec3 v_normal;
layout(location = 3) out vec3 v_tangent;
layout(location = 4) out vec2 v_uv;
layout(location = 5) flat out vec3 v_beam;  // x: handedness, y: normal scale, z: owner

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
    // The corner's barycentrics in the triangle (outside it: the grown corner) and the values there.
    const vec3 w = beam_omega_2d(px, p[0], p[1], p[2]);
    v_omega = w;
    v_dir = w.x * b.dirs[0].xyz + w.y * b.dirs[1].xyz + w.z * b.dirs[2].xyz;
    v_normal = w.x * b.normals[0].xyz + w.y * b.normals[1].xyz + w.z * b.normals[2].xyz;
    v_tangent = w.x * b.tangents[0].xyz + w.y * b.tangents[1].xyz + w.z * b.tangents[2].xyz;
    v_uv = w.x * b.uv01.xy + w.y * b.uv01.zw + w.z * b.uv2.xy;
    v_beam = vec3(b.tangents[0].w, b.p3.z, b.owner.x);
}
