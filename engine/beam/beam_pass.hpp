// The nonlinear rasterizer's GPU pass (§4.2–4.3): beams × scene triangles rendered into regions of an atlas.
//
// Per (beam, scene triangle) pair the vertex stage draws the bounding polygon of a bounding mode
// (NLBT_BOUND_PAPER / HOU / TIGHT / FULL, shaders/shared/beam_bounds.glsl) as a fan in the beam's region;
// the fragment stage casts the pixel's ray (C0, S3 or bump) at the scene triangle, discards misses and
// writes depth from t, so the z-test keeps the nearest hit. Every rasterized fragment is counted.
// Shaders: shaders/passes/beam.vert, beam.frag / beam_color.frag, beam_bound.vert. Notes: docs/BEAM_PASS.md.
#pragma once

#include "bt/atlas.hpp"
#include "core/error.hpp"
#include "device/device.hpp"
#include "device/gpu_timer.hpp"
#include "shared/beam_pass.h"
#include "shared/beam_types.h"

#include <nlbt/options.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace nlbt {

const char* bound_source_name(BoundSource source);
const char* bound_mode_name(unsigned mode);  // "paper", "hou", "full", "tight"

// A beam's triangle in the atlas: P1, P2, P3 go to these pixel positions (x right, y down from the
// top-left of the atlas; pixel (i, j) is centred at (i + 0.5, j + 0.5)).
glsl::BeamRegion beam_region(glm::vec2 p1, glm::vec2 p2, glm::vec2 p3);
// The same from the BT atlas layout: the region's right angle gets P1, the ends of its x and y legs P2, P3.
glsl::BeamRegion beam_region(const AtlasRegion& region);

// One batch of work. Triangles are world-space; every draw renders a range of them into one beam's
// region (a beam may have several draws: one per scene object its culling kept).
struct BeamBatch {
    static constexpr uint32_t kNoExclusion = 0xffffffffu;
    struct Draw {
        uint32_t beam = 0;
        uint32_t first = 0;  // scene triangles [first, first + count)
        uint32_t count = 0;
        // Pair pipeline only (BeamPass rejects them): cone-cull each triangle on the GPU, and leave out the
        // triangles whose fine→BT candidate list (PairPipeline's exclusion buffer, offset table at
        // exclude_lists, first fine triangle = scene triangle `first`) holds BT triangle exclude_bt: the fine
        // triangles that may land on the beam's own base, which its rays would cross at t ≈ 0.
        bool cull = false;
        uint32_t exclude_bt = kNoExclusion;
        uint32_t exclude_lists = 0;
        // Which sides of the draw's triangles rays may hit, beyond the triangles' own rule (their first corner's w):
        // both, or only the one their counter-clockwise winding faces, or only the other.
        enum class Sides : uint8_t { Both, CounterClockwise, Clockwise };
        Sides sides = Sides::Both;
    };
    std::vector<glsl::BeamInfo> beams;      // from glsl::beam_prepare
    std::vector<glsl::BeamRegion> regions;  // per beam
    std::vector<Draw> draws;                // in the order they are rendered
    // xyz world positions, 3 per scene triangle. The first corner's w says which sides rays may hit:
    // ≥ 0 both, -1 only the side its counter-clockwise winding faces, -2 only the other.
    std::vector<glm::vec4> triangles;
    std::vector<uint32_t> triangle_ids;  // per scene triangle; the hit target stores id + 1 (< 2^32 - 1)
};

// Checks a batch's sizes, draws, ids and values (messages name the draw or triangle).
Status validate(const BeamBatch& batch);

// The atlas one render writes: hits (RGBA32Uint: id + 1 or 0, then t, u, v as float bits; t is negated
// where the ray meets the triangle's back, the side its counter-clockwise winding faces away from; u, v
// are the barycentrics of the hit in the scene triangle, of its second and third corner), depth (D32Float, t · 2^-64)
// and an optional RGBA32Float colour (for now the triangle id as a colour, shaded by the barycentrics).
struct BeamTargets {
    static Result<BeamTargets> create(gpu::Device& device, uint32_t width, uint32_t height, bool color);
    uint32_t width() const { return hits ? hits->desc().width : 0; }
    uint32_t height() const { return hits ? hits->desc().height : 0; }
    std::unique_ptr<gpu::Texture> hits, depth, color;
};

