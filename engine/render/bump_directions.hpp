// Bump directions: the perturbed rays of normal-mapped mirrors' beams (§4.3.2), one texel at a time, into a direction
// atlas that the beam pass reads (BeamDraw::directions) for beams flagged NLBT_BEAM_FLAG_MAPPED.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"
#include "device/device.hpp"
#include "device/gpu_timer.hpp"
#include "shared/bump.glsl"

#include <memory>
#include <span>
#include <vector>

namespace nlbt {

class BumpDirectionPass {
public:
    // The scene's normal textures are uploaded on first use (RGBA8 unorm, the texture's own sampler, level 0).
    static Result<std::unique_ptr<BumpDirectionPass>> create(gpu::Device& device, const Scene& scene);
    ~BumpDirectionPass();

    // Clears `directions` (RGBA32Float, the level's atlas size) and writes, for every texel of each beam's atlas
    // triangle, the ray the beam pass casts there. normal_texture[i]: beam i's scene texture (its material's normal
    // texture). Errors: a texture index out of range, sizes that differ.
    Status render(std::span<const glsl::BumpBeam> beams, std::span<const int> normal_texture, gpu::Texture& directions,
                  gpu::TimerStage timer = {});

private:
    struct Impl;
    explicit BumpDirectionPass(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
