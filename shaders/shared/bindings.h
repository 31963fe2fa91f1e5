// The one binding table: slot numbers shared by the C++ passes and the GLSL shaders.
// Vulkan uses them as set 0 bindings; GL as the binding point of the slot's type (UBO, SSBO, texture
// unit), which is why a slot number is used by one resource type only. Slot 15 is GL's push-constant UBO.
#ifndef NLBT_BINDINGS_H
#define NLBT_BINDINGS_H

// Eye pass (passes/eye.*): vertex pulling from storage buffers.
#define NLBT_SLOT_FRAME 0       // uniform: FrameUniforms (camera, lights)
#define NLBT_SLOT_POSITIONS 1   // storage: vec4 positions (object space)
#define NLBT_SLOT_NORMALS 2     // storage: vec4 normals (object space)
#define NLBT_SLOT_TEXCOORDS 3   // storage: vec2 texcoords
#define NLBT_SLOT_DRAWS 4       // storage: DrawData per draw item
#define NLBT_SLOT_MATERIALS 5   // storage: MaterialData per material
#define NLBT_SLOT_BASE_COLOR 6  // sampled texture: the draw's base colour texture (sRGB)
#define NLBT_SLOT_EYE_SHADOW_MAP 7  // sampled texture: the directional light's shadow map (D32Float; eye.glsl)
#define NLBT_SLOT_EYE_CAUSTICS 8    // storage: uint caustic map (shared/caustics.glsl; eye.glsl)
// The environment passes (eye_sky.frag, atlas_sky.frag), which draw no material: the equirectangular environment
// map (RGBA16Float, linear; a black texel when the frame has none), u repeating, v clamped.
#define NLBT_SLOT_ENVIRONMENT 6

// Beam pass (passes/beam.*, passes/beam_bound.vert): the nonlinear rasterizer (§4.2–4.3).
#define NLBT_SLOT_BEAMS 7               // storage: BeamInfo per beam
#define NLBT_SLOT_BEAM_REGIONS 8        // storage: BeamRegion per beam (its triangle in the atlas)
#define NLBT_SLOT_BEAM_TRIANGLES 9      // storage: vec4 world positions, 3 per scene triangle
#define NLBT_SLOT_BEAM_TRIANGLE_IDS 10  // storage: uint id per scene triangle
#define NLBT_SLOT_BEAM_POLYS 11         // storage: BeamPairPoly per (beam, triangle) pair of a draw
#define NLBT_SLOT_BEAM_COUNTERS 12      // storage: uint fragment counters (bounding_px)
#define NLBT_SLOT_BEAM_DIRECTIONS 13    // sampled texture: per atlas texel, mapped bump beams' ray directions (RGBA32F)

// Bump directions (passes/bump_directions.*): normal-mapped mirrors' perturbed rays per atlas texel.
#define NLBT_SLOT_BUMP_BEAMS 7  // storage: BumpBeam per drawn beam (shared/bump.glsl)
#define NLBT_SLOT_NORMAL_MAP 6  // sampled texture: the group's normal map (RGBA8 unorm, the texture's sampler)

// GPU-driven pair pipeline (passes/pair_*): with BEAMS, BEAM_REGIONS, BEAM_TRIANGLES, BEAM_TRIANGLE_IDS,
// BEAM_POLYS (per large pair) and BEAM_COUNTERS (fragments per beam). Numbers repeat only between slots
// that no pipeline of the pipeline uses together.
#define NLBT_SLOT_PAIR_CHUNKS 1  // storage: PairChunk work list of the culling stage
#define NLBT_SLOT_PAIR_LIST 2    // storage: uvec2 (beam, triangle) per kept pair
#define NLBT_SLOT_PAIR_COUNTS 3  // storage: uint counters and dispatch arguments (NLBT_PAIR_*)
#define NLBT_SLOT_PAIR_SMALL 4   // storage: PairHit per tile with a hit
#define NLBT_SLOT_PAIR_LARGE 5   // storage: uvec4 (beam, triangle, box x0|y0<<16, box x1|y1<<16) per large pair
#define NLBT_SLOT_PAIR_DEPTH 14  // storage: uint per atlas texel, the nearest t's bits (atomicMin)
#define NLBT_SLOT_PAIR_WINNER 1  // storage: uint per atlas texel, the nearest hit's triangle (atomicMin)
#define NLBT_SLOT_PAIR_OWNER \
    0                             // storage: uint per atlas texel, the beam whose hit it holds (the one
                                  // storage use of slot 0, FRAME's; they never share a pipeline)
#define NLBT_SLOT_PAIR_EXCLUDE 4  // storage: uint fine→BT candidate lists (NLBT_PAIR_CHUNK_EXCLUDE)
#define NLBT_SLOT_PAIR_TILES 10   // storage: uvec2 (large pair, tile x0 | y0 << 16) per tile

// Compute rasterization of the CPU's small boxes (passes/beam_small.glsl, beam_small_merge.frag;
// BeamDraw::compute_small): with BEAMS, BEAM_REGIONS, BEAM_TRIANGLES, BEAM_TRIANGLE_IDS and the pair pipeline's
// PAIR_DEPTH and PAIR_WINNER.
#define NLBT_SLOT_SMALL_BOXES 5    // storage: uvec4 (beam, triangle | NLBT_PAIR_TRIANGLE_* rule, x0 | y0 << 16, w | h << 8)
#define NLBT_SLOT_SMALL_MASKS 4    // storage: uvec2 per box, the pixels where its ray hit (row-major bits)
#define NLBT_SLOT_SMALL_RECORDS 2  // storage: uvec2 per atlas texel, the nearest compute hit's id + 1 and ±t
#define NLBT_SLOT_SMALL_UVS 3      // storage: uvec2 per atlas texel, its barycentrics' bits

