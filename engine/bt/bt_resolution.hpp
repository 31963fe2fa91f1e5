// Choosing a BT mesh's resolution from an error bound instead of one fixed count.
#pragma once

#include <nlbt/scene.hpp>
#include "bt/bt_mesh.hpp"
#include "bt/fine_mapping.hpp"
#include "core/error.hpp"

namespace nlbt {

// How far the BT mesh's interpolated vertex normals turn from the fine surface's own normals, over the
// fine vertices (each landed on the BT mesh by the fine-surface map). The fine normal of a vertex is the
// average of the fine normals welded at its position (as build_bt_mesh averages them into its vertices), so
// a crease of the fine mesh — split normals at one position — is measured against the smooth normal the BT
// mesh can represent there, not against either side. The BT normal is the barycentric blend of the landed
// triangle's vertex normals, normalised: the C0 beam's field (S3's cubic only follows the surface closer).
// The beams reflect and refract about these normals, so a mirror's reflected directions err by up to twice
// this angle — and by more: reflection is quadratic in the normal, so blending the vertices' reflected
// directions is not reflecting about the blended normal, and the error of that grows with the normals'
// spread over a BT triangle. On a sphere the shell projection makes the blended normal exact (0°) at any
// BT count, and only the second measure sees that 32 triangles are too few.
//
// The reflection error: at every fine vertex, for parallel light arriving from nine directions spread over
// its hemisphere (0°, 45° and 75° from the fine normal, four azimuths), the angle between the exact mirror
// direction about the fine normal and the C0 beam's direction there — the landed triangle's three vertex
// reflections, clamped above the BT triangle's plane as beam_prepare clamps them (1°), blended by the
// barycentrics — the worst of the nine. View-independent: a camera's rays over one reflector are near
// parallel; this is what the mirror's reflected picture errs by.
struct BtError {
    float max_degrees = 0.0f;
    float mean_degrees = 0.0f;  // area-weighted (a vertex weighs a third of its triangles' area)
    // Area-weighted quantile: this share of the surface is within `quantile_degrees`.
    static constexpr float kQuantile = 0.95f;
    float quantile_degrees = 0.0f;
};

struct BtMeshError {
    BtError normal;      // the blended normal against the fine normal
    BtError reflection;  // the C0 beam's reflected direction against the exact one
};

BtMeshError measure_bt_error(const Primitive& fine, const BtMesh& bt, const FineToBtMap& map);

struct BtResolutionOptions {
    // The bound: the area-weighted 99 % quantile of the reflection error, in degrees. The quantile, not the
    // maximum, so that a handful of fine vertices at a cusp (the teapot's spout tip, a pole) do not drive the
    // whole mesh to full resolution.
    float max_error_degrees = 3.0f;
    int min_triangles = 32;
    // No BT mesh finer than this (nor than the fine mesh): every BT triangle is a beam, and a level's beam
    // count is budgeted. Where the cap stops the search, the result says the bound is not met.
    int max_triangles = 4096;
    BtMeshOptions mesh;
};

struct BtResolution {
    BtMesh mesh;
    FineToBtMap map;
    BtMeshError error;
    int target = 0;          // the count asked of the decimation (the mesh has it or one fewer)
    bool bound_met = false;  // false only where max_triangles (or the fine count) stopped the search
    int builds = 0;          // fine-surface maps made and measured to find it
};

// The coarsest BT mesh that meets the bound, on a ladder of counts rising by 2^(1/4) from min_triangles to
// max_triangles (one decimation pass reads them all, build_bt_mesh_ladder), by bisection: the top rung first
// (where it fails, it is the answer, bound_met false), then halving. The error falls with the count nearly but
// not strictly, so the answer is a rung that meets the bound whose lower neighbour does not. The fine mesh is
// its own BT mesh where it has no more than min_triangles triangles, and is the top rung where it has no more
// than max_triangles. Errors: those of build_bt_mesh and map_fine_to_bt, and options out of range (a bound
// not above 0, counts below 1, min above max).
Result<BtResolution> build_bt_mesh_for_error(const Primitive& fine, const BtResolutionOptions& options = {});

}  // namespace nlbt
