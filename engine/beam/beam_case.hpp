// Conservativeness and overdraw of the bounding modes, measured on the GPU (§4.3): one beam and its scene
// triangles rendered once per mode, each image compared with `full`'s (the exact reference).
// The CLI's `nlbt beam-case` and `nlbt overdraw` sit on these calls.
#pragma once

#include "beam/beam_pass.hpp"
#include "core/error.hpp"
#include "device/device.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace nlbt {

struct BeamCase {
    int resolution = 128;           // legs of the beam's right-isosceles atlas region, in pixels (4..1024)
    unsigned param = NLBT_BEAM_C0;  // NLBT_BEAM_C0, NLBT_BEAM_S3 or NLBT_BEAM_BUMP
    float delta_deg = 0.0f;         // bump: largest angle of a perturbed ray to its C0 ray, degrees (0..60)
    float bump_frequency = 2.0f;    // bump: field frequency and phase (shaders/shared/beam_param.glsl)
    float bump_phase = 0.0f;
    // Modes to measure (NLBT_BOUND_*); `full` is rendered in any case, as the reference.
    std::vector<unsigned> modes = {NLBT_BOUND_PAPER, NLBT_BOUND_HOU, NLBT_BOUND_TIGHT};
    std::array<glm::vec3, 3> base{};     // P1, P2, P3
    std::array<glm::vec3, 3> dirs{};     // ray directions at P1, P2, P3 (any length > 0)
    std::array<glm::vec3, 3> normals{};  // reflector normals (S3)
    std::vector<glm::vec3> triangles;    // world space, 3 per scene triangle

    glsl::Beam beam() const;  // the input record for glsl::beam_prepare
    static BeamCase from_beam(const glsl::Beam& beam, int resolution);
};

struct BeamModeResult {
    unsigned mode = NLBT_BOUND_FULL;
    uint64_t bounding_px = 0;  // fragments the bounding polygons rasterized (atomic counter, before any discard)
    uint64_t hit_px = 0;       // pixels with a hit
    uint64_t missed_px = 0;    // pixels whose (triangle, t, u, v) differ from full's: 0 = exactly full's image
    double overdraw = 0.0;     // bounding_px / covered_px (0 when nothing is covered)
    std::array<uint32_t, 6>
        table2_cases{};  // pairs per NLBT_CASE_* (empty, brute force, general, unique, full, affine)
};

struct BeamCaseResult {
    uint64_t covered_px = 0;            // pixels hit in `full` mode
    uint64_t region_px = 0;             // pixels the beam owns (centres in its atlas triangle)
    uint32_t beam_flags = 0;            // NLBT_BEAM_FLAG_* of the prepared beam
    std::vector<BeamModeResult> modes;  // BeamCase::modes in order, then full if it was not among them

    const BeamModeResult* find(unsigned mode) const;
};

struct BeamSweepOptions {
    BoundSource source = BoundSource::GpuPrepass;  // falls back to per-vertex where the device lacks the prepass
    float margin_px = BeamDraw{}.margin_px;
    float shrink = 1.0f;         // test hook (BeamDraw::shrink), applied to every mode but full
    uint32_t max_atlas = 2048;   // atlas side; larger sweeps are split into several batches
    bool table2 = true;          // per-pair cases: from the GPU's polygons, or the CPU for per-vertex
    bool quick = false;          // BeamDraw::quick (tight; the CPU sources)
    bool compute_small = false;  // BeamDraw::compute_small (CpuTriangle with quick)
};

struct BeamSweepStats {
    size_t cases = 0, pairs = 0, batches = 0;
    uint32_t atlas_width = 0, atlas_height = 0;   // of the first batch
    BoundSource source = BoundSource::PerVertex;  // the one actually used
    std::array<double, 4> render_ms{};            // per NLBT_BOUND_* mode: upload of draw data, prepass, fan, wait
    std::array<uint64_t, 4> bounding_px{};
    double prepare_ms = 0.0;   // beam_prepare, layout and upload
    double readback_ms = 0.0;  // hit targets and counters
    double compare_ms = 0.0;
    double table2_ms = 0.0;    // CPU bounds for the per-pair cases (per-vertex source only)
    size_t compute_pairs = 0;  // BeamSweepOptions::compute_small: pairs rasterized in compute
};

// One case on its own. The device overload creates (compiles) a BeamPass first: seconds on a software
// rasterizer, so keep a BeamPass for repeated calls, and batch sweeps with run_beam_cases.
Result<BeamCaseResult> run_beam_case(gpu::Device& device, const BeamCase& c, const BeamSweepOptions& options = {});
Result<BeamCaseResult> run_beam_case(BeamPass& pass, const BeamCase& c, const BeamSweepOptions& options = {});
// Many cases, batched into as few atlases and submissions as fit (one beam per case, one region each).
Result<std::vector<BeamCaseResult>> run_beam_cases(BeamPass& pass, const std::vector<BeamCase>& cases,
                                                   const BeamSweepOptions& options = {},
                                                   BeamSweepStats* stats = nullptr);
Result<std::vector<BeamCaseResult>> run_beam_cases(gpu::Device& device, const std::vector<BeamCase>& cases,
                                                   const BeamSweepOptions& options = {},
                                                   BeamSweepStats* stats = nullptr);

}  // namespace nlbt
