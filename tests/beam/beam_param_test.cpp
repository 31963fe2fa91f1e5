// Unit properties of the shared beam math: parameterizations, per-beam precomputation (App. A), roots,
// polygons and the per-pixel ray, each against an independent double-precision computation.
#include "beam_cases.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace nlbt;
using namespace nlbt::test;

namespace {

constexpr double kDeg = M_PI / 180.0;

dvec3 dv(glm::vec4 v) {
    return dvec3(v.x, v.y, v.z);
}
dvec3 dv(glm::vec3 v) {
    return dvec3(v.x, v.y, v.z);
}

dvec3 random_omega(CaseGenerator& g) {
    const double a = g.uniform(0, 1), b = g.uniform(0, 1);
    return a + b > 1.0 ? dvec3(1 - a, 1 - b, a + b - 1) : dvec3(a, b, 1 - a - b);
}

// Is direction d inside the cone spanned by the three extremal directions (a little slack for float)?
bool in_cone(const glsl::BeamInfo& b, dvec3 d, double slack) {
    const dvec3 e[3] = {dv(b.extremal[0]), dv(b.extremal[1]), dv(b.extremal[2])};
    const double vol = glm::dot(glm::cross(e[0], e[1]), e[2]);
    for (int i = 0; i < 3; ++i) {
        const double side = glm::dot(glm::cross(e[(i + 1) % 3], e[(i + 2) % 3]), d) / vol;
        if (side < -slack * glm::length(d) * glm::length(e[(i + 1) % 3]) * glm::length(e[(i + 2) % 3]) / std::abs(vol))
            return false;
    }
    return true;
}

}  // namespace

TEST_CASE("S3 control points interpolate the corners and keep L linear (Eq. 2)") {
    CaseGenerator g(11);
    for (int k = 0; k < 200; ++k) {
        const glsl::Beam beam = g.beam(NLBT_BEAM_S3, BeamShape::Twisted);
        const glsl::BeamInfo info = glsl::beam_prepare(beam);
        const BeamOracle o(info);
        for (int i = 0; i < 3; ++i) {
            dvec3 w(0.0);
            w[i] = 1.0;
            CHECK(glm::length(o.origin(w) - dv(info.base[i])) < 1e-5 * (1.0 + glm::length(dv(info.base[i]))));
            CHECK(glm::length(o.smooth_direction(w) - dv(info.dirs[i])) < 1e-5);
        }
        // Eq. 2: the control points of P + s d are those of P plus s times those of d.
        glm::vec3 p[3], d[3], n[3];
        for (int i = 0; i < 3; ++i) {
            p[i] = glsl::beam_xyz(info.base[i]);
            d[i] = glsl::beam_xyz(info.dirs[i]);
            n[i] = glm::normalize(glsl::beam_xyz(beam.normals[i]));
        }
        const float s = float(g.uniform(-5, 5));
        const glsl::BeamControl a =
            glsl::beam_s3_control(p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2], n[0], n[1], n[2]);
        const glsl::BeamControl cp = glsl::beam_s3_control(p[0], p[1], p[2], n[0], n[1], n[2]);
        const glsl::BeamControl cd = glsl::beam_s3_control(d[0], d[1], d[2], n[0], n[1], n[2]);
        for (int i = 0; i < 10; ++i)
            CHECK(glm::length(a.c[i] - (cp.c[i] + s * cd.c[i])) < 1e-4f * (1.0f + glm::length(a.c[i])));
        // The float evaluation the GPU runs agrees with the double oracle.
        const dvec3 w = random_omega(g);
        CHECK(glm::length(dv(glsl::beam_origin(info, fv(w))) - o.origin(w)) < 1e-4 * (1 + glm::length(o.origin(w))));
        CHECK(glm::length(dv(glsl::beam_direction(info, fv(w))) - o.direction(w)) < 1e-5);
    }
}

