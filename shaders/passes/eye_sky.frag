#version 450
#extension GL_GOOGLE_include_directive : require
// The environment where no draw wrote depth (the depth test LESS_EQUAL at the far plane): environment_radiance of
// the pixel's camera ray, as the reference's camera rays that hit nothing.
#include "shared/bindings.h"
#include "shared/environment.glsl"
#include "shared/frame_data.h"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(NLBT_SET_BINDING(NLBT_SLOT_ENVIRONMENT)) uniform sampler2D environment_map;

vec3 environment(vec3 dir) {
    if (frame.counts.y == NLBT_ENV_MAP) return textureLod(environment_map, environment_map_uv(dir), 0.0).rgb;
    return environment_radiance(frame.counts.y, dir);
}

layout(location = 0) in vec2 v_clip;
layout(location = 0) out vec4 out_color;

void main() {
    // Two points of the ray at depths 0 and 0.5 (finite with an infinite far plane, where depth 1 is not).
    const vec4 near = frame.inverse_view_projection * vec4(v_clip, 0.0, 1.0);
    const vec4 far = frame.inverse_view_projection * vec4(v_clip, 0.5, 1.0);
    const vec3 dir = far.xyz / far.w - near.xyz / near.w;
    out_color = vec4(environment(dir), 1.0);
}
