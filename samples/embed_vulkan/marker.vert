#version 450
// The engine's own marker objects: positions in a vertex buffer, one matrix and colour per draw.
layout(location = 0) in vec3 position;
layout(push_constant) uniform Push {
    mat4 clip_from_object;  // Vulkan's clip convention (y down, depth in [0, 1]), as nlbt's
    vec4 colour;
} push;
void main() {
    gl_Position = push.clip_from_object * vec4(position, 1.0);
}
