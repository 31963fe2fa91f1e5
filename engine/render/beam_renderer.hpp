// The whole method for one frame (§4–4.7): beam tree, culled per-beam passes, atlas shading, composite.
//
// Per frame: the BT meshes of the scene's mirrors (built once, in object space) are moved to world space
// and the beam tree is built on the CPU (build_beam_tree) to max_depth levels. The levels are then rendered from
// the deepest up (§4.6): each level's beams render the scene triangles their culling kept into their regions of the
// level's atlas (BeamPass or PairPipeline), and a shading pass turns the atlas's hits into colours with the shared
// shading model — a hit on a mirror reading the picture of the child beam that carries it from the level below's
// shaded atlas, by the composite's own lookup. The eye pass finally draws the scene, texturing every mirror fragment
// from level 1's shaded atlas through the fine→BT map (fine_mapping.hpp), evaluated per fragment so that BT borders
// leave no crack. A scene without mirrors costs one eye pass.
//
// Memory does not grow with depth: a level's hits and depth are spent once it is shaded, and its shaded atlas once
// the level above is, so two shaded atlases and one hit/depth target serve any depth (the paper keeps n copies for
// n bounces). Beyond the last level a mirror is shaded as a diffuse surface of its base colour (the Embree
// reference's ExceededShading::BaseColor), or shows placeholder_color with `placeholders`. Refractors are not
// rendered yet: they show the placeholder in the eye pass and the fallback inside beams.
#pragma once

#include <nlbt/scene.hpp>
#include "beam/beam_pass.hpp"
#include "beam_tree/beam_tree.hpp"
#include "core/error.hpp"
#include "core/image.hpp"
#include "device/device.hpp"
#include "scene/lod.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace nlbt {

struct BeamRenderOptions {
    BeamParameterization parameterization = BeamParameterization::S3;
    // NLBT_BOUND_PAPER / HOU / TIGHT / FULL (shared/beam_types.h). Default: the fastest conservative one.
    unsigned bounding = NLBT_BOUND_TIGHT;
    // BT triangles per mirror/refractor primitive. Unset (the default): chosen per primitive, once, from the
    // reflection error its BT mesh makes (bt/bt_resolution.hpp: 95 % of the surface, seen from every side,
    // reflects within bt_error_degrees of the fine surface's mirror direction), at most bt_max_triangles; see
    // BeamRenderer::bt_meshes for what was chosen. Set: exactly this many (build_bt_mesh's target), at least 1.
    // Either way a primitive with no more fine triangles serves as its own BT mesh.
    std::optional<int> bt_triangles;
    float bt_error_degrees = 2.0f;
    int bt_max_triangles = 2048;  // the paper's teapot count
    int atlas_size = 1024;        // texels, square; one atlas per tree level
    // More beams than this in one frame is an error (the tree can grow large with the BT count).
    // Levels of the beam tree: 1 is one bounce (a mirror seen in a mirror shows the fallback), 2 shows it.
    int max_depth = 2;
    static constexpr int kMaxDepth = 8;
    // More beams than this in one level of the tree is an error (the count can grow exponentially with depth).
    size_t max_beams = 16384;
    // Mirrors beyond the last level show placeholder_color instead of their base colour (debugging).
    bool placeholders = false;
    // Refractors both reflect and refract, blended per pixel by Schlick's Fresnel term (the Embree reference alike,
    // ReferenceOptions::fresnel): each refractor BT triangle spawns two beams. Off: pure refractors.
    bool fresnel = false;
    // Where the bounding polygons are computed. Unset: on the CPU (all cores) for software rasterizers, whose
    // vertex stage runs on one thread and is ~10x slower per pair than a CPU core, drawn as one enclosing
    // triangle a pair (CpuTriangle: 3 vertices instead of 21); else the GPU pre-pass (BeamPass's default).
    std::optional<BoundSource> bound_source;
    // How beams are rasterized: the GPU-driven pair pipeline (PairPipeline: culling, bounds and rasterization
    // of small projections in compute, no CPU wait inside the frame), or the fan polygons of BeamPass through
    // the hardware rasterizer (bounds from bound_source, triangles culled on the CPU). Auto: the hardware
    // path for now — on lavapipe the pair pipeline is slower at the small scale (docs/PERFORMANCE.md), and it
    // has not yet run on a hardware GPU.
    enum class Raster { Auto, PairPipeline, Hardware };
    Raster raster = Raster::Auto;
    // `tight` may use the quick bound for small projections (the pair pipeline, and the CPU bound sources).
    bool quick_bound = true;
    // Geometry LOD (§4.7.2, scene/lod.hpp): every scene primitive gets a chain of simplified index buffers, and
    // each (beam, object) pair draws the coarsest level whose geometric error, scaled by the texels per world unit
    // of the object's bounding box projected onto the beam, is within lod_error_px texels of the beam's atlas
    // region. A beam's own reflector is always drawn in full (its rays start on it). Off: full detail everywhere,
    // as the paper's timings.
    bool lod = false;
    float lod_error_px = 1.0f;
};

