// Texel → region of an atlas laid out by engine/bt/atlas.cpp, shared by AtlasLayout::owner_of_texel and the atlas
// shading: two triangles per square cell of `cell` texels, `columns` cells a row; the first lies above the cell's
// free diagonal (local x + y < cell - 1), the second below it. The texel may still lie in neither triangle's guard
// band (the free diagonal, the gap to the cell's edges): AtlasRegion::owns_texel says.
#ifndef NLBT_ATLAS_REGION_GLSL
#define NLBT_ATLAS_REGION_GLSL

#include "shared/glsl_cpp.h"

NLBT_GLSL_NAMESPACE_BEGIN

// texel components ≥ 0 and cell > 0.
NLBT_FN uint atlas_region_of_texel(ivec2 texel, uint cell, uint columns) {
    const uint cx = uint(texel.x) / cell, cy = uint(texel.y) / cell;
    const uint lx = uint(texel.x) - cx * cell, ly = uint(texel.y) - cy * cell;
    return 2u * (cy * columns + cx) + (lx + ly >= cell ? 1u : 0u);
}

NLBT_GLSL_NAMESPACE_END

#endif
