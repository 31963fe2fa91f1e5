#version 450
#extension GL_GOOGLE_include_directive : require
// The environment behind the eye pass's draws: one triangle over the target at the far plane (depth 1), passing
// its clip position on, so that the fragment stage finds its pixel's ray through the inverse view-projection
// whatever the API's window conventions.
layout(location = 0) out vec2 v_clip;

void main() {
    const uint i = uint(NLBT_VERTEX_INDEX);
    v_clip = vec2(i == 1u ? 3.0 : -1.0, i == 2u ? 3.0 : -1.0);
    gl_Position = vec4(v_clip, 1.0, 1.0);
}
