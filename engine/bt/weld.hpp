// Welding vertices by position, within a tolerance (a hash grid of tolerance-sized cells).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace nlbt {

struct Welded {
    std::vector<uint32_t> of_vertex;  // per input vertex: its welded index
    std::vector<uint32_t> first;      // per welded index: the first input vertex welded there
};

// Vertices closer than tolerance share a welded index (the first one met represents them). Chains
// do not grow: a vertex joins an existing representative only if it is within tolerance of it.
// The tolerance should be relative to the positions' extent (say 1e-6 of bounds_diagonal); 0 welds
// exactly equal positions only.
Welded weld_positions(const std::vector<glm::vec3>& positions, float tolerance);

// The diagonal of the positions' bounding box (0 for none), for tolerances relative to size.
float bounds_diagonal(const std::vector<glm::vec3>& positions);

}  // namespace nlbt
