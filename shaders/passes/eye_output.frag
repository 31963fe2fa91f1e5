#version 450
#extension GL_GOOGLE_include_directive : require
// The eye pass's picture and depth copied into an application's colour and depth targets, pixel for pixel (the
// targets' formats convert: an sRGB target encodes). push.x = 1: the frame's projection is reverse-Z, drawn as its
// forward twin (z' = w - z), so the application's depth is 1 - the twin's. push.y = 1: reflections only — the
// radiance of the mirror and refractor pixels with alpha 1, (0, 0, 0, 0) elsewhere (alpha is the mask).
#include "shared/bindings.h"

layout(NLBT_SET_BINDING(NLBT_SLOT_OUTPUT_COLOR)) uniform sampler2D eye_color;
layout(NLBT_SET_BINDING(NLBT_SLOT_OUTPUT_DEPTH)) uniform sampler2D eye_depth;
NLBT_PUSH_CONSTANTS Push { uvec4 flags; } push;

layout(location = 0) out vec4 out_color;

void main() {
    const ivec2 p = ivec2(gl_FragCoord.xy);
    const vec4 c = texelFetch(eye_color, p, 0);
    const bool mirror = c.a > 0.5 * (1.0 + NLBT_EYE_ALPHA_MIRROR);
    out_color = push.flags.y != 0u ? (mirror ? vec4(c.rgb, 1.0) : vec4(0.0)) : vec4(c.rgb, 1.0);
    const float depth = texelFetch(eye_depth, p, 0).r;
    gl_FragDepth = push.flags.x != 0u ? 1.0 - depth : depth;
}
