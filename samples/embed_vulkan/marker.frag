#version 450
layout(push_constant) uniform Push {
    mat4 clip_from_object;
    vec4 colour;  // linear; the sRGB target encodes it
} push;
layout(location = 0) out vec4 out_colour;
void main() {
    out_colour = push.colour;
}
