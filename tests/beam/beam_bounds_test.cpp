// Property tests of the bounding polygons: on random (beam, triangle) cases every projection inside the
// base must lie inside the polygon of `paper`, `hou` and `tight`; a shrunk or under-expanded polygon must fail.
#include "beam_cases.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

using namespace nlbt;
using namespace nlbt::test;

namespace {

const unsigned kModes[3] = {NLBT_BOUND_PAPER, NLBT_BOUND_HOU, NLBT_BOUND_TIGHT};
const char* kModeNames[3] = {"paper", "hou", "tight"};
const char* kKindNames[3] = {"C0", "S3", "bump"};
const char* kCaseNames[6] = {"empty", "brute-force", "general", "unique", "full", "affine"};

struct KindStats {
    long cases = 0, projected = 0, samples = 0;
    long missed[3] = {}, missed_samples[3] = {};
    double worst[3] = {};
    long table2[6] = {};  // paper's case
    long tight_case[6] = {}, tight_planes[6] = {};
    long unique_rejected = 0, eq4_cubic = 0, max_corners = 0, bad_poly = 0, tight_above_paper = 0;
    // Bump, paper: missed samples whose scene point has an unperturbed (C0) projection inside the base
    // (the case App. B.6 proves) and those without one (the case it leaves open).
    long eq4_proven_missed = 0, eq4_open_missed = 0;
    // The pair pipeline's quick bound (C0, S3): cases it bounded (or found empty), and those it missed.
    long quick_bounded = 0, quick_empty = 0, quick_missed = 0, quick_larger_than_tight = 0;
    // The cluster test (beam_box_empty) on a box around the triangle: boxes found empty, and of those boxes
    // with a point that a ray of the beam reaches (the triangle's samples, or points sampled in the box).
    long box_empty = 0, box_missed = 0;
};

bool poly_ok(const glsl::BeamPoly& p) {
    if (p.count == 0) return true;
    if (p.count < 3 || p.count > NLBT_BEAM_POLY_MAX) return false;
    for (int i = 0; i < p.count; ++i) {
        const glm::vec2 v = p.v[i];
        if (!(v.x >= -1e-5f && v.y >= -1e-5f && v.x + v.y <= 1.0f + 1e-5f)) return false;
    }
    return polygon_area(p) >= -1e-9;
}

struct Sweep {
    KindStats kind[3];
    double seconds = 0.0;
};

// kind_only: every beam of that kind (NLBT_BEAM_*), else 40 % C0, 30 % S3, 30 % bump.
Sweep run_sweep(int beams, int tris_per_beam, uint64_t seed, int kind_only = -1) {
    Sweep sweep;
    CaseGenerator gen(seed);
    const auto start = std::chrono::steady_clock::now();
    for (int bi = 0; bi < beams; ++bi) {
        const unsigned kind = kind_only >= 0 ? unsigned(kind_only)
                              : bi % 10 < 4  ? NLBT_BEAM_C0
                              : bi % 10 < 7  ? NLBT_BEAM_S3
                                             : NLBT_BEAM_BUMP;
        const auto shape = BeamShape(gen.pick(int(BeamShape::Count)));
        const glsl::BeamInfo info = glsl::beam_prepare(gen.beam(kind, shape));
        const BeamOracle oracle(info);
        glsl::BeamInfo c0_info = info;
        c0_info.info.x = NLBT_BEAM_C0;
        const BeamOracle c0_oracle(c0_info);
        KindStats& ks = sweep.kind[kind];
        for (int ti = 0; ti < tris_per_beam; ++ti) {
            const Tri q = gen.triangle(oracle, gen.shape());
            ++ks.cases;
            glsl::BeamBound b[3];
            for (int m = 0; m < 3; ++m) {
                b[m] = bound(info, q, kModes[m]);
                if (!poly_ok(b[m].poly)) ++ks.bad_poly;
                ks.max_corners = std::max<long>(ks.max_corners, b[m].poly.count);
            }
            ++ks.table2[b[0].table2_case];
            ++ks.tight_case[b[2].table2_case];
            ++ks.tight_planes[std::min(b[2].planes, 5)];
            if (b[0].flags & NLBT_BOUND_FLAG_UNIQUE_REJECTED) ++ks.unique_rejected;
            if (b[0].flags & NLBT_BOUND_FLAG_EQ4_CUBIC) ++ks.eq4_cubic;
            // For C0, tight applies a superset of paper's half-planes (unless paper took the whole base).
            if (kind == NLBT_BEAM_C0 && polygon_area(b[2].poly) > polygon_area(b[0].poly) * (1.0 + 1e-3) + 1e-7 &&
                polygon_area(b[2].poly) > polygon_area(b[1].poly) * (1.0 + 1e-3) + 1e-7) {
                ++ks.tight_above_paper;
            }
            const CoverageSamples s = true_projection(oracle, q, kind == NLBT_BEAM_C0 ? 12 : 7, 16);
            if (!s.points.empty()) ++ks.projected;
            if (kind != NLBT_BEAM_BUMP) {
                const glsl::BeamQuick quick = glsl::beam_bound_quick(info, fv(q[0]), fv(q[1]), fv(q[2]));
                if (quick.state != NLBT_QUICK_UNKNOWN) {
                    // As the raster stage reads it: the hexagon lo ≤ ω ≤ hi (ω3's bounds as −ω1 − ω2).
                    const glsl::BeamPoly hex =
                        quick.state == NLBT_QUICK_EMPTY
                            ? glsl::beam_poly_empty()
                            : glsl::beam_poly_box(glm::vec3(quick.lo.x, quick.lo.y, quick.lo.z - 1.0f),
                                                  glm::vec3(quick.hi.x, quick.hi.y, quick.hi.z - 1.0f));
                    ++(quick.state == NLBT_QUICK_EMPTY ? ks.quick_empty : ks.quick_bounded);
                    if (check_coverage(s, hex).missed > 0) ++ks.quick_missed;
                    // Tight's first round holds the same six half-planes on its own planes, then more.
                    if (kind == NLBT_BEAM_C0 && polygon_area(b[2].poly) > polygon_area(hex) * (1.0 + 1e-3) + 1e-7)
                        ++ks.quick_larger_than_tight;
                }
            }
            if (kind != NLBT_BEAM_BUMP) {
                // The triangle's box, grown on each side by up to its own size (half the cases not at all).
                dvec3 lo = glm::min(glm::min(q[0], q[1]), q[2]), hi = glm::max(glm::max(q[0], q[1]), q[2]);
                if (gen.pick(2) == 1) {
                    const dvec3 size = hi - lo;
                    for (int a = 0; a < 3; ++a) {
                        lo[a] -= gen.uniform(0.0, 1.0) * size[a];
                        hi[a] += gen.uniform(0.0, 1.0) * size[a];
                    }
                    lo = to_float(lo);
                    hi = to_float(hi);
                }
                if (glsl::beam_box_empty(info, fv(lo), fv(hi))) {
                    ++ks.box_empty;
                    bool reached = !s.points.empty();
                    for (int i = 0; i < 64 && !reached; ++i) {
                        // The corners first, then random points inside.
                        const dvec3 f = i < 8 ? dvec3(i & 1, (i >> 1) & 1, (i >> 2) & 1)
                                              : dvec3(gen.uniform(0, 1), gen.uniform(0, 1), gen.uniform(0, 1));
                        reached = !oracle.projections(lo + f * (hi - lo)).empty();
                    }
                    if (reached) ++ks.box_missed;
                }
            }
            ks.samples += long(s.points.size());
            for (int m = 0; m < 3; ++m) {
                const Coverage c = check_coverage(s, b[m].poly);
                if (c.missed > 0) {
                    ++ks.missed[m];
                    ks.missed_samples[m] += c.missed;
                    ks.worst[m] = std::max(ks.worst[m], c.worst);
                    if (kind == NLBT_BEAM_BUMP && kModes[m] == NLBT_BOUND_PAPER) {
                        for (size_t i : missed_samples(s, b[m].poly)) {
                            (c0_oracle.projections(s.scene[i]).empty() ? ks.eq4_open_missed : ks.eq4_proven_missed) +=
                                1;
                        }
                    }
                }
            }
        }
    }
    sweep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return sweep;
}

std::string report(const Sweep& s) {
    std::ostringstream o;
    char line[512];
    std::snprintf(line, sizeof line, "beam bound sweep: %.1f s\n", s.seconds);
    o << line;
    for (int k = 0; k < 3; ++k) {
        const KindStats& ks = s.kind[k];
        if (ks.cases == 0) continue;
        std::snprintf(line, sizeof line, "%s: %ld cases, %ld with a projection inside the base, %ld samples\n",
                      kKindNames[k], ks.cases, ks.projected, ks.samples);
        o << line;
        for (int m = 0; m < 3; ++m) {
            std::snprintf(line, sizeof line, "  %-5s: %ld cases missed (%ld samples), worst %.3g outside\n",
                          kModeNames[m], ks.missed[m], ks.missed_samples[m], ks.worst[m]);
            o << line;
        }
        o << "  paper Table 2 case:";
        for (int c = 0; c < 6; ++c) {
            std::snprintf(line, sizeof line, " %s %.1f%%", kCaseNames[c], 100.0 * ks.table2[c] / ks.cases);
            o << line;
        }
        std::snprintf(line, sizeof line,
                      "\n  paper unique case rejected by the d^ side test: %.2f%%; Eq. 4 cubic: %.1f%%\n",
                      100.0 * ks.unique_rejected / ks.cases, 100.0 * ks.eq4_cubic / ks.cases);
        o << line;
        if (k == NLBT_BEAM_BUMP) {
            std::snprintf(line, sizeof line,
                          "  paper (Eq. 4) missed samples: %ld with a C0 projection in the base (proved case), %ld "
                          "without (App. B.6's open case)\n",
                          ks.eq4_proven_missed, ks.eq4_open_missed);
            o << line;
        }
        o << "  tight outcome:";
        for (int c = 0; c < 6; ++c) {
            std::snprintf(line, sizeof line, " %s %.1f%%", kCaseNames[c], 100.0 * ks.tight_case[c] / ks.cases);
            o << line;
        }
        o << "\n  tight planes used:";
        for (int c = 0; c < 6; ++c) {
            std::snprintf(line, sizeof line, " %d:%.1f%%", c, 100.0 * ks.tight_planes[c] / ks.cases);
            o << line;
        }
        std::snprintf(line, sizeof line, "\n  malformed polygons %ld, most corners %ld, tight larger than paper %ld\n",
                      ks.bad_poly, ks.max_corners, ks.tight_above_paper);
        o << line;
        std::snprintf(line, sizeof line,
                      "  quick bound: %ld bounded, %ld empty, %ld missed, %ld where tight is larger (C0)\n",
                      ks.quick_bounded, ks.quick_empty, ks.quick_missed, ks.quick_larger_than_tight);
        o << line;
        std::snprintf(line, sizeof line, "  box test: %ld boxes around the triangle found empty, %ld missed\n",
                      ks.box_empty, ks.box_missed);
        o << line;
    }
    return o.str();
}

void write_report(const std::string& name, const std::string& text) {
    std::printf("%s", text.c_str());
    std::ofstream(artifact_dir() + "/" + name) << text;
}

void expect_conservative(const Sweep& s) {
    for (int k = 0; k < 3; ++k) {
        const KindStats& ks = s.kind[k];
        if (ks.cases == 0) continue;  // a sweep of one kind
        INFO(kKindNames[k]);
        CHECK(ks.bad_poly == 0);
        CHECK(ks.max_corners <= NLBT_BEAM_POLY_MAX);
        CHECK(ks.missed[2] == 0);  // tight
        CHECK(ks.missed[1] == 0);  // hou (general case with d̂ and ε: conservative for every kind)
        if (k != NLBT_BEAM_BUMP) CHECK(ks.missed[0] == 0);  // paper
        // Bump, paper: Eq. 4 holds where App. B.6 proves it; the open case (no unperturbed projection in
        // the base) is where the published method is not conservative.
        if (k == NLBT_BEAM_BUMP) CHECK(ks.eq4_proven_missed == 0);
        if (k == NLBT_BEAM_C0) CHECK(ks.tight_above_paper == 0);
        CHECK(ks.quick_missed == 0);                                        // the quick bound of the pair pipeline
        if (k != NLBT_BEAM_BUMP) CHECK(ks.quick_bounded > ks.cases / 4);    // it is used, not always unknown
        CHECK(ks.box_missed == 0);                                          // the cluster test before the quick bound
        if (k != NLBT_BEAM_BUMP) CHECK(ks.box_empty > ks.quick_empty / 4);  // and it rejects boxes
    }
}

}  // namespace

