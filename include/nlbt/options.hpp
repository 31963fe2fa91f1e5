// Options of the beam renderer: how beams are parameterized, bounded, rasterized and budgeted.
// Plain values with defaults; validate(BeamOptions) (and every renderer's creation) names the field that is wrong.
#pragma once

#include <nlbt/result.hpp>

#include <cstddef>
#include <optional>

namespace nlbt {

// How a beam's rays vary over its base triangle (§4.1): C0 interpolates the corner directions linearly, S3 is the
// smooth cubic parameterization; Bump perturbs them by a bump map (not in the mirror renderer yet).
enum class Parameterization { C0, S3, Bump };

// The bounding polygon of a (beam, scene triangle) pair (§4.3): Paper is Table 2 as published (+ Eq. 4 for bump
// beams); Hou is its general case alone (Hou et al. 2006 for C0); Full is the whole base triangle; Tight intersects
// transfer hulls on several affine planes (this project's, conservative like the others).
enum class Bounds { Paper = 0, Hou = 1, Full = 2, Tight = 3 };

// Where the vertex stage gets each pair's bounding polygon.
enum class BoundSource {
    PerVertex,   // each of a pair's 21 fan vertices computes the bound: one pass, no buffer
    GpuPrepass,  // a vertex-only pass computes it once per pair and stores the polygon; the fan only reads it
    Cpu,         // the CPU runs the same shared code and uploads the polygons
    // The CPU computes the polygons as Cpu does, then uploads for each pair one triangle in atlas pixels that
    // holds its polygon grown by the margin: 3 vertices instead of 21 and a simple vertex shader, for about twice
    // the fragments. For software rasterizers, whose vertex stage runs on one thread.
    CpuTriangle,
};

struct BeamOptions {
    Parameterization parameterization = Parameterization::S3;
    // How each (beam, triangle) pair is bounded. Default: the fastest conservative one.
    Bounds bounding = Bounds::Tight;
    // BT triangles per mirror/refractor primitive. Unset (the default): chosen per primitive, once, from the
    // reflection error its BT mesh makes (95 % of the surface, seen from every side,
    // reflects within bt_error_degrees of the fine surface's mirror direction), at most bt_max_triangles; see
    // BeamFrameStats::bt_meshes for what was chosen. Set: exactly this many (the decimation's target), at least 1.
    // Either way a primitive with no more fine triangles serves as its own BT mesh.
    std::optional<int> bt_triangles;
    float bt_error_degrees = 2.0f;
    int bt_max_triangles = 2048;  // the paper's teapot count
    int atlas_size = 1024;        // texels, square; one atlas per tree level
    // More beams than this in one frame is an error (the tree can grow large with the BT count).
    // Levels of the beam tree: 1 is one bounce (a mirror seen in a mirror shows the fallback), 2 shows it.
    int max_depth = 2;
    static constexpr int kMaxDepth = 8;
    // More beams than this in one level of the tree is an error (the count can grow exponentially with depth).
    size_t max_beams = 16384;
    // How a mirror or refractor point reads the picture of the beam that carries it (the composite, and every level's
    // shading of the mirrors it sees). On (the default): where that beam's ray sees what the exact secondary ray
    // (reflected or refracted about the fine surface's normal) sees, found from the picture's own depth — the BT
    // mesh's interpolated directions then cost parallax instead of an angular error. Off: at the point's own
    // barycentrics on its BT triangle, as the paper does (§4.4).
    bool ray_matched = true;
    // Mirrors beyond the last level show placeholder_color instead of their base colour (debugging).
    bool placeholders = false;
    // Refractors both reflect and refract, blended per pixel by Schlick's Fresnel term (the Embree reference alike,
    // ReferenceOptions::fresnel): each refractor BT triangle spawns two beams. Off: pure refractors.
    bool fresnel = false;
    // Shadows of the frame's first directional light on every diffuse surface, in the eye pass and in every beam
    // level's shading alike: a shadow map of shadow_map_size texels a side fitted to the frame's draws, every
    // surface occluding from either side (mirrors and refractors too, as the reference's shadow rays:
    // ReferenceOptions::shadows). Point and spot lights cast no shadows yet.
    bool shadows = false;
    int shadow_map_size = 2048;
    // Light through refractors (caustics, and the shadows cast through them: the paper's Fig. 9c/d): beams from the
    // first directional light through every refractor's BT mesh, rendered by the same nonlinear rasterizer, their
    // hits splatted as photons into a caustic map of caustic_map_size texels a side over the refractors seen along
    // the light, which every diffuse surface gathers (the Embree reference's photons alike, ReferenceOptions::
    // caustics). Needs shadows (the refractor blocks the light's straight path). One interface deep.
    bool caustics = false;
    int caustic_map_size = 512;
    // Where the bounding polygons are computed. Unset: on the CPU (all cores) for software rasterizers, whose
    // vertex stage runs on one thread and is ~10x slower per pair than a CPU core, drawn as one enclosing
    // triangle a pair (CpuTriangle: 3 vertices instead of 21); else the GPU pre-pass (BeamPass's default).
    std::optional<BoundSource> bound_source;
    // How beams are rasterized: the GPU-driven pair pipeline (culling, bounds and rasterization of small
    // projections in compute, no CPU wait inside the frame), or fan polygons through the hardware rasterizer
    // (bounds from bound_source, triangles culled on the CPU). Auto: the hardware
    // path for now — on lavapipe the pair pipeline is slower at the small scale (docs/PERFORMANCE.md in the source
    // tree), and it has not yet run on a hardware GPU.
    enum class Raster { Auto, PairPipeline, Hardware };
    Raster raster = Raster::Auto;
    // `tight` may use the quick bound for small projections (the pair pipeline, and the CPU bound sources).
    bool quick_bound = true;
    // The hardware path with enclosing triangles (BoundSource::CpuTriangle): pairs whose quick bound spans a few
    // pixels are rasterized in compute (each pixel's ray tested as the fragment stage tests it) instead of as one
    // triangle each, whose setup runs on one thread on software rasterizers; off: every pair a triangle.
    bool compute_small = true;
    // Geometry LOD (§4.7.2): every scene primitive gets a chain of simplified index buffers, and
    // each (beam, object) pair draws the coarsest level whose geometric error, scaled by the texels per world unit
    // of the object's bounding box projected onto the beam, is within lod_error_px texels of the beam's atlas
    // region. A beam's own reflector is always drawn in full (its rays start on it). Off: full detail everywhere,
    // as the paper's timings.
    bool lod = false;
    float lod_error_px = 1.0f;
    // Bump-mapped mirrors (§4.3.2): the paper bounds each beam's perturbed rays by one angle δ over its whole BT
    // triangle, which grows the bounds fast (whole bases from δ ≈ 10° in a room-sized scene). Split on: a beam is
    // cut into sub-beams (k x k per BT triangle, k up to 16, legs of at least 3 atlas texels), each the C0 beam
    // of the least-squares linear field of its texels' perturbed rays, k the coarsest whose rays stay within
    // bump_split_degrees of that field over every texel (measured each frame) — overdraw that grows slowly with δ.
    // Off: the paper's one δ per beam.
    bool bump_split = true;
    float bump_split_degrees = 1.75f;
};

// Checks every field; the message names the field and its value ("bt_triangles 0: ...").
Status validate(const BeamOptions& options);

}  // namespace nlbt
