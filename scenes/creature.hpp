// Procedurally deforming meshes of the Fig. 1 scene: a walking four-legged creature, butterflies.
#pragma once

#include <nlbt/scene.hpp>

#include <functional>
#include <vector>

namespace nlbt::samples {

// A tube swept along a spine curve, capped at both ends, inside a Primitive. Its vertices are
// rewritten every frame from the spine and radius the frame's pose gives.
struct Tube {
    uint32_t first_vertex = 0;
    int rings = 0;                          // along the spine
    int segments = 0;                       // around it
    glm::vec3 reference{0.0f, 1.0f, 0.0f};  // the frame's normal leans towards this (never along the spine)
};

// Appends the tube's vertices (rings x segments, then the two cap poles) and triangles.
Tube append_tube(Primitive& mesh, int rings, int segments, glm::vec3 reference);

// Rewrites the tube's positions and normals: spine(s) and radius(s) for s in [0, 1].
void pose_tube(Primitive& mesh, const Tube& tube, const std::function<glm::vec3(float)>& spine,
               const std::function<float(float)>& radius);

struct CreatureRig {
    Tube body, neck, tail;
    Tube legs[4];  // left fore, right fore, left hind, right hind
};

// The creature's mesh in its own frame: +x forward, +y up, hooves on y = 0, about 3 long and
// 3 tall. detail scales every tube's rings and segments (1: a few thousand triangles).
Primitive make_creature(float detail, CreatureRig& rig);
// A walk: legs swing with a lateral-sequence gait and bend at the knee, the body bobs and flexes,
// the neck nods, the tail swings. Every vertex moves; bounds are recomputed.
void pose_creature(Primitive& mesh, const CreatureRig& rig, float t);

struct ButterflyRig {
    Tube body;
    uint32_t wing_first_vertex = 0;
    int wing_span = 0, wing_chord = 0;  // grid of each wing
    float phase = 0.0f, rate = 1.0f;    // wing-flap phase and frequency (Hz)
};

// A butterfly in its own frame: +x forward, +y up, wings spanning z, about 0.6 across.
Primitive make_butterfly(int detail, ButterflyRig& rig);
// Flaps both wings (rotating about the body and bending along the span) and breathes the body.
void pose_butterfly(Primitive& mesh, const ButterflyRig& rig, float t);

// A water surface (the paper's Fig. 9): a square grid on y = 0 displaced by a sum of travelling sine waves, the
// paper's "planar base mesh with procedural, sinusoidal-like vertex motions plus further mesh subdivision".
struct WaterWave {
    glm::vec2 direction{1.0f, 0.0f};  // on the xz plane, unit
    float wavelength = 4.0f, amplitude = 0.05f;
    float speed = 1.0f;  // phase speed, units a second
    float phase = 0.0f;
};
struct WaterRig {
    int cells = 48;      // fine grid cells per side
    int base_every = 3;  // the base grid (the BT mesh, Primitive::bt_indices) takes every base_every-th line
    float half = 10.0f;  // the square spans [-half, half] in x and z
    std::vector<WaterWave> waves;
};
// The grid at rest with texcoords (0..1) and its base grid as bt_indices (cells must be a multiple of base_every);
// counter-clockwise seen from above.
Primitive make_water(const WaterRig& rig);
// Heights and analytic normals at time t; bounds recomputed.
void pose_water(Primitive& mesh, const WaterRig& rig, float t);
// The height of the rig's surface at (x, z) and time t (pose_water's function).
float water_height(const WaterRig& rig, float x, float z, float t);

// A fish: one tube with a tapering body that wags side to side, +x forward, about `length` long.
struct FishRig {
    Tube body;
    float length = 1.0f;
    float phase = 0.0f, rate = 1.5f;  // tail beats a second
    // Its loop under the water (update_mirror_teapot_scene); 0: spread by the fish's index.
    float loop_radius = 0.0f, depth = 0.0f, speed = 0.0f;
};
Primitive make_fish(int detail, float length, FishRig& rig);
void pose_fish(Primitive& mesh, const FishRig& rig, float t);

}  // namespace nlbt::samples
