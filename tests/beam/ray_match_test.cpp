// The ray-matched lookup's math (shaders/shared/ray_match.glsl, compiled as C++): from a start inside the base, the
// Gauss–Newton steps find the ω whose beam ray passes through a target point, or runs along a target direction,
// for C0 and S3 beams of every shape; a field of parallel rays keeps its start; specular_direction is the law of
// reflection and Snell's.
#include "beam_cases.hpp"

#include "shared/ray_match.glsl"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace nlbt;
using namespace nlbt::test;

namespace {

glm::vec3 random_inside(CaseGenerator& g, double margin) {
    const double a = g.uniform(margin, 1.0 - 2.0 * margin), b = g.uniform(margin, 1.0 - a - margin);
    return glm::vec3(float(a), float(b), float(1.0 - a - b));
}

// Angle in degrees between the beam's ray at w and the ray from its origin there to y (or direction t).
double miss_degrees(const glsl::BeamInfo& info, glm::vec3 w, glm::vec3 y, bool at_infinity) {
    // In double, by the sine (an arccosine of a float dot product near 1 reads 0.03° of rounding).
    const glm::dvec3 d = glm::normalize(glm::dvec3(glsl::beam_smooth_direction(info, w)));
    const glm::dvec3 want =
        glm::normalize(at_infinity ? glm::dvec3(y) : glm::dvec3(y) - glm::dvec3(glsl::beam_origin(info, w)));
    const double sine = glm::length(glm::cross(d, want));
    return glm::degrees(glm::dot(d, want) >= 0.0 ? std::asin(std::min(sine, 1.0))
                                                 : M_PI - std::asin(std::min(sine, 1.0)));
}

}  // namespace

TEST_CASE("ray match: Gauss-Newton finds the beam ray through a point or along a direction, C0 and S3") {
    CaseGenerator g(2027);
    int cases = 0, parallel = 0, solved = 0, tries = 0;
    double worst_point = 0.0, worst_direction = 0.0;
    for (unsigned kind : {NLBT_BEAM_C0, NLBT_BEAM_S3})
        for (int shape = 0; shape < int(BeamShape::Count); ++shape)
            for (int k = 0; k < 60; ++k) {
                const glsl::BeamInfo info = glsl::beam_prepare(g.beam(kind, BeamShape(shape)));
                if ((info.info.y & NLBT_BEAM_FLAG_DEGENERATE) != 0u) continue;
                // The target: the ray at a known ω, a point some way along it, reached from a start ω0 nearby
                // (the BT location of a fine point is within a fraction of the triangle of the answer).
                const glm::vec3 want = random_inside(g, 0.15);
                const glm::vec3 start = glm::clamp(
                    want + glm::vec3(float(g.uniform(-0.08, 0.08)), float(g.uniform(-0.08, 0.08)), 0.0f), 0.0f, 1.0f);
                const glm::vec3 w0(start.x, start.y, 1.0f - start.x - start.y);
                const glm::vec3 d = glm::normalize(glsl::beam_smooth_direction(info, want));
                const glm::vec3 o = glsl::beam_origin(info, want);
                const float s = float(g.uniform(0.5, 20.0));
                const glm::vec3 y = o + s * d;
                // The exact ray of the lookup: from a point p near the beam's origin, through y.
                const glm::vec3 p = o + 0.02f * glm::vec3(g.unit()) *
                                            glm::length(glsl::beam_xyz(info.base[1]) - glsl::beam_xyz(info.base[0]));
                const glm::vec3 t = glm::normalize(y - p);
                // Two calls: the lookup's two rounds.
                const float sy = glm::dot(y - p, t);
                const glm::vec3 wp =
                    glsl::ray_match(info, info.info.x, glsl::ray_match(info, info.info.x, w0, p, t, sy), p, t, sy);
                const glm::vec3 wd = glsl::ray_match(info, info.info.x,
                                                     glsl::ray_match(info, info.info.x, w0, p, d, -1.0f), p, d, -1.0f);
                ++cases;
                CAPTURE(kind);
                CAPTURE(shape);
                CAPTURE(k);
                const double miss_p = miss_degrees(info, wp, y, false), miss_d = miss_degrees(info, wd, d, true);
                CHECK(std::abs(wp.x + wp.y + wp.z - 1.0f) < 1e-5f);
                worst_point = std::max(worst_point, miss_p);
                solved += miss_p < 0.01 ? 1 : 0;
                ++tries;
                if (BeamShape(shape) == BeamShape::Parallel) {
                    // Nearly parallel rays: a direction may not pin ω down; it must not get worse.
                    ++parallel;
                    CHECK(miss_d <= miss_degrees(info, w0, d, true) + 1e-4);
                    continue;
                }
                worst_direction = std::max(worst_direction, miss_d);
                solved += miss_d < 0.01 ? 1 : 0;
                ++tries;
            }
    // A few strongly converging, grazing or twisted beams need more steps than the lookup takes from a start that
    // far off; there the lookup keeps whichever of start and result is nearer (mirror_lookup.glsl).
    MESSAGE(cases << " beams (" << parallel << " parallel): " << solved << " of " << tries
                  << " matches within 0.01 deg; worst miss through a point " << worst_point
                  << " deg, along a direction " << worst_direction << " deg");
    CHECK(cases > 500);
    CHECK(double(solved) >= 0.99 * double(tries));
}

