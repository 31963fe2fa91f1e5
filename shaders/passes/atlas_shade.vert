#version 450
#extension GL_GOOGLE_include_directive : require
// Atlas shading: one triangle over the whole atlas (the fragment stage reads each texel's hit), at the depth of
// the texture group it shades (NLBT_SHADE_GROUP_DEPTH; the classifying draw ignores it).
#include "shared/composite_data.h"

NLBT_PUSH_CONSTANTS Push { uvec4 group; } push;  // x: texture group

void main() {
    const uint i = uint(NLBT_VERTEX_INDEX);
    gl_Position = vec4(i == 1u ? 3.0 : -1.0, i == 2u ? 3.0 : -1.0, NLBT_SHADE_GROUP_DEPTH(push.group.x), 1.0);
}