TEST_CASE("bounding polygons cover every projection: 100,000 random cases") {
    const Sweep s = run_sweep(25000, 4, 20240601);
    write_report("beam_bounds_sweep.txt", report(s));
    long total = 0;
    for (const KindStats& ks : s.kind) total += ks.cases;
    CHECK(total == 100000);
    expect_conservative(s);
    // The open case of App. B.6 is rare but real: the published bump bound misses a few percent of cases.
    const KindStats& bump = s.kind[NLBT_BEAM_BUMP];
    CHECK(bump.missed[0] <= bump.cases / 20);
}

TEST_CASE("slow: bounding polygons cover every projection: 1,000,000 random cases" * doctest::skip()) {
    const Sweep s = run_sweep(250000, 4, 777);
    write_report("beam_bounds_sweep_slow.txt", report(s));
    expect_conservative(s);
}

TEST_CASE("slow: perturbed beams with δ up to 60°: 1,000,000 random bump cases" * doctest::skip()) {
    const Sweep s = run_sweep(250000, 4, 4242, NLBT_BEAM_BUMP);
    write_report("beam_bounds_sweep_bump.txt", report(s));
    CHECK(s.kind[NLBT_BEAM_BUMP].cases == 1000000);
    expect_conservative(s);  // tight and hou miss nothing; paper's misses are reported (App. B.6's open case)
}

