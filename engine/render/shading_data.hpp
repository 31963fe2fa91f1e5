// Scene records → the shared shading structs (shaders/shared/scene_data.h), for every renderer.
#pragma once

#include "scene/scene.hpp"
#include "shared/scene_data.h"

namespace nlbt {

glsl::ShadingLight to_shading_light(const WorldLight& light);
uint32_t surface_kind_code(SurfaceKind kind);  // NLBT_KIND_*

}  // namespace nlbt
