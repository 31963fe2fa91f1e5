// Nearest-triangle grid and closest point of a triangle.
#include "core/triangle_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nlbt {

// Closest point of a triangle by its Voronoi regions (Ericson, Real-Time Collision Detection, 5.1.5).
glm::vec3 closest_point_on_triangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return a;
    const glm::vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + ab * (d1 / (d1 - d3));
    const glm::vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + ac * (d2 / (d2 - d6));
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && d4 >= d3 && d5 >= d6) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const float denom = 1.0f / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

TriangleGrid::TriangleGrid(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                           const std::vector<glm::vec3>& queries)
    : positions_(positions), indices_(indices) {
    const size_t triangles = indices.size() / 3;
    glm::vec3 hi(-std::numeric_limits<float>::max());
    lo_ = glm::vec3(std::numeric_limits<float>::max());
    for (const auto* set : {&positions, &queries})
        for (const glm::vec3& p : *set) {
            lo_ = glm::min(lo_, p);
            hi = glm::max(hi, p);
        }
    double extent_sum = 0.0;
    for (uint32_t t = 0; t < triangles; ++t) {
        const glm::vec3 a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
        const glm::vec3 e = glm::max(glm::max(a, b), c) - glm::min(glm::min(a, b), c);
        extent_sum += std::max({e.x, e.y, e.z});
    }
    const glm::vec3 size = hi - lo_;
    cell_ = std::max({float(extent_sum / double(std::max<size_t>(triangles, 1))), 1e-6f * glm::length(size), 1e-30f});
    cell_ = std::max(cell_, std::max({size.x, size.y, size.z}) / 128.0f);  // at most 128 cells a side
    dims_ = glm::max(glm::ivec3(glm::ceil(size / cell_)), glm::ivec3(1));
    std::vector<std::vector<uint32_t>> cells(size_t(dims_.x) * size_t(dims_.y) * size_t(dims_.z));
    for (uint32_t t = 0; t < triangles; ++t) {
        const glm::vec3 a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
        const glm::ivec3 c0 = cell_of(glm::min(glm::min(a, b), c)), c1 = cell_of(glm::max(glm::max(a, b), c));
        for (int z = c0.z; z <= c1.z; ++z)
            for (int y = c0.y; y <= c1.y; ++y)
                for (int x = c0.x; x <= c1.x; ++x) cells[flat({x, y, z})].push_back(t);
    }
    offsets_.push_back(0);
    for (const auto& c : cells) {
        items_.insert(items_.end(), c.begin(), c.end());
        offsets_.push_back(uint32_t(items_.size()));
    }
}

TriangleGrid::Nearest TriangleGrid::nearest(glm::vec3 p, const std::vector<int32_t>* parts, int32_t part) const {
    // Rings of cells around p's cell are searched until no unvisited cell can hold anything nearer.
    const glm::ivec3 home = cell_of(p);
    Nearest best{0, std::numeric_limits<float>::max()};
    const int max_ring = std::max({dims_.x, dims_.y, dims_.z});
    for (int r = 0; r <= max_ring; ++r) {
        for (int z = home.z - r; z <= home.z + r; ++z)
            for (int y = home.y - r; y <= home.y + r; ++y)
                for (int x = home.x - r; x <= home.x + r; ++x) {
                    if (std::max({std::abs(x - home.x), std::abs(y - home.y), std::abs(z - home.z)}) != r) continue;
                    if (x < 0 || y < 0 || z < 0 || x >= dims_.x || y >= dims_.y || z >= dims_.z) continue;
                    const size_t c = flat({x, y, z});
                    for (uint32_t i = offsets_[c]; i < offsets_[c + 1]; ++i) {
                        const uint32_t t = items_[i];
                        if (parts && part >= 0 && (*parts)[t] != part) continue;
                        const float d = glm::distance(p, closest_point_on_triangle(p, corner(t, 0), corner(t, 1), corner(t, 2)));
                        if (d < best.distance) best = {t, d};
                    }
                }
        if (best.distance <= float(r) * cell_) break;
    }
    return best;
}

glm::ivec3 TriangleGrid::cell_of(glm::vec3 p) const {
    return glm::clamp(glm::ivec3(glm::floor((p - lo_) / cell_)), glm::ivec3(0), dims_ - 1);
}

size_t TriangleGrid::flat(glm::ivec3 c) const {
    return (size_t(c.z) * size_t(dims_.y) + size_t(c.y)) * size_t(dims_.x) + size_t(c.x);
}

}  // namespace nlbt
