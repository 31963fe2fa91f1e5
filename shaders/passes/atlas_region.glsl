// Texel → region (beam) of an atlas laid out by engine/bt/atlas.cpp: two triangles per square cell of `cell` texels,
// `columns` cells a row; the first lies above the cell's free diagonal (local x + y < cell - 1), the second below it.
#ifndef NLBT_ATLAS_REGION_GLSL
#define NLBT_ATLAS_REGION_GLSL

uint atlas_region_of_texel(ivec2 texel, uint cell, uint columns) {
    const uvec2 c = uvec2(texel) / cell, local = uvec2(texel) - c * cell;
    return 2u * (c.y * columns + c.x) + (local.x + local.y >= cell ? 1u : 0u);
}

#endif
