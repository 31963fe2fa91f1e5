// Evaluates a scene at time t: animation sampling, world transforms, the camera, the lights.
#pragma once

#include "core/error.hpp"
#include "scene/scene.hpp"

namespace nlbt {

struct EvaluateOptions {
    float time = 0.0f;  // seconds; animations are sampled here (clamped to each channel's key range)
    float aspect = 1.0f;  // of the output, used to frame a default camera
};

// Samples one animation channel at time t (linear / step / cubic spline; rotations by slerp).
glm::vec4 sample_channel(const AnimationChannel& channel, float t);

// The scene must have passed validate_scene. The first camera found in depth-first order of the
// default scene's roots is used; without one a default camera frames the scene's bounds
// (SceneFrame::camera.is_default). Without lights a default directional light is placed
// (SceneFrame::default_lights).
SceneFrame evaluate_scene(const Scene& scene, const EvaluateOptions& options);

}  // namespace nlbt
