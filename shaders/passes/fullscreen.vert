#version 450
#extension GL_GOOGLE_include_directive : require
// One triangle over the whole target, at depth 0.5, with no inputs (full-target passes such as the pair
// pipeline's resolve).
void main() {
    const uint i = uint(NLBT_VERTEX_INDEX);
    gl_Position = vec4(i == 1u ? 3.0 : -1.0, i == 2u ? 3.0 : -1.0, 0.5, 1.0);
}