struct BeamDraw {
    unsigned mode = NLBT_BOUND_TIGHT;
    // GpuPrepass falls back to PerVertex on devices whose vertex stage cannot write storage buffers
    // (BeamRenderStats::source tells which ran).
    BoundSource source = BoundSource::GpuPrepass;
    // Polygons grow by this much (pixels) before rasterization: the rasterizer snaps vertices to its
    // sub-pixel grid (1/256 pixel on llvmpipe), which must not cost a pixel centre on a tight edge.
    float margin_px = 1.0f / 16.0f;
    // Test hook: < 1 shrinks every polygon about the mean of its corners (a deliberately broken bound).
    float shrink = 1.0f;
    // false: the vertex stage runs in full but nothing is rasterized (measures the vertex stage's cost).
    bool rasterize = true;
    // GpuPrepass: read every pair's polygon back into BeamRenderStats::polygons (tests, beam-case); CpuTriangle:
    // keep them there.
    bool read_polygons = true;
    // Cpu and CpuTriangle, tight only: a pair whose quick bound (glsl::beam_bound_quick) spans at most
    // kQuickBoxPx pixels each way (S3 beams: kQuickBoxPxS3, whose hexagons carry the patch's slack) is drawn from
    // that hexagon instead of tight's polygon (empty: not at all).
    // With `quick`, tight refines only first-round polygons of at least kRefineMinPx pixels: on a CPU the
    // refinement's eight planes cost ~10 µs a pair, more than the fragments it saves on smaller ones. (Both were
    // 16 and 64 while polygons went as their box-based enclosing triangles; drawn as themselves, a fragment saved is
    // worth less: paper-scale frame 1.36 -> 1.24 s, 15.2 M -> 17.7 M fragments; S3 stays at 16 px: at 32 its small
    // projections' overdraw rose by half.)
    bool quick = false;
    static constexpr float kQuickBoxPx = 32.0f;
    static constexpr float kQuickBoxPxS3 = 16.0f;
    static constexpr float kRefineMinPx = 256.0f;
    gpu::TimerStage timer;  // GPU time of the pass's submissions, one span each
    // The GPU's fragment counters come back later (BeamRenderStats::counters, no wait) instead of into
    // bounding_px (a wait for the pass).
    bool defer_counters = false;
    // Per atlas texel, the ray direction of normal-mapped bump beams (NLBT_BEAM_FLAG_MAPPED; BumpDirectionPass):
    // RGBA32Float of the targets' size. Required when the batch has such beams.
    const gpu::Texture* directions = nullptr;
    // CpuTriangle with `quick`, `tight`, on devices with compute, without a colour target, at atlases whose
    // per-texel buffers fit a storage binding: pairs whose polygon's grown box holds at most kComputeBoxPx pixel
    // centres each way are rasterized in compute (passes/beam_small.glsl, the fragment stage's very test per
    // pixel) instead of as triangles, whose setup runs on one thread on llvmpipe; the nearer hit of the two paths
    // stays per texel, bit for bit the image of triangles alone (normal-mapped beams too: their variant reads the
    // direction atlas).
    bool compute_small = false;
    static constexpr uint32_t kComputeBoxPx = 24;
};

struct BeamRenderStats {
    BoundSource source = BoundSource::PerVertex;  // the one used
    std::vector<uint64_t> bounding_px;            // per beam: fragments rasterized, counted before any discard
    std::vector<glsl::BeamPairPoly> polygons;     // GpuPrepass / Cpu: per pair, in draw order
    double bound_ms = 0.0;                        // Cpu: computing the polygons (included in render_ms)
    size_t quick = 0, quick_empty = 0;            // BeamDraw::quick: pairs drawn from the quick hexagon, or not drawn
    size_t compute_pairs = 0, compute_boxes = 0;  // BeamDraw::compute_small: pairs rasterized in compute, their boxes
    double render_ms = 0.0;                       // upload of per-draw data, record, submit, wait
    double counters_ms = 0.0;                     // reading back the fragment counters (and polygons)
    // BeamDraw::defer_counters with counters on the GPU: their readback (counter_words uints; a beam's fragments
    // are the sum of its NLBT_COUNTER_SLOTS slots, beam_fragments), bounding_px holding the CPU-counted part.
    gpu::Readback counters = 0;
    size_t counter_words = 0;
};

// Per beam, the fragments of `counters` as the GPU's fragment counters hold them (NLBT_COUNTER_INDEX).
std::vector<uint64_t> beam_fragments(const uint32_t* counters, size_t beams);

class BeamPass {
public:
    static constexpr size_t kMaxPairsPerSubmission = size_t(1) << 20;  // 96 MiB of polygons
    // BoundSource::CpuTriangle bounds and submits a submission's draws in parts of about this many pairs (cut
    // between draws), so that the GPU rasterizes one part while the CPU bounds the next.
    static constexpr size_t kCpuPartPairs = size_t(1) << 17;

    // Compiles the shaders and pipelines once per device (the prepass only where the device lets the
    // vertex stage write storage buffers).
    static Result<std::unique_ptr<BeamPass>> create(gpu::Device& device);
    ~BeamPass();

    bool supports(BoundSource source) const;
    gpu::Device& device() const;

    // Test hook: submissions hold at most this many pairs from the next upload on (≤ kMaxPairsPerSubmission).
    void limit_pairs_per_submission(size_t pairs);
    size_t submissions() const;  // of the uploaded batch

    // Uploads a batch (validated: sizes, draws, ids). It stays until the next upload.
    Status upload(const BeamBatch& batch);
    const BeamBatch& batch() const;
    size_t pair_count() const;

    // Clears `targets` and renders the uploaded batch into them. The GPU prepass stores at most
    // kMaxPairsPerSubmission polygons: larger batches go in several submissions.
    // Regions must lie inside the targets.
    Result<BeamRenderStats> render(const BeamDraw& draw, BeamTargets& targets);

    // The hit target's texels of `rect` (whole target when rect.width is 0), rows from the top.
    std::vector<glm::uvec4> read_hits(const BeamTargets& targets, gpu::Rect rect = {}) const;

private:
    struct Impl;
    explicit BeamPass(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
