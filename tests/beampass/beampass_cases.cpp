// Random beam cases for the GPU tests and their totals (see beampass_cases.hpp).
#include "beampass_cases.hpp"

#include "beam_cases.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace nlbt::test {

namespace {

const char* kParamNames[3] = {"C0", "S3", "bump"};
const char* kCaseNames[6] = {"empty", "brute", "general", "unique", "full", "affine"};

}  // namespace

std::vector<BeamCase> random_beam_cases(uint64_t seed, unsigned param, size_t count, int resolution, int triangles) {
    CaseGenerator g(seed);
    std::vector<BeamCase> cases;
    for (size_t i = 0; i < count; ++i) {
        const glsl::Beam beam = g.beam(param, BeamShape(i % size_t(BeamShape::Count)));
        const BeamOracle oracle(glsl::beam_prepare(beam));
        BeamCase c = BeamCase::from_beam(beam, resolution);
        c.modes = {NLBT_BOUND_PAPER, NLBT_BOUND_HOU, NLBT_BOUND_TIGHT, NLBT_BOUND_FULL};
        for (int t = 0; t < triangles; ++t) {
            const Tri q = g.triangle(oracle, g.shape());
            for (const dvec3& v : q) c.triangles.push_back(fv(v));
        }
        cases.push_back(std::move(c));
    }
    return cases;
}

namespace {
struct Shared {
    std::unique_ptr<gpu::Device> device;
    std::unique_ptr<BeamPass> pass;
};

Shared& shared() {
    static Shared s = [] {
        Shared r;
        r.device = create_test_device();
        if (r.device) {
            auto pass = BeamPass::create(*r.device);
            if (pass)
                r.pass = std::move(pass).value();
            else
                FAIL_CHECK("BeamPass::create: " << pass.error().message);
        }
        return r;
    }();
    REQUIRE(s.pass);
    return s;
}
}  // namespace

gpu::Device& shared_device() {
    return *shared().device;
}
BeamPass& shared_pass() {
    return *shared().pass;
}

BeamBatch timing_batch(const std::vector<BeamCase>& cases, int resolution) {
    BeamBatch batch;
    const float r = float(resolution);
    for (const BeamCase& c : cases) {
        batch.beams.push_back(glsl::beam_prepare(c.beam()));
        batch.regions.push_back(beam_region({0, 0}, {r, 0}, {0, r}));
        batch.draws.push_back(
            {uint32_t(batch.beams.size() - 1), uint32_t(batch.triangle_ids.size()), uint32_t(c.triangles.size() / 3)});
        for (const glm::vec3& v : c.triangles) batch.triangles.emplace_back(v, 1.0f);
        for (size_t t = 0; t < c.triangles.size() / 3; ++t)
            batch.triangle_ids.push_back(uint32_t(batch.triangle_ids.size()));
    }
    return batch;
}

std::vector<BeamCaseResult> run_cases(BeamPass& pass, const std::vector<BeamCase>& cases,
                                      const BeamSweepOptions& options, BeamSweepStats* stats) {
    auto r = run_beam_cases(pass, cases, options, stats);
    REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
    return std::move(r).value();
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

void SweepTotals::add(unsigned param, const BeamCaseResult& r) {
    for (const BeamModeResult& m : r.modes) {
        ModeTotals& t = modes[param][m.mode];
        t.cases += 1;
        t.covered_px += r.covered_px;
        t.bounding_px += m.bounding_px;
        t.missed_px += m.missed_px;
        if (m.missed_px > 0) t.cases_missed += 1;
        for (int k = 0; k < 6; ++k) t.table2[k] += m.table2_cases[k];
        if (r.covered_px > 0) {
            t.covered_cases += 1;
            t.overdraw.push_back(m.overdraw);
        }
    }
}

std::string SweepTotals::report(const std::string& title) const {
    std::ostringstream out;
    out << title << "\n";
    char line[512];
    for (unsigned p = 0; p < 3; ++p) {
        for (unsigned mode : {NLBT_BOUND_PAPER, NLBT_BOUND_HOU, NLBT_BOUND_TIGHT, NLBT_BOUND_FULL}) {
            const ModeTotals& t = modes[p][mode];
            if (t.cases == 0) continue;
            uint64_t pairs = 0;
            for (uint64_t n : t.table2) pairs += n;
            const double od_max = t.overdraw.empty() ? 0.0 : *std::max_element(t.overdraw.begin(), t.overdraw.end());
            std::snprintf(
                line, sizeof line,
                "  %-4s %-5s cases %5llu (covered %5llu) covered_px %9llu bounding_px %10llu missed_px %6llu "
                "in %4llu cases; overdraw total %.2f median %.2f max %.1f; pairs:",
                kParamNames[p], bound_mode_name(mode), (unsigned long long)t.cases, (unsigned long long)t.covered_cases,
                (unsigned long long)t.covered_px, (unsigned long long)t.bounding_px, (unsigned long long)t.missed_px,
                (unsigned long long)t.cases_missed, t.covered_px ? double(t.bounding_px) / double(t.covered_px) : 0.0,
                median(t.overdraw), od_max);
            out << line;
            for (int k = 0; k < 6; ++k) {
                if (t.table2[k] == 0) continue;
                std::snprintf(line, sizeof line, " %s %.1f%%", kCaseNames[k],
                              100.0 * double(t.table2[k]) / double(pairs));
                out << line;
            }
            out << "\n";
        }
    }
    return out.str();
}

}  // namespace nlbt::test
