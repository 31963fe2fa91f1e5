// The fragment stage's per-pixel work (§4.2): barycentric ω of a base pixel, its ray (O(ω), d(ω)), and
// the Möller–Trumbore intersection with the scene triangle; misses and t ≤ 0 are rejected.
#ifndef NLBT_BEAM_RAY_GLSL
#define NLBT_BEAM_RAY_GLSL

#include "shared/beam_param.glsl"

NLBT_GLSL_NAMESPACE_BEGIN

struct BeamRay {
    vec3 origin;
    vec3 dir;  // not unit length: t is in units of |dir|
};

struct BeamHit {
    bool hit;
    float t;  // ray parameter of the hit: origin + t dir
    vec2 uv;  // barycentrics of the hit: (1 − u − v) q1 + u q2 + v q3
};

// ω of a point on (or projected onto) the base plane.
NLBT_FN vec3 beam_omega_of_point(NLBT_IN(BeamInfo) b, vec3 p) {
    const vec3 p1 = beam_xyz(b.base[0]), p2 = beam_xyz(b.base[1]), p3 = beam_xyz(b.base[2]);
    const vec3 n = cross(p2 - p1, p3 - p1);
    const float inv = 1.0f / dot(n, n);
    const float w1 = dot(cross(p2 - p, p3 - p), n) * inv;
    const float w2 = dot(cross(p3 - p, p1 - p), n) * inv;
    return vec3(w1, w2, 1.0f - w1 - w2);
}

// ω of a pixel position inside the beam's atlas triangle a (↔ P1), b (↔ P2), c (↔ P3).
NLBT_FN vec3 beam_omega_2d(vec2 p, vec2 a, vec2 b, vec2 c) {
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    const float w1 = ((b.x - p.x) * (c.y - p.y) - (b.y - p.y) * (c.x - p.x)) / area;
    const float w2 = ((c.x - p.x) * (a.y - p.y) - (c.y - p.y) * (a.x - p.x)) / area;
    return vec3(w1, w2, 1.0f - w1 - w2);
}

// ω of a BeamPoly corner, whose coordinates are (ω1, ω2).
NLBT_FN vec3 beam_omega(vec2 w12) {
    return vec3(w12.x, w12.y, 1.0f - w12.x - w12.y);
}

// The ray of a beam known to be of kind `param` (NLBT_BEAM_*): one fragment pipeline per kind on software
// rasterizers, where a C0 fragment would otherwise pay for S3's Bernstein patches and the bump field (2.6 of the
// beam pass's 4.0 s at the small scale; beam_param.glsl).
NLBT_FN BeamRay beam_ray_as(NLBT_IN(BeamInfo) b, vec3 w, uint param) {
    BeamRay r;
    r.origin = beam_origin_as(b, w, param);
    r.dir = beam_direction_as(b, w, param);
    return r;
}

NLBT_FN BeamRay beam_ray(NLBT_IN(BeamInfo) b, vec3 w) {
    return beam_ray_as(b, w, b.info.x);
}

// Möller–Trumbore, two-sided. Edges count as inside so that neighbouring triangles leave no cracks.
NLBT_FN BeamHit beam_intersect(BeamRay r, vec3 q1, vec3 q2, vec3 q3) {
    BeamHit h;
    h.hit = false;
    h.t = 0.0f;
    h.uv = vec2(0.0f);
    const vec3 e1 = q2 - q1;
    const vec3 e2 = q3 - q1;
    const vec3 pv = cross(r.dir, e2);
    const float det = dot(e1, pv);
    if (abs(det) <= 1e-20f * length(e1) * length(e2) * length(r.dir) || det == 0.0f) return h;
    const float inv = 1.0f / det;
    const vec3 tv = r.origin - q1;
    const float u = dot(tv, pv) * inv;
    if (u < 0.0f || u > 1.0f) return h;
    const vec3 qv = cross(tv, e1);
    const float v = dot(r.dir, qv) * inv;
    if (v < 0.0f || u + v > 1.0f) return h;
    const float t = dot(e2, qv) * inv;
    if (!(t > 0.0f)) return h;
    h.hit = true;
    h.t = t;
    h.uv = vec2(u, v);
    return h;
}

// The beam pass's verdict on one pixel's ray against scene triangle q1 q2 q3: the hit, its t negated where the ray
// meets the triangle's back (the side its counter-clockwise winding faces away from: the hit record's convention,
// so shading knows the side without the ray); no hit where none, or where a side rule excludes it — the triangle's
// own (`sides`, its first corner's w: >= 0 both sides, -1 the counter-clockwise side only, -2 the clockwise side
// only: a single-sided surface under a mirroring transform) or the draw's (ccw_only, cw_only: a beam's own
// reflector or refractor, seen from its medium's side). The fragment stage (passes/beam_fragment.glsl), the compute
// raster of small projections (passes/beam_small.glsl) and the pair pipeline (passes/pair_common.glsl) all decide by
// it, so their images agree bit for bit.
NLBT_FN BeamHit beam_pass_hit(BeamRay ray, vec3 q1, vec3 q2, vec3 q3, float sides, bool ccw_only, bool cw_only) {
    BeamHit h = beam_intersect(ray, q1, q2, q3);
    if (!h.hit) return h;
    const bool back = dot(cross(q2 - q1, q3 - q1), ray.dir) > 0.0f;
    if ((sides == -1.0f && back) || (sides == -2.0f && !back) || (ccw_only && back) || (cw_only && !back)) {
        h.hit = false;
        return h;
    }
    if (back) h.t = -h.t;
    return h;
}

NLBT_GLSL_NAMESPACE_END

#endif
