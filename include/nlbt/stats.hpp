// What a frame of the beam renderer did: beams, pairs, fragments, overdraw, and where the time went.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace nlbt {

// The BT mesh of one mirror/refractor primitive, as the renderer built it.
struct BtMeshInfo {
    int mesh = -1, primitive = -1;
    size_t fine_triangles = 0, bt_triangles = 0;
    bool chosen = false;           // by the error bound (BeamOptions::bt_triangles unset)
    bool given = false;            // the primitive's own (Primitive::bt_indices)
    size_t reposes = 0;            // times it followed its deforming fine surface (update_meshes), topology kept
    bool bound_met = true;         // chosen: the bound was met within bt_max_triangles
    float error_degrees = 0;       // the reflection error's 95 % quantile , any choice
    float mean_error_degrees = 0;  // its area-weighted mean
    // A normal-mapped mirror (bump-mapped reflection): the largest perturbation angle δ of its BT triangles' beams
    // (twice the map's largest normal tilt over a triangle), and how many triangles see a flat map (ordinary beams).
    bool bump = false;
    float bump_max_delta_degrees = 0;
    size_t bump_flat_triangles = 0;
};

struct BeamFrameStats {
    std::vector<BtMeshInfo> bt_meshes;  // the renderer's BT meshes (also SceneRenderer::bt_meshes)
    size_t beams = 0;                   // beams rendered, all levels
    size_t bump_beams = 0;              // of those, perturbed by a normal map (bump beams)
    size_t bump_sub_beams = 0;          // the sub-beams those were cut into (BeamOptions::bump_split)
    size_t light_beams = 0;  // beams from the light through refractors (BeamOptions::caustics), not in `beams`
    std::vector<int> beams_per_level;           // [k]: level k + 1
    std::vector<uint64_t> fragments_per_level;  // [k]: level k + 1's share of fragments
    std::vector<size_t> pairs_per_level;        // [k]: level k + 1's share of pairs_drawn
    uint64_t atlas_bytes = 0;            // GPU memory of the atlases (hits, depth, two shaded atlases), any depth
    size_t scene_triangles = 0;          // triangles of the frame's draws
    size_t pairs_drawn = 0;              // (beam, scene triangle) pairs sent to the beam pass after all culling
    size_t pairs_before_cull = 0;        // (beam, scene triangle) pairs without culling
    size_t pairs_after_object_cull = 0;  // after the tree's per-object culling, before the per-triangle one
    size_t pairs_cluster_empty = 0;      // of those, in clusters of 32 triangles that no ray of the beam reaches
    uint64_t fragments = 0;              // beam-pass fragments rasterized (bounding_px summed over beams)
    uint64_t covered_px = 0;             // atlas texels holding a hit
    bool pair_pipeline = false;          // the beams went through the pair pipeline (else BeamPass)
    size_t pairs_quick = 0;              // pairs rasterized from the quick bound (pair pipeline, CPU bound sources)
    size_t pairs_quick_empty = 0;        // CPU bound sources: pairs the quick bound showed no ray can hit
    size_t pairs_compute = 0;            // BeamOptions::compute_small: pairs rasterized in compute, not as triangles
    size_t compute_boxes = 0;            // ... and the boxes of at most 8×8 pixels they went as
    size_t pairs_large = 0;              // pair pipeline: pairs bounded by a polygon cut into tiles
    int pair_resubmits = 0;              // pair pipeline: renders repeated because a list outgrew its buffer
    bool lod = false;                    // geometry LOD was on (BeamOptions::lod)
    size_t lod_object_pairs = 0;         // (beam, object) pairs drawn at a coarser LOD level than the full mesh
    size_t lod_pairs_saved = 0;          // (beam, triangle) pairs those levels left out
    double overdraw = 0.0;               // fragments / covered_px (0 when nothing is covered)
    size_t unmapped_mirror_px = 0;       // mirror pixels of the image whose BT triangle had no beam (should be 0)
    // Wall time of each stage on the CPU. The beam pass and the shading submit without waiting for the GPU (the
    // frame waits at its end, for the image and the counters of these statistics: FrameResult::cpu_waits), so what
    // the GPU does for them shows in gpu_ms, and in the wall time of the stage that waits: the composite.
    struct {
        double tree = 0, cull = 0, beams = 0, shade = 0, composite = 0, total = 0;
        double bounds = 0;  // of beams: bounding polygons computed on the CPU (the CPU bound sources)
        double bump = 0;    // normal-mapped mirrors' beams: sub-beams and their δ, the direction pass's submission
    } ms;
    // GPU execution time of the stages' submissions (timestamps; gpu_timed false where the device has none).
    // A stage's wall time (ms) minus this is what the CPU adds: recording, uploads, bounds, waiting.
    bool gpu_timed = false;
    struct {
        double beams = 0, shade = 0, composite = 0;
        double bump = 0;  // the direction pass of normal-mapped mirrors' beams (in none of the others)
    } gpu_ms;
};

}  // namespace nlbt
