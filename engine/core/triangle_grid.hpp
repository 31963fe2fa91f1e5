// Nearest-triangle queries over a triangle list: a uniform grid of the triangles' boxes searched in growing rings,
// and the closest point of a triangle. Used by the fine→BT map (bt/fine_mapping.cpp) and the LOD error (scene/lod.cpp).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace nlbt {

// Closest point of a triangle by its Voronoi regions (Ericson, Real-Time Collision Detection, 5.1.5).
glm::vec3 closest_point_on_triangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c);

class TriangleGrid {
public:
    // The triangles `indices` (3 per triangle, at least one) over `positions`; the grid also spans `queries`, the
    // points that will be asked about. Both arrays must outlive the grid.
    TriangleGrid(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                 const std::vector<glm::vec3>& queries);

    struct Nearest {
        uint32_t triangle = 0;
        float distance = 0.0f;
    };
    // The triangle nearest to p (p inside the grid's bounds). With `parts` (one per triangle), only triangles whose
    // part is `part` count, unless part < 0; such a part must have a triangle.
    Nearest nearest(glm::vec3 p, const std::vector<int32_t>* parts = nullptr, int32_t part = -1) const;

private:
    glm::ivec3 cell_of(glm::vec3 p) const;
    size_t flat(glm::ivec3 c) const;
    glm::vec3 corner(uint32_t t, int k) const { return positions_[indices_[3 * size_t(t) + size_t(k)]]; }

    const std::vector<glm::vec3>& positions_;
    const std::vector<uint32_t>& indices_;
    glm::vec3 lo_;
    float cell_ = 1.0f;
    glm::ivec3 dims_{1};
    std::vector<uint32_t> offsets_, items_;
};

}  // namespace nlbt
