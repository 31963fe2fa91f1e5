// Overdraw of each bounding mode in Fig. 5-style sweeps: one diverging beam, a scene triangle of varying
// size at a fixed distance and of fixed size at varying distance. Overdraw = area(polygon ∩ base) / area
// of the true projection, the latter by ray casting a fine grid of base samples.
#include "beam_cases.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

using namespace nlbt;
using namespace nlbt::test;

namespace {

constexpr double kDeg = M_PI / 180.0;
const unsigned kModes[4] = {NLBT_BOUND_HOU, NLBT_BOUND_PAPER, NLBT_BOUND_TIGHT, NLBT_BOUND_FULL};
const char* kModeNames[4] = {"hou", "paper", "tight", "full"};

// Base: equilateral, circumradius 10, in z = 0; rays from an eye 10 below the centre (a 90° cone).
// S3: reflector normals tilted `tilt` outwards, as on a convex mirror. Bump: δ and a field of 2 cycles.
glsl::BeamInfo sweep_beam(unsigned kind, double tilt, double delta) {
    glsl::Beam beam;
    const dvec3 eye(0, 0, -10);
    for (int i = 0; i < 3; ++i) {
        const double a = (90.0 + 120.0 * i) * kDeg;
        const dvec3 p(10 * std::cos(a), 10 * std::sin(a), 0);
        const dvec3 d = glm::normalize(p - eye);
        const dvec3 n(std::sin(tilt) * std::cos(a), std::sin(tilt) * std::sin(a), std::cos(tilt));
        beam.base[i] = glm::vec4(fv(p), 0.0f);
        beam.dirs[i] = glm::vec4(fv(d), 0.0f);
        beam.normals[i] = glm::vec4(fv(n), 0.0f);
    }
    beam.bump = glm::vec4(float(delta), 2.0f, 0.7f, 0.0f);
    beam.kind = glm::uvec4(kind, 0u, 0u, 0u);
    return glsl::beam_prepare(beam);
}

// An equilateral scene triangle of edge `size` centred at (offset, 0, distance), facing the base, rotated
// in its plane by `spin` and tilted about the x axis by `tilt`.
Tri scene_triangle(double size, double distance, double offset, double spin, double tilt) {
    Tri q;
    const double r = size / std::sqrt(3.0);
    for (int i = 0; i < 3; ++i) {
        const double a = (90.0 + 120.0 * i) * kDeg + spin;
        const dvec3 local(r * std::cos(a), r * std::sin(a), 0.0);
        const dvec3 t(local.x, local.y * std::cos(tilt), local.y * std::sin(tilt));
        q[i] = to_float(dvec3(offset, 0, distance) + t);
    }
    return q;
}

struct Config {
    double size, distance, offset, spin, tilt;
    bool size_sweep;
};

std::vector<Config> configs() {
    std::vector<Config> out;
    const double spins[2] = {0.0, 180.0 * kDeg};  // same orientation as the base, and inverted
    const double tilts[2] = {0.0, 45.0 * kDeg};
    for (double offset_frac : {0.0, 0.3}) {
        for (double spin : spins) {
            for (double tilt : tilts) {
                for (double s = 10; s <= 60; s += 5) out.push_back({s, 30, offset_frac * 40, spin, tilt, true});
                for (double d = 5; d <= 50; d += 5) out.push_back({10, d, offset_frac * (d + 10), spin, tilt, false});
            }
        }
    }
    return out;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

struct SweepResult {
    std::vector<double> overdraw[4];
    std::string table;
    long missed = 0;
};

SweepResult run(const glsl::BeamInfo& info, int samples) {
    SweepResult r;
    const BeamOracle oracle(info);
    std::ostringstream t;
    char line[256];
    for (const Config& c : configs()) {
        const Tri q = scene_triangle(c.size, c.distance, c.offset, c.spin, c.tilt);
        glsl::BeamBound b[4];
        for (int m = 0; m < 4; ++m) b[m] = bound(info, q, kModes[m]);
        r.missed += check_coverage(true_projection(oracle, q, 10, 0), b[2].poly).missed;
        const double area = projection_area(oracle, q, b[2].poly, samples);
        if (area <= 0.0) continue;
        double od[4];
        for (int m = 0; m < 4; ++m) r.overdraw[m].push_back(od[m] = polygon_area(b[m].poly) / area);
        if (c.offset == 0.0 && c.spin == 0.0 && c.tilt == 0.0) {
            std::snprintf(line, sizeof line, "  %s %4.0f: hou %8.1f  paper %6.2f  tight %5.2f  full %8.1f\n",
                          c.size_sweep ? "size    " : "distance", c.size_sweep ? c.size : c.distance, od[0], od[1],
                          od[2], od[3]);
            t << line;
        }
    }
    r.table = t.str();
    return r;
}

std::string summary(const char* name, const SweepResult& r) {
    std::ostringstream o;
    char line[256];
    std::snprintf(line, sizeof line, "%s (%zu configurations; median / max overdraw):\n", name, r.overdraw[0].size());
    o << line;
    for (int m = 0; m < 4; ++m) {
        const auto& v = r.overdraw[m];
        std::snprintf(line, sizeof line, "  %-5s %8.2f / %9.2f\n", kModeNames[m], median(v),
                      v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
        o << line;
    }
    return o.str();
}

}  // namespace

TEST_CASE("overdraw of the bounding modes in Fig. 5-style sweeps") {
    std::ostringstream report;
    const SweepResult c0 = run(sweep_beam(NLBT_BEAM_C0, 0.0, 0.0), 40000);
    report << summary("C0 diverging beam", c0) << "  Fig. 5 (centred, facing the base):\n" << c0.table;
    const SweepResult s3 = run(sweep_beam(NLBT_BEAM_S3, 10.0 * kDeg, 0.0), 20000);
    report << summary("S3, normals tilted 10 deg", s3);
    const SweepResult s3b = run(sweep_beam(NLBT_BEAM_S3, 20.0 * kDeg, 0.0), 20000);
    report << summary("S3, normals tilted 20 deg", s3b);
    const SweepResult bump = run(sweep_beam(NLBT_BEAM_BUMP, 0.0, 2.0 * kDeg), 20000);
    report << summary("bump, delta 2 deg", bump);
    std::printf("%s", report.str().c_str());
    std::ofstream(artifact_dir() + "/beam_overdraw.txt") << report.str();

    CHECK(c0.missed + s3.missed + s3b.missed + bump.missed == 0);
    REQUIRE(c0.overdraw[2].size() > 150);
    // Hou's bound degrades with distance (Fig. 5); Table 2 stays flat; tight stays close to 1.
    CHECK(median(c0.overdraw[0]) > 10.0);
    CHECK(*std::max_element(c0.overdraw[0].begin(), c0.overdraw[0].end()) > 100.0);
    CHECK(median(c0.overdraw[1]) < 5.0);
    // Measured 1.05 / 1.39 with the C0 refinement (1.22 / 1.99 without).
    CHECK(median(c0.overdraw[2]) < 1.12);
    CHECK(*std::max_element(c0.overdraw[2].begin(), c0.overdraw[2].end()) < 1.6);
    // S3 with the sub-beam refinement: measured 1.20 / 1.81 (10°) and 1.30 / 2.16 (20°); 4.17 / 17.1 and
    // 7.92 / 47.7 without it, the whole beam's ε dominating the far, small triangles.
    for (const SweepResult* r : {&s3, &s3b}) {
        CHECK(median(r->overdraw[2]) < 1.45);
        CHECK(*std::max_element(r->overdraw[2].begin(), r->overdraw[2].end()) < 2.6);
    }
    for (const SweepResult* r : {&c0, &s3, &s3b, &bump}) {
        CHECK(median(r->overdraw[2]) <= median(r->overdraw[1]) + 1e-9);
        CHECK(*std::min_element(r->overdraw[2].begin(), r->overdraw[2].end()) >= 0.97);  // sampling noise only
    }
}
