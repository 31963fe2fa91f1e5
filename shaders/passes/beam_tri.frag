#version 450
#extension GL_GOOGLE_include_directive : require
// Beam pass, fragment stage after beam_tri.vert (the scene triangle in flat inputs), hit target only.
#define NLBT_BEAM_FLAT_TRIANGLE 1
#include "passes/beam_fragment.glsl"
