// Records of the GPU-driven pair pipeline (passes/pair_*.comp, engine/beam/pair_pipeline.*) shared by C++
// and GLSL: the culling work list, the pairs and hit lists between the stages, counters, push constants.
// vec4 / uvec4 members only (std430 and GL's std140 push-constant block match the C++ layout).
#ifndef NLBT_PAIR_PASS_H
#define NLBT_PAIR_PASS_H

#include "shared/glsl_cpp.h"

// Invocations per workgroup of every pair stage; groups are laid out 2D (x < NLBT_PAIR_GROUPS_X) so that
// millions of pairs fit the guaranteed 65,535 groups per dimension.
#define NLBT_PAIR_GROUP 64u
#define NLBT_PAIR_GROUPS_X 32768u
// Every rasterization is a tile of at most this many pixels square, tested by one invocation (its pixels are
// one 64-bit mask): a pair whose quick bound's box fits one tile, or a tile of a large pair's polygon box.
#define NLBT_PAIR_SMALL_BOX 8u
#define NLBT_PAIR_NO_HIT 0xffffffffu
// Large list entry .z before the bound stage: the polygon is already in the polygon buffer (the quick hexagon).
#define NLBT_PAIR_POLY_READY 0xfffffffeu

// Counters (one uint array): list sizes, then the dispatch arguments of the stages that read them.
#define NLBT_PAIR_COUNT_PAIRS 0u        // pairs kept by culling
#define NLBT_PAIR_COUNT_SMALL 1u        // hit records (small pairs and tiles of large ones that hit something)
#define NLBT_PAIR_COUNT_LARGE 2u        // large pairs
#define NLBT_PAIR_COUNT_QUICK 3u        // pairs rasterized from the quick bound (statistics)
#define NLBT_PAIR_ARGS_PAIRS 4u         // uints 4..6: groups over the pairs
#define NLBT_PAIR_COUNT_TILES 7u        // tiles of large pairs
#define NLBT_PAIR_ARGS_SMALL 8u         // 8..10: groups over the hit records
#define NLBT_PAIR_ARGS_TILES 12u        // 12..14: groups over the tiles
#define NLBT_PAIR_ARGS_LARGE_BOUND 16u  // 16..18: groups over the large pairs (their bounds)
#define NLBT_PAIR_COUNTER_UINTS 20u

// PairPush.mode.w: what the raster stage (pair_raster.comp) reads.
#define NLBT_PAIR_PASS_PAIRS 0u  // kept pairs: quick bound, then a small box or the large list
#define NLBT_PAIR_PASS_TILES 1u  // tiles of large pairs' polygons
#define NLBT_PAIR_PASS_IDS 2u    // hit records: the nearest hit's triangle per texel

NLBT_GLSL_NAMESPACE_BEGIN

// Up to NLBT_PAIR_GROUP consecutive scene triangles one beam may draw: one workgroup of the culling stage.
struct PairChunk {
    uvec4 draw;     // x: beam, y: first scene triangle, z: count (≤ NLBT_PAIR_GROUP), w: flags (NLBT_PAIR_CHUNK_*)
    uvec4 exclude;  // with NLBT_PAIR_CHUNK_EXCLUDE: x: BT triangle, y: offset table of the draw's fine→BT
                    // candidate lists, z: scene triangle of the draw's first fine triangle
};
#define NLBT_PAIR_CHUNK_CULL 1u     // cone-cull each triangle (beam_may_reach on its bounding sphere)
#define NLBT_PAIR_CHUNK_EXCLUDE 2u  // leave out triangles whose candidate list holds exclude.x (own base)
// Hits only on the side the triangles' counter-clockwise winding faces, or only on the other (BeamBatch::Draw::sides).
#define NLBT_PAIR_CHUNK_CCW_ONLY 4u
#define NLBT_PAIR_CHUNK_CW_ONLY 8u
// A kept pair's triangle in the pair list and the large list: the scene triangle in the low 30 bits, the chunk's
// side rule above (bit 30: counter-clockwise side only, bit 31: the other).
#define NLBT_PAIR_TRIANGLE_MASK 0x3fffffffu
#define NLBT_PAIR_TRIANGLE_CCW_ONLY 0x40000000u
#define NLBT_PAIR_TRIANGLE_CW_ONLY 0x80000000u

// A tile (a small pair's box, or a tile of a large pair's) that hit something: the box, and which of its
// pixels hold one of the pair's hits.
struct PairHit {
    uvec4 pair;  // x: beam, y: scene triangle, z: box x0 | y0 << 16, w: box width | height << 8
    uvec4 mask;  // x, y: bits of the box's pixels (row-major) where the pair's ray hit
};

struct PairPush {
    uvec4 sizes;   // x: chunks, y: pair capacity, z: hit record capacity, w: large capacity
    uvec4 mode;    // x: NLBT_BOUND_* mode, y: atlas width, z: 1 = quick bound allowed, w: NLBT_PAIR_PASS_*
    uvec4 tiles;   // x: tile capacity
    vec4 raster;   // x: margin in pixels by which polygons grow, y: shrink factor (1: none; test hook),
                   // z: 1 = large tight pairs get the full tight polygon, 0 = they keep the quick hexagon
};

NLBT_GLSL_NAMESPACE_END

#endif
