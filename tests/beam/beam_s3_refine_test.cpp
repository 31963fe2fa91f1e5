// S3 `tight` refinement on curved mirrors: beams whose reflector normals turn 20–30° across the base (a coarse
// BT mesh on a teapot-like sphere) and scene triangles small against the beam's footprint, at distances from
// near the base to far away. The refined bound must cover every projection and must be much smaller than the
// first round's (the unrefined bound), so that a bound shrunk by half is caught.
#include "beam_cases.hpp"

#include <doctest/doctest.h>

#include <cstdio>

using namespace nlbt;
using namespace nlbt::test;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// poly scaled by `factor` about the mean of its corners.
glsl::BeamPoly shrink(glsl::BeamPoly p, float factor) {
    glm::vec2 c(0.0f);
    for (int i = 0; i < p.count; ++i) c += p.v[i];
    c /= float(p.count);
    for (int i = 0; i < p.count; ++i) p.v[i] = c + (p.v[i] - c) * factor;
    return p;
}

// A beam off a sphere of radius r about `center`: three surface points within `spread` of a random direction
// facing the eye, their sphere normals (so the normals turn by up to about 2 spread), and eye rays reflected
// there; with `keep` the directions carry the unfolded path length, as the beam tree's do.
glsl::Beam sphere_beam(CaseGenerator& gen, dvec3 center, double r, dvec3 eye, double spread, bool keep) {
    const dvec3 to_eye = glm::normalize(eye - center);
    dvec3 axis = glm::normalize(to_eye + gen.uniform(0.1, 0.8) * gen.unit());
    if (glm::dot(axis, to_eye) < 0.3) axis = to_eye;
    const dvec3 u = glm::normalize(glm::cross(axis, gen.unit()));
    const dvec3 v = glm::cross(axis, u);
    glsl::Beam beam;
    const double phase = gen.uniform(0, 2 * M_PI);
    for (int i = 0; i < 3; ++i) {
        const double a = phase + i * 2.0 * M_PI / 3.0 + gen.uniform(-0.3, 0.3);
        const double s = spread * gen.uniform(0.7, 1.0);
        const dvec3 n = glm::normalize(std::cos(s) * axis + std::sin(s) * (std::cos(a) * u + std::sin(a) * v));
        const dvec3 p = to_float(center + r * n);
        const dvec3 in = p - eye;
        const dvec3 d = in - 2.0 * glm::dot(in, n) * n;
        beam.base[i] = glm::vec4(glm::vec3(p), 0.0f);
        beam.dirs[i] = glm::vec4(glm::vec3(keep ? d : glm::normalize(d)), 0.0f);
        beam.normals[i] = glm::vec4(glm::vec3(n), 0.0f);
    }
    beam.bump = glm::vec4(0.0f);
    beam.kind = glm::uvec4(NLBT_BEAM_S3, keep ? NLBT_BEAM_KEEP_LENGTHS : 0u, 0u, 0u);
    return beam;
}

// A small triangle around the point the ray of a random ω reaches at parameter t, turned at random, with an
// edge of `size` (world units).
Tri small_triangle(CaseGenerator& gen, const BeamOracle& o, double t, double size) {
    const double a = gen.uniform(0, 1), b = gen.uniform(0, 1);
    const dvec3 w = a + b > 1.0 ? dvec3(1 - a, 1 - b, a + b - 1) : dvec3(a, b, 1 - a - b);
    const dvec3 c = o.origin(w) + t * glm::normalize(o.direction(w));
    const dvec3 u = gen.unit(), v = glm::normalize(glm::cross(u, gen.unit()));
    const dvec3 x = glm::normalize(glm::cross(v, gen.unit()));
    Tri q;
    for (int i = 0; i < 3; ++i) {
        const double ang = i * 2.0 * M_PI / 3.0;
        q[i] = to_float(c + size * 0.577 * (std::cos(ang) * v + std::sin(ang) * x));
    }
    return q;
}

// The unrefined `tight` bound (its first round only), for comparison.
glsl::BeamPoly first_round(const glsl::BeamInfo& info, const Tri& q) {
    const glsl::BeamTri t = glsl::beam_tri(info, fv(q[0]), fv(q[1]), fv(q[2]));
    int planes = 0;
    return glsl::beam_tight_round(info, t, glsl::beam_poly_base(), glm::vec3(info.extremal[0]),
                                  glm::vec3(info.extremal[1]), glm::vec3(info.extremal[2]), 0,
                                  NLBT_BEAM_TIGHT_PLANES - 1, planes);
}

}  // namespace

TEST_CASE("S3 tight refinement on curved mirrors: conservative and much tighter") {
    CaseGenerator gen(9731);
    long cases = 0, projected = 0, missed = 0, halved_tried = 0, halved_caught = 0;
    double area_refined = 0.0, area_first = 0.0, area_true = 0.0, worst = 0.0;
    for (int bi = 0; bi < 240; ++bi) {
        const double radius = gen.uniform(2.0, 20.0);
        const dvec3 center = 5.0 * gen.unit();
        const dvec3 eye = center + radius * gen.uniform(1.5, 6.0) * gen.unit();
        // Half-angles 10°–15°: the normals turn by 20–30° across the base.
        const double spread = gen.uniform(10.0, 15.0) * kDeg;
        const glsl::BeamInfo info = glsl::beam_prepare(sphere_beam(gen, center, radius, eye, spread, bi % 2 == 0));
        if (info.info.y & NLBT_BEAM_FLAG_DEGENERATE) continue;
        const BeamOracle oracle(info);
        const double footprint = glm::length(oracle.base(1) - oracle.base(0));
        for (int ti = 0; ti < 5; ++ti) {
            const double t = footprint * std::pow(10.0, gen.uniform(-1.0, 1.5));
            // 1/100 to 1/10 of the beam's width at that distance (it widens roughly like the base plus t × 0.5).
            const double size = (footprint + 0.5 * t) * std::pow(10.0, gen.uniform(-2.0, -1.0));
            const Tri q = small_triangle(gen, oracle, t, size);
            ++cases;
            const glsl::BeamBound b = bound(info, q, NLBT_BOUND_TIGHT);
            const CoverageSamples s = true_projection(oracle, q, 7, 16);
            if (s.points.empty()) continue;
            ++projected;
            const Coverage c = check_coverage(s, b.poly);
            if (c.missed > 0) ++missed, worst = std::max(worst, c.worst);
            const glsl::BeamPoly r0 = first_round(info, q);
            const double a_true = projection_area(oracle, q, b.poly, 4096);
            if (a_true <= 0.0) continue;
            area_refined += polygon_area(b.poly);
            area_first += polygon_area(r0);
            area_true += a_true;
            ++halved_tried;
            halved_caught += check_coverage(s, shrink(b.poly, 0.5f)).missed > 0;
        }
    }
    const double caught = halved_tried ? double(halved_caught) / halved_tried : 0.0;
    std::printf(
        "S3 curved mirrors: %ld cases, %ld projected, %ld missed (worst %.3g); overdraw (bound / true area): "
        "first round %.2f, refined %.2f; shrunk by 50%% caught in %.1f%% of %ld\n",
        cases, projected, missed, worst, area_first / area_true, area_refined / area_true, 100.0 * caught,
        halved_tried);
    CHECK(projected > cases / 2);
    CHECK(missed == 0);
    CHECK(area_refined < 0.3 * area_first);
    CHECK(caught > 0.9);
}
