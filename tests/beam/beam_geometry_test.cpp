// Unit properties of the shared geometry helpers: root solvers, threshold plane (Claim B.3), bounding cone
// (Eq. 6), polygon reduction and the Möller–Trumbore ray test, each against a double-precision answer.
#include "beam_cases.hpp"

#include "beam/cpu_bounds.hpp"
#include "shared/beam_poly.glsl"
#include "shared/beam_ray.glsl"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace nlbt;
using namespace nlbt::test;

namespace {

dvec3 dv(glm::vec4 v) {
    return dvec3(v.x, v.y, v.z);
}

bool has_root(const glsl::BeamRoots& r, double x, double tol) {
    for (int i = 0; i < r.count; ++i) {
        if (std::abs(r.r[i] - x) <= tol) return true;
    }
    return false;
}

}  // namespace

TEST_CASE("cubic and quadratic roots: distinct, close, double and with a vanishing leading term") {
    CaseGenerator g(21);
    for (int k = 0; k < 3000; ++k) {
        const double r1 = g.uniform(-50, 50), r2 = k % 3 == 0 ? r1 + g.uniform(-1e-3, 1e-3) : g.uniform(-50, 50);
        const double r3 = g.uniform(-50, 50), a = std::pow(10.0, g.uniform(-3, 3));
        // a (x − r1)(x − r2)(x − r3)
        const double c2 = -a * (r1 + r2 + r3), c1 = a * (r1 * r2 + r2 * r3 + r1 * r3), c0 = -a * r1 * r2 * r3;
        const glsl::BeamRoots r = glsl::beam_solve_cubic(float(a), float(c2), float(c1), float(c0));
        INFO(r1 << " " << r2 << " " << r3);
        // Float coefficients blur a near-double root by about sqrt(float eps) of the roots' size.
        const double tol = 5e-2 * (1.0 + std::abs(r1) + std::abs(r2) + std::abs(r3));
        CHECK(has_root(r, r1, tol));
        CHECK(has_root(r, r3, tol));
        const glsl::BeamRoots q = glsl::beam_solve_quadratic(float(a), float(-a * (r1 + r3)), float(a * r1 * r3));
        CHECK(has_root(q, r1, 1e-3 * (1 + std::abs(r1) + std::abs(r3))));
        CHECK(has_root(q, r3, 1e-3 * (1 + std::abs(r1) + std::abs(r3))));
    }
    // Leading coefficient far below the others: the cubic's huge root is dropped, the small ones found.
    const glsl::BeamRoots r = glsl::beam_solve_cubic(1e-9f, 1.0f, -3.0f, 2.0f);
    CHECK(has_root(r, 1.0, 1e-4));
    CHECK(has_root(r, 2.0, 1e-4));
    CHECK(glsl::beam_solve_quadratic(0.0f, 0.0f, 1.0f).count == 0);
    CHECK(glsl::beam_solve_quadratic(1.0f, 0.0f, 1.0f).count == 0);  // x² + 1: none
}

TEST_CASE("above the threshold plane a beam point has exactly one projection (Claim B.3)") {
    CaseGenerator g(22);
    int checked = 0;
    for (int k = 0; k < 400; ++k) {
        const glsl::BeamInfo b = glsl::beam_prepare(g.beam(NLBT_BEAM_C0, BeamShape(k % 5)));
        const BeamOracle o(b);
        const double t_res = b.normal.w;
        for (int j = 0; j < 20; ++j) {
            const double u = g.uniform(0.02, 0.96), v = g.uniform(0.02, 0.98 - u);
            const dvec3 w(u, v, 1 - u - v);
            const double t = std::max(t_res * 1.05, 1e-3) + g.uniform(0, 20);
            const dvec3 q = o.origin(w) + t * o.direction(w);
            // Distinct projections only (the oracle may report one root twice).
            std::vector<dvec3> p = o.projections(q);
            std::vector<dvec3> distinct;
            for (const dvec3& x : p) {
                bool seen = false;
                for (const dvec3& y : distinct) seen = seen || glm::length(x - y) < 1e-6;
                if (!seen) distinct.push_back(x);
            }
            INFO("beam " << k << " t_res " << t_res << " t " << t);
            CHECK(distinct.size() == 1);
            ++checked;
        }
    }
    CHECK(checked == 8000);
}

