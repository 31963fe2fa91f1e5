// Scenes built in code for the beam-tree tests: mirrors (planes, spheres, the teapot), objects, a camera.
#pragma once

#include <nlbt/scene.hpp>
#include "beam_tree/beam_tree.hpp"
#include "bt/bt_mesh.hpp"

#include <glm/glm.hpp>

#include <map>
#include <memory>
#include <string>

namespace nlbt::test {

// A regular grid of n x n quads (2 triangles each) over [-1, 1]² in the xy plane, normal +z.
Primitive grid_primitive(int n);
// A UV sphere of radius r (rings x segments), smooth normals, welded poles.
Primitive sphere_primitive(float r, int rings, int segments);
// A spherical cap: the part of a sphere of radius r with z ≥ r cos(angle), seen from +z (convex side +z
// when convex, else the inner side faces +z), rings x segments.
Primitive cap_primitive(float r, float angle, int rings, int segments, bool concave);
// An axis-aligned box [-1, 1]³.
Primitive box_primitive();

class TestScene {
public:
    TestScene();
    // Adds a mesh with one primitive and a node placing it; returns the draw's node index.
    int add(const std::string& name, Primitive p, SurfaceKind kind, const glm::mat4& world, float ior = 1.5f);
    // The BT mesh of the node's primitive (bt_mesh_from_procedural of a copy unless given).
    void set_bt(int node, BtMesh bt);
    void look_at(glm::vec3 eye, glm::vec3 target, float yfov = 0.8f, float znear = 0.05f);

    const Scene& scene() const { return scene_; }
    Scene& scene() { return scene_; }
    SceneFrame frame(float aspect = 1.0f) const;
    // Interfaces for every mirror/refractor draw of the frame (their BT meshes).
    std::vector<BeamInterface> interfaces(const SceneFrame& frame) const;
    Result<BeamTree> build(const BeamTreeOptions& options, float aspect = 1.0f) const;
    const BtMesh& bt_of_mesh(int mesh) const { return *bt_.at(mesh); }
    int mesh_of(int node) const { return scene_.nodes[size_t(node)].mesh; }

private:
    Scene scene_;
    int materials_[4] = {};  // per SurfaceKind
    int camera_node_ = -1;
    std::map<int, std::unique_ptr<BtMesh>> bt_;  // per mesh
};

glm::mat4 trs(glm::vec3 t, glm::vec3 axis = {0, 1, 0}, float angle = 0.0f, glm::vec3 s = {1, 1, 1});

// The world triangles of a draw.
std::vector<glm::vec3> world_triangles(const Scene& scene, const DrawItem& draw);

}  // namespace nlbt::test
