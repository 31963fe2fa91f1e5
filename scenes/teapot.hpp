// The Newell (Utah) teapot: its 32 Bézier patches, tessellated into one welded, smooth-shaded mesh.
#pragma once

#include <nlbt/scene.hpp>

#include <array>

namespace nlbt {

// The four parts of the teapot. Vertices are welded within a part only: the handle's lower end
// touches the body at one control point, and merging there would make a non-manifold vertex.
enum class TeapotPart { Body, Handle, Spout, Lid };

struct TeapotPatch {
    std::array<glm::vec3, 16> points;  // row-major 4x4, rows along the profile; y up
    TeapotPart part = TeapotPart::Body;
};

// The 32 patches of third_party/newell_teapot, turned to y up (the data is z up): the spout points
// to +x, the handle to -x, the bottom rests on y = 0 and the lid's knob reaches y = 3.15.
// Every patch is oriented so that dP/du x dP/dv (u along a row, v down the rows) points outward.
const std::array<TeapotPatch, 32>& teapot_patches();

// Tessellates every patch into segments x segments quads (segments >= 2: with one segment the handle's
// and the spout's halves would be flat and coincide), welds vertices shared by
// patches of one part, drops the triangles that collapse at the lid's and the bottom's poles, and
// gives every vertex the unit outward normal of the surface (averaged over the patches meeting
// there; at a pole, where dP/du vanishes, the normal is taken a hair inside the patch).
// Counts for n = segments: 32 n^2 + 4 n + 2 vertices, 64 n^2 - 8 n triangles. Boundaries: the
// rim's inner edge, the lid's edge and both ends of the handle and of the spout (16 n edges); every
// other edge has exactly two triangles. No texcoords; material -1. triangle_parts, when given, gets
// the part of every triangle.
Primitive tessellate_teapot(int segments_per_patch, std::vector<TeapotPart>* triangle_parts = nullptr);

}  // namespace nlbt
