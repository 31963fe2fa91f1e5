// Atlas shading: the beam pass's hit records → colours, with the shading model the eye pass and Embree use.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"
#include "device/device.hpp"
#include "device/gpu_timer.hpp"
#include "render/eye_pass.hpp"
#include "shared/composite_data.h"

#include <memory>
#include <span>

namespace nlbt {

// The tree level an atlas holds: its beams (texels without a hit show the environment along their rays), and what
// mirrors seen in it show (§4.6): the pictures of the level below, found through the composite's lookup
// (passes/mirror_lookup.glsl). Buffers are the beam renderer's; null child buffers: no level below.
struct AtlasLevel {
    const gpu::Buffer* beams = nullptr;    // BeamInfo per beam (region) of the level
    const gpu::Buffer* regions = nullptr;  // BeamRegion per beam
    uint32_t beam_count = 0;
    // ShadeBeam per beam of the frame's tree (ChildRange::range.z and ChildBeam::p3.z index it): the rays of this
    // level and of the next, for Fresnel weights and the ray-matched lookup.
    const gpu::Buffer* tree_beams = nullptr;
    const gpu::Buffer* mirror_draws = nullptr;     // MirrorDrawData per frame draw
    const gpu::Buffer* fine_candidates = nullptr;  // the fine→BT candidate lists
    const gpu::Buffer* bt_vertices = nullptr;
    const gpu::Buffer* bt_triangles = nullptr;
    const gpu::Buffer* child_ranges = nullptr;  // ChildRange per beam (region) of the level shaded
    const gpu::Buffer* child_beams = nullptr;   // ChildBeam list
    const gpu::Texture* child_atlas = nullptr;  // the child level's shaded atlas (RGBA32Float)
    // Normal-mapped beams' rays per texel (BumpDirectionPass), for the environment they see; null: none.
    const gpu::Texture* directions = nullptr;
    // The shaded level's AtlasLayout: cell side and columns, for texel → region.
    uint32_t cell = 0, columns = 0;
    // Mirror hits without a picture show placeholder_color instead of the diffuse fallback (debugging).
    bool placeholders = false;
    // Refractor hits blend their Fresnel reflection's picture with their refraction's (BeamOptions::fresnel).
    bool fresnel = false;
    // Mirror hits read the child's picture by the ray-matched lookup (BeamOptions::ray_matched).
    bool ray_matched = false;
};

// Deferred: one full-atlas draw per base-colour texture of the scene (and one for untextured materials),
// each shading the texels whose hit lies on a material of its group; texels without a hit show the frame's
// environment along their beam's ray (opaque black by default, as the eye pass and the reference). Hit ids are
// indices into `triangles` + 1.
// A hit on a mirror shows the child beam's picture (AtlasLevel), else, beyond the last level, the mirror's base
// colour shaded as a diffuse surface.
class AtlasShadePass {
public:
    static Result<std::unique_ptr<AtlasShadePass>> create(gpu::Device& device, const Scene& scene);
    ~AtlasShadePass();

    // Shades `hits` (RGBA32Uint, sampled) into `color` (RGBA32Float, same size), using `depth` (D32Float, same
    // size; overwritten) to classify the texels by texture group. Submits without waiting for the GPU.
    // `eye` provides the materials and textures.
    // `mirrors` null: no mirror has a picture.
    Status shade(const EyePass& eye, const SceneFrame& frame, std::span<const glsl::ShadeTriangle> triangles,
                 const gpu::Texture& hits, gpu::Texture& color, gpu::Texture& depth,
                 const AtlasLevel* mirrors = nullptr, gpu::TimerStage timer = {});
    // At most this many shade() calls between begin_frame() calls (one per tree level).
    static constexpr uint32_t kMaxLevels = 8;
    void begin_frame();
    // The texels the shade() calls since begin_frame() found holding a hit, on their way back without a wait: the
    // readback of `count` uint64 query results, which the caller sums (count 0 and no readback where the device has
    // no exact occlusion queries).
    gpu::Readback covered_texels_later(uint32_t& count);

private:
    struct Impl;
    explicit AtlasShadePass(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
