// The coverage check must be able to fail: polygons that are deliberately too small (shrunk, without the S3
// ε expansion, without the bump cone growth) have to be caught on the same kind of random cases.
#include "beam_cases.hpp"

#include <doctest/doctest.h>

#include <cstdio>

using namespace nlbt;
using namespace nlbt::test;

namespace {

// poly scaled by `factor` about the mean of its corners.
glsl::BeamPoly shrink(glsl::BeamPoly p, float factor) {
    glm::vec2 c(0.0f);
    for (int i = 0; i < p.count; ++i) c += p.v[i];
    c /= float(p.count);
    for (int i = 0; i < p.count; ++i) p.v[i] = c + (p.v[i] - c) * factor;
    return p;
}

struct Rate {
    long tried = 0, caught = 0;
    double rate() const { return tried ? double(caught) / tried : 0.0; }
};

}  // namespace

TEST_CASE("too small bounding polygons are detected") {
    CaseGenerator gen(4242);
    Rate shrunk, halved, s3_no_eps, bump_no_grow, honest;
    for (int bi = 0; bi < 1500; ++bi) {
        const unsigned kind = unsigned(bi % 3);
        const glsl::BeamInfo info = glsl::beam_prepare(gen.beam(kind, BeamShape(gen.pick(int(BeamShape::Count)))));
        const BeamOracle oracle(info);
        // The mutants: S3 offsets ignored (the polygon code sees a C0 beam with the S3 cone), and bump beams
        // bounded with the unperturbed C0 cone.
        glsl::BeamInfo mutant = info;
        mutant.info.x = NLBT_BEAM_C0;
        if (kind == NLBT_BEAM_BUMP) {
            for (int i = 0; i < 3; ++i) mutant.extremal[i] = info.dirs[i] / info.dirs[i].w;
        }
        for (int ti = 0; ti < 4; ++ti) {
            // Small triangles near the base, where offsets and perturbations matter most.
            const Tri q = gen.triangle(oracle, ti % 2 ? TriShape::Inside : TriShape::Tiny);
            const CoverageSamples s = true_projection(oracle, q, 8, 16);
            if (s.points.empty()) continue;
            const glsl::BeamBound tight = bound(info, q, NLBT_BOUND_TIGHT);
            ++honest.tried;
            honest.caught += check_coverage(s, tight.poly).missed > 0;
            // Shrinking means something where the polygon is tight: C0 (S3 and bump polygons carry their ε),
            // and projections larger than the rounding margins (~1e-5).
            dvec2 lo(1e30), hi(-1e30);
            for (const dvec2& w : s.points) lo = glm::min(lo, w), hi = glm::max(hi, w);
            if (kind == NLBT_BEAM_C0 && glm::max(hi.x - lo.x, hi.y - lo.y) > 1e-3) {
                ++shrunk.tried;
                shrunk.caught += check_coverage(s, shrink(tight.poly, 0.9f)).missed > 0;
                ++halved.tried;
                halved.caught += check_coverage(s, shrink(tight.poly, 0.5f)).missed > 0;
            }
            if (kind == NLBT_BEAM_C0 || (info.info.y & NLBT_BEAM_FLAG_NO_CONE)) continue;
            Rate& r = kind == NLBT_BEAM_S3 ? s3_no_eps : bump_no_grow;
            ++r.tried;
            r.caught += check_coverage(s, bound(mutant, q, NLBT_BOUND_TIGHT).poly).missed > 0 ||
                        check_coverage(s, bound(mutant, q, NLBT_BOUND_PAPER).poly).missed > 0;
        }
    }
    std::printf(
        "mutants caught: shrunk by 10%% %.1f%% of %ld, by 50%% %.1f%%, S3 without eps %.1f%% of %ld, bump without cone "
        "growth %.1f%% of %ld; the real tight bound %.1f%% of %ld\n",
        100 * shrunk.rate(), shrunk.tried, 100 * halved.rate(), 100 * s3_no_eps.rate(), s3_no_eps.tried,
        100 * bump_no_grow.rate(), bump_no_grow.tried, 100 * honest.rate(), honest.tried);
    CHECK(honest.caught == 0);
    CHECK(shrunk.rate() > 0.7);
    CHECK(halved.rate() > 0.95);
    CHECK(s3_no_eps.rate() > 0.05);
    CHECK(bump_no_grow.rate() > 0.2);
}
