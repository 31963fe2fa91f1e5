// The ray-matched picture lookup: where in a beam's picture the exact secondary ray is seen.
//
// A point p of a fine mirror or refractor, reached by a ray, leaves along one exact direction t (reflection or
// refraction about the fine surface's interpolated normal: specular_direction). The beam that carries p's BT
// triangle holds, at p's own barycentrics, the picture of its *interpolated* ray there, whose direction differs
// from t by the BT mesh's interpolation error (degrees on a coarse mesh, more through a lens). Looking the picture
// up at p's barycentrics therefore shows the scene a few degrees off. The lookup below moves instead to the
// barycentrics ω whose beam ray sees the point the exact ray sees: a point Y = p + s t at the distance s that
// the picture's own depth gives there (the atlas keeps each texel's hit parameter), or, where the picture shows no
// hit, the direction t itself (the environment at infinity). What is left is parallax between two rays that see the
// same point from origins a fraction of a BT triangle apart. Solved by Gauss–Newton steps on ω (two unknowns; the
// Jacobian by forward differences), for C0 and S3 beams alike.
#ifndef NLBT_RAY_MATCH_GLSL
#define NLBT_RAY_MATCH_GLSL

#include "shared/beam_param.glsl"

NLBT_GLSL_NAMESPACE_BEGIN

// The squared cosine of the refracted angle for a ray of unit direction d meeting unit normal n (eta > 0: incoming
// over outgoing index): negative where it reflects totally instead.
NLBT_FN float specular_refracted_cos2(vec3 d, vec3 n, float eta) {
    const float cos_in = dot(d, n);
    return 1.0f - eta * eta * (1.0f - cos_in * cos_in);
}

// The exact direction leaving a surface of unit normal n (facing the ray: dot(n, d) < 0) hit along unit d: the
// mirror reflection (eta = 0), or the refraction with eta = incoming over outgoing index, which reflects on total
// internal reflection. The Embree reference scatters by the same function (reference_tracer.cpp).
NLBT_FN vec3 specular_direction(vec3 d, vec3 n, float eta) {
    const float cos_in = dot(d, n);
    if (eta > 0.0f) {
        const float k = specular_refracted_cos2(d, n, eta);
        if (k >= 0.0f) return normalize(eta * d - (eta * cos_in + sqrt(k)) * n);
    }
    return normalize(d - 2.0f * cos_in * n);
}

// How far the beam's ray at ω is from passing through the target: the difference of unit directions from the
// ray's direction to the target's (s >= 0: towards the point p + s t; s < 0: the direction t itself).
NLBT_FN vec3 ray_match_residual(NLBT_IN(BeamInfo) b, uint kind, vec3 w, vec3 p, vec3 t, float s) {
    const vec3 d = normalize(beam_smooth_direction_as(b, w, kind));
    if (s < 0.0f) return d - t;
    const vec3 to = p + s * t - beam_origin_as(b, w, kind);
    const float len = length(to);
    if (!(len > 0.0f)) return vec3(0.0f);
    return d - to / len;
}

// Gauss–Newton steps from ω = w towards the ray through the target (unbounded barycentrics: the answer may lie in a
// neighbouring beam). Steps are at most half a triangle long; a field whose directions change by less than 1e-3 per
// unit of ω (rays parallel to float precision, looking at infinity) has nothing to match and keeps w.
NLBT_FN vec3 ray_match(NLBT_IN(BeamInfo) b, uint kind, vec3 w, vec3 p, vec3 t, float s) {
    const float h = 1e-3f;
    for (int it = 0; it < 3; ++it) {
        const vec3 r = ray_match_residual(b, kind, w, p, t, s);
        const vec3 j1 = (ray_match_residual(b, kind, w + vec3(h, 0.0f, -h), p, t, s) - r) / h;
        const vec3 j2 = (ray_match_residual(b, kind, w + vec3(0.0f, h, -h), p, t, s) - r) / h;
        const float a = dot(j1, j1), c = dot(j2, j2), e = dot(j1, j2);
        const float det = a * c - e * e;
        if (!(a > 1e-6f && c > 1e-6f && det > 1e-4f * a * c)) break;
        const float g1 = dot(j1, r), g2 = dot(j2, r);
        vec2 step = vec2(e * g2 - c * g1, e * g1 - a * g2) / det;
        const float len = length(step);
        if (len > 0.5f) step = step * (0.5f / len);
        w = w + vec3(step.x, step.y, -step.x - step.y);
        if (len < 1e-5f) break;
    }
    return w;
}

NLBT_GLSL_NAMESPACE_END

#endif
