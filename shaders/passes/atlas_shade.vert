#version 450
#extension GL_GOOGLE_include_directive : require
// Atlas shading: one triangle over the whole atlas (the fragment stage reads each texel's hit).
void main() {
    const uint i = uint(NLBT_VERTEX_INDEX);
    gl_Position = vec4(i == 1u ? 3.0 : -1.0, i == 2u ? 3.0 : -1.0, 0.5, 1.0);
}
