// Beam math records shared by GLSL and C++: the input beam, its precomputed BeamInfo and bounding polygons.
// Layouts are vec4 / uvec4 only, so a BeamInfo array is the same bytes in a C++ vector and a std430 buffer.
// Formulas and their justification: docs/BEAM_MATH.md.
#ifndef NLBT_BEAM_TYPES_H
#define NLBT_BEAM_TYPES_H

#include "shared/glsl_cpp.h"

// Parameterizations (§4.1).
#define NLBT_BEAM_C0 0u
#define NLBT_BEAM_S3 1u
#define NLBT_BEAM_BUMP 2u

// Beam.kind.y options.
// C0 and S3: keep the vertex directions' relative lengths instead of normalising them. With di the
// unfolded path from the (virtual) eye to Pi, Σ ωi di is then exactly P − eye for a pinhole beam and its
// mirror images (a planar reflector at any depth), and S3 reduces to C0 on a plane. Bump beams ignore it
// (their bounds read di·nb as the sine of the elevation).
#define NLBT_BEAM_KEEP_LENGTHS 1u
// Bump: the perturbed directions come from a normal map (the frame's direction atlas, written per texel by
// passes/bump_directions.frag), not from the synthetic field beam_bump_field; δ bounds them all the same.
#define NLBT_BEAM_MAPPED 2u

// Bounding modes (§4.3).
#define NLBT_BOUND_PAPER 0u  // Table 2 as published (+ Eq. 4 for bump beams)
#define NLBT_BOUND_HOU 1u    // the general case alone: Hou et al. 2006 for C0
#define NLBT_BOUND_FULL 2u   // the whole base triangle
#define NLBT_BOUND_TIGHT 3u  // intersection of transfer hulls on several valid affine planes

// Which case produced a bound (Table 2 names, plus the outcomes of the other modes).
#define NLBT_CASE_EMPTY 0        // provably nothing inside the base (tight: behind the base, or clipped away)
#define NLBT_CASE_BRUTE_FORCE 1  // Table 2: vertices on both sides of the beam boundary
#define NLBT_CASE_GENERAL 2      // Table 2: transfers onto the base plane
#define NLBT_CASE_UNIQUE 3       // Table 2: transfers onto the affine plane through the centroid
#define NLBT_CASE_FULL 4         // mode full, or a fallback to the whole base (no valid plane, Eq. 4 unbounded)
#define NLBT_CASE_AFFINE 5       // tight: hulls on the base plane and on further affine planes

// BeamInfo.info.y flags.
#define NLBT_BEAM_FLAG_DEGENERATE 1u  // zero-area base: covers no pixel, every bound is empty
#define NLBT_BEAM_FLAG_NO_CONE 2u     // no extremal cone above the base plane (bump δ ≥ elevation): whole base
#define NLBT_BEAM_FLAG_CLAMPED 4u     // a vertex direction was turned towards nb (§4.1, grazing rays)
#define NLBT_BEAM_FLAG_WIDE_CONE 8u   // bounding cone angle ≥ 90°: Eq. 6 culling accepts everything
#define NLBT_BEAM_FLAG_MAPPED 16u     // NLBT_BEAM_MAPPED: the fragment reads its direction from the direction atlas

// Polygon sizes: the GPU draws at most NLBT_BEAM_POLY_MAX corners (a fan of 7 triangles); clipping
// works in a larger buffer before the corner count is brought down conservatively.
#define NLBT_BEAM_POLY_MAX 9
#define NLBT_BEAM_POLY_WORK 16

NLBT_GLSL_NAMESPACE_BEGIN

// A beam as the beam tree describes it.
struct Beam {
    vec4 base[3];     // xyz: base vertex Pi
    vec4 dirs[3];     // xyz: ray direction di at Pi (any length; only kept with NLBT_BEAM_KEEP_LENGTHS)
    vec4 normals[3];  // xyz: reflector normal ni at Pi (used by S3)
    vec4 bump;        // x: δ in radians (bump beams), y: field frequency, z: field phase
    uvec4 kind;       // x: NLBT_BEAM_C0 / NLBT_BEAM_S3 / NLBT_BEAM_BUMP, y: NLBT_BEAM_KEEP_LENGTHS | NLBT_BEAM_MAPPED
};

// Everything the vertex and fragment stages need per beam (App. A), computed once by beam_prepare.
struct BeamInfo {
    vec4 base[3];       // xyz: Pi; w: height of the base triangle over the edge opposite Pi
    vec4 dirs[3];       // xyz: di after the grazing clamp (unit, or of mean length 1 when kept); w: di·nb
    vec4 extremal[3];   // xyz: extremal direction d̂i, scaled to d̂i·nb = 1
    vec4 normal;        // xyz: unit base normal nb (di·nb > 0); w: t_res (threshold plane, App. A)
    vec4 offsets;       // x: µb, y: µd (Eq. 8 bounds), z: sin θmin of the d̂i against Πb, w: δ
    vec4 bump;          // x: tan δ, y: field frequency, z: field phase, w: φ (largest angle between two di)
    vec4 cone_axis;     // xyz: dC; w: cos θC (Eq. 6)
    vec4 cone_apex;     // xyz: PC; w: θC
    vec4 ctrl_pos[10];  // S3 Bernstein control points of O: 300 030 003 210 120 021 012 102 201 111
    vec4 ctrl_dir[10];  // the same for d (C0 and bump: the degree-elevated linear ones)
    // Per base edge Pi → Pi+1 a plane that every ray stays behind: xyz unit outward normal n, w the offset (n·x ≤ w
    // on every ray); zero (no test) for bump beams and beams without a cone (beam_prepare: beam_side_planes).
    vec4 sides[3];
    uvec4 info;  // x: kind, y: NLBT_BEAM_FLAG_*, z: grazing clamp step used
};

// A convex polygon in barycentric coordinates (ω1, ω2) of the base triangle (ω3 = 1 − ω1 − ω2),
// counter-clockwise in that plane. count < 3 means empty.
struct BeamPoly {
    vec2 v[NLBT_BEAM_POLY_WORK];
    int count;
};

// The result of one bounding call.
struct BeamBound {
    BeamPoly poly;    // at most NLBT_BEAM_POLY_MAX corners, inside the base triangle
    int table2_case;  // NLBT_CASE_*
    int planes;       // affine planes whose transfer points were used (0: none, whole base or empty)
    int flags;        // NLBT_BOUND_FLAG_* (beam_bounds.glsl)
};

NLBT_GLSL_NAMESPACE_END

#endif
