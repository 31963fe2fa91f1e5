// The GPU-driven pair pipeline (§4.2–4.3, §4.7.1): the nonlinear rasterizer as compute work with no CPU
// wait or readback between its stages.
//
// Per (beam, draw) the CPU hands over whole objects (the tree's per-object culling); on the GPU, in one
// submission: (1) every triangle of a draw is cone-culled (beam_may_reach) and the survivors appended to a
// pair list; (2) `tight` pairs get the quick bound (one plane, six half-planes, shared/beam_bounds.glsl) and,
// when its pixel box fits one 8×8 tile, are rasterized by their own invocation — per pixel the ray test, the
// nearest t kept per texel by a 32-bit atomicMin (a visibility buffer); (3) the other pairs ("large") get a
// polygon (the mode's, or the quick hexagon) cut into tiles, and (4) each tile is rasterized the same way;
// (5) a pass over the tiles that hit keeps, per texel, the triangle of that nearest t, and (6) a full-atlas
// draw turns the visibility buffer into the hit target that atlas shading reads. Every stage's size comes
// from the previous one through GPU-written dispatch arguments (dispatch_indirect). The same rays as BeamPass
// (ω from the pixel centre), so both paths give the same hits; paper / hou / full go through (3)–(4) with
// their own polygons. Shaders: shaders/passes/pair_*.comp, pair_resolve.frag. Notes: docs/BEAM_PASS.md.
#pragma once

#include "beam/beam_pass.hpp"

namespace nlbt {

struct PairDraw {
    unsigned mode = NLBT_BOUND_TIGHT;
    // Let `tight` use the quick bound for small projections (off: every pair gets the full tight polygon).
    bool quick = true;
    // With `quick`: pairs whose quick bound is too large for one invocation get tight's full polygon
    // (refinement included) rather than keep the quick hexagon. The full bound costs ~350 µs a pair on a
    // software device (a huge, divergent shader on 8-wide SIMD; ~10 µs on a CPU core), far more than the
    // pixels it saves there, so Auto refines on hardware GPUs only.
    enum class Refine { Auto, Always, Never };
    Refine refine_large = Refine::Auto;
    float margin_px = 1.0f / 16.0f;  // large polygons grow by this much, as in BeamPass
    float shrink = 1.0f;             // test hook: < 1 shrinks every large polygon about its corners' mean
    gpu::TimerStage timer;           // GPU time of the submission
};

struct PairRenderStats {
    std::vector<uint64_t> bounding_px;  // per beam: pixels tested against the ray (inside the bound)
    size_t candidates = 0;  // (beam, triangle) pairs handed over, before the GPU's per-triangle culling
    size_t chunks = 0;      // culling workgroups (≤ 64 triangles of one draw each)
    uint32_t pairs = 0;     // kept by the GPU's culling
    uint32_t quick = 0;     // rasterized from the quick bound by their own invocation
    uint32_t small_hits = 0;  // of those, pairs that hit something
    uint32_t large = 0;       // bounded by a polygon (the mode's, or the quick hexagon) cut into tiles
    uint32_t tiles = 0;       // tiles of those polygons' pixel boxes
    int resubmits = 0;        // a list outgrew its buffer: buffers grown, frame rendered again
    double record_ms = 0.0;   // CPU: chunks, uploads, recording, submission
    double gpu_ms = 0.0;      // wait for the GPU, and the counters' readback
};

class PairPipeline {
public:
    // Compiles the stages (needs DeviceFeatures::compute).
    static Result<std::unique_ptr<PairPipeline>> create(gpu::Device& device);
    ~PairPipeline();

    // Renders `batch` into `targets.hits` (cleared first; depth and colour targets are not used).
    // `exclusion_lists`: the fine→BT candidate lists that draws with exclude_bt name (may be null without such
    // draws). Regions must lie inside the targets.
    Result<PairRenderStats> render(const BeamBatch& batch, const gpu::Buffer* exclusion_lists, const PairDraw& draw,
                                   BeamTargets& targets);

private:
    struct Impl;
    explicit PairPipeline(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
