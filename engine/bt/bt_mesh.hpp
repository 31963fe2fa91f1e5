// The BT mesh (§4.4): the coarse proxy of a reflector/refractor whose triangles are the beams' bases.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace nlbt {

// A welded, manifold triangle mesh, in the object space of the fine surface it stands for.
struct BtMesh {
    std::vector<glm::vec3> positions;
    // Unit, per vertex: the fine surface's own normal there (see build_bt_mesh). The beam tree
    // reflects and refracts about these (§4.5), and the fine-surface mapping interpolates them.
    std::vector<glm::vec3> normals;
    std::vector<uint32_t> indices;   // 3 per triangle, wound like the fine mesh (CCW seen from outside)
    std::vector<int32_t> neighbors;  // 3 per triangle: the triangle across edge (k, k+1), -1 on a boundary
    // Per vertex, the fine vertex it is (build_bt_mesh keeps fine vertices where they are, and a procedural BT
    // mesh is made of the fine mesh's own vertices): what repose_bt_mesh reads when the fine surface moves.
    std::vector<uint32_t> source_vertex;
    // Per vertex, the fine vertices whose normals (once per fine triangle corner there) sum to its normal:
    // normal_sources[normal_offset[v] .. normal_offset[v + 1]). Empty offsets (a mesh made by hand): the
    // coarse faces' area-weighted normals.
    std::vector<uint32_t> normal_offset, normal_sources;
    // Connected parts (the teapot's body, lid, handle, spout: parts that only touch stay apart).
    // Per BT triangle, and per vertex of the fine mesh it was built from; both empty for a
    // procedural BT mesh. The fine-surface map lands each fine vertex on a triangle of its own part.
    std::vector<int32_t> triangle_part;
    std::vector<int32_t> fine_vertex_part;

    size_t triangle_count() const { return indices.size() / 3; }
    glm::vec3 corner(size_t triangle, int k) const { return positions[indices[3 * triangle + size_t(k)]]; }
};

struct BtMeshOptions {
    // The coarse triangles are beam bases and atlas regions: slivers waste texels and make
    // ill-conditioned beams. Collapses that leave a triangle with a longer-side-to-height ratio
    // above this are refused while the target can be reached without them.
    float max_aspect_ratio = 6.0f;
    // Collapses that turn a face normal by more than this are refused (no fold-overs).
    float max_normal_deviation_degrees = 60.0f;
};

// Simplifies a static reflector/refractor to about target_triangles triangles (Hoppe-style
// quadric-error halfedge collapses: OpenMesh's decimater, as the paper does). The fine mesh is
// welded by position first (within 1e-6 of its size), so glTF seams do not become holes; vertices
// where parts only touch (the teapot's handle end on the body) are kept apart instead of making the
// mesh non-manifold. The result has target_triangles or one fewer triangles.
//
// Vertex normals: a halfedge collapse keeps the surviving vertex where it was, so every BT vertex
// is a vertex of the fine surface and gets the fine surface's normal there (the average of the fine
// normals welded into it). Averaging the coarse faces instead would tilt the normals wherever the
// coarse mesh cuts across curvature (the spout, the handle, the rim), and the beam tree reflects
// about them. Fine normals that cancel out fall back to the coarse faces' area-weighted average.
//
// Errors (InvalidInput, messages name the counts): target_triangles < 1; a target above the fine
// triangle count; a fine mesh with no triangles, non-finite positions, or that cannot be decimated
// as far as asked (every remaining collapse would break the topology); a mesh OpenMesh cannot hold.
Result<BtMesh> build_bt_mesh(const Primitive& fine, int target_triangles, const BtMeshOptions& options = {});

// The same simplification read back at several counts, strictly falling, from one pass: one decimater walks
// down the ladder, its quadrics carrying on from rung to rung, so each rung is (up to the heap's order among
// equal priorities) what build_bt_mesh makes of it, for the cost of one build. The ladder stops at the first
// rung the decimation cannot reach (the result then has fewer meshes than targets, the lowest rungs missing).
// Errors: build_bt_mesh's (for the first rung), and targets that do not fall.
Result<std::vector<BtMesh>> build_bt_mesh_ladder(const Primitive& fine, std::span<const int> targets,
                                                 const BtMeshOptions& options = {});

// A mesh that serves as its own BT mesh: the coarse base mesh of a procedural surface (the
// paper's water: a base mesh with sinusoidal vertex motion, subdivided for rendering). Welds
// coincident vertices, normalises the normals (computing smooth ones when the primitive has none),
// drops triangles that collapse after welding, and fills the neighbours. Cheap enough for every
// frame; the primitive must be valid (indices in range).
BtMesh bt_mesh_from_procedural(const Primitive& mesh);
// The same over a given triangulation of the primitive's own vertices (indices into mesh.positions, 3 per
// triangle): a coarse base mesh that shares its vertices with the fine surface, as a subdivided water grid's
// base (Primitive::bt_indices). The primitive must be valid and the indices in range.
BtMesh bt_mesh_over(const Primitive& mesh, std::span<const uint32_t> indices);
// A deforming reflector/refractor (§4.4: "animation coherence"): moves its BT mesh with the fine surface, topology
// kept — every BT vertex back onto the fine vertex it is (source_vertex), its normal summed again from the fine
// normals it was made of (normal_sources), so a BT mesh re-posed to the pose it was built at is the one built. No
// decimation: cheap enough for every frame. Errors: a BT mesh without sources, or sources past the fine mesh (a
// fine mesh that lost vertices since the BT mesh was built).
Status repose_bt_mesh(const Primitive& fine, BtMesh& bt);
// Vertex normals from normal_sources (the faces' where they cancel or are missing).
void set_bt_normals(const Primitive& fine, BtMesh& bt);

// Fills mesh.neighbors from mesh.indices (an edge used by more than two triangles links none).
void compute_bt_neighbors(BtMesh& mesh);

}  // namespace nlbt
