// Per-frame uniforms of the eye pass (std140; vec4-aligned members only), shared by C++ and GLSL.
#ifndef NLBT_FRAME_DATA_H
#define NLBT_FRAME_DATA_H

#include "shared/caustics.glsl"
#include "shared/scene_data.h"

NLBT_GLSL_NAMESPACE_BEGIN

struct FrameData {
    mat4 view_projection;
    mat4 inverse_view_projection;  // clip → world: the direction of a pixel's ray (the environment)
    vec4 camera_position;          // xyz
    vec4 ambient;                  // rgb ambient radiance factor (multiplies albedo)
    uvec4 counts;                  // x = number of lights, y = environment (NLBT_ENV_*, shared/environment.glsl)
    ShadingLight lights[NLBT_MAX_LIGHTS];
    // Shadow map of one directional light (passes/shadow_lookup.glsl): world → the map's clip space (x, y in
    // [-1, 1], depth in [0, 1] from the side the light comes from).
    mat4 shadow_matrix;
    vec4 shadow;  // x = the shadowed light's index + 1 (0: no shadows), y = a map texel in world units, z = the map's
                  // side in texels, w = the depth range in world units
    // The caustic map that light beams through refractors filled this frame (BeamOptions::caustics; light.w = 0:
    // none), gathered by passes/caustic_lookup.glsl.
    CausticView caustic;
};

NLBT_GLSL_NAMESPACE_END

#endif