TEST_CASE("S3 offsets stay within µb and µd (Eq. 8) and vanish for C0") {
    CaseGenerator g(12);
    for (int k = 0; k < 200; ++k) {
        const glsl::BeamInfo s3 = glsl::beam_prepare(g.beam(NLBT_BEAM_S3, BeamShape(k % 5)));
        const BeamOracle o(s3);
        for (int j = 0; j < 50; ++j) {
            const dvec3 w = random_omega(g);
            const dvec3 lin = w.x * dv(s3.base[0]) + w.y * dv(s3.base[1]) + w.z * dv(s3.base[2]);
            const dvec3 dlin = w.x * dv(s3.dirs[0]) + w.y * dv(s3.dirs[1]) + w.z * dv(s3.dirs[2]);
            CHECK(glm::length(o.origin(w) - lin) <= s3.offsets.x * (1 + 1e-5) + 1e-6);
            CHECK(glm::length(o.smooth_direction(w) - dlin) <= s3.offsets.y * (1 + 1e-5) + 1e-6);
        }
        const glsl::BeamInfo c0 = glsl::beam_prepare(g.beam(NLBT_BEAM_C0, BeamShape(k % 5)));
        CHECK(c0.offsets.x == 0.0f);
        CHECK(c0.offsets.y == 0.0f);
    }
}

TEST_CASE("bump perturbation turns rays by at most δ") {
    CaseGenerator g(13);
    double largest = 0.0;
    for (int k = 0; k < 300; ++k) {
        const glsl::BeamInfo b = glsl::beam_prepare(g.beam(NLBT_BEAM_BUMP, BeamShape(k % 5)));
        const BeamOracle o(b);
        for (int j = 0; j < 50; ++j) {
            const dvec3 w = random_omega(g);
            const dvec3 d0 = o.smooth_direction(w), d1 = o.direction(w);
            const double angle = std::acos(std::clamp(glm::dot(glm::normalize(d0), glm::normalize(d1)), -1.0, 1.0));
            CHECK(angle <= b.offsets.w + 1e-6);
            largest = std::max(largest, angle / std::max(double(b.offsets.w), 1e-9));
            CHECK(glm::length(dv(glsl::beam_direction(b, fv(w))) - d1) < 1e-5);
        }
    }
    CHECK(largest > 0.8);  // the field does use most of δ
}

TEST_CASE("extremal directions contain every ray direction and lie above the base plane") {
    CaseGenerator g(14);
    for (unsigned kind : {NLBT_BEAM_C0, NLBT_BEAM_S3, NLBT_BEAM_BUMP}) {
        int no_cone = 0;
        for (int k = 0; k < 400; ++k) {
            const glsl::BeamInfo b = glsl::beam_prepare(g.beam(kind, BeamShape(k % 5)));
            INFO("kind " << kind << " beam " << k);
            const dvec3 nb = dv(b.normal);
            if (b.info.y & NLBT_BEAM_FLAG_NO_CONE) {
                ++no_cone;
                continue;
            }
            for (int i = 0; i < 3; ++i) {
                CHECK(glm::dot(dv(b.extremal[i]), nb) > 0.0);
                CHECK(b.dirs[i].w >= 0.0174f);  // the grazing clamp: at least 1°
            }
            const BeamOracle o(b);
            for (int j = 0; j < 100; ++j) {
                const dvec3 w = random_omega(g);
                CHECK(in_cone(b, o.direction(w), 1e-5));
                // Bump: every direction within δ of a C0 ray, not only the field's, is in the cone.
                if (kind == NLBT_BEAM_BUMP) {
                    const dvec3 d = glm::normalize(o.smooth_direction(w));
                    const dvec3 t = glm::normalize(glm::cross(d, g.unit()));
                    const double delta = b.offsets.w;
                    CHECK(in_cone(b, std::cos(delta) * d + std::sin(delta) * t, 1e-5));
                }
            }
        }
        if (kind != NLBT_BEAM_BUMP) CHECK(no_cone == 0);
    }
}
