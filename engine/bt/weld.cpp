// Welding vertices by position (hash grid with tolerance-sized cells, neighbours searched).
#include "bt/weld.hpp"

#include <algorithm>
#include <unordered_map>

namespace nlbt {
namespace {

uint64_t cell_key(glm::ivec3 c) {
    // A hash, not an identity: cells sharing a key only cost a distance check.
    return (uint64_t(uint32_t(c.x)) * 73856093u) ^ (uint64_t(uint32_t(c.y)) << 21) ^ (uint64_t(uint32_t(c.z)) << 42);
}

}  // namespace

float bounds_diagonal(const std::vector<glm::vec3>& positions) {
    if (positions.empty()) return 0.0f;
    glm::vec3 lo = positions[0], hi = positions[0];
    for (const glm::vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::length(hi - lo);
}

Welded weld_positions(const std::vector<glm::vec3>& positions, float tolerance) {
    Welded w;
    w.of_vertex.resize(positions.size());
    if (positions.empty()) return w;
    // Cells are counted from the lower corner, so a tolerance relative to the object's size keeps
    // the cell coordinates small however far the object sits from the origin.
    glm::vec3 lo = positions[0];
    for (const glm::vec3& p : positions) lo = glm::min(lo, p);
    const float cell = tolerance > 0.0f ? tolerance : 1.0f;
    std::unordered_multimap<uint64_t, uint32_t> cells;
    cells.reserve(positions.size());
    for (size_t v = 0; v < positions.size(); ++v) {
        const glm::vec3 p = positions[v];
        const glm::ivec3 c = glm::ivec3(glm::floor((p - lo) / cell));
        int64_t found = -1;
        for (int dz = -1; dz <= 1 && found < 0; ++dz)
            for (int dy = -1; dy <= 1 && found < 0; ++dy)
                for (int dx = -1; dx <= 1 && found < 0; ++dx) {
                    auto range = cells.equal_range(cell_key(c + glm::ivec3(dx, dy, dz)));
                    for (auto it = range.first; it != range.second; ++it) {
                        if (glm::distance(positions[w.first[it->second]], p) <= tolerance) {
                            found = it->second;
                            break;
                        }
                    }
                }
        if (found < 0) {
            found = int64_t(w.first.size());
            w.first.push_back(uint32_t(v));
            cells.emplace(cell_key(c), uint32_t(found));
        }
        w.of_vertex[v] = uint32_t(found);
    }
    return w;
}

}  // namespace nlbt