TEST_CASE("the bounding cone contains the beam and rejects what lies behind it (Eq. 6)") {
    CaseGenerator g(23);
    int rejected = 0;
    for (int k = 0; k < 600; ++k) {
        const unsigned kind = unsigned(k % 3);
        const glsl::BeamInfo b = glsl::beam_prepare(g.beam(kind, BeamShape(k % 5)));
        const BeamOracle o(b);
        const double size = glm::length(dv(b.base[1]) - dv(b.base[0]));
        for (int j = 0; j < 30; ++j) {
            const double u = g.uniform(0, 1), v = g.uniform(0, 1 - u);
            const dvec3 w(u, v, 1 - u - v);
            const dvec3 d = o.direction(w);
            const dvec3 q = o.origin(w) + g.uniform(0, 100) * size * d / glm::length(d);
            INFO("kind " << kind << " beam " << k << " flags " << b.info.y);
            CHECK(glsl::beam_cone_meets_sphere(b, fv(q), float(size * g.uniform(0, 0.1))));
        }
        if (b.info.y & NLBT_BEAM_FLAG_WIDE_CONE) continue;
        // Far behind the apex, off the axis: outside the cone.
        const dvec3 apex = dv(b.cone_apex), axis = dv(b.cone_axis);
        rejected += !glsl::beam_cone_meets_sphere(b, fv(apex - axis * (10.0 * size + 1.0)), float(size * 0.01));
    }
    CHECK(rejected > 300);
}

TEST_CASE("the side planes hold every ray of the beam, and reject triangles beside it") {
    CaseGenerator g(31);
    int planes = 0, rejected = 0, points = 0;
    for (int k = 0; k < 900; ++k) {
        const unsigned kind = unsigned(k % 3);
        const glsl::BeamInfo b = glsl::beam_prepare(g.beam(kind, BeamShape(k % 5)));
        const BeamOracle o(b);
        const double size = glm::length(dv(b.base[1]) - dv(b.base[0]));
        const bool any = glm::length(glm::vec3(b.sides[0])) > 0.0f;
        // Bump beams and beams without a cone have none; every other beam has all three.
        CHECK(any ==
              (kind != NLBT_BEAM_BUMP && (b.info.y & (NLBT_BEAM_FLAG_NO_CONE | NLBT_BEAM_FLAG_DEGENERATE)) == 0u));
        if (!any) continue;
        planes += 3;
        for (int j = 0; j < 200; ++j) {
            // Points of the rays in double precision, corners and edges of the base included.
            double u = g.uniform(0, 1), v = g.uniform(0, 1 - u);
            if (j % 10 == 0) u = 0.0;
            if (j % 20 == 1) u = 1.0, v = 0.0;
            const dvec3 w(u, v, 1 - u - v);
            const dvec3 d = o.direction(w);
            const dvec3 x = o.origin(w) + std::pow(10.0, g.uniform(-3, 3)) * size * d / glm::length(d);
            for (int e = 0; e < 3; ++e) {
                const double over = glm::dot(dv(b.sides[e]), x) - double(b.sides[e].w);
                INFO("kind " << kind << " beam " << k << " side " << e << " past by " << over);
                CHECK(over <= 1e-5 * (glm::length(x) + glm::length(dv(b.base[0]))));
            }
            ++points;
        }
        // A small triangle just outside each side, off the base's edge midpoint, is rejected; one straddling the
        // beam's own rays is not.
        for (int e = 0; e < 3; ++e) {
            const dvec3 n = dv(b.sides[e]);
            const dvec3 mid = 0.5 * (dv(b.base[e]) + dv(b.base[(e + 1) % 3]));
            const dvec3 a = mid + 0.05 * size * n, t1 = glm::normalize(glm::cross(n, dv(b.normal)));
            const glm::vec3 q1 = fv(a + 0.01 * size * n), q2 = fv(a + 0.02 * size * t1),
                            q3 = fv(a + 0.02 * size * dv(b.normal));
            rejected += glsl::beam_sides_exclude(b, q1, q2, q3, 1e-5f * size);
        }
        const dvec3 c = o.origin(dvec3(1.0 / 3.0)) + size * o.direction(dvec3(1.0 / 3.0));
        CHECK(!glsl::beam_sides_exclude(b, fv(c), fv(c + 0.1 * size * dv(b.normal)), fv(c + 0.1 * size * dv(b.dirs[0])),
                                        1e-5f * float(size)));
    }
    MESSAGE("side planes: " << planes << " planes, " << points << " ray points behind them, " << rejected
                            << " triangles beside the beams rejected");
    CHECK(planes > 1000);
    CHECK(rejected > planes / 2);
}

