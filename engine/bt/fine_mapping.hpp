// Texturing the fine surface from the BT atlas (§4.4): where each fine point lands on the BT mesh.
#pragma once

#include "bt/bt_mesh.hpp"
#include "core/error.hpp"

#include <cstdint>
#include <vector>

namespace nlbt {

// A point of the BT mesh: a triangle and barycentric coordinates there (summing to 1), plus the
// height above it along the interpolated vertex normal.
struct BtLocation {
    int32_t triangle = -1;
    glm::vec3 bary{0.0f};
    float height = 0.0f;
};

// The map from space to the BT mesh is the "shell" projection along the interpolated normals: a
// point X lands at barycentrics b of triangle T when X = sum_i b_i (v_i + h n_i) for some height h.
// Unlike the closest-point projection it is continuous across BT edges, concave ones included:
// on each side of an edge the map is decided by the edge's two vertices and their normals alone,
// so the two triangles agree on the ruled surface between them. (The closest point jumps from one
// face to the other across a concave edge.)
//
// A fine triangle that straddles BT triangles, with corners landing in different ones, cannot
// interpolate its corners' barycentrics: they belong to different atlas regions. Such triangles are
// not split; the lookup is done per fragment instead. Every fine triangle carries a short list of
// candidate BT triangles (one when all its corners land in the same triangle, else those triangles
// and every triangle around their vertices), and the fragment stage evaluates locate_on_bt() at
// the fragment's object-space position over that list, then reads the atlas region of the winner.
// Because the result is a function of the position alone, two fragments at the same point agree
// whichever fine triangle they belong to and whichever side of a BT edge they are on: no crack
// and no seam beyond the texture's own filtering, which the atlas guard band covers (a winner's
// barycentrics may be a hair negative where a fine edge bulges past a curved shell side; the guard
// texels there hold the same beam's extended picture). Splitting the fine mesh along the BT edges
// would also work but makes new vertices whenever the BT mesh changes; per-fragment lookup keeps
// the fine mesh as it is.
//
// This is the CPU side: the per-vertex locations (for triangles that do not straddle, the vertex
// barycentrics may also simply be interpolated) and the candidate lists, and the reference lookup
// the fragment stage mirrors.
struct FineToBtMap {
    std::vector<BtLocation> vertices;        // per fine vertex
    std::vector<uint32_t> candidate_offset;  // per fine triangle, plus one: its list is
                                             // candidates[candidate_offset[t] .. candidate_offset[t + 1])
    std::vector<uint32_t> candidates;        // BT triangle indices
    size_t straddling_triangles = 0;         // fine triangles with more than one candidate
    size_t research_vertices = 0;            // follow_fine_to_bt: vertices it searched for again from scratch

    size_t candidate_count(size_t fine_triangle) const {
        return candidate_offset[fine_triangle + 1] - candidate_offset[fine_triangle];
    }
    const uint32_t* candidates_of(size_t fine_triangle) const { return &candidates[candidate_offset[fine_triangle]]; }
};

// The shell projection onto one triangle (barycentrics unbounded: negative outside it). The height
// is the root of the shell's cubic nearest the point's plain distance to the triangle's plane.
BtLocation project_to_bt_triangle(const BtMesh& bt, uint32_t triangle, glm::vec3 point);

// The per-fragment rule: among the candidates, the one whose projection is inside (barycentrics >=
// -1e-6) with the smallest |height|; when none is inside, the one least outside, barycentrics
// clamped into the triangle. The fragment stage must pick exactly like this.
BtLocation locate_on_bt(const BtMesh& bt, const uint32_t* candidates, size_t count, glm::vec3 point);

// sum_i b_i v_i, the located point on the BT mesh itself.
glm::vec3 bt_surface_point(const BtMesh& bt, const BtLocation& where);

// Maps every fine vertex (object space of both meshes) and builds the candidate lists. Errors: an
// empty BT mesh, a fine mesh with no vertices.
Result<FineToBtMap> map_fine_to_bt(const Primitive& fine, const BtMesh& bt);
// Shortens the candidate lists of straddling fine triangles to the BT triangles some point of the fine triangle
// can land inside. Each candidate's barycentrics are evaluated on a grid of 10 points over the fine triangle and
// taken as linear functions of the fine triangle's parameters through the corners' values; the candidate stays
// when the fine triangle, clipped by those three half-planes grown by twice the grid's largest departure from
// linearity (the projection's curvature across a fine triangle, small), keeps an area. A triangle that no point
// lands inside never wins locate_on_bt's rule, so the lookup's result is unchanged (tests/bt: every one of ~190 K
// points off the grid located alike); a fine triangle with a grid point that lands inside no candidate (where the
// rule falls back to the least outside) keeps its whole list. The composite's per-pixel loop runs over these
// lists: on the paper-scale teapot (12.4 K fine triangles over 2000 BT ones) 16 candidates a fine triangle on
// average become 5. About 10 shell projections per candidate, on all cores: for static mirrors, done once.
// Returns the number of candidates removed.
size_t prune_candidates(const Primitive& fine, const BtMesh& bt, FineToBtMap& map);
// The map of a fine surface that moved, with its BT mesh re-posed (repose_bt_mesh): each fine vertex is
// searched for from where it was last (its triangle's neighbourhood, walking towards where it lands), the
// candidate lists rebuilt — the same rule as map_fine_to_bt without its search structure, which a frame's small
// motion does not need. A vertex the walk cannot place inside a triangle is searched for again by map_fine_to_bt's
// rule (research_vertices counts them) and keeps the better of the two. Errors: a map of another mesh (vertex or
// triangle counts differ), an empty BT mesh.
Status follow_fine_to_bt(const Primitive& fine, const BtMesh& bt, FineToBtMap& map);

}  // namespace nlbt
