// Random beam cases for the GPU beam-pass tests (beams and triangles from tests/beam's generator) and
// per-(parameterization, mode) totals of their results.
#pragma once

#include "beam/beam_case.hpp"
#include "device/device.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace nlbt::test {

// `count` cases of parameterization `param` (NLBT_BEAM_*), beams of every shape in turn, each with
// `triangles` scene triangles of mixed shapes (inside, straddling, outside, near the threshold plane,
// tiny, huge, degenerate, behind), all four modes.
std::vector<BeamCase> random_beam_cases(uint64_t seed, unsigned param, size_t count, int resolution, int triangles);

struct ModeTotals {
    uint64_t cases = 0, covered_cases = 0, cases_missed = 0;
    uint64_t covered_px = 0, bounding_px = 0, missed_px = 0;
    std::array<uint64_t, 6> table2{};
    std::vector<double> overdraw;  // per case with covered_px > 0
};

struct SweepTotals {
    // [param][mode]
    std::array<std::array<ModeTotals, 4>, 3> modes{};
    void add(unsigned param, const BeamCaseResult& r);
    std::string report(const std::string& title) const;
};

double median(std::vector<double> v);

// One device of the backend under test and one BeamPass for the whole test binary: creating the pass
// compiles shaders that take a software rasterizer seconds (tens of seconds with a cold Mesa cache).
gpu::Device& shared_device();
BeamPass& shared_pass();

// A BeamBatch of the cases' beams and triangles, every beam in the same region (for timings only).
BeamBatch timing_batch(const std::vector<BeamCase>& cases, int resolution);

// Runs the cases; fails the test on an error.
std::vector<BeamCaseResult> run_cases(BeamPass& pass, const std::vector<BeamCase>& cases,
                                      const BeamSweepOptions& options, BeamSweepStats* stats = nullptr);

}  // namespace nlbt::test
