// Specular scattering of a ray direction and the projection of a point onto a (nonlinear) beam (§4.5).
#include "beam_tree/beam_tree.hpp"

#include "shared/beam_plane.glsl"
#include "shared/beam_ray.glsl"

#include <algorithm>
#include <cmath>

namespace nlbt {

ScatterResult scatter_direction(glm::vec3 d, glm::vec3 n, SurfaceKind kind, float ior, bool inside) {
    ScatterResult r;
    if (kind != SurfaceKind::Refractor) {
        r.direction = glm::normalize(d - 2.0f * glm::dot(d, n) * n);
        return r;
    }
    // Snell with the normal facing the incoming side.
    const glm::vec3 nf = inside ? -n : n;
    const float eta = inside ? ior : 1.0f / ior;
    float c = -glm::dot(d, nf);
    glm::vec3 din = d;
    if (c < 0.0f) {
        // The smooth normal turned away from a ray that does arrive from this side (a silhouette):
        // take it as grazing, along the tangent plane.
        din = d + c * nf;
        if (glm::length(din) < 1e-6f) {
            r.direction = d;
            return r;
        }
        din = glm::normalize(din);
        c = 0.0f;
    }
    const float k = 1.0f - eta * eta * (1.0f - c * c);
    if (k < 0.0f) {
        r.direction = glm::normalize(din + 2.0f * c * nf);
        r.total_internal_reflection = true;
        return r;
    }
    r.direction = glm::normalize(eta * din + (eta * c - std::sqrt(k)) * nf);
    return r;
}

namespace {

// How far ω lies outside the base triangle (0 inside).
float outside(glm::vec3 w) {
    return std::max(0.0f, -std::min(std::min(w.x, w.y), w.z));
}

// Is a better than b? Projections in front of the base (t > 0) first, then the one nearest the base
// triangle, then the nearer one along the ray.
bool better(const BeamProjection& a, const BeamProjection& b) {
    if ((a.t > 0.0f) != (b.t > 0.0f)) return a.t > 0.0f;
    const float oa = outside(a.omega), ob = outside(b.omega);
    if (std::abs(oa - ob) > 1e-6f) return oa < ob;
    return std::abs(a.t) < std::abs(b.t);
}

// C0 (Claim B.1): q lies on the affine plane Πa(s) of each root s, with the base barycentrics of its
// point there, and q = P(ω) + s d(ω), so t = s.
BeamProjection project_c0(const glsl::BeamInfo& info, glm::vec3 q) {
    const glm::vec3 pg = glsl::beam_centroid(info);
    const glm::vec3 d1 = glsl::beam_xyz(info.dirs[0]), d2 = glsl::beam_xyz(info.dirs[1]),
                    d3 = glsl::beam_xyz(info.dirs[2]);
    const glsl::BeamRoots roots = glsl::beam_planes_through(info, q - pg);
    BeamProjection best;
    bool any = false;
    for (int i = 0; i < roots.count; ++i) {
        const glsl::BeamPlane pl = glsl::beam_affine_plane(info, roots.r[i], d1, d2, d3);
        if (pl.area2 <= 1e-29f) continue;  // the affine triangle collapses (the virtual eye of a pinhole beam)
        const glm::vec2 w = glsl::beam_plane_coords(pl, q - pg);
        BeamProjection p;
        p.omega = glm::vec3(w.x, w.y, 1.0f - w.x - w.y);
        p.t = roots.r[i];
        p.exact = true;
        if (!std::isfinite(p.omega.x) || !std::isfinite(p.omega.y)) continue;
        if (!any || better(p, best)) best = p;
        any = true;
    }
    if (any) return best;
    best.omega = glsl::beam_omega_of_point(info, q);
    best.t = glm::dot(q - glsl::beam_origin(info, best.omega), glsl::beam_xyz(info.normal));
    best.exact = false;
    return best;
}

glm::vec3 residual(const glsl::BeamInfo& info, glm::vec3 w, float t, glm::vec3 q) {
    return glsl::beam_origin(info, w) + t * glsl::beam_direction(info, w) - q;
}

// S3 and bump: Newton on F(ω1, ω2, t) = O(ω) + t d(ω) − q (ω3 = 1 − ω1 − ω2), Jacobian by central
// differences, from the C0 projection. Keeps the best iterate; gives up when it wanders far off the base.
BeamProjection refine(const glsl::BeamInfo& info, glm::vec3 q, BeamProjection start) {
    const float scale = glm::length(glsl::beam_xyz(info.base[1]) - glsl::beam_xyz(info.base[0])) +
                        glm::length(glsl::beam_xyz(info.base[2]) - glsl::beam_xyz(info.base[0]));
    glm::vec3 w = start.omega;
    float t = start.t;
    float best_err = glm::length(residual(info, w, t, q));
    BeamProjection best = start;
    const float h = 1e-3f;
    for (int iter = 0; iter < 12 && best_err > 1e-6f * scale; ++iter) {
        const glm::vec3 e1(h, 0.0f, -h), e2(0.0f, h, -h);
        const glm::vec3 f = residual(info, w, t, q);
        const glm::vec3 j1 = (residual(info, w + e1, t, q) - residual(info, w - e1, t, q)) / (2.0f * h);
        const glm::vec3 j2 = (residual(info, w + e2, t, q) - residual(info, w - e2, t, q)) / (2.0f * h);
        const glm::vec3 j3 = glsl::beam_direction(info, w);
        const glm::mat3 jac(j1, j2, j3);
        if (std::abs(glm::determinant(jac)) < 1e-20f) break;
        const glm::vec3 step = glm::inverse(jac) * f;
        w -= glm::vec3(step.x, step.y, -step.x - step.y);
        t -= step.z;
        if (!std::isfinite(t) || outside(w) > 10.0f) break;
        const float err = glm::length(residual(info, w, t, q));
        if (err < best_err) {
            best_err = err;
            best.omega = w;
            best.t = t;
            best.exact = true;
        }
    }
    if (best_err > 1e-3f * scale) best.exact = false;
    return best;
}

}  // namespace

float beam_box_density(const glsl::BeamInfo& info, const AtlasRegion& region, const Aabb& box) {
    if (box.empty()) return 0.0f;
    glm::vec3 corner[8];
    glm::vec2 texel[8];
    for (int c = 0; c < 8; ++c) {
        corner[c] =
            glm::vec3(c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z);
        const BeamProjection p = project_c0(info, corner[c]);
        if (!p.exact || !(p.t > 0.0f)) return 0.0f;
        texel[c] = region.texel_of(p.omega);
    }
    float density = 0.0f;
    for (int c = 0; c < 8; ++c)
        for (int axis = 1; axis < 8; axis <<= 1) {
            if (c & axis) continue;  // each edge once, from its lower corner
            const float world = glm::length(corner[c | axis] - corner[c]);
            if (world <= 0.0f) continue;  // a flat box has no extent along this axis
            density = std::max(density, glm::length(texel[c | axis] - texel[c]) / world);
        }
    return std::isfinite(density) ? density : 0.0f;
}

BeamProjection project_onto_beam(const glsl::BeamInfo& info, glm::vec3 q) {
    const BeamProjection c0 = project_c0(info, q);
    if (info.info.x == NLBT_BEAM_C0) return c0;
    return refine(info, q, c0);
}

BeamRayThrough beam_ray_through(const glsl::BeamInfo& info, glm::vec3 q) {
    BeamRayThrough r;
    r.projection = project_onto_beam(info, q);
    unsigned kind = info.info.x;
    const glm::vec3 w = r.projection.omega;
    if (kind == NLBT_BEAM_S3 && std::min({w.x, w.y, w.z}) < -1e-3f) {
        r.projection = project_c0(info, q);
        kind = NLBT_BEAM_C0;
    }
    r.origin = glsl::beam_origin_as(info, r.projection.omega, kind);
    r.direction = glsl::beam_direction_as(info, r.projection.omega, kind);
    return r;
}

SelfReach self_reach(const TreeBeam& beam) {
    const glm::vec3 p1 = glsl::beam_xyz(beam.beam.base[0]), p2 = glsl::beam_xyz(beam.beam.base[1]),
                    p3 = glsl::beam_xyz(beam.beam.base[2]);
    glm::vec3 n = glm::cross(p2 - p1, p3 - p1);
    const float len = glm::length(n);
    SelfReach r;
    if (!(len > 0.0f)) return r;  // degenerate: no plane to judge by, everything passes
    n /= len;
    // The side the surface's normals face (the rays' side for a mirror seen from outside), the other one for a beam
    // travelling inside its refractor. Not the directions' side: a silhouette beam's rays may dip below the base.
    const glm::vec3 outward = glsl::beam_xyz(beam.beam.normals[0]) + glsl::beam_xyz(beam.beam.normals[1]) +
                              glsl::beam_xyz(beam.beam.normals[2]);
    const bool inside = beam.medium >= 0 && beam.medium == beam.interface;
    r.normal = (glm::dot(n, outward) >= 0.0f) != inside ? n : -n;
    r.offset = glm::dot(r.normal, p1);
    const float size = std::max({glm::length(p2 - p1), glm::length(p3 - p1), glm::length(p3 - p2)});
    r.margin = 1e-3f * size;
    r.valid = true;
    return r;
}

}  // namespace nlbt
