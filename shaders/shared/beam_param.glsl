// Beam parameterizations (§4.1, Eq. 1–3, App. B.1): ray origin O(ω) and direction d(ω) over the base
// triangle for C0, S3 (PN-triangle control points) and bump beams (C0 plus a bounded perturbation field).
#ifndef NLBT_BEAM_PARAM_GLSL
#define NLBT_BEAM_PARAM_GLSL

#include "shared/beam_types.h"

NLBT_GLSL_NAMESPACE_BEGIN

NLBT_FN vec3 beam_xyz(vec4 v) {
    return vec3(v.x, v.y, v.z);
}

// The ten cubic Bernstein control points, in BeamInfo order 300 030 003 210 120 021 012 102 201 111.
struct BeamControl {
    vec3 c[10];
};

// App. B.1 (after Vlachos et al. 2001) for a vertex triple X and the reflector normals n. Positions and
// directions use the same normals, which keeps L linear (Eq. 2): control(P + s d) = control(P) + s control(d).
NLBT_FN BeamControl beam_s3_control(vec3 x1, vec3 x2, vec3 x3, vec3 n1, vec3 n2, vec3 n3) {
    BeamControl k;
    k.c[0] = x1;
    k.c[1] = x2;
    k.c[2] = x3;
    k.c[3] = (2.0f * x1 + x2 - dot(x2 - x1, n1) * n1) / 3.0f;  // 210
    k.c[4] = (2.0f * x2 + x1 - dot(x1 - x2, n2) * n2) / 3.0f;  // 120
    k.c[5] = (2.0f * x2 + x3 - dot(x3 - x2, n2) * n2) / 3.0f;  // 021
    k.c[6] = (2.0f * x3 + x2 - dot(x2 - x3, n3) * n3) / 3.0f;  // 012
    k.c[7] = (2.0f * x3 + x1 - dot(x1 - x3, n3) * n3) / 3.0f;  // 102
    k.c[8] = (2.0f * x1 + x3 - dot(x3 - x1, n1) * n1) / 3.0f;  // 201
    const vec3 e = (k.c[3] + k.c[4] + k.c[5] + k.c[6] + k.c[7] + k.c[8]) / 6.0f;
    const vec3 v = (x1 + x2 + x3) / 3.0f;
    k.c[9] = e + (e - v) * 0.5f;  // 111
    return k;
}

// Degree elevation of the linear interpolant to cubic Bernstein form: control point ijk = (i X1 + j X2 + k X3)/3.
NLBT_FN BeamControl beam_linear_control(vec3 x1, vec3 x2, vec3 x3) {
    BeamControl k;
    k.c[0] = x1;
    k.c[1] = x2;
    k.c[2] = x3;
    k.c[3] = (2.0f * x1 + x2) / 3.0f;
    k.c[4] = (2.0f * x2 + x1) / 3.0f;
    k.c[5] = (2.0f * x2 + x3) / 3.0f;
    k.c[6] = (2.0f * x3 + x2) / 3.0f;
    k.c[7] = (2.0f * x3 + x1) / 3.0f;
    k.c[8] = (2.0f * x1 + x3) / 3.0f;
    k.c[9] = (x1 + x2 + x3) / 3.0f;
    return k;
}

// The linear control point with index i (same order), for a triple stored in BeamInfo vec4s.
NLBT_FN vec3 beam_linear_point(int i, vec4 x1, vec4 x2, vec4 x3) {
    // Weights (i, j, k)/3 per index, as in beam_linear_control.
    vec3 w = vec3(1.0f, 1.0f, 1.0f) / 3.0f;
    if (i == 0) w = vec3(1.0f, 0.0f, 0.0f);
    if (i == 1) w = vec3(0.0f, 1.0f, 0.0f);
    if (i == 2) w = vec3(0.0f, 0.0f, 1.0f);
    if (i == 3) w = vec3(2.0f, 1.0f, 0.0f) / 3.0f;
    if (i == 4) w = vec3(1.0f, 2.0f, 0.0f) / 3.0f;
    if (i == 5) w = vec3(0.0f, 2.0f, 1.0f) / 3.0f;
    if (i == 6) w = vec3(0.0f, 1.0f, 2.0f) / 3.0f;
    if (i == 7) w = vec3(1.0f, 0.0f, 2.0f) / 3.0f;
    if (i == 8) w = vec3(2.0f, 0.0f, 1.0f) / 3.0f;
    return w.x * beam_xyz(x1) + w.y * beam_xyz(x2) + w.z * beam_xyz(x3);
}

