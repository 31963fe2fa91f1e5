#version 450
#extension GL_GOOGLE_include_directive : require
// Beam pass, vertex stage that computes each pair's polygon in every fan vertex: see beam_vertex.glsl.
#define NLBT_BEAM_INLINE_BOUND 1
#include "passes/beam_vertex.glsl"
