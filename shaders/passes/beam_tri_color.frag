#version 450
#extension GL_GOOGLE_include_directive : require
// Beam pass, fragment stage after beam_tri.vert (the scene triangle in flat inputs), with the colour target.
#define NLBT_BEAM_FLAT_TRIANGLE 1
#define NLBT_BEAM_COLOR_TARGET 1
#include "passes/beam_fragment.glsl"
