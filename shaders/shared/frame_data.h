// Per-frame uniforms of the eye pass (std140; vec4-aligned members only), shared by C++ and GLSL.
#ifndef NLBT_FRAME_DATA_H
#define NLBT_FRAME_DATA_H

#include "shared/scene_data.h"

NLBT_GLSL_NAMESPACE_BEGIN

struct FrameData {
    mat4 view_projection;
    mat4 inverse_view_projection;  // clip → world: the direction of a pixel's ray (the environment)
    vec4 camera_position;          // xyz
    vec4 ambient;                  // rgb ambient radiance factor (multiplies albedo)
    uvec4 counts;                  // x = number of lights, y = environment (NLBT_ENV_*, shared/environment.glsl)
    ShadingLight lights[NLBT_MAX_LIGHTS];
};

NLBT_GLSL_NAMESPACE_END

#endif