// Cubic Bernstein evaluation Σ B_ijk(ω) c_ijk of ten control points stored as vec4s.
NLBT_FN vec3 beam_bernstein(vec4 c0, vec4 c1, vec4 c2, vec4 c3, vec4 c4, vec4 c5, vec4 c6, vec4 c7, vec4 c8, vec4 c9,
                            vec3 w) {
    const float a = w.x, b = w.y, c = w.z;
    return (a * a * a) * beam_xyz(c0) + (b * b * b) * beam_xyz(c1) + (c * c * c) * beam_xyz(c2) +
           (3.0f * a * a * b) * beam_xyz(c3) + (3.0f * a * b * b) * beam_xyz(c4) + (3.0f * b * b * c) * beam_xyz(c5) +
           (3.0f * b * c * c) * beam_xyz(c6) + (3.0f * a * c * c) * beam_xyz(c7) + (3.0f * a * a * c) * beam_xyz(c8) +
           (6.0f * a * b * c) * beam_xyz(c9);
}

// The bump perturbation field p(ω), |p| ≤ 1: three sinusoids over the barycentric coordinates, a stand-in
// for a normal map that is deterministic, smooth per pixel and identical on CPU and GPU.
NLBT_FN vec3 beam_bump_field(vec3 w, float frequency, float phase) {
    const float k = 6.2831853f * frequency;
    const vec3 p = vec3(sin(k * (w.x - 0.5f * w.y) + phase), sin(k * (w.y - 0.5f * w.z) + 1.7f * phase + 2.1f),
                        sin(k * (w.z - 0.5f * w.x) + 2.3f * phase + 4.2f));
    return p * 0.57735027f;
}

// Perturbs d by an angle of at most δ: d' = d + tan δ |d| p⊥, p⊥ the part of the field normal to d, so
// angle(d, d') = atan(tan δ |p⊥|) ≤ δ because |p⊥| ≤ |p| ≤ 1.
NLBT_FN vec3 beam_perturb(vec3 d, vec3 w, float tan_delta, float frequency, float phase) {
    const float len = length(d);
    if (len == 0.0f || tan_delta == 0.0f) return d;
    const vec3 u = d / len;
    const vec3 p = beam_bump_field(w, frequency, phase);
    return d + (tan_delta * len) * (p - dot(p, u) * u);
}

// C0 interpolation Σ ωi Xi of a BeamInfo triple (Eq. 3).
NLBT_FN vec3 beam_linear(vec4 x1, vec4 x2, vec4 x3, vec3 w) {
    return w.x * beam_xyz(x1) + w.y * beam_xyz(x2) + w.z * beam_xyz(x3);
}

// Ray origin O(ω) (Eq. 1; C0 and bump: O = P).
NLBT_FN vec3 beam_origin_as(NLBT_IN(BeamInfo) b, vec3 w, uint kind) {
    if (kind == NLBT_BEAM_S3) {
        return beam_bernstein(b.ctrl_pos[0], b.ctrl_pos[1], b.ctrl_pos[2], b.ctrl_pos[3], b.ctrl_pos[4], b.ctrl_pos[5],
                              b.ctrl_pos[6], b.ctrl_pos[7], b.ctrl_pos[8], b.ctrl_pos[9], w);
    }
    return beam_linear(b.base[0], b.base[1], b.base[2], w);
}

// Unperturbed direction: C0 (Eq. 3) or S3 (Eq. 1). Not unit length; only its direction matters.
NLBT_FN vec3 beam_smooth_direction_as(NLBT_IN(BeamInfo) b, vec3 w, uint kind) {
    if (kind == NLBT_BEAM_S3) {
        return beam_bernstein(b.ctrl_dir[0], b.ctrl_dir[1], b.ctrl_dir[2], b.ctrl_dir[3], b.ctrl_dir[4], b.ctrl_dir[5],
                              b.ctrl_dir[6], b.ctrl_dir[7], b.ctrl_dir[8], b.ctrl_dir[9], w);
    }
    return beam_linear(b.dirs[0], b.dirs[1], b.dirs[2], w);
}

// Ray direction d(ω), perturbed for bump beams.
NLBT_FN vec3 beam_direction_as(NLBT_IN(BeamInfo) b, vec3 w, uint kind) {
    const vec3 d = beam_smooth_direction_as(b, w, kind);
    // Mapped bump beams: the perturbed direction is the direction atlas's (the beam pass reads it); the smooth one
    // stands in wherever no atlas is at hand.
    if (kind == NLBT_BEAM_BUMP && (b.info.y & NLBT_BEAM_FLAG_MAPPED) == 0u)
        return beam_perturb(d, w, b.bump.x, b.bump.y, b.bump.z);
    return d;
}

// The same for the beam's own kind (b.info.x). The _as forms take the kind as an argument: a constant there folds
// the other kinds' code away, which matters where both sides of every branch run (llvmpipe before Mesa 23).
NLBT_FN vec3 beam_origin(NLBT_IN(BeamInfo) b, vec3 w) {
    return beam_origin_as(b, w, b.info.x);
}
NLBT_FN vec3 beam_smooth_direction(NLBT_IN(BeamInfo) b, vec3 w) {
    return beam_smooth_direction_as(b, w, b.info.x);
}
NLBT_FN vec3 beam_direction(NLBT_IN(BeamInfo) b, vec3 w) {
    return beam_direction_as(b, w, b.info.x);
}

NLBT_GLSL_NAMESPACE_END

#endif