// The passes below reuse storage slots of passes they never share a pipeline with (slots end at 14; each
// number keeps one resource type).
// Mirror composite (passes/eye_mirror.*): mirrors of the eye pass textured from the shaded atlas.
#define NLBT_SLOT_COMPOSITE_COUNTERS 3  // storage: uint counters (x: mirror fragments with no beam)
#define NLBT_SLOT_INDICES 7             // storage: uint indices of the eye pass (vertex pulling by triangle)
#define NLBT_SLOT_MIRROR_DRAWS 8        // storage: MirrorDrawData per draw
#define NLBT_SLOT_FINE_CANDIDATES 9     // storage: uint per-fine-triangle offsets, then candidate BT triangles
#define NLBT_SLOT_BT_VERTICES 10        // storage: vec4 position, vec4 normal per BT vertex (object space)
#define NLBT_SLOT_BT_TRIANGLES 11       // storage: uvec4 BT triangle (absolute vertex indices)
#define NLBT_SLOT_BT_REGIONS 12         // storage: BeamRegion per (mirror draw, BT triangle); p3.w < 0: no beam
#define NLBT_SLOT_ATLAS 13              // sampled texture: the shaded atlas (RGBA32Float, read by texelFetch)
#define NLBT_SLOT_COMPOSITE_BEAMS 14    // storage: ShadeBeam per beam of the frame's tree (the ray-matched lookup)

// Atlas shading (passes/atlas_shade.*): the beam pass's hits → colours (with FRAME, MATERIALS, BASE_COLOR).
#define NLBT_SLOT_SHADE_TRIANGLES 7  // storage: ShadeTriangle per scene triangle of the frame
#define NLBT_SLOT_ATLAS_HITS 13      // sampled texture: the hit target (RGBA32Uint)
#define NLBT_SLOT_SHADE_SHADOW_MAP 4  // sampled texture: the shadow map (as NLBT_SLOT_EYE_SHADOW_MAP)
// ... and of a level with a child level (with MIRROR_DRAWS, FINE_CANDIDATES, BT_VERTICES, BT_TRIANGLES):
#define NLBT_SLOT_CHILD_RANGES 12  // storage: ChildRange per beam of the level shaded
// storage: ShadeBeam per beam of the frame's tree (the rays of the level shaded and of its children: Fresnel weights,
// the ray-matched lookup)
#define NLBT_SLOT_SHADE_BEAMS 1
#define NLBT_SLOT_SHADE_CAUSTICS 2  // storage: uint caustic map (shared/caustics.glsl)
#define NLBT_SLOT_CHILD_BEAMS 3    // storage: ChildBeam, per parent sorted by (draw, BT triangle)
#define NLBT_SLOT_CHILD_ATLAS \
    14  // sampled texture: the child level's shaded atlas (the one sampled use of 14;
        // GL's texture units and Vulkan's per-pipeline layouts keep it apart from
        // PAIR_DEPTH's storage)

// Caustic splat (passes/caustic_splat.frag): light beams' hits → photons in the caustic map (with FRAME, MATERIALS,
// SHADE_TRIANGLES, ATLAS_HITS).
#define NLBT_SLOT_CAUSTIC_BEAMS 1    // storage: BeamInfo per light beam
#define NLBT_SLOT_CAUSTIC_REGIONS 2  // storage: BeamRegion per light beam
#define NLBT_SLOT_CAUSTIC_MAP 3      // storage: uint caustic map, atomically added to
#define NLBT_SLOT_CAUSTIC_SHADOW 4   // sampled texture: the shadow map (what the light reaches before the water)
#define NLBT_SLOT_CAUSTIC_SHARES 8   // storage: vec4 per light beam: transmitted share at its corners, base area

// The eye pass's output into an application's targets (passes/eye_output.frag).
#define NLBT_SLOT_OUTPUT_COLOR 0  // sampled texture: the eye pass's picture (RGBA32Float)
#define NLBT_SLOT_OUTPUT_DEPTH 1  // sampled texture: the eye pass's depth (D32Float)
// The eye pass's own colour target holds alpha 1, and this on the pixels of mirrors and refractors (a float target;
// the output pass and the picture's readback turn it back into 1).
#define NLBT_EYE_ALPHA_MIRROR 2.0

// Per-fragment counters (the beam pass's bounding_px where the GPU counts it) are spread over slots on
// separate 64-byte lines: software rasterizers shade 64x64-pixel tiles on several threads at once, and atomics of
// two threads on one cache line serialise (lavapipe: a third of the beam pass's time with one shared line).
// Counter c's slot for a fragment at pixel xy: its tile's parity in x and y. The CPU sums a counter's slots.
#define NLBT_COUNTER_SLOTS 4u
#define NLBT_COUNTER_STRIDE 16u  // uints from one slot to the next
#define NLBT_COUNTER_INDEX(c, xy) \
    (((c)*NLBT_COUNTER_SLOTS + ((uint((xy).x) >> 6u) & 1u) + 2u * ((uint((xy).y) >> 6u) & 1u)) * NLBT_COUNTER_STRIDE)

#endif
