// Scene records → the shared shading structs (shaders/shared/scene_data.h), for every renderer.
#pragma once

#include <nlbt/scene.hpp>
#include "device/device.hpp"
#include "shared/frame_data.h"
#include "shared/scene_data.h"

namespace nlbt {

glsl::ShadingLight to_shading_light(const WorldLight& light);
uint32_t surface_kind_code(SurfaceKind kind);  // NLBT_KIND_*
// The per-frame uniforms (camera for an image of this aspect, ambient, lights) of every pass that shades.
glsl::FrameData make_frame_data(const SceneFrame& frame, float aspect);
// A scene texture's sampler as every pass samples it: level 0 only, filtered by the mag filter also when minified
// (exactly what the reference does), its wrap modes.
gpu::SamplerDesc sampler_desc_of(const SceneTexture& texture);

}  // namespace nlbt