TEST_CASE("back-face culling against the beam never culls a triangle that a ray meets from an allowed side") {
    CaseGenerator g(29);
    int culled = 0, kept = 0;
    for (int k = 0; k < 600; ++k) {
        const unsigned kind = unsigned(k % 3);
        const glsl::BeamInfo b = glsl::beam_prepare(g.beam(kind, BeamShape(k % 5)));
        for (int j = 0; j < 20; ++j) {
            // Normals near the beam's mean direction and at random, for both single-sided rules.
            const glm::vec3 mean = glm::normalize(glm::vec3(b.dirs[0]) + glm::vec3(b.dirs[1]) + glm::vec3(b.dirs[2]));
            const glm::vec3 n = j % 2 ? fv(g.unit()) : glm::normalize(mean + 0.6f * fv(g.unit()));
            const float sides = j % 4 < 2 ? -1.0f : -2.0f;
            if (glsl::beam_may_face(b, n, sides)) {
                ++kept;
                continue;
            }
            ++culled;
            // Every ray of the beam, as the fragment stage computes it, must then hit the refused side.
            for (int r = 0; r < 40; ++r) {
                const float u = float(g.uniform(0, 1)), v = float(g.uniform(0, 1 - u));
                const glsl::BeamRay ray = glsl::beam_ray(b, glm::vec3(u, v, 1.0f - u - v));
                const bool back = glm::dot(n, ray.dir) > 0.0f;  // beam_fragment.glsl's test
                INFO("kind " << kind << " beam " << k << " sides " << sides);
                CHECK(((sides == -1.0f && back) || (sides == -2.0f && !back)));
            }
        }
    }
    MESSAGE("back-face culling: " << culled << " culled, " << kept << " kept");
    CHECK(culled > 1000);
    CHECK(kept > 1000);
}

TEST_CASE("polygon reduction keeps every corner, stays in the base and ends with at most nine corners") {
    CaseGenerator g(24);
    for (int k = 0; k < 2000; ++k) {
        // A convex polygon from clipping the base by random tangents of an ellipse, with clustered tangents.
        glsl::BeamPoly p = glsl::beam_poly_base();
        const glm::vec2 c(float(g.uniform(0.2, 0.4)), float(g.uniform(0.2, 0.4)));
        const float rx = float(g.uniform(0.001, 0.2)), ry = float(g.uniform(0.001, 0.2));
        for (int i = 0; i < 16; ++i) {
            const float a = float(k % 2 ? g.uniform(0, 2 * M_PI) : (i / 4) * 1.57 + g.uniform(0, 1e-3));
            const glm::vec2 n(std::cos(a) / rx, std::sin(a) / ry);
            const glm::vec2 x = c - glm::vec2(rx * std::cos(a), ry * std::sin(a));
            p = glsl::beam_poly_clip(p, n, glm::dot(n, x));
        }
        p = glsl::beam_poly_convex(glsl::beam_poly_dedupe(p));
        REQUIRE(p.count >= 3);
        const glsl::BeamPoly r = glsl::beam_poly_reduce(p, NLBT_BEAM_POLY_MAX);
        CHECK(r.count <= NLBT_BEAM_POLY_MAX);
        CHECK(r.count >= 3);
        for (int i = 0; i < p.count; ++i) {
            double out = 0.0;
            polygon_contains(r, dvec2(p.v[i]), &out);
            CHECK(out <= 1e-6);
        }
        for (int i = 0; i < r.count; ++i) CHECK(glsl::beam_in_base(r.v[i], 1e-5f));
    }
}

