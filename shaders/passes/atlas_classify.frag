#version 450
#extension GL_GOOGLE_include_directive : require
// Atlas shading, first draw: each texel's hit → the depth of its material's texture group
// (NLBT_SHADE_GROUP_DEPTH); texels without a hit keep the cleared depth, which no group's draw matches.
#include "shared/bindings.h"
#include "shared/composite_data.h"
#include "shared/scene_data.h"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MATERIALS)) readonly buffer Materials { MaterialData materials[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SHADE_TRIANGLES)) readonly buffer Triangles { ShadeTriangle tris[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_ATLAS_HITS)) uniform usampler2D hits;

void main() {
    const uint id = texelFetch(hits, ivec2(gl_FragCoord.xy), 0).x;
    if (id == 0u) discard;
    gl_FragDepth = NLBT_SHADE_GROUP_DEPTH(materials[tris[id - 1u].info.x].flags.y);
}
