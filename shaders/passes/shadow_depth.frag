#version 450
// The shadow map (EyePass::draw_shadow_map): depth only, written by the rasterizer. The inputs are eye.vert's
// outputs, declared so that the interfaces match; nothing reads them.
layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;

void main() {}
