#version 450
#extension GL_GOOGLE_include_directive : require
// Atlas shading, first draw: each texel's hit → the depth of its shading group (NLBT_SHADE_GROUP_DEPTH of
// NLBT_SHADE_GROUP: its material's texture group, and whether it reads a mirror's picture); texels without a hit keep
// the cleared depth, which no group's draw matches.
#include "shared/bindings.h"
#include "shared/composite_data.h"
#include "shared/scene_data.h"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MATERIALS)) readonly buffer Materials { MaterialData materials[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SHADE_TRIANGLES)) readonly buffer Triangles { ShadeTriangle tris[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_ATLAS_HITS)) uniform usampler2D hits;

// w: NLBT_SHADE_* flags (NLBT_SHADE_CHILDREN or NLBT_SHADE_PLACEHOLDER: mirror and refractor hits go to their own
// groups)
NLBT_PUSH_CONSTANTS Push { uvec4 group; } push;

void main() {
    const uint id = texelFetch(hits, ivec2(gl_FragCoord.xy), 0).x;
    if (id == 0u) discard;
    const MaterialData m = materials[tris[id - 1u].info.x];
    const bool specular = (m.flags.x == NLBT_KIND_MIRROR || m.flags.x == NLBT_KIND_REFRACTOR) &&
                          (push.group.w & (NLBT_SHADE_CHILDREN | NLBT_SHADE_PLACEHOLDER)) != 0u;
    gl_FragDepth = NLBT_SHADE_GROUP_DEPTH(NLBT_SHADE_GROUP(m.flags.y, specular));
}
