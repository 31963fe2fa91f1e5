// Normal-mapped (bump) mirrors, compiled as GLSL and C++: the tangent-space decode, the perturbed normal, the
// perturbed ray of a C0 beam (§4.3.2: "C0 followed by standard bump mapping"), and the per-beam record that
// passes/bump_directions.* read. The Embree reference perturbs its mirror normals with the same functions
// (engine/scene/normal_map.hpp), so the two renderers reflect about the same normals.
#ifndef NLBT_BUMP_GLSL
#define NLBT_BUMP_GLSL

#include "shared/glsl_cpp.h"

NLBT_GLSL_NAMESPACE_BEGIN

// One beam of a normal-mapped mirror, as the direction pass draws it.
struct BumpBeam {
    vec4 p12;          // the beam's atlas triangle (BeamRegion): xy P1, zw P2
    vec4 p3;           // xy: P3; z: the material's normal scale; w: unused
    vec4 dirs[3];      // xyz: the smooth C0 directions at its corners (the tree beam's field, which the pass turns)
    vec4 normals[3];   // xyz: the mirror's world normals at the corners (its own side, not turned to the rays;
                       // normalised after interpolation, so a sub-beam's hold the whole beam's weighted sums)
    vec4 tangents[3];  // xyz: world tangents at the corners; w: the handedness (corner 0's holds for the triangle)
    vec4 uv01;         // texture coordinates of corners 1 (xy) and 2 (zw)
    vec4 uv2;          // xy: of corner 3
    // x: the beam's index in the batch (the texel's owner: the beam pass renders a mapped beam's texel only where
    // this says it is the beam's); yzw: unused
    vec4 owner;
};

// A normal map texel (unorm, filtered) as a unit tangent-space vector: 2 x - 1, x and y scaled, normalised;
// (0, 0, 1) where nothing is left.
NLBT_FN vec3 bump_decode(vec3 texel, float scale) {
    vec3 v = texel * 2.0f - vec3(1.0f);
    v = vec3(v.x * scale, v.y * scale, v.z);
    const float len = length(v);
    if (!(len > 0.0f)) return vec3(0.0f, 0.0f, 1.0f);
    return v / len;
}

// The perturbed normal: ts in the frame of unit normal n and tangent t (t.w the handedness; the tangent made
// orthogonal to n, bitangent t.w · cross(n, t)). Its tilt from n equals ts's from (0, 0, 1). n itself where the
// tangent has no part orthogonal to n.
NLBT_FN vec3 bump_perturb_normal(vec3 n, vec4 t, vec3 ts) {
    const vec3 t3 = vec3(t.x, t.y, t.z);
    vec3 tangent = t3 - dot(t3, n) * n;
    const float len = length(tangent);
    if (!(len > 1e-12f)) return n;
    tangent = tangent / len;
    const vec3 bitangent = (t.w < 0.0f ? -1.0f : 1.0f) * cross(n, tangent);
    return normalize(ts.x * tangent + ts.y * bitangent + ts.z * n);
}

// A C0 ray d reflected off a surface about normal n, turned to the reflection about the perturbed normal np: the
// incident ray i = d − 2 (d·n) n is recovered and reflected about np. Both are reflections, so the length is kept
// and the angle to d is at most 2 · angle(n, np) (their composition is a rotation by twice that angle).
NLBT_FN vec3 bump_reflect(vec3 d, vec3 n, vec3 np) {
    const vec3 i = d - 2.0f * dot(d, n) * n;
    return i - 2.0f * dot(i, np) * np;
}

NLBT_GLSL_NAMESPACE_END

#endif
