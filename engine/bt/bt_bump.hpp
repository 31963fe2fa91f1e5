// A bump-mapped mirror's BT mesh (§4.3.2): where its normal map lies on each BT triangle, and the perturbation
// angle δ each beam must allow for.
#pragma once

#include <nlbt/scene.hpp>
#include "bt/bt_mesh.hpp"
#include "core/error.hpp"

#include <glm/glm.hpp>

#include <vector>

namespace nlbt {

struct BtBump {
    // Per BT triangle, 3 each: the texture coordinate and object-space tangent (w: handedness) of its corners. A BT
    // vertex is a fine vertex, or welded from several on a UV seam; each triangle takes, among the copies, the ones
    // that lie together in UV space (with the map's Repeat wrap: the nearest period), so seams do not smear the map.
    std::vector<glm::vec2> corner_uv;
    std::vector<glm::vec4> corner_tangent;
    // Per BT triangle: δ, radians, the largest angle between a perturbed ray of its beam and the beam's C0 ray there:
    // twice the largest tilt a bilinear lookup inside the triangle's UV footprint can return (a reflection about a
    // normal tilted by α turns the reflected ray by at most 2α), plus a rounding margin. Bounded through the lookup's
    // bilinearity per cell of texel centres: its values over a box lie in the hull of those at the box's corners.
    // 0 where every such texel is flat (tilts up to 0.5°, an 8-bit map's flat texels included): that beam is an
    // ordinary C0 beam.
    std::vector<float> delta;
    float max_delta = 0.0f;
    size_t flat_triangles = 0;  // δ = 0

    // Sub-beams (BeamOptions::bump_split, render/bump_beams.hpp): a BT triangle split by midpoints down to k x k
    // sub-triangles, k = 1, 2, 4, 8, 16 (level 0..4).
    static constexpr int kSplitLevels = 5;
    static int split_k(int level) { return 1 << level; }
};

// The bump data of `bt`, built from `fine` (with texcoords; tangents from primitive_tangents) and its material's
// normal map. Errors (InvalidInput): a fine mesh without texcoords, or a BT vertex that is no fine vertex.
Result<BtBump> build_bt_bump(const Primitive& fine, const BtMesh& bt, const SceneImage& map,
                             const SceneTexture& texture, float scale);

}  // namespace nlbt
