#version 450
#extension GL_GOOGLE_include_directive : require
// Eye pass for mirrors textured from the atlas: like eye.vert, but indices are pulled here (non-indexed draw),
// so the fragment stage knows its fine triangle (gl_PrimitiveID would need the geometry-shader feature).
#include "shared/bindings.h"
#include "shared/frame_data.h"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_POSITIONS)) readonly buffer Positions { vec4 positions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_NORMALS)) readonly buffer Normals { vec4 normals[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_DRAWS)) readonly buffer Draws { DrawData draws[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_INDICES)) readonly buffer Indices { uint indices[]; };

// x: draw index, y: 1 when the transform mirrors, z: first index of the primitive, w: its vertex offset
NLBT_PUSH_CONSTANTS Push { uvec4 draw; } push;

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec3 v_object;
layout(location = 3) flat out uint v_triangle;

void main() {
    const uint k = uint(NLBT_VERTEX_INDEX);
    const uint i = indices[push.draw.z + k] + push.draw.w;
    const DrawData d = draws[push.draw.x];
    v_object = positions[i].xyz;
    const vec4 world = d.world * vec4(v_object, 1.0);
    v_world = world.xyz;
    v_normal = mat3(d.normal_matrix) * normals[i].xyz;
    v_triangle = k / 3u;
    gl_Position = frame.view_projection * world;
}
