#version 450
#extension GL_GOOGLE_include_directive : require
// Beam pass, fragment stage with the RGBA32Float colour target: see beam_fragment.glsl.
#define NLBT_BEAM_COLOR_TARGET 1
#include "passes/beam_fragment.glsl"