TEST_CASE("Möller–Trumbore agrees with a double-precision ray test and rejects t <= 0") {
    CaseGenerator g(25);
    int hits = 0, behind = 0;
    for (int k = 0; k < 20000; ++k) {
        Tri q = {g.unit() * 3.0, g.unit() * 3.0, g.unit() * 3.0};
        for (auto& v : q) v = to_float(v);
        // Aim at a point of the triangle's plane near the triangle, from either side, forwards or backwards.
        const double a = g.uniform(-0.3, 1.1), b = g.uniform(-0.3, 1.1);
        const dvec3 target = (1 - a - b) * q[0] + a * q[1] + b * q[2];
        glsl::BeamRay ray;
        ray.origin = fv(g.unit() * 5.0);
        ray.dir = fv((target - dvec3(ray.origin)) * g.uniform(-1.0, 1.0));
        const glsl::BeamHit h = glsl::beam_intersect(ray, fv(q[0]), fv(q[1]), fv(q[2]));
        // Double reference: solve o + t d = (1 − u − v) q1 + u q2 + v q3.
        const dvec3 o(ray.origin), d(ray.dir);
        const glm::dmat3 m(-d, q[1] - q[0], q[2] - q[0]);
        const dvec3 x = glm::inverse(m) * (o - q[0]);
        const bool inside = x.y > 1e-4 && x.z > 1e-4 && x.y + x.z < 1 - 1e-4;
        const bool outside = x.y < -1e-4 || x.z < -1e-4 || x.y + x.z > 1 + 1e-4;
        if (inside && x.x > 1e-4) {
            CHECK(h.hit);
            CHECK(std::abs(h.t - x.x) < 1e-3 * (1 + x.x));
            CHECK(std::abs(h.uv.x - x.y) < 1e-3);
            ++hits;
        }
        if (outside || x.x < -1e-4) CHECK_FALSE(h.hit);
        behind += inside && x.x < -1e-4;
    }
    CHECK(hits > 500);
    CHECK(behind > 500);
}

TEST_CASE("ω of a base point, of an atlas pixel and of a polygon corner agree") {
    CaseGenerator g(26);
    for (int k = 0; k < 200; ++k) {
        const glsl::BeamInfo b = glsl::beam_prepare(g.beam(NLBT_BEAM_C0, BeamShape::Diverging));
        const double u = g.uniform(-0.2, 1), v = g.uniform(-0.2, 1 - u);
        const dvec3 w(u, v, 1 - u - v);
        const dvec3 p = w.x * dv(b.base[0]) + w.y * dv(b.base[1]) + w.z * dv(b.base[2]);
        const glm::vec3 wp = glsl::beam_omega_of_point(b, fv(p));
        CHECK(glm::length(dvec3(wp) - w) < 1e-3);
        const glm::vec2 a(10, 20), bb(200, 40), c(60, 230);
        const glm::vec2 pix = float(w.x) * a + float(w.y) * bb + float(w.z) * c;
        CHECK(glm::length(dvec3(glsl::beam_omega_2d(pix, a, bb, c)) - w) < 1e-4);
        CHECK(glm::length(dvec3(glsl::beam_omega(glm::vec2(w.x, w.y))) - w) < 1e-6);
    }
}

TEST_CASE("the enclosing triangle holds a polygon's corners at least the margin inside its edges") {
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double triangle_area = 0.0, box_area = 0.0;
    for (int i = 0; i < 2000; ++i) {
        // A random convex polygon on the base: the hull of a few random ω points (beam_poly_convex).
        glsl::BeamPoly poly{};
        const int n = 3 + i % 6;
        const float cx = u(rng) * 0.6f, cy = u(rng) * 0.6f, size = i % 3 == 0 ? 0.002f : 0.3f * u(rng) + 1e-3f;
        for (int k = 0; k < n; ++k) poly.v[k] = glm::vec2(cx + size * u(rng), cy + size * u(rng));
        poly.count = n;
        poly = glsl::beam_poly_convex(poly);
        if (poly.count < 3) continue;
        const glsl::BeamRegion region =
            beam_region(glm::vec2(10, 10), glm::vec2(10 + 200 * u(rng) + 5, 12), glm::vec2(8, 10 + 200 * u(rng) + 5));
        const float margin = i % 2 ? 1.0f / 16.0f : 0.0f;
        const auto t = beam_enclosing_triangle(poly, region, margin);
        const float area2 = (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x);
        REQUIRE(std::abs(area2) > 0.0f);
        glm::vec2 lo(INFINITY), hi(-INFINITY);
        for (int k = 0; k < poly.count; ++k) {
            const glm::vec3 w = glsl::beam_omega(poly.v[k]);
            const glm::vec2 px = w.x * glm::vec2(region.p12.x, region.p12.y) +
                                 w.y * glm::vec2(region.p12.z, region.p12.w) +
                                 w.z * glm::vec2(region.p3.x, region.p3.y);
            lo = glm::min(lo, px);
            hi = glm::max(hi, px);
            for (int e = 0; e < 3; ++e) {
                const glm::vec2 a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
                const glm::vec2 edge = b - a;
                // Signed distance inside the edge, positive on the triangle's side.
                const float inside =
                    (area2 > 0 ? 1.0f : -1.0f) * (edge.x * (px.y - a.y) - edge.y * (px.x - a.x)) / glm::length(edge);
                CHECK(inside >= margin * 0.999f - 1e-4f);
            }
        }
        triangle_area += std::abs(area2) / 2.0;
        box_area += double(hi.x - lo.x + 2 * margin) * double(hi.y - lo.y + 2 * margin);
    }
    MESSAGE("enclosing triangles: " << triangle_area / box_area << " times their polygons' boxes");
    CHECK(triangle_area <= 2.0 * box_area * 1.05);
    // An empty polygon: nothing to rasterize.
    glsl::BeamPoly empty{};
    const auto t = beam_enclosing_triangle(empty, beam_region(glm::vec2(0), glm::vec2(9, 0), glm::vec2(0, 9)), 0.1f);
    CHECK(t[0] == t[1]);
    CHECK(t[1] == t[2]);
}

