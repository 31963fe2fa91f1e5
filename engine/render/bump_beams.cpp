// Whole and split beams of normal-mapped mirrors.
#include "render/bump_beams.hpp"

#include "scene/normal_map.hpp"
#include "shared/beam_prepare.glsl"
#include "shared/beam_ray.glsl"

#include <algorithm>
#include <cmath>

namespace nlbt {
namespace {

// Everything the direction pass interpolates, at barycentric ω of tree beam tb's base.
struct SurfacePoint {
    glm::vec3 position{0.0f}, dir{0.0f}, normal{0.0f};
    glm::vec4 tangent{0.0f};
    glm::vec2 uv{0.0f};
};

struct Corners {
    glm::vec3 normal[3];
    glm::vec4 tangent[3];
    glm::vec2 uv[3];
};

Corners corners_of(const TreeBeam& tb, const BumpSurface& s) {
    Corners c;
    const size_t t = size_t(tb.bt_triangle);
    for (int k = 0; k < 3; ++k) {
        const uint32_t v = s.bt->indices[3 * t + size_t(k)];
        c.normal[k] = glm::normalize(s.draw->normal_matrix * s.bt->normals[v]);
        c.tangent[k] = world_tangent(s.draw->world, s.draw->mirrored, s.bump->corner_tangent[3 * t + size_t(k)]);
        c.uv[k] = s.bump->corner_uv[3 * t + size_t(k)];
    }
    return c;
}

// Everything the direction pass interpolates, at barycentric ω of tb's base. `unit` false leaves the normal as the
// weighted sum of the corners' (a sub-beam's record: the pass normalises after interpolating, so every texel of a
// sub-beam sees the whole beam's normal there).
SurfacePoint point_at(const TreeBeam& tb, const Corners& c, glm::vec3 w, bool unit = true) {
    SurfacePoint p;
    for (int k = 0; k < 3; ++k) {
        p.position += w[k] * glm::vec3(tb.info.base[k]);
        p.dir += w[k] * glm::vec3(tb.info.dirs[k]);
        p.normal += w[k] * c.normal[k];
        p.tangent += w[k] * c.tangent[k];
        p.uv += w[k] * c.uv[k];
    }
    if (unit) p.normal = glm::normalize(p.normal);
    p.tangent.w = c.tangent[0].w;  // one handedness per triangle: its first corner's (the direction pass's rule)
    return p;
}

// The ray the direction pass casts where the interpolated values are p's: bump_directions.frag's formula.
glm::vec3 texel_ray(const SurfacePoint& p, const BumpSurface& s) {
    const glm::vec3 n = glm::normalize(p.normal);
    const glm::vec3 ts = sample_normal_map(*s.image, *s.texture, p.uv, s.scale);
    return glsl::bump_reflect(p.dir, n, glsl::bump_perturb_normal(n, p.tangent, ts));
}

glsl::BumpBeam record(const glsl::BeamRegion& region, const SurfacePoint (&p)[3], float scale, uint32_t index) {
    glsl::BumpBeam b{};
    b.p12 = region.p12;
    b.p3 = glm::vec4(region.p3.x, region.p3.y, scale, 0.0f);
    for (int k = 0; k < 3; ++k) {
        b.dirs[k] = glm::vec4(p[k].dir, 0.0f);
        b.normals[k] = glm::vec4(p[k].normal, 0.0f);
        b.tangents[k] = p[k].tangent;
    }
    b.uv01 = glm::vec4(p[0].uv, p[1].uv);
    b.uv2 = glm::vec4(p[2].uv, 0.0f, 0.0f);
    b.owner = glm::vec4(float(index), 0.0f, 0.0f, 0.0f);
    return b;
}

// A texel centre the direction pass may write for a triangle: its barycentrics there are at least this (the pass's
// own tolerance is 1e-4, the later draw owning a shared edge).
constexpr float kOwnedTolerance = 1e-3f;
// δ's margin, radians, for the float rounding between the CPU's rays and the direction pass's (interpolations
// associated differently, float texel coordinates): ~1e-5 at a steep 2048-texel map.
constexpr float kDeltaMargin = 5e-4f;
// The finest sub-triangles keep legs of at least this many atlas texels (at 4, steep maps stopped a level short:
// overdraw 17.4 against 10.5 at δ = 60° in the Fig. 7 sweep; the default Fig. 7 frame takes about 7 % longer at 3).
constexpr int kMinLegTexels = 3;
// δ of a field that leaves some owned ray behind it (or has none to compare): no bound short of the whole base.
constexpr float kUnbounded = 3.14159265f;

// Gives `info` the Eq. 6 cone of the unit rays visit(f) passes to f (from origins on its base): around their
// mean, as wide as the widest plus kDeltaMargin, its apex behind the base as for any cone, where that is narrower
// than its own (or it has none). Returns whether it did.
template <typename Visit>
bool fit_ray_cone(glsl::BeamInfo& info, Visit&& visit) {
    glm::vec3 mean(0.0f);
    visit([&](glm::vec3 ray) { mean += ray; });
    if (!(glm::length(mean) > 0.0f)) return false;
    const glm::vec3 axis = glm::normalize(mean);
    float cosine = 1.0f;
    visit([&](glm::vec3 ray) { cosine = std::min(cosine, glm::dot(ray, axis)); });
    const float theta = std::max(std::acos(std::clamp(cosine, -1.0f, 1.0f)) + kDeltaMargin, 1e-3f);
    const bool wide = (info.info.y & NLBT_BEAM_FLAG_WIDE_CONE) != 0u;
    if (!(theta < 1.5f) || (!wide && theta >= info.cone_apex.w)) return false;
    const glm::vec3 p[3] = {glm::vec3(info.base[0]), glm::vec3(info.base[1]), glm::vec3(info.base[2])};
    const glm::vec3 pg = (p[0] + p[1] + p[2]) / 3.0f;
    // Every origin, also of the texels just outside the base that the tolerance lets a beam own.
    const float size = std::max({glm::length(p[1] - p[0]), glm::length(p[2] - p[1]), glm::length(p[0] - p[2])});
    float radius = 0.0f;
    for (int q = 0; q < 3; ++q) radius = std::max(radius, glm::length(p[q] - pg));
    radius += 2.0f * kOwnedTolerance * size;
    info.cone_axis = glm::vec4(axis, std::cos(theta));
    info.cone_apex = glm::vec4(pg - axis * (radius / std::sin(theta)), theta);
    info.info.y &= ~NLBT_BEAM_FLAG_WIDE_CONE;
    return true;
}

// Gives `info` side planes (BeamInfo::sides, as beam_side_planes builds them from extremal directions) from the unit
// rays visit(f) passes to f: through each base edge, leaning out as far as the widest ray (each allowed kDeltaMargin of
// turn), moved out by the texels' tolerance beyond the base. None where a ray leaves along or below the base plane.
template <typename Visit>
void fit_side_planes(glsl::BeamInfo& info, Visit&& visit) {
    const glm::vec3 nb(info.normal);
    const glm::vec3 p[3] = {glm::vec3(info.base[0]), glm::vec3(info.base[1]), glm::vec3(info.base[2])};
    const float size = std::max({glm::length(p[1] - p[0]), glm::length(p[2] - p[1]), glm::length(p[0] - p[2])});
    glm::vec4 sides[3];
    for (int e = 0; e < 3; ++e) {
        const glm::vec3 pi = p[e], pj = p[(e + 1) % 3], pk = p[(e + 2) % 3];
        glm::vec3 u = glm::cross(pj - pi, nb);
        if (glm::dot(u, pk - pi) > 0.0f) u = -u;
        if (!(glm::length(u) > 0.0f)) return;
        u = glm::normalize(u);
        // The widest lean: the largest angle of a ray from nb towards u in the (u, nb) plane (the largest x / z), plus
        // the most the margin can add to any (it turns that angle by at most the margin over the projection's length).
        float slope = -INFINITY, proj2 = INFINITY;
        bool below = false;
        visit([&](glm::vec3 r) {
            const float x = glm::dot(u, r), z = glm::dot(nb, r);
            if (!(z > 0.0f)) below = true;
            slope = std::max(slope, x / z);
            proj2 = std::min(proj2, x * x + z * z);
        });
        if (below || !(proj2 > 1e-12f) || !std::isfinite(slope)) return;
        const float lean = std::atan(slope) + kDeltaMargin / std::sqrt(proj2);
        if (!(lean < 1.5f)) return;
        const glm::vec3 n = glm::normalize(u - std::tan(lean) * nb);
        float w = -INFINITY;
        for (int q = 0; q < 3; ++q) w = std::max(w, glm::dot(n, p[q]));
        sides[e] = glm::vec4(n, w + 2.0f * kOwnedTolerance * size);
    }
    for (int e = 0; e < 3; ++e) info.sides[e] = sides[e];
}

}  // namespace

glsl::BumpBeam whole_bump_record(const TreeBeam& tb, const glsl::BeamRegion& region, const BumpSurface& surface,
                                 uint32_t index) {
    const Corners c = corners_of(tb, surface);
    const SurfacePoint p[3] = {point_at(tb, c, {1, 0, 0}), point_at(tb, c, {0, 1, 0}), point_at(tb, c, {0, 0, 1})};
    return record(region, p, surface.scale, index);
}

void append_sub_beams(const TreeBeam& tb, const glsl::BeamRegion& region, const BumpSurface& surface,
                      float target_radians, int leg_texels, SubBeams& out, glsl::BeamInfo* parent) {
    const Corners c = corners_of(tb, surface);
    const glm::vec2 r[3] = {{region.p12.x, region.p12.y}, {region.p12.z, region.p12.w}, {region.p3.x, region.p3.y}};
    const auto at = [&](glm::vec3 w) { return w.x * r[0] + w.y * r[1] + w.z * r[2]; };

    // The region's texel centres and their unit rays, once: every level's sub-beams own some of them.
    const glm::vec2 lo = glm::min(glm::min(r[0], r[1]), r[2]), hi = glm::max(glm::max(r[0], r[1]), r[2]);
    const int x0 = int(std::floor(lo.x)) - 1, y0 = int(std::floor(lo.y)) - 1;
    const int gw = int(std::ceil(hi.x)) - x0 + 1, gh = int(std::ceil(hi.y)) - y0 + 1;
    std::vector<glm::vec4> rays(size_t(gw) * size_t(gh), glm::vec4(0.0f));  // w = 1: inside the region
    for (int y = 0; y < gh; ++y)
        for (int x = 0; x < gw; ++x) {
            const glm::vec2 centre(float(x0 + x) + 0.5f, float(y0 + y) + 0.5f);
            const glm::vec3 w = glsl::beam_omega_2d(centre, r[0], r[1], r[2]);
            if (std::min({w.x, w.y, w.z}) < -kOwnedTolerance) continue;
            const glm::vec3 ray = texel_ray(point_at(tb, c, w, false), surface);
            if (glm::length(ray) > 0.0f)
                rays[size_t(y) * size_t(gw) + size_t(x)] = glm::vec4(glm::normalize(ray), 1.0f);
        }
    // visit(ray, ω) for the texel centres that the sub-triangle a, b, e of the region may own (ω ≥ −tolerance; ω
    // affine in the centre, stepped along rows: rounding far below the tolerance).
    const auto owned = [&](glm::vec2 a, glm::vec2 b, glm::vec2 e, auto&& visit) {
        const glm::vec2 ea = a - e, eb = b - e;
        const float det = ea.x * eb.y - ea.y * eb.x;
        if (!(std::abs(det) > 0.0f)) return;
        // (v.x, v.y) = M (p − e), M the inverse of the columns ea, eb.
        const glm::vec2 mx(eb.y / det, -eb.x / det), my(-ea.y / det, ea.x / det);
        const glm::vec2 slo = glm::min(glm::min(a, b), e), shi = glm::max(glm::max(a, b), e);
        const int ya = std::max(int(std::floor(slo.y)) - 1 - y0, 0), yb = std::min(int(std::ceil(shi.y)) - y0, gh - 1);
        const int xa = std::max(int(std::floor(slo.x)) - 1 - x0, 0), xb = std::min(int(std::ceil(shi.x)) - x0, gw - 1);
        const glm::vec2 step(mx.x, my.x);  // d(v.x, v.y) / dx
        for (int y = ya; y <= yb; ++y) {
            const glm::vec2 q = glm::vec2(float(x0 + xa) + 0.5f, float(y0 + y) + 0.5f) - e;
            glm::vec2 v(glm::dot(mx, q), glm::dot(my, q));
            for (int x = xa; x <= xb; ++x, v += step) {
                const glm::vec4& ray = rays[size_t(y) * size_t(gw) + size_t(x)];
                if (ray.w == 0.0f) continue;
                const glm::vec3 w(v.x, v.y, 1.0f - v.x - v.y);
                if (std::min({w.x, w.y, w.z}) >= -kOwnedTolerance) visit(glm::vec3(ray), w);
            }
        }
    };

    if (parent) {
        *parent = tb.info;
        parent->sides[0] = parent->sides[1] = parent->sides[2] = glm::vec4(0.0f);
        parent->info.y |= NLBT_BEAM_FLAG_NO_CONE;  // its cone's test alone
        parent->info.y |= NLBT_BEAM_FLAG_WIDE_CONE;
        fit_ray_cone(*parent, [&](auto&& f) {
            for (const glm::vec4& ray : rays)
                if (ray.w != 0.0f) f(glm::vec3(ray));
        });
    }

    int finest = 0;
    while (finest + 1 < BtBump::kSplitLevels && leg_texels / BtBump::split_k(finest + 1) >= kMinLegTexels) ++finest;
    // A sub-triangle (barycentric corners in the BT triangle, wound like it) as a C0 beam fitted to the texel rays it
    // may own, prepared with δ = 0 (the clamped field the bounds use), and its δ over those texels.
    struct Sub {
        glm::vec3 w[3];
        glsl::Beam beam{};
        glsl::BeamInfo info{};
        float delta = 0.0f;
    };
    const auto evaluate = [&](const glm::vec3(&w)[3]) {
        Sub s;
        for (int q = 0; q < 3; ++q) {
            s.w[q] = w[q];
            const SurfacePoint p = point_at(tb, c, w[q], false);
            s.beam.base[q] = glm::vec4(p.position, 1.0f);
            s.beam.dirs[q] = glm::vec4(texel_ray(p, surface), 0.0f);
            s.beam.normals[q] = glm::vec4(glm::normalize(p.normal), 0.0f);
        }
        s.beam.kind = glm::uvec4(NLBT_BEAM_BUMP, NLBT_BEAM_MAPPED, 0u, 0u);
        const glm::vec2 a = at(w[0]), b = at(w[1]), e = at(w[2]);
        // δ of the field through corner directions `dirs`, prepared with δ = 0 (the clamped field the bounds use):
        // the largest angle between a texel's (unit) ray and the field there (under 90°, or π).
        const auto measure = [&](glsl::Beam& beam, glsl::BeamInfo& info) {
            info = glsl::beam_prepare(beam);
            const glm::vec3 d[3] = {glm::vec3(info.dirs[0]), glm::vec3(info.dirs[1]), glm::vec3(info.dirs[2])};
            float sine2 = 0.0f;
            bool behind = false;
            owned(a, b, e, [&](glm::vec3 ray, glm::vec3 v) {
                const glm::vec3 fit = v.x * d[0] + v.y * d[1] + v.z * d[2];
                const float fit2 = glm::dot(fit, fit);
                if (!(fit2 > 0.0f) || glm::dot(ray, fit) <= 0.0f) {
                    behind = true;
                    return;
                }
                const glm::vec3 x = glm::cross(ray, fit);
                sine2 = std::max(sine2, glm::dot(x, x) / fit2);
            });
            return behind ? kUnbounded : std::asin(std::min(std::sqrt(sine2), 1.0f)) + kDeltaMargin;
        };
        // The least-squares linear field of the owned texels' rays: its largest error is typically well under that
        // of the field through the corners' own rays (zero at the corners, largest inside them), so that fewer
        // splits reach the target (20 % fewer sub-beams at the same target in the Fig. 7 sweep), and a sub-beam of the
        // same size is bounded tighter. Where it has no solution (under three texels in general position) or
        // leaves rays behind it, the corners' rays.
        // Σ v vᵀ (its diagonal and the products v0 v1, v1 v2, v2 v0) and, per corner j, Σ v_j ray: the normal
        // equations. In float: any field is sound (δ is measured against it next), rounding only costs fit.
        glm::vec3 diagonal(0.0f), cross_terms(0.0f), rhs[3] = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
        owned(a, b, e, [&](glm::vec3 ray, glm::vec3 v) {
            diagonal += v * v;
            cross_terms += v * glm::vec3(v.y, v.z, v.x);
            rhs[0] += v.x * ray;
            rhs[1] += v.y * ray;
            rhs[2] += v.z * ray;
        });
        const glm::dmat3 m(diagonal.x, cross_terms.x, cross_terms.z,  //
                           cross_terms.x, diagonal.y, cross_terms.y,  //
                           cross_terms.z, cross_terms.y, diagonal.z);
        s.delta = kUnbounded;
        if (std::abs(glm::determinant(m)) > 1e-12) {
            const glm::dmat3 inv = glm::inverse(m);  // symmetric, as m is
            glsl::Beam fitted = s.beam;
            for (int k = 0; k < 3; ++k) {
                glm::dvec3 dk(0.0);
                for (int j = 0; j < 3; ++j) dk += inv[k][j] * glm::dvec3(rhs[j]);
                fitted.dirs[k] = glm::vec4(glm::vec3(dk), 0.0f);
            }
            glsl::BeamInfo info;
            const float delta = measure(fitted, info);
            if (delta < s.delta) {
                s.beam = fitted;
                s.info = info;
                s.delta = delta;
            }
        }
        if (!(s.delta < kUnbounded)) s.delta = measure(s.beam, s.info);
        return s;
    };
    // Midpoint subdivision where δ exceeds the target, down to the finest level: the fit's error falls about 4× a
    // level (second order in the size), so smooth parts of the map stay coarse while steep ones split.
    std::vector<Sub> subs;
    const auto split = [&](auto&& self, const glm::vec3(&w)[3], int level) -> void {
        Sub s = evaluate(w);
        if (s.delta <= target_radians || level >= finest) {
            subs.push_back(s);
            return;
        }
        const glm::vec3 m01 = 0.5f * (w[0] + w[1]), m12 = 0.5f * (w[1] + w[2]), m20 = 0.5f * (w[2] + w[0]);
        const glm::vec3 children[4][3] = {{w[0], m01, m20}, {m01, w[1], m12}, {m20, m12, w[2]}, {m12, m20, m01}};
        for (const auto& child : children) self(self, child, level + 1);
    };
    const glm::vec3 whole[3] = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
    split(split, whole, 0);

    std::vector<glm::vec3> own_rays;
    const uint32_t first_index = uint32_t(out.records.size());
    for (size_t i = 0; i < subs.size(); ++i) {
        Sub& s = subs[i];
        s.beam.bump = glm::vec4(s.delta, 0.0f, 0.0f, 0.0f);
        glsl::BeamInfo info = glsl::beam_prepare(s.beam);
        const glm::vec2 a = at(s.w[0]), b = at(s.w[1]), e = at(s.w[2]);
        // The Eq. 6 cone of the rays themselves, which the CPU knows: culling keeps working where the rays graze
        // the base plane and no extremal cone holds them (NLBT_BEAM_FLAG_NO_CONE: whole bases).
        own_rays.clear();
        owned(a, b, e, [&](glm::vec3 ray, glm::vec3) { own_rays.push_back(ray); });
        const auto rays_of = [&](auto&& f) {
            for (const glm::vec3& ray : own_rays) f(ray);
        };
        fit_ray_cone(info, rays_of);
        // And side planes from them, where the extremal directions gave none (bump beams never have them).
        if (info.sides[0] == glm::vec4(0.0f)) fit_side_planes(info, rays_of);
        SurfacePoint p[3];
        for (int q = 0; q < 3; ++q) p[q] = point_at(tb, c, s.w[q], false);
        out.beams.push_back(info);
        glsl::BeamRegion sr{};
        sr.p12 = glm::vec4(a, b);
        sr.p3 = glm::vec4(e, 0.0f, 0.0f);
        out.regions.push_back(sr);
        out.records.push_back(record(sr, p, surface.scale, first_index + uint32_t(i)));
    }
}

}  // namespace nlbt
