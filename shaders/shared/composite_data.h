// Records of the atlas shading and the mirror composite (passes/atlas_shade.*, passes/eye_mirror.*), shared by
// C++ and GLSL (std430, vec4 members only).
#ifndef NLBT_COMPOSITE_DATA_H
#define NLBT_COMPOSITE_DATA_H

#include "shared/glsl_cpp.h"

NLBT_GLSL_NAMESPACE_BEGIN

// A scene triangle of the frame as the atlas shading reads it: world corners and normals, texture coordinates.
struct ShadeTriangle {
    vec4 p[3];    // xyz world positions
    vec4 n[3];    // xyz world normals (not normalised)
    vec4 uv01;    // texture coordinates of corners 0 (xy) and 1 (zw)
    vec4 uv2;     // xy: of corner 2
    uvec4 info;   // x: material index, y: draw, z: 1 when the draw's transform mirrors
};

// Atlas shading classifies every texel with a hit by the texture group of its material (0: untextured, k + 1:
// scene texture k) as this depth, then draws each group with the depth test EQUAL, so each texel is shaded once,
// by its group's draw, and texels of other groups never reach the fragment shader. Exact in D32 for any group
// below 2^24.
#define NLBT_SHADE_GROUP_DEPTH(group) (float((group) + 1u) * (1.0f / 16777216.0f))

// Per draw of the eye pass: how a mirror draw finds its BT triangles (unused for other draws).
struct MirrorDrawData {
    uvec4 info;  // x: first entry of the draw's fine-triangle offset table in the candidate buffer,
                 // y: first BT triangle (NLBT_SLOT_BT_TRIANGLES), z: first region (NLBT_SLOT_BT_REGIONS), w: 1 = mirror
};

NLBT_GLSL_NAMESPACE_END

#endif