// The bound source `options` resolves to on `device`.
BoundSource resolved_bound_source(const BeamRenderOptions& options, const gpu::Device& device);

// Validates options (messages name the option: "--bt-triangles 0: ...").
Status validate(const BeamRenderOptions& options);

// The BT mesh of one mirror/refractor primitive, as BeamRenderer::create built it.
struct BtMeshInfo {
    int mesh = -1, primitive = -1;
    size_t fine_triangles = 0, bt_triangles = 0;
    bool chosen = false;           // by the error bound (BeamRenderOptions::bt_triangles unset)
    bool bound_met = true;         // chosen: the bound was met within bt_max_triangles
    float error_degrees = 0;       // the reflection error's 95 % quantile (bt/bt_resolution.hpp), any choice
    float mean_error_degrees = 0;  // its area-weighted mean
};

struct BeamFrameStats {
    std::vector<BtMeshInfo> bt_meshes;          // the renderer's BT meshes (static: BeamRenderer::bt_meshes)
    size_t beams = 0;                           // beams rendered, all levels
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
    size_t pairs_large = 0;              // pair pipeline: pairs bounded by a polygon cut into tiles
    int pair_resubmits = 0;              // pair pipeline: renders repeated because a list outgrew its buffer
    bool lod = false;                    // geometry LOD was on (BeamRenderOptions::lod)
    size_t lod_object_pairs = 0;         // (beam, object) pairs drawn at a coarser LOD level than the full mesh
    size_t lod_pairs_saved = 0;          // (beam, triangle) pairs those levels left out
    double overdraw = 0.0;               // fragments / covered_px (0 when nothing is covered)
    size_t unmapped_mirror_px = 0;       // mirror pixels of the image whose BT triangle had no beam (should be 0)
    // Wall time of each stage on the CPU. The beam pass and the shading submit without waiting for the GPU (the
    // frame waits once, for the image), so what the GPU does for them shows in gpu_ms, and in the wall time of the
    // stage that waits: the composite.
    struct {
        double tree = 0, cull = 0, beams = 0, shade = 0, composite = 0, total = 0;
        double bounds = 0;  // of beams: bounding polygons computed on the CPU (the CPU bound sources)
    } ms;
    // GPU execution time of the stages' submissions (timestamps; gpu_timed false where the device has none).
    // A stage's wall time (ms) minus this is what the CPU adds: recording, uploads, bounds, waiting.
    bool gpu_timed = false;
    struct {
        double beams = 0, shade = 0, composite = 0;
    } gpu_ms;
};

class BeamRenderer {
public:
    // Uploads the scene and builds the BT meshes and fine→BT maps of its mirrors. Errors: bad options,
    // mirror meshes that cannot be simplified, device failures.
    static Result<std::unique_ptr<BeamRenderer>> create(gpu::Device& device, const Scene& scene,
                                                        const BeamRenderOptions& options);
    ~BeamRenderer();

    // The vertex data (positions, normals) of these meshes changed in the Scene since the last call
    // (deforming objects): re-uploads them. Meshes keep their vertex and index counts.
    Status update_meshes(std::span<const int> meshes);

    // The BT mesh of each mirror/refractor primitive, as built by create (in scene order).
    std::span<const BtMeshInfo> bt_meshes() const;

    // Renders `frame` (an evaluation of the scene given to create) as linear RGBA, row 0 at the top.
    // Errors (InvalidInput): a size the device cannot render; more beams than max_beams; an atlas
    // too small for the beams (the message gives the smallest size that fits).
    Result<ImageF> render(const SceneFrame& frame, int width, int height, BeamFrameStats* stats = nullptr);

    const BeamRenderOptions& options() const;

private:
    struct Impl;
    explicit BeamRenderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
