// The beam tree (§4.5–4.7): which beams a frame needs, their vertex directions, atlas regions and culled draws.
#pragma once

#include <nlbt/scene.hpp>
#include "bt/atlas.hpp"
#include "bt/bt_mesh.hpp"
#include "core/error.hpp"

#include "shared/beam_types.h"
#include "shared/caustics.glsl"

#include <nlbt/options.hpp>

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace nlbt {

// A reflector or refractor of the frame: one draw and its BT mesh, in that draw's object space (the
// tree moves it to world space with the draw's world and normal matrices every frame, so a static BT
// mesh is built once and a procedural one may be rebuilt per frame).
struct BeamInterface {
    int draw = -1;                           // index into SceneFrame::draws
    const BtMesh* bt_mesh = nullptr;         // not owned; read during build_beam_tree only
    SurfaceKind kind = SurfaceKind::Mirror;  // Mirror or Refractor
    float ior = 1.5f;                        // refractors: the material's index of refraction
    // A normal-mapped mirror (bt/bt_bump.hpp): per BT triangle the perturbation angle δ, radians. Its beams with
    // δ > 0 become bump beams whose directions the renderer's direction atlas gives (NLBT_BEAM_MAPPED); null: smooth.
    const std::vector<float>* bump_delta = nullptr;
};

// Every draw whose material is a Mirror or a Refractor, with the BT mesh bt_mesh_of(mesh, primitive)
// gives for it. Error (InvalidInput) when it gives none for one of them, naming the node and mesh.
Result<std::vector<BeamInterface>> find_beam_interfaces(
    const Scene& scene, const SceneFrame& frame,
    const std::function<const BtMesh*(int mesh, int primitive)>& bt_mesh_of);

// How a BT vertex of level ≥ 2 combines the directions that the parents of one connected group give it (§4.5).
enum class DirectionBlend {
    // The rays that really pass through the vertex: those of the parents whose base holds its projection, averaged
    // by Eq. 5's τ among themselves (total internal reflection decided by them too); the paper's Eq. 5 where no
    // parent holds it. Then, per parent, its children's vertex directions are fitted (least squares, a ridge towards
    // those) to the exact scattering of 36 of its rays where they land on its children (beam_children.cpp,
    // fit_directions): a child's far corners are often reached by no ray at all. Measured on a glass sphere's exit
    // beams: mean error 4.2° (13.5° without the fit; 35.7° with Eq5, whose extrapolated parents refract the wrong way
    // or reflect totally), see tests/mirror/multi_bounce_test.cpp.
    Covering,
    // The paper's Eq. 5: every parent of the group weighted by τ, the projected area of the triangle on its base,
    // reflected and refracted directions kept apart.
    Eq5,
};

struct BeamTreeOptions {
    // Tree levels below the eye beam: 1 is one bounce. Every level is built the same way (levels ≥ 2
    // project onto nonlinear parents and blend directions by Eq. 5).
    int max_depth = 1;
    Parameterization parameterization = Parameterization::C0;  // of level 1
    // Of levels ≥ 2. C0 by default: S3's PN control directions (App. B.1) suit the nearly parallel rays a reflector
    // sends from the eye, but a level-2 beam's vertex directions can differ by tens of degrees, and S3's interior
    // then leaves the true field by up to 100° where C0 stays within 10° (tests/mirror/multi_bounce_test.cpp).
    Parameterization deep_parameterization = Parameterization::C0;
    DirectionBlend blend = DirectionBlend::Covering;
    // A refractor's BT triangle spawns two children: its refraction, and a Fresnel reflection (TreeBeam::
    // fresnel_reflection) that the renderer blends with it by Schlick's term. Off: refractors refract only (total
    // internal reflection aside).
    bool fresnel = false;
    float bump_delta = 0.0f;  // Bump: the largest perturbation angle δ, radians (the paper caps it at 30°)
    float bump_frequency = 1.0f;
    float bump_phase = 0.0f;
    // More beams than this in one level is an error (the count can grow exponentially with depth, §4.6).
    size_t max_beams_per_level = 4096;
    AtlasOptions atlas;  // one atlas of this size per level, one region per beam of the level
    // A tree of light beams (caustics): level 1 from this directional light's view (shared/caustics.glsl: its
    // window is the frustum, rays along its direction) instead of the camera. Null: the camera's eye beam.
    const glsl::CausticView* light = nullptr;
    float aspect = 1.0f;  // width / height of the output: the eye beam's frustum
};

// One beam. Its base is a BT triangle in world space; its parent is a beam of the level above (or the
// eye beam, the pinhole camera).
struct TreeBeam {
    glsl::Beam beam;      // base = the BT triangle's world vertices, dirs (lengths: below), normals = BT normals
    glsl::BeamInfo info;  // glsl::beam_prepare(beam): what the beam pass and the culling use
    int parent = -1;      // index into BeamTree::beams; -1: the eye beam
    int level = 1;        // 1: seen from the eye
    int interface = -1;   // index into the interfaces given to build_beam_tree
    int draw = -1;        // the reflector's draw (SceneFrame::draws)
    int bt_triangle = -1;
    int region = -1;      // in levels[level - 1].atlas.regions; also the beam's index within its level
    int first_child = 0;  // children: beams[first_child, first_child + child_count), all of level + 1
    int child_count = 0;
    int group = -1;  // connected group within the level (Eq. 5): same interface, parents in one group, adjacent
    uint32_t cull_begin = 0;  // culled draws: BeamTree::culled_draws[cull_begin, cull_begin + cull_count)
    uint32_t cull_count = 0;
    uint32_t tir_mask = 0;  // bit i: vertex i of a refractor beam was totally internally reflected
    // The refractor (interface index) whose inside this beam's rays travel in, -1: outside every one.
    // Refraction into an interface enters it, refraction out of it leaves; reflection keeps the medium
    // (by the majority of the three vertices where total internal reflection splits them).
    int medium = -1;
    // The reflection off a refractor that BeamTreeOptions::fresnel adds beside its refraction (same parent, same BT
    // triangle; the medium stays the parent's).
    bool fresnel_reflection = false;
};

struct BeamLevel {
    int first = 0;  // beams[first, first + count)
    int count = 0;
    AtlasLayout atlas;
};

struct BeamTreeStats {
    std::vector<int> beams_per_level;  // [k]: level k + 1
    size_t candidates = 0;             // (parent, BT triangle) pairs considered
    size_t back_facing = 0;            // of those, facing away from the parent's rays
    size_t self_hidden = 0;            // of those, on the parent's own interface but out of its rays' half-space
    size_t outside_parent = 0;         // of those, outside the parent (eye: the view frustum)
    size_t degenerate = 0;             // zero-area bases, dropped
    size_t tir_vertices = 0;           // refractor vertex directions that fell back to reflection
    // Culling (§4.7.1) over (beam, draw) and (beam, scene triangle) pairs. The beam's own reflector is
    // not counted: it is never drawn into its own beams (see build_beam_tree).
    size_t draw_pairs = 0, draw_pairs_kept = 0;
    size_t triangle_pairs = 0, triangle_pairs_kept = 0;
    double build_ms = 0.0;  // everything but the culling
    double cull_ms = 0.0;
};

struct BeamTree {
    glm::vec3 eye{0.0f};
    std::vector<TreeBeam> beams;         // level by level; a parent's children are contiguous
    std::vector<BeamLevel> levels;       // [k]: level k + 1; the tree stops at its first empty level
    std::vector<uint32_t> culled_draws;  // draw indices, per beam (TreeBeam::cull_begin / cull_count)
    // Depth-first post-order over the whole tree: every beam comes after all of its children, so a
    // scheduler walking this list has each beam's children in the next level's atlas when it renders
    // the beam; the eye pass (the root) comes after the list.
    std::vector<int> render_order;
    BeamTreeStats stats;

    std::span<const uint32_t> draws_of(size_t beam) const {
        return {culled_draws.data() + beams[beam].cull_begin, beams[beam].cull_count};
    }
};

// Builds the tree for one frame.
//
// Level 1: one beam per BT triangle that faces the eye (its plane, or the smooth surface at one of
// its vertices: silhouette triangles keep their beams so that every visible fine fragment finds a
// region) and is not entirely outside one plane of the view frustum. Level k + 1: per beam of level
// k, the BT triangles of the interfaces its culling kept whose bounding sphere meets its cone, that
// face its rays and whose tight bounding polygon on its base is not empty.
//
// Vertex directions (§4.5): each BT vertex Q is projected onto the parent (the eye: Q − eye; a
// nonlinear parent: its ω, see project_onto_beam), the parent's direction there is reflected or
// refracted about Q's normal (scatter_direction), also where ω lies outside the parent's base
// (extrapolation, no splitting). Directions found from several parents of one connected group are
// blended with weights τ = projected area of the BT triangle on each parent's base (Eq. 5), so
// adjacent child beams agree at shared vertices. A direction's length is the unfolded path length
// from the eye to Q, and the beams ask beam_prepare to keep it (NLBT_BEAM_KEEP_LENGTHS): then C0 is
// exact for a planar mirror (every ray is the mirror image of an eye ray, through the virtual eye) and
// S3 reduces to C0 there.
//
// Culling (Eq. 6): a beam keeps the draws whose world bounding sphere meets its bounding cone and reaches
// in front of its base plane (the cone alone reaches back behind the reflector, to its apex), except
// its own reflector (a beam refracted into a refractor keeps it: its far side is what the beam sees). Another
// reflector kept in a beam's list shows the pictures of its beams at the next level (or, beyond the last level, the
// renderer's fallback); the beam's own reflector is drawn by the renderer apart, without the fine triangles under its
// base and without what lies outside the half-space its rays leave into (SelfReach), and its children on it are the
// self-reflection (the teapot's spout in its body).
//
// Errors (InvalidInput): bad options; an interface whose draw is out of range or repeated, whose BT
// mesh is missing, empty or malformed, or whose material is not a mirror or refractor; a level with
// more beams than max_beams_per_level; an atlas too small for a level (the message gives the
// smallest square size that fits).
Result<BeamTree> build_beam_tree(const Scene& scene, const SceneFrame& frame, std::span<const BeamInterface> interfaces,
                                 const BeamTreeOptions& options);

// ---- the pieces, for tests and for the scheduler ----

// Where a beam's rays may meet its own interface again (self-reflection, a refractor's far side): every ray starts
// on the base triangle and leaves into the side of its plane that the surface's normals face (the inside for a beam
// travelling in its refractor), so only what reaches into that half-space by more than `margin` (10^-3 of the
// base's longest side) can be hit. A convex reflector thus never sees itself; the teapot's body sees its spout and
// handle, the lid its knob. Rays that leave below the base's plane (a silhouette's smooth normals) would meet the
// surface at t ≈ 0 only: left out alike.
struct SelfReach {
    glm::vec3 normal{0.0f};  // the base plane's unit normal, on the rays' side
    float offset = 0.0f;     // dot(normal, a point of the base)
    float margin = 0.0f;
    bool valid = false;  // false (a degenerate base): everything may be reached
    bool reaches(glm::vec3 a, glm::vec3 b, glm::vec3 c) const {
        if (!valid) return true;
        const float lim = offset + margin;
        return glm::dot(normal, a) > lim || glm::dot(normal, b) > lim || glm::dot(normal, c) > lim;
    }
};
SelfReach self_reach(const TreeBeam& beam);

struct ScatterResult {
    glm::vec3 direction{0.0f};  // unit
    bool total_internal_reflection = false;
};

// One specular interaction of the unit direction d with a surface whose outward unit normal is n:
// a mirror reflects (the normal's sign does not matter); a refractor refracts by Snell's law, entering
// (1 → ior) when the ray travels outside and leaving (ior → 1) when `inside`, and reflects on total
// internal reflection. The side comes from the ray's medium, not from d·n: at a silhouette the smooth
// normal may face away from a ray that still enters (it then refracts as if grazing).
ScatterResult scatter_direction(glm::vec3 d, glm::vec3 n, SurfaceKind kind, float ior, bool inside = false);

struct BeamProjection {
    glm::vec3 omega{1.0f / 3.0f};  // barycentrics on the base; may be outside it (extrapolation)
    float t = 0.0f;                // q ≈ O(ω) + t d(ω)
    bool exact = false;            // false: no projection found, ω is the nearest point of the base plane
};

// The culling test (Eq. 6 plus the base plane) is glsl::beam_may_reach (shared/beam_prepare.glsl): the tree
// applies it to draws, the renderer and the GPU's pair culling to single triangles of the draws it keeps.

// Projects q onto the beam along its rays: C0 by the affine planes through q (the cubic of
// glsl::beam_planes_through); S3 and bump by Newton's method from the C0 answer. Of several
// projections the one with t > 0 closest to the base triangle wins.
BeamProjection project_onto_beam(const glsl::BeamInfo& info, glm::vec3 q);

// The beam's ray through q, as a child vertex at q takes it from its parent (§4.5): the projection's ray. A cubic
// (S3) beam's field holds inside its base only — beyond it the cubic runs off within a fraction of the base's size
// (tens of degrees at a level-2 vertex) — so where q projects outside the base, the C0 projection and the linear
// extrapolation of the vertex directions are taken instead (measured in tests/mirror/multi_bounce_test.cpp).
struct BeamRayThrough {
    BeamProjection projection;
    glm::vec3 origin{0.0f}, direction{0.0f};  // direction not unit length
};
BeamRayThrough beam_ray_through(const glsl::BeamInfo& info, glm::vec3 q);

// Texels per world unit at which `box` is seen through a beam whose base maps to `region` (§4.7.2: the object's
// bounding box projected onto the beam): the largest ratio of projected to world length over the box's 12 edges,
// the corners projected as C0 (the S3 and bump offsets change a length ratio little). 0 where a corner has no
// projection in front of the base (a box that reaches behind it): the caller keeps full detail then.
float beam_box_density(const glsl::BeamInfo& info, const AtlasRegion& region, const Aabb& box);

}  // namespace nlbt