// Found by a million-case random sweep (a variant of the one above): a tiny triangle ~120 base sizes away, the cone's
// directions 1° off the affine planes through its corners. Transfers along directions that graze the plane
// amplify the rounding of d·n by 1/sin θmin, and the displacement itself is reach / sin θmin: tight's planes
// through the corners missed the true projection by 8.3e-5 until beam_round_off allowed for the product.
TEST_CASE("tight covers a far triangle seen along rays that graze its planes") {
    glsl::Beam beam{};
    const glm::vec3 base[3] = {{2.60871577f, 2.55106378f, 1.91677594f},
                               {2.53504848f, 2.72425723f, 3.19336939f},
                               {3.15888786f, 2.10860515f, 1.99095571f}};
    const glm::vec3 dirs[3] = {{0.743962705f, -0.551148057f, 0.37782985f},
                               {0.738529146f, -0.545025289f, 0.39689064f},
                               {0.74418056f, -0.551396072f, 0.377038121f}};
    glm::vec3 n = glm::normalize(glm::cross(base[1] - base[0], base[2] - base[0]));
    if (glm::dot(n, dirs[0]) < 0.0f) n = -n;
    for (int k = 0; k < 3; ++k) {
        beam.base[k] = glm::vec4(base[k], 1.0f);
        beam.dirs[k] = glm::vec4(dirs[k], 0.0f);
        beam.normals[k] = glm::vec4(n, 0.0f);
    }
    beam.kind = glm::uvec4(NLBT_BEAM_C0, 0u, 0u, 0u);
    const glsl::BeamInfo info = glsl::beam_prepare(beam);
    const BeamOracle oracle(info);
    const Tri q = {dvec3(90.658699f, -62.5412598f, 48.1353302f), dvec3(90.6573563f, -62.5378075f, 48.1357384f),
                   dvec3(90.658989f, -62.5425529f, 48.1379395f)};
    const CoverageSamples s = true_projection(oracle, q, 12, 16);
    REQUIRE(!s.points.empty());
    for (unsigned mode : {NLBT_BOUND_HOU, NLBT_BOUND_TIGHT}) {
        INFO("mode " << mode);
        const glsl::BeamBound b = bound(info, q, mode);
        CHECK(check_coverage(s, b.poly).missed == 0);
    }
}
