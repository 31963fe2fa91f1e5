#version 450
#extension GL_GOOGLE_include_directive : require
// Eye pass (the eye beam B0): ordinary rasterization with vertex pulling from storage buffers.
#include "shared/bindings.h"
#include "shared/frame_data.h"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_POSITIONS)) readonly buffer Positions { vec4 positions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_NORMALS)) readonly buffer Normals { vec4 normals[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_TEXCOORDS)) readonly buffer Texcoords { vec2 texcoords[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_DRAWS)) readonly buffer Draws { DrawData draws[]; };

NLBT_PUSH_CONSTANTS Push { uvec4 draw; } push;  // x = draw index

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;

void main() {
    const uint i = uint(NLBT_VERTEX_INDEX);
    const DrawData d = draws[push.draw.x];
    const vec4 world = d.world * vec4(positions[i].xyz, 1.0);
    v_world = world.xyz;
    v_normal = mat3(d.normal_matrix) * normals[i].xyz;
    v_uv = texcoords[i];
    gl_Position = frame.view_projection * world;
}
