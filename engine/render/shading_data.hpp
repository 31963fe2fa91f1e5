// Scene records → the shared shading structs (shaders/shared/scene_data.h), for every renderer.
#pragma once

#include <nlbt/scene.hpp>

#include <span>
#include "device/device.hpp"
#include "shared/caustics.glsl"
#include "shared/frame_data.h"
#include "shared/scene_data.h"

namespace nlbt {

glsl::ShadingLight to_shading_light(const WorldLight& light);
uint32_t surface_kind_code(SurfaceKind kind);  // NLBT_KIND_*
// The per-frame uniforms (camera for an image of this aspect, ambient, lights) of every pass that shades.
glsl::FrameData make_frame_data(const SceneFrame& frame, float aspect);

// A directional light's shadow map over the frame (BeamOptions::shadows): an orthographic view along the light fitted
// to the world bounds of every draw, `size` texels a side. light < 0: the frame has no directional light (point and
// spot lights cast no shadows yet).
struct ShadowView {
    int light = -1;  // index into SceneFrame::lights (and FrameData::lights)
    glm::mat4 matrix{1.0f};
    float texel = 0.0f;        // a texel's side in world units
    float depth_range = 0.0f;  // world units from depth 0 to 1
    int size = 0;
};
ShadowView fit_shadow_view(const SceneFrame& frame, int size);
// The light that casts shadows and caustics: the frame's first directional light among those the passes shade with
// (NLBT_MAX_LIGHTS), or -1.
int first_directional_light(const SceneFrame& frame);

// The caustic map's view (shared/caustics.glsl) of directional light `light` over the interfaces whose world bounds
// are given: the window their bounds cover seen along the light, widened by an eighth of its side on every side (light
// refracted sideways lands there), `side` texels a side; slabs along
// the light from the interfaces' top down, each 1/64 of the window's side deep, as many as reach a quarter of the
// window's side past the interfaces' bottom, at most `slabs` (what lies further below is out of the map). No
// interfaces or not a directional light: a view without a light (w = 0).
glsl::CausticView fit_caustic_view(const SceneFrame& frame, int light, std::span<const Aabb> interfaces, int side,
                                   int slabs);
// Fills FrameData's shadow members (none for a view without a light).
void set_shadow(glsl::FrameData& fd, const ShadowView& view);
// A scene texture's sampler as every pass samples it: level 0 only, filtered by the mag filter also when minified
// (exactly what the reference does), its wrap modes.
gpu::SamplerDesc sampler_desc_of(const SceneTexture& texture);

}  // namespace nlbt
