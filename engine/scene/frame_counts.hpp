// What a frame draws, counted once for every renderer's statistics (the public API's, the Embree reference's).
#pragma once

#include <nlbt/scene.hpp>

#include <cstddef>

namespace nlbt {

struct FrameCounts {
    size_t draws = 0, triangles = 0;
    bool default_lights = false;  // the frame uses the engine's default light and some surface is lit by it
};

FrameCounts count_frame(const Scene& scene, const SceneFrame& frame);

}  // namespace nlbt