TEST_CASE("ray match: a field of exactly parallel rays keeps its start along a direction, and matches a point") {
    glsl::Beam beam{};
    beam.base[0] = glm::vec4(0, 0, 0, 0);
    beam.base[1] = glm::vec4(1, 0, 0, 0);
    beam.base[2] = glm::vec4(0, 1, 0, 0);
    for (int i = 0; i < 3; ++i) {
        beam.dirs[i] = glm::vec4(0.2f, 0.1f, 1.0f, 0.0f);
        beam.normals[i] = glm::vec4(0, 0, 1, 0);
    }
    beam.kind = glm::uvec4(NLBT_BEAM_C0, 0u, 0u, 0u);
    const glsl::BeamInfo info = glsl::beam_prepare(beam);
    const glm::vec3 w0(0.3f, 0.3f, 0.4f), p(0.25f, 0.35f, 0.0f), t = glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f));
    CHECK(glm::length(glsl::ray_match(info, NLBT_BEAM_C0, w0, p, t, -1.0f) - w0) < 1e-6f);
    // Through p + 3 t the beam's ray starts at p itself: ω = (0.4, 0.25, 0.35).
    const glm::vec3 wp = glsl::ray_match(info, NLBT_BEAM_C0, w0, p, t, 3.0f);
    CHECK(glm::length(wp - glm::vec3(0.4f, 0.25f, 0.35f)) < 1e-4f);
}

TEST_CASE("ray match: specular_direction reflects, refracts by Snell's law, and reflects beyond the critical angle") {
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    for (float deg : {0.0f, 20.0f, 40.0f, 60.0f, 85.0f}) {
        const float a = glm::radians(deg);
        const glm::vec3 d(std::sin(a), 0.0f, -std::cos(a));
        const glm::vec3 r = glsl::specular_direction(d, n, 0.0f);
        CHECK(glm::length(r - glm::vec3(d.x, d.y, -d.z)) < 1e-6f);
        // Into glass (eta = 1 / 1.5): sin θt = sin θi / 1.5, on the far side.
        const glm::vec3 in = glsl::specular_direction(d, n, 1.0f / 1.5f);
        CHECK(std::abs(in.x - std::sin(a) / 1.5f) < 1e-6f);
        CHECK(in.z < 0.0f);
        CHECK(std::abs(glm::length(in) - 1.0f) < 1e-6f);
        // Out of glass (eta = 1.5): refracts below the critical angle (41.8°), reflects totally above it.
        const glm::vec3 out = glsl::specular_direction(d, n, 1.5f);
        if (deg < 41.8f) {
            CHECK(std::abs(out.x - 1.5f * std::sin(a)) < 1e-5f);
            CHECK(out.z < 0.0f);
        } else {
            CHECK(glm::length(out - r) < 1e-6f);
        }
    }
}
