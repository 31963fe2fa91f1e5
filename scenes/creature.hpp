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

}  // namespace nlbt::samples
