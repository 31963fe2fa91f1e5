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

#include <nlbt/options.hpp>
#include <nlbt/stats.hpp>
#include "core/image.hpp"
#include "device/device.hpp"
#include "render/frame_readbacks.hpp"
#include "scene/lod.hpp"
#include "shared/caustics.glsl"

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace nlbt {

// The bound source `options` resolves to on `device`.
BoundSource resolved_bound_source(const BeamOptions& options, const gpu::Device& device);

// Where render_to puts the picture: an application's colour target (any colour format) and optionally its depth
// (D32Float), which gets 1 - depth when reverse_depth (a reverse-Z projection, drawn as its forward twin).
struct BeamOutput {
    gpu::Texture* color = nullptr;
    gpu::Texture* depth = nullptr;
    bool reverse_depth = false;
    bool reflections_only = false;  // EyePass::output's: the mirrors' and refractors' pixels alone, alpha the mask
};

class BeamRenderer {
public:
    // Uploads the scene and builds the BT meshes and fine→BT maps of its mirrors. Errors: bad options,
    // mirror meshes that cannot be simplified, device failures.
    static Result<std::unique_ptr<BeamRenderer>> create(gpu::Device& device, const Scene& scene,
                                                        const BeamOptions& options);
    ~BeamRenderer();

    // The vertex data (positions, normals) of these meshes changed in the Scene since the last call
    // (deforming objects): re-uploads them. Meshes keep their vertex and index counts.
    Status update_meshes(std::span<const int> meshes);

    // The BT mesh of each mirror/refractor primitive, as built by create (in scene order).
    std::span<const BtMeshInfo> bt_meshes() const;

    // The last frame's caustic map (BeamOptions::caustics) and its view (light.w = 0: none), read back — a wait for
    // the GPU, for tests and tools comparing it with the photon reference's.
    Result<std::vector<uint32_t>> read_caustic_map(glsl::CausticView& view) const;

    // Renders `frame` (an evaluation of the scene given to create) as linear RGBA, row 0 at the top.
    // Errors (InvalidInput): a size the device cannot render; more beams than max_beams; an atlas
    // too small for the beams (the message gives the smallest size that fits).
    Result<ImageF> render(const SceneFrame& frame, int width, int height, BeamFrameStats* stats = nullptr);

    // The same frame recorded and submitted without any CPU wait, its picture (linear RGBA) and depth going into
    // `output`'s targets (an application's, of the frame's size) instead of a CPU image. The statistics the GPU
    // counts (fragments, covered texels, unmapped pixels, GPU times) are left in `pending`, to be applied to `stats`
    // frames later (FrameReadbacks::finish). Errors as render(), and Raster::PairPipeline (it waits for its list
    // sizes).
    Status render_to(const SceneFrame& frame, int width, int height, const BeamOutput& output, BeamFrameStats& stats,
                     FrameReadbacks& pending);

    const BeamOptions& options() const;

private:
    struct Impl;
    explicit BeamRenderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
