// Records of the beam pass (passes/beam.*, passes/beam_bound.vert) shared by C++ and GLSL: a beam's
// region in the atlas, a (beam, scene triangle) pair's bounding polygon, and the push constants.
// vec4 / uvec4 members only: std430 buffers and GL's std140 push-constant block match the C++ layout.
#ifndef NLBT_BEAM_PASS_H
#define NLBT_BEAM_PASS_H

#include "shared/beam_types.h"

// A pair's bounding polygon (≤ 9 corners) is drawn as a fan of ≤ 7 triangles: 21 vertices per pair.
#define NLBT_BEAM_FAN_VERTICES 21u

// BeamPush.select.y: where the vertex stage gets its polygon.
#define NLBT_BEAM_SOURCE_INLINE 0u  // every fan vertex calls beam_bound itself
#define NLBT_BEAM_SOURCE_BUFFER 1u  // read from the BeamPairPoly buffer (GPU prepass or CPU)

// BeamPush.select.w flags.
#define NLBT_BEAM_DRAW_NO_RASTER 1u  // the vertex stage runs in full, then puts every vertex outside the clip volume
// Hits only on the side of the draw's triangles that their counter-clockwise winding faces, or only on the other
// (BeamBatch::Draw::sides: a refractor's own triangles seen from the medium a beam's rays travel in).
#define NLBT_BEAM_DRAW_CCW_ONLY 2u
#define NLBT_BEAM_DRAW_CW_ONLY 4u

// Depth written for a hit at ray parameter t: t · 2^-64. Scaling by a power of two is exact, so the
// depth buffer orders hits by their exact float t for 2^-62 ≤ t < 2^64 (outside: 0 or clamped to 1).
#define NLBT_BEAM_DEPTH_SCALE 5.42101086242752217e-20f

NLBT_GLSL_NAMESPACE_BEGIN

// A beam's triangle in the atlas, in pixels (x right, y down, pixel (i, j) centred at (i + 0.5, j + 0.5)):
// base barycentrics (1,0,0), (0,1,0), (0,0,1) land on p12.xy, p12.zw, p3.xy; ω ↦ pixel is affine.
struct BeamRegion {
    vec4 p12;  // xy: pixel position of P1; zw: of P2
    vec4 p3;   // xy: pixel position of P3; zw: unused
};

// One pair's polygon, as beam_bound returns it: corner k (ω1, ω2) at v[k / 2].xy (k even) or .zw (k odd).
struct BeamPairPoly {
    vec4 v[5];
    uvec4 info;  // x: corner count (< 3: nothing to draw), y: NLBT_CASE_*, z: planes used, w: NLBT_BOUND_FLAG_*
};

// A polygon into its stored record and back (corners beyond the count are padding).
NLBT_FN BeamPairPoly beam_pair_poly(BeamPoly poly, int table2_case, int planes, int flags) {
    BeamPairPoly rec;
    for (int k = 0; k < 5; ++k) {
        const int a = min(2 * k, NLBT_BEAM_POLY_WORK - 1), c = min(2 * k + 1, NLBT_BEAM_POLY_WORK - 1);
        rec.v[k] = vec4(poly.v[a].x, poly.v[a].y, poly.v[c].x, poly.v[c].y);
    }
    rec.info = uvec4(uint(max(poly.count, 0)), uint(table2_case), uint(planes), uint(flags));
    return rec;
}

NLBT_FN BeamPoly beam_pair_poly_read(BeamPairPoly rec) {
    BeamPoly poly;
    poly.count = int(min(rec.info.x, uint(NLBT_BEAM_POLY_MAX)));
    for (int k = 0; k < NLBT_BEAM_POLY_MAX; ++k) {
        const vec4 q = rec.v[k / 2];
        poly.v[k] = k % 2 == 0 ? vec2(q.x, q.y) : vec2(q.z, q.w);
    }
    return poly;
}

struct BeamPush {
    uvec4 draw;    // x: beam index, y: first scene triangle, z: triangle count, w: NLBT_BOUND_* mode
    uvec4 select;  // x: fragment counter index, y: NLBT_BEAM_SOURCE_*, z: BeamPairPoly of the draw's first pair,
                   // w: NLBT_BEAM_DRAW_* flags
    vec4 raster;   // x: margin in pixels by which polygons grow, y: shrink factor (1: none; test hook),
                   // z, w: 2 / atlas width, 2 / atlas height (pixels to clip space)
};

NLBT_GLSL_NAMESPACE_END

#endif
