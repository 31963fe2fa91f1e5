// Random beams × random triangles on the GPU, per parameterization: every mode's image against full's.
// paper (C0, S3), hou (C0) and tight (all) must reproduce full exactly; paper's bump misses are measured.
#include "beampass_cases.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <sstream>

using namespace nlbt;

namespace {

const char* kParams[3] = {"C0", "S3", "bump"};

struct Sweep {
    test::SweepTotals totals;
    std::string timings;
};

Sweep sweep(size_t cases_per_param, int resolution, int triangles, uint64_t seed, const BeamSweepOptions& options) {
    BeamPass& pass = test::shared_pass();
    Sweep s;
    std::ostringstream t;
    for (unsigned p = 0; p < 3; ++p) {
        const auto cases = test::random_beam_cases(seed + p, p, cases_per_param, resolution, triangles);
        BeamSweepStats st;
        const auto t0 = std::chrono::steady_clock::now();
        const auto results = test::run_cases(pass, cases, options, &st);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        for (const BeamCaseResult& r : results) s.totals.add(p, r);
        t << "  " << kParams[p] << ": " << st.cases << " cases, " << st.pairs << " pairs, " << st.batches
          << " batch(es), atlas " << st.atlas_width << "x" << st.atlas_height << " (" << bound_source_name(st.source)
          << "): " << ms << " ms; render ms paper " << st.render_ms[NLBT_BOUND_PAPER] << ", hou "
          << st.render_ms[NLBT_BOUND_HOU] << ", tight " << st.render_ms[NLBT_BOUND_TIGHT] << ", full "
          << st.render_ms[NLBT_BOUND_FULL] << "; prepare " << st.prepare_ms << ", readback " << st.readback_ms
          << ", compare " << st.compare_ms << "\n";
    }
    s.timings = t.str();
    return s;
}

void check_exact(const test::SweepTotals& totals) {
    for (unsigned p = 0; p < 3; ++p) {
        CAPTURE(std::string(kParams[p]));
        const auto& m = totals.modes[p];
        CHECK(m[NLBT_BOUND_TIGHT].missed_px == 0u);
        CHECK(m[NLBT_BOUND_FULL].missed_px == 0u);
        if (p != NLBT_BEAM_BUMP) CHECK(m[NLBT_BOUND_PAPER].missed_px == 0u);
        if (p == NLBT_BEAM_C0) CHECK(m[NLBT_BOUND_HOU].missed_px == 0u);
        // The generator must produce real work: most cases cover pixels.
        CHECK(m[NLBT_BOUND_FULL].covered_cases * 10 >= m[NLBT_BOUND_FULL].cases * 8);
        CHECK(m[NLBT_BOUND_TIGHT].bounding_px < m[NLBT_BOUND_FULL].bounding_px);
    }
}

}  // namespace

TEST_CASE("random beams and triangles: paper, hou and tight reproduce full's image") {
    const Sweep s = sweep(400, 64, 6, 1000, {});
    const std::string text =
        s.totals.report("GPU sweep, 64 px legs, 6 triangles per beam [" + test::backend_label() + "]") + s.timings;
    MESSAGE(text);
    check_exact(s.totals);
    test::check_no_messages();
}

TEST_CASE("a deliberately broken bound is caught") {
    BeamPass& pass = test::shared_pass();
    BeamSweepOptions shrunk;
    shrunk.shrink = 0.9f;  // every polygon but full's, 10% smaller about its corner mean
    BeamSweepOptions no_margin;
    no_margin.margin_px = 0.0f;
    std::ostringstream out;
    for (unsigned p = 0; p < 3; ++p) {
        CAPTURE(std::string(kParams[p]));
        const auto cases = test::random_beam_cases(2000 + p, p, 100, 64, 4);
        const auto broken = test::run_cases(pass, cases, shrunk);
        const auto unmargined = test::run_cases(pass, cases, no_margin);
        size_t wide = 0, caught = 0;
        uint64_t margin_missed[4] = {};
        for (size_t i = 0; i < cases.size(); ++i) {
            for (const BeamModeResult& m : unmargined[i].modes) margin_missed[m.mode] += m.missed_px;
            if (broken[i].covered_px < 30) continue;
            ++wide;
            caught += broken[i].find(NLBT_BOUND_TIGHT)->missed_px > 0;
        }
        out << kParams[p] << ": tight shrunk by 10% misses pixels in " << caught << " of " << wide
            << " cases covering >= 30 px; without the 1/16 px margin: missed_px paper "
            << margin_missed[NLBT_BOUND_PAPER] << ", hou " << margin_missed[NLBT_BOUND_HOU] << ", tight "
            << margin_missed[NLBT_BOUND_TIGHT] << "\n";
        CHECK(wide >= 30);
        CHECK(caught * 10 >= wide * 8);
    }
    MESSAGE(out.str());
    test::check_no_messages();
}

TEST_CASE("slow: random beams and triangles at 128 px, 3000 cases per parameterization" * doctest::skip()) {
    const Sweep s = sweep(3000, 128, 8, 5000, {});
    const std::string text =
        s.totals.report("GPU sweep, 128 px legs, 8 triangles per beam [" + test::backend_label() + "]") + s.timings;
    MESSAGE(text);
    check_exact(s.totals);
    test::check_no_messages();
}
