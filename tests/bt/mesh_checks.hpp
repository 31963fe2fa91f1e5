// Geometry helpers shared by the BT tests: edge topology, ray parity, point-to-mesh distance.
#pragma once

#include <nlbt/scene.hpp>

#include <cstddef>

namespace nlbt::test {

struct EdgeReport {
    size_t boundary_edges = 0;      // edges with one triangle
    size_t non_manifold_edges = 0;  // edges with three or more
    size_t inconsistent_edges = 0;  // two triangles crossing the edge in the same direction
};
EdgeReport edge_report(const std::vector<uint32_t>& indices);

// Number of triangles a ray from origin along dir crosses at t > 0.
int ray_crossings(const Primitive& mesh, glm::vec3 origin, glm::vec3 dir);

// Distance from p to the nearest triangle of the mesh (brute force).
float distance_to_mesh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices, glm::vec3 p);

// max over the sample points of each mesh (vertices plus triangle centroids) of the distance to the other.
float hausdorff_like(const Primitive& a, const std::vector<glm::vec3>& b_positions,
                     const std::vector<uint32_t>& b_indices);

}  // namespace nlbt::test
