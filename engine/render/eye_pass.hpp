// The eye pass (the paper's eye beam B0): the scene rasterized from its camera on any device.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"
#include "core/image.hpp"
#include "device/device.hpp"
#include "device/gpu_timer.hpp"
#include "render/shading_data.hpp"

#include <memory>
#include <vector>

namespace nlbt {

struct EyePassStats {
    size_t draws = 0;
    size_t triangles = 0;
    double upload_ms = 0.0;  // per-frame data (draw records, frame uniforms)
    double render_ms = 0.0;  // record + submit + wait
    double readback_ms = 0.0;
};

// What the eye pass needs to texture mirrors from a shaded atlas (the composite of beam_renderer.hpp);
// buffers as described in shared/bindings.h (NLBT_SLOT_MIRROR_DRAWS ... NLBT_SLOT_COMPOSITE_COUNTERS).
struct EyeComposite {
    const gpu::Buffer* mirror_draws = nullptr;  // MirrorDrawData per frame draw
    const gpu::Buffer* fine_candidates = nullptr;
    const gpu::Buffer* bt_vertices = nullptr;
    const gpu::Buffer* bt_triangles = nullptr;
    const gpu::Buffer* bt_regions = nullptr;
    const gpu::Buffer* tree_beams = nullptr;  // ShadeBeam per beam of the frame's tree (BeamRegion::p3.z - 1)
    const gpu::Buffer* counters = nullptr;
    const gpu::Texture* atlas = nullptr;  // RGBA32Float, shaded
    const gpu::Sampler* atlas_sampler = nullptr;
    std::vector<uint8_t> composited;  // per frame draw: 1 = draw it textured from the atlas
};

// Geometry, materials and textures of one Scene on one device. Static data is uploaded once; every
// frame only the per-draw records change, so animated (dynamic) scenes cost one small upload.
class EyePass {
public:
    static Result<std::unique_ptr<EyePass>> create(gpu::Device& device, const Scene& scene);
    ~EyePass();

    // Renders `frame` (an evaluation of the same scene) into a linear RGBA float image, row 0 at the top.
    // With a composite, the draws it marks are textured from its atlas. `timer`: GPU time of the draws.
    Result<ImageF> render(const SceneFrame& frame, int width, int height, EyePassStats* stats = nullptr,
                          const EyeComposite* composite = nullptr, gpu::TimerStage timer = {});

    // The same in two steps: draw records and submits the frame into the pass's own targets without waiting;
    // read_image then reads the picture back (a wait), or output copies it into other targets (an application's).
    Status draw(const SceneFrame& frame, int width, int height, EyePassStats* stats = nullptr,
                const EyeComposite* composite = nullptr, gpu::TimerStage timer = {});
    ImageF read_image() const;
    // The last drawn picture (linear RGBA) into `color` (any colour format: an sRGB one encodes) and its depth into
    // `depth` (D32Float; nullptr: none), both of the frame's size; reverse_depth writes 1 - depth (the picture of a
    // reverse-Z projection, drawn as its forward twin). reflections_only: the colour of mirror and refractor pixels
    // with alpha 1, (0, 0, 0, 0) elsewhere. Submitted, no wait.
    Status output(gpu::Texture& color, gpu::Texture* depth, bool reverse_depth, bool reflections_only = false);

    // Shadows of the frame's first directional light (BeamOptions::shadows): `size` texels a side, 0 for none.
    void set_shadows(int size);
    // Renders the frame's shadow map (nothing without shadows or a directional light); every pass that shades this
    // frame (draw, the atlas shading) then reads it. Call once a frame, before them. Submitted, no wait.
    Status draw_shadow_map(const SceneFrame& frame);
    // The view draw_shadow_map fitted (light < 0: no shadows this frame) and its map (a white texel without one).
    const ShadowView& shadow_view() const;
    const gpu::Texture& shadow_map() const;
    const gpu::Sampler& shadow_sampler() const;
    // The caustic map of this frame (BeamOptions::caustics: light beams' photons, engine/render/caustic_pass), read
    // by every pass that shades it; a view without a light (light.w = 0) and null: none. The buffer must outlive the
    // frames drawn with it. caustic_map() is a zero buffer without one.
    void set_caustics(const glsl::CausticView& view, const gpu::Buffer* map);
    const glsl::CausticView& caustic_view() const;
    const gpu::Buffer& caustic_map() const;

    // The vertex positions and normals of this mesh changed in the Scene (a deforming object): re-uploads
    // them. Vertex and index counts must not change.
    Status update_mesh(int mesh);

    // Shared with the passes that shade the same scene (the atlas shading): MaterialData per material
    // (flags.y: base-colour texture + 1, or 0), and each SceneTexture's texture and sampler.
    const gpu::Buffer& materials() const;
    const gpu::Texture& texture(int scene_texture) const;  // -1: a white texel
    const gpu::Sampler& sampler(int scene_texture) const;
    // The scene's environment map (Environment::Map; a black texel without one) and its sampler (linear, u
    // repeating, v clamped), for the passes that draw the environment (NLBT_SLOT_ENVIRONMENT).
    const gpu::Texture& environment_map() const;
    const gpu::Sampler& environment_sampler() const;

private:
    struct Impl;
    explicit EyePass(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