TEST_CASE(
    "the enclosing polygon (three or four corners) holds a polygon's corners at least the margin inside its edges") {
    std::mt19937 rng(78);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double quad_area = 0.0, poly_area = 0.0, triangle_area = 0.0;
    int made = 0, tried = 0;
    for (int i = 0; i < 3000; ++i) {
        // Random convex polygons on the base: the hull of up to nine random ω points, clipped to the base.
        glsl::BeamPoints pts{};
        pts.count = 3 + i % 7;
        const float cx = u(rng) * 0.6f, cy = u(rng) * 0.6f, size = i % 3 == 0 ? 0.002f : 0.3f * u(rng) + 1e-3f;
        for (int k = 0; k < pts.count; ++k) pts.p[k] = glm::vec2(cx + size * u(rng), cy + size * u(rng));
        const glsl::BeamPoly poly = glsl::beam_poly_clip(glsl::beam_hull(pts), glm::vec2(-1.0f), -1.0f);
        if (poly.count < 3) continue;
        ++tried;
        const glsl::BeamRegion region =
            beam_region(glm::vec2(10, 10), glm::vec2(10 + 200 * u(rng) + 5, 12), glm::vec2(8, 10 + 200 * u(rng) + 5));
        const float margin = i % 2 ? 1.0f / 16.0f : 0.0f;
        std::array<glm::vec2, 4> q;
        const int m = beam_enclosing_polygon(poly, region, margin, q);
        if (m == 0) continue;
        REQUIRE((m == 3 || m == 4));
        REQUIRE(m <= poly.count);
        ++made;
        float area2 = 0.0f;
        for (int k = 0; k < m; ++k)
            area2 += q[size_t(k)].x * q[size_t((k + 1) % m)].y - q[size_t((k + 1) % m)].x * q[size_t(k)].y;
        REQUIRE(area2 > 0.0f);  // counter-clockwise
        float parea2 = 0.0f;
        glm::vec2 px[NLBT_BEAM_POLY_WORK];
        for (int k = 0; k < poly.count; ++k) {
            const glm::vec3 w = glsl::beam_omega(poly.v[k]);
            px[k] = w.x * glm::vec2(region.p12.x, region.p12.y) + w.y * glm::vec2(region.p12.z, region.p12.w) +
                    w.z * glm::vec2(region.p3.x, region.p3.y);
        }
        for (int k = 0; k < poly.count; ++k) {
            const glm::vec2 a = px[k], b = px[(k + 1) % poly.count];
            parea2 += a.x * b.y - b.x * a.y;
            for (int e = 0; e < m; ++e) {
                const glm::vec2 qa = q[size_t(e)], edge = q[size_t((e + 1) % m)] - qa;
                const float inside = (edge.x * (a.y - qa.y) - edge.y * (a.x - qa.x)) / glm::length(edge);
                INFO("polygon " << i << " corner " << k << " edge " << e);
                CHECK(inside >= margin * 0.999f - 1e-4f);
            }
        }
        const auto t = beam_enclosing_triangle(poly, region, margin);
        quad_area += area2 / 2.0;
        poly_area += std::abs(parea2) / 2.0;
        triangle_area += std::abs((t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x)) / 2.0;
    }
    MESSAGE("enclosing polygons for " << made << " of " << tried << " polygons: " << quad_area / poly_area
                                      << " times their area (enclosing triangles: " << triangle_area / poly_area
                                      << ")");
    CHECK(made > tried * 9 / 10);
    CHECK(quad_area < triangle_area);
}
