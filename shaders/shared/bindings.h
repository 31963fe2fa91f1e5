// The one binding table: slot numbers shared by the C++ passes and the GLSL shaders.
// Vulkan uses them as set 0 bindings; GL as the binding point of the slot's type (UBO, SSBO, texture
// unit), which is why a slot number is used by one resource type only. Slot 15 is GL's push-constant UBO.
#ifndef NLBT_BINDINGS_H
#define NLBT_BINDINGS_H

// Eye pass (passes/eye.*): vertex pulling from storage buffers.
#define NLBT_SLOT_FRAME 0        // uniform: FrameUniforms (camera, lights)
#define NLBT_SLOT_POSITIONS 1    // storage: vec4 positions (object space)
#define NLBT_SLOT_NORMALS 2      // storage: vec4 normals (object space)
#define NLBT_SLOT_TEXCOORDS 3    // storage: vec2 texcoords
#define NLBT_SLOT_DRAWS 4        // storage: DrawData per draw item
#define NLBT_SLOT_MATERIALS 5    // storage: MaterialData per material
#define NLBT_SLOT_BASE_COLOR 6   // sampled texture: the draw's base colour texture (sRGB)

// Beam pass (passes/beam.*, passes/beam_bound.vert): the nonlinear rasterizer (§4.2–4.3).
#define NLBT_SLOT_BEAMS 7                // storage: BeamInfo per beam
#define NLBT_SLOT_BEAM_REGIONS 8         // storage: BeamRegion per beam (its triangle in the atlas)
#define NLBT_SLOT_BEAM_TRIANGLES 9       // storage: vec4 world positions, 3 per scene triangle
#define NLBT_SLOT_BEAM_TRIANGLE_IDS 10   // storage: uint id per scene triangle
#define NLBT_SLOT_BEAM_POLYS 11          // storage: BeamPairPoly per (beam, triangle) pair of a draw
#define NLBT_SLOT_BEAM_COUNTERS 12       // storage: uint fragment counters (bounding_px)

#endif
