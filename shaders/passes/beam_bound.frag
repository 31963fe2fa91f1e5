#version 450
// Beam pass prepass: never runs (the prepass rasterizes nothing); the pipeline needs a fragment stage.
layout(location = 0) out uvec4 out_hit;
void main() { out_hit = uvec4(0u); }
