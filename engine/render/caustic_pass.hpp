// Caustics (BeamOptions::caustics; the paper's §5 two-pass method): the light beams' photons splatted into the caustic
// map that every pass shading the frame gathers (shared/caustics.glsl).
#pragma once

#include "core/error.hpp"
#include "device/device.hpp"
#include "render/eye_pass.hpp"
#include "shared/caustics.glsl"
#include "shared/composite_data.h"

#include <memory>
#include <span>

namespace nlbt {

// The light beams of one frame as the splat reads them: their rendered hits, beams and regions by region index,
// and per beam the transmitted share at its base corners (xyz) and its base's area across the light (w).
struct LightBeams {
    const gpu::Texture* hits = nullptr;         // the light beams' hit target (RGBA32Uint)
    gpu::Texture* scratch = nullptr;            // an RGBA32Float target of the atlas's size the pass may overwrite
    const gpu::Buffer* beams = nullptr;         // BeamInfo per light beam
    const gpu::Buffer* regions = nullptr;       // BeamRegion per light beam
    const gpu::Buffer* shares = nullptr;        // vec4 per light beam
    uint32_t count = 0, cell = 0, columns = 0;  // beams; the atlas layout's cell side and columns
    // Texel centres a region owns (the beam pass's rule), for regions above and below their cell's diagonal.
    uint32_t owned[2] = {0, 0};
};

class CausticPass {
public:
    static Result<std::unique_ptr<CausticPass>> create(gpu::Device& device);
    ~CausticPass();

    // Clears the map (sized for `view`) and splats one photon per owned light-atlas texel whose ray met a diffuse
    // surface; hands the map to `eye` for the frame's shading. Submitted, no wait.
    Status splat(EyePass& eye, const SceneFrame& frame, const glsl::CausticView& view,
                 std::span<const glsl::ShadeTriangle> triangles, const LightBeams& light);
    // The map (uint per texel and slab, NLBT_CAUSTIC_SCALE per unit of power), for tests and readbacks.
    const gpu::Buffer* map() const;

private:
    struct Impl;
    explicit CausticPass(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
