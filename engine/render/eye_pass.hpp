// The eye pass (the paper's eye beam B0): the scene rasterized from its camera on any device.
#pragma once

#include "core/error.hpp"
#include "core/image.hpp"
#include "device/device.hpp"
#include "scene/scene.hpp"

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

// Geometry, materials and textures of one Scene on one device. Static data is uploaded once; every
// frame only the per-draw records change, so animated (dynamic) scenes cost one small upload.
class EyePass {
public:
    static Result<std::unique_ptr<EyePass>> create(gpu::Device& device, const Scene& scene);
    ~EyePass();

    // Renders `frame` (an evaluation of the same scene) into a linear RGBA float image, row 0 at the top.
    Result<ImageF> render(const SceneFrame& frame, int width, int height, EyePassStats* stats = nullptr);

private:
    struct Impl;
    explicit EyePass(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt
