#version 450
#extension GL_GOOGLE_include_directive : require
// Beam pass, fragment stage, hit target only: see beam_fragment.glsl.
#include "passes/beam_fragment.glsl"
