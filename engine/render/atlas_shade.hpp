// Atlas shading: the beam pass's hit records → colours, with the shading model the eye pass and Embree use.
#pragma once

#include "core/error.hpp"
#include "device/device.hpp"
#include "device/gpu_timer.hpp"
#include "render/eye_pass.hpp"
#include "scene/scene.hpp"
#include "shared/composite_data.h"

#include <memory>
#include <span>

namespace nlbt {

// Deferred: one full-atlas draw per base-colour texture of the scene (and one for untextured materials),
// each shading the texels whose hit lies on a material of its group; texels without a hit keep the
// background (opaque black, as the eye pass and the reference). Hit ids are indices into `triangles` + 1.
class AtlasShadePass {
public:
    static Result<std::unique_ptr<AtlasShadePass>> create(gpu::Device& device, const Scene& scene);
    ~AtlasShadePass();

    // Shades `hits` (RGBA32Uint, sampled) into `color` (RGBA32Float, same size), using `depth` (D32Float, same
    // size; overwritten) to classify the texels by texture group. Submits without waiting for the GPU.
    // `eye` provides the materials and textures.
    Status shade(const EyePass& eye, const SceneFrame& frame, std::span<const glsl::ShadeTriangle> triangles,
                 const gpu::Texture& hits, gpu::Texture& color, gpu::Texture& depth, gpu::TimerStage timer = {});
    // The texels the last shade() found holding a hit (waits for it; 0 where the device has no exact occlusion
    // queries).
    uint64_t covered_texels();

private:
    struct Impl;
    explicit AtlasShadePass(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
