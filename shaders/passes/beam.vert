#version 450
#extension GL_GOOGLE_include_directive : require
// Beam pass, vertex stage fed by stored polygons (GPU prepass or CPU): see beam_vertex.glsl.
#include "passes/beam_vertex.glsl"
