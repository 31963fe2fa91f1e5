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

// Per draw of the eye pass: how a mirror draw finds its BT triangles (unused for other draws).
struct MirrorDrawData {
    uvec4 info;  // x: first entry of the draw's fine-triangle offset table in the candidate buffer,
                 // y: first BT triangle (NLBT_SLOT_BT_TRIANGLES), z: first region (NLBT_SLOT_BT_REGIONS), w: 1 = mirror
};

NLBT_GLSL_NAMESPACE_END

#endif
