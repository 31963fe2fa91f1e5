// Geometry helpers shared by the BT tests (brute force: the meshes under test are small).
#include "mesh_checks.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace nlbt::test {

EdgeReport edge_report(const std::vector<uint32_t>& indices) {
    std::map<std::pair<uint32_t, uint32_t>, std::pair<int, int>> edges;  // undirected -> (forward, backward)
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = indices[t + size_t(k)], b = indices[t + size_t((k + 1) % 3)];
            auto& e = edges[{std::min(a, b), std::max(a, b)}];
            (a < b ? e.first : e.second)++;
        }
    }
    EdgeReport r;
    for (const auto& [key, count] : edges) {
        const int total = count.first + count.second;
        if (total == 1) r.boundary_edges++;
        if (total > 2) r.non_manifold_edges++;
        if (total == 2 && count.first != 1) r.inconsistent_edges++;
    }
    return r;
}

int ray_crossings(const Primitive& mesh, glm::vec3 origin, glm::vec3 dir) {
    int hits = 0;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                        c = mesh.positions[mesh.indices[t + 2]];
        const glm::vec3 e1 = b - a, e2 = c - a, pv = glm::cross(dir, e2);
        const float det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-12f) continue;
        const glm::vec3 tv = origin - a;
        const float u = glm::dot(tv, pv) / det;
        if (u < 0.0f || u > 1.0f) continue;
        const glm::vec3 qv = glm::cross(tv, e1);
        const float v = glm::dot(dir, qv) / det;
        if (v < 0.0f || u + v > 1.0f) continue;
        if (glm::dot(e2, qv) / det > 0.0f) hits++;
    }
    return hits;
}

namespace {
// Ericson, Real-Time Collision Detection, closest point on a triangle (re-derived by regions).
glm::vec3 closest_on_triangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const glm::vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    const glm::vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const float denom = 1.0f / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}
}  // namespace

float distance_to_mesh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices, glm::vec3 p) {
    float best = INFINITY;
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const glm::vec3 q =
            closest_on_triangle(p, positions[indices[t]], positions[indices[t + 1]], positions[indices[t + 2]]);
        best = std::min(best, glm::distance(p, q));
    }
    return best;
}

float hausdorff_like(const Primitive& a, const std::vector<glm::vec3>& b_positions,
                     const std::vector<uint32_t>& b_indices) {
    const auto samples = [](const std::vector<glm::vec3>& pos, const std::vector<uint32_t>& idx) {
        std::vector<glm::vec3> s = pos;
        for (size_t t = 0; t + 2 < idx.size(); t += 3)
            s.push_back((pos[idx[t]] + pos[idx[t + 1]] + pos[idx[t + 2]]) / 3.0f);
        return s;
    };
    float worst = 0.0f;
    for (const glm::vec3& p : samples(a.positions, a.indices))
        worst = std::max(worst, distance_to_mesh(b_positions, b_indices, p));
    for (const glm::vec3& p : samples(b_positions, b_indices))
        worst = std::max(worst, distance_to_mesh(a.positions, a.indices, p));
    return worst;
}

}  // namespace nlbt::test
