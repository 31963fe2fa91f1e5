// Internals of build_beam_tree shared by its source files: world-space BT meshes and child-beam candidates.
#pragma once

#include "beam_tree/beam_tree.hpp"

#include <array>

namespace nlbt::beam_tree_detail {

// A BT mesh moved to world space for this frame.
struct WorldInterface {
    int draw = -1;
    SurfaceKind kind = SurfaceKind::Mirror;
    float ior = 1.5f;
    const BtMesh* mesh = nullptr;
    const std::vector<float>* bump_delta = nullptr;  // BeamInterface::bump_delta
    std::vector<glm::vec3> positions;                // world
    std::vector<glm::vec3> normals;                  // world, unit
    std::vector<glm::vec3> face_normals;             // unit, outward (the winding is flipped for mirrored draws)
    std::vector<glm::vec4> face_spheres;             // xyz: centre, w: radius (bounds the triangle)

    size_t triangle_count() const { return mesh->triangle_count(); }
    uint32_t vertex(size_t triangle, int k) const { return mesh->indices[3 * triangle + size_t(k)]; }
    glm::vec3 corner(size_t triangle, int k) const { return positions[vertex(triangle, k)]; }
};

// The eye beam B0: a pinhole camera and its view frustum.
struct EyeBeam {
    glm::vec3 eye{0.0f};
    glm::mat4 view_projection{1.0f};
    bool far_plane = false;  // the projection has a finite far plane
    // A directional light instead of a pinhole (BeamTreeOptions::light): rays along `direction` everywhere, the
    // view_projection orthographic; path lengths from the plane through `eye` across the direction.
    bool parallel = false;
    glm::vec3 direction{0.0f};
};

// The vertex directions a parent gives one BT vertex (§4.5), before blending.
struct VertexDirection {
    glm::vec3 unit{0.0f};
    float length = 0.0f;  // unfolded path length from the eye
    bool tir = false;
    // How far the vertex's projection onto the parent lies outside the parent's base (barycentric units; 0 inside,
    // infinite where no projection was found): a direction from outside is the parent's field extrapolated.
    float outside = 0.0f;
};

// A child beam before preparation: the parent, the BT triangle and what its vertices got from the parent.
struct Candidate {
    int parent = -1;  // beam index, -1: the eye
    int parent_group = -1;
    int interface = -1;
    int triangle = -1;
    std::array<VertexDirection, 3> dirs{};
    float tau = 0.0f;  // Eq. 5: projected area of the triangle on the parent's base (level ≥ 2)
    int medium = -1;   // TreeBeam::medium of the child
    int parent_medium = -1;
    glm::vec4 parent_base{0.0f};  // xyz: the centroid of the parent's base, w: its longest side (level ≥ 2)
    bool reflection = false;      // a refractor's Fresnel reflection (TreeBeam::fresnel_reflection)
};

// Level 1: the BT triangles seen by the eye.
std::vector<Candidate> eye_children(const EyeBeam& eye, const std::vector<WorldInterface>& interfaces, bool fresnel,
                                    BeamTreeStats& stats);

// Level k + 1 from the beams of level k (their culling lists must be filled).
std::vector<Candidate> beam_children(const BeamTree& tree, const BeamLevel& parents,
                                     const std::vector<WorldInterface>& interfaces,
                                     const std::vector<int>& interface_of_draw, bool fresnel, BeamTreeStats& stats);

// Eq. 5 (DirectionBlend): the directions every BT vertex got from the parents of one connected group, blended;
// the children's media follow their blended vertices' total internal reflection.
void blend_directions(std::vector<Candidate>& candidates, const BeamTree& tree,
                      const std::vector<WorldInterface>& interfaces, DirectionBlend blend);

// Connected groups of one level (TreeBeam::group), numbered from first_group.
int assign_groups(BeamTree& tree, const BeamLevel& level, const std::vector<WorldInterface>& interfaces,
                  int first_group);

// §4.7.1: fills the culling lists of one level's beams.
void cull_level(BeamTree& tree, const BeamLevel& level, const SceneFrame& frame,
                const std::vector<size_t>& draw_triangles);

bool degenerate_triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c);

}  // namespace nlbt::beam_tree_detail
