// BT mesh construction: welding, OpenMesh quadric decimation, fine-surface normals, neighbours.
#include "bt/bt_mesh.hpp"

#include "bt/weld.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Utils/vector_cast.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cassert>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>

namespace nlbt {
namespace {

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;
using Decimater = OpenMesh::Decimater::DecimaterT<OmMesh>;
using ModQuadric = OpenMesh::Decimater::ModQuadricT<OmMesh>;
using ModNormalFlipping = OpenMesh::Decimater::ModNormalFlippingT<OmMesh>;
using ModAspectRatio = OpenMesh::Decimater::ModAspectRatioT<OmMesh>;

// OpenMesh reports refused faces on its error stream; they are expected here (handled by
// splitting vertices), so it is muted while the mesh is built.
class MuteOpenMeshErrors {
public:
    MuteOpenMeshErrors() : was_enabled_(omerr().is_enabled()) { omerr().disable(); }
    ~MuteOpenMeshErrors() {
        if (was_enabled_) omerr().enable();
    }

private:
    bool was_enabled_;
};

struct FineAsOpenMesh {
    OmMesh mesh;
    std::vector<glm::vec3> normal_sum;  // per OpenMesh vertex: fine normals welded into it
    std::vector<uint32_t> source;       // per OpenMesh vertex: a fine vertex at its place
    std::vector<uint32_t> of_fine;      // per fine vertex: the OpenMesh vertex it went into first
    // Per OpenMesh vertex: the fine vertices whose normals make normal_sum, once per fine triangle corner.
    std::vector<std::vector<uint32_t>> normal_from;
};

// Connected parts of the mesh, per vertex (union-find over the faces).
std::vector<int32_t> vertex_parts(const OmMesh& mesh) {
    std::vector<int32_t> parent(mesh.n_vertices());
    for (size_t v = 0; v < parent.size(); ++v) parent[v] = int32_t(v);
    const auto root = [&](int32_t v) {
        while (parent[size_t(v)] != v) v = parent[size_t(v)] = parent[size_t(parent[size_t(v)])];
        return v;
    };
    for (auto f : mesh.faces()) {
        int32_t first = -1;
        for (auto v : mesh.fv_range(f)) {
            if (first < 0)
                first = root(v.idx());
            else
                parent[size_t(root(v.idx()))] = first;
        }
    }
    std::vector<int32_t> part(parent.size(), -1), label(parent.size(), -1);
    int32_t next = 0;
    for (size_t v = 0; v < parent.size(); ++v) {
        const int32_t r = root(int32_t(v));
        if (label[size_t(r)] < 0) label[size_t(r)] = next++;
        part[v] = label[size_t(r)];
    }
    return part;
}

// Adds the fine triangles to an OpenMesh mesh over the welded vertices. A face OpenMesh refuses
// (it would make a non-manifold edge or vertex: parts that only touch) is retried with private
// copies of some of its corners, one copy per fine vertex, so the touching parts stay apart.
Result<FineAsOpenMesh> to_openmesh(const Primitive& fine, const Welded& welded) {
    FineAsOpenMesh out;
    const auto add_vertex = [&](uint32_t fine_vertex) {
        out.normal_sum.emplace_back(0.0f);
        out.normal_from.emplace_back();
        out.source.push_back(fine_vertex);
        const glm::vec3 p = fine.positions[fine_vertex];
        return out.mesh.add_vertex(OmMesh::Point(p.x, p.y, p.z));
    };
    std::vector<OmMesh::VertexHandle> shared;
    for (uint32_t first : welded.first) shared.push_back(add_vertex(first));
    std::unordered_map<uint32_t, OmMesh::VertexHandle> split;  // fine vertex -> its private copy
    out.of_fine.assign(fine.positions.size(), UINT32_MAX);
    const MuteOpenMeshErrors mute;
    for (size_t t = 0; t < fine.triangle_count(); ++t) {
        const uint32_t f[3] = {fine.indices[3 * t], fine.indices[3 * t + 1], fine.indices[3 * t + 2]};
        const uint32_t w[3] = {welded.of_vertex[f[0]], welded.of_vertex[f[1]], welded.of_vertex[f[2]]};
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;  // collapses to a line: no surface
        OmMesh::FaceHandle face;
        OmMesh::VertexHandle h[3];
        for (int mask = 0; mask < 8 && !face.is_valid(); ++mask) {
            for (int k = 0; k < 3; ++k) {
                const auto it = split.find(f[k]);
                if (it != split.end()) {
                    h[k] = it->second;
                } else if (mask & (1 << k)) {
                    h[k] = split[f[k]] = add_vertex(f[k]);
                } else {
                    h[k] = shared[w[k]];
                }
            }
            face = out.mesh.add_face(h[0], h[1], h[2]);
        }
        if (!face.is_valid())
            return Error::invalid("build_bt_mesh: the fine mesh cannot be made manifold at triangle " +
                                  std::to_string(t) + " (an edge shared by more than two triangles)");
        for (int k = 0; k < 3; ++k) {
            if (!fine.normals.empty()) {
                out.normal_sum[size_t(h[k].idx())] += fine.normals[f[k]];
                out.normal_from[size_t(h[k].idx())].push_back(f[k]);
            }
            if (out.of_fine[f[k]] == UINT32_MAX) out.of_fine[f[k]] = uint32_t(h[k].idx());
        }
    }
    return out;
}

size_t live_faces(const OmMesh& mesh) {
    size_t n = 0;
    for (auto f : mesh.faces()) n += mesh.status(f).deleted() ? 0 : 1;
    return n;
}

void setup_decimater(Decimater& decimater, const BtMeshOptions& options, bool shape_constraints) {
    ModQuadric::Handle quadric;
    decimater.add(quadric);
    decimater.module(quadric).unset_max_err();  // priority only: the target decides where to stop
    ModNormalFlipping::Handle flipping;
    decimater.add(flipping);
    decimater.module(flipping).set_max_normal_deviation(options.max_normal_deviation_degrees);
    if (shape_constraints) {
        ModAspectRatio::Handle aspect;
        decimater.add(aspect);
        decimater.module(aspect).set_binary(true);
        decimater.module(aspect).set_aspect_ratio(options.max_aspect_ratio);
    }
    const bool ready = decimater.initialize();
    assert(ready);
    (void)ready;
}

}  // namespace

void compute_bt_neighbors(BtMesh& mesh) {
    const size_t n = mesh.triangle_count();
    mesh.neighbors.assign(3 * n, -1);
    std::unordered_map<uint64_t, std::vector<uint32_t>> edges;  // undirected edge -> triangle*3 + k
    edges.reserve(3 * n);
    const auto key = [](uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); };
    for (size_t t = 0; t < n; ++t)
        for (int k = 0; k < 3; ++k)
            edges[key(mesh.indices[3 * t + size_t(k)], mesh.indices[3 * t + size_t((k + 1) % 3)])].push_back(
                uint32_t(3 * t + size_t(k)));
    for (const auto& [edge, sides] : edges) {
        if (sides.size() != 2) continue;
        mesh.neighbors[sides[0]] = int32_t(sides[1] / 3);
        mesh.neighbors[sides[1]] = int32_t(sides[0] / 3);
    }
}

namespace {

Status check_fine_mesh(const Primitive& fine) {
    if (fine.triangle_count() == 0) return Error::invalid("build_bt_mesh: the fine mesh has no triangles");
    for (const glm::vec3& p : fine.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return Error::invalid("build_bt_mesh: the fine mesh has a non-finite vertex position");
    for (uint32_t i : fine.indices)
        if (i >= fine.positions.size())
            return Error::invalid("build_bt_mesh: the fine mesh has an index " + std::to_string(i) + " past its " +
                                  std::to_string(fine.positions.size()) + " vertices");
    if (!fine.normals.empty() && fine.normals.size() != fine.positions.size())
        return Error::invalid("build_bt_mesh: the fine mesh has " + std::to_string(fine.normals.size()) +
                              " normals for " + std::to_string(fine.positions.size()) + " vertices");
    return ok();
}

// Reads the live part of a (partly decimated) mesh back, without touching it: deleted and isolated vertices
// are skipped, so the decimation can go on afterwards.
BtMesh read_back(const OmMesh& mesh, const FineAsOpenMesh& converted, const std::vector<int32_t>& parts,
                 OpenMesh::VPropHandleT<int> original) {
    BtMesh bt;
    bt.normal_offset.push_back(0);
    std::vector<int64_t> remap(mesh.n_vertices(), -1);
    for (auto v : mesh.vertices()) {
        if (mesh.has_vertex_status() && mesh.status(v).deleted()) continue;
        if (mesh.is_isolated(v)) continue;
        remap[size_t(v.idx())] = int64_t(bt.positions.size());
        const auto p = mesh.point(v);
        const size_t o = size_t(mesh.property(original, v));
        bt.positions.emplace_back(p[0], p[1], p[2]);
        bt.normals.push_back(converted.normal_sum[o]);
        bt.source_vertex.push_back(converted.source[o]);
        bt.normal_sources.insert(bt.normal_sources.end(), converted.normal_from[o].begin(),
                                 converted.normal_from[o].end());
        bt.normal_offset.push_back(uint32_t(bt.normal_sources.size()));
    }
    std::vector<glm::vec3> face_normal_sum(bt.positions.size(), glm::vec3(0.0f));
    for (auto f : mesh.faces()) {
        if (mesh.has_face_status() && mesh.status(f).deleted()) continue;
        uint32_t tri[3];
        int k = 0;
        int32_t part = -1;
        for (auto v : mesh.fv_range(f)) {
            if (k == 0) part = parts[size_t(mesh.property(original, v))];
            tri[k++] = uint32_t(remap[size_t(v.idx())]);
        }
        const glm::vec3 area2 =
            glm::cross(bt.positions[tri[1]] - bt.positions[tri[0]], bt.positions[tri[2]] - bt.positions[tri[0]]);
        for (uint32_t i : tri) {
            bt.indices.push_back(i);
            face_normal_sum[i] += area2;
        }
        bt.triangle_part.push_back(part);
    }
    for (size_t v = 0; v < bt.normals.size(); ++v) {
        const float len = glm::length(bt.normals[v]);
        bt.normals[v] = len > 1e-6f ? bt.normals[v] / len : glm::normalize(face_normal_sum[v]);
    }
    bt.fine_vertex_part.reserve(converted.of_fine.size());
    for (uint32_t om : converted.of_fine) bt.fine_vertex_part.push_back(om == UINT32_MAX ? -1 : parts[om]);
    compute_bt_neighbors(bt);
    return bt;
}

}  // namespace

Result<std::vector<BtMesh>> build_bt_mesh_ladder(const Primitive& fine, std::span<const int> targets,
                                                 const BtMeshOptions& options) {
    const size_t fine_triangles = fine.triangle_count();
    NLBT_TRY(check_fine_mesh(fine));
    if (targets.empty()) return Error::invalid("build_bt_mesh: no target triangle count given");
    for (size_t i = 0; i < targets.size(); ++i) {
        if (targets[i] < 1)
            return Error::invalid("build_bt_mesh: target_triangles must be at least 1, got " +
                                  std::to_string(targets[i]));
        if (size_t(targets[i]) > fine_triangles)
            return Error::invalid("build_bt_mesh: asked for " + std::to_string(targets[i]) +
                                  " BT triangles but the fine mesh has only " + std::to_string(fine_triangles));
        if (i > 0 && targets[i] >= targets[i - 1])
            return Error::invalid("build_bt_mesh: the target counts must fall strictly (" +
                                  std::to_string(targets[i - 1]) + " then " + std::to_string(targets[i]) + ")");
    }

    const Welded welded = weld_positions(fine.positions, 1e-6f * bounds_diagonal(fine.positions));
    auto converted = to_openmesh(fine, welded);
    if (!converted) return converted.error();
    OmMesh& mesh = converted->mesh;
    // Parts before decimation: collapses never join or remove one.
    const std::vector<int32_t> parts = vertex_parts(mesh);
    // Each vertex's index before decimation, which the per-vertex tables (parts, sources, normal sums) use:
    // the garbage collection between the two passes renumbers the vertices.
    OpenMesh::VPropHandleT<int> original;
    mesh.add_property(original);
    for (auto v : mesh.vertices()) mesh.property(original, v) = v.idx();
    mesh.request_vertex_status();
    mesh.request_edge_status();
    mesh.request_face_status();
    mesh.request_face_normals();
    mesh.update_face_normals();

    std::vector<BtMesh> out;
    out.reserve(targets.size());
    // One decimater goes down the whole ladder (its quadrics carry on from rung to rung), shape-constrained
    // until a rung cannot be reached that way; from there on without the shape limit.
    std::optional<Decimater> decimater;
    bool shaped = true;
    for (const int t : targets) {
        const size_t target = size_t(t);
        if (!decimater) {
            decimater.emplace(mesh);
            setup_decimater(*decimater, options, shaped);
        }
        // The decimater counts the mesh's faces, the ones earlier rungs deleted among them (no garbage collection
        // between rungs: it would renumber what the decimater holds).
        if (live_faces(mesh) > target) decimater->decimate_to_faces(0, target + (mesh.n_faces() - live_faces(mesh)));
        // Well-shaped triangles are preferred, not required: finish without the shape limit. A new decimater
        // must not see the deleted elements of the earlier passes (its quadric set-up walks every face).
        if (live_faces(mesh) > target && shaped) {
            decimater.reset();
            mesh.garbage_collection();
            shaped = false;
            decimater.emplace(mesh);
            setup_decimater(*decimater, options, shaped);
            decimater->decimate_to_faces(0, target);
        }
        const size_t reached = live_faces(mesh);
        if (reached > target && !out.empty()) break;  // the rungs below cannot be reached either
        if (reached > target)
            return Error::invalid("build_bt_mesh: the fine mesh (" + std::to_string(fine_triangles) +
                                  " triangles) can be simplified only to " + std::to_string(reached) +
                                  " triangles, not to the " + std::to_string(target) +
                                  " asked: every further collapse would change its topology");
        out.push_back(read_back(mesh, *converted, parts, original));
    }
    return out;
}

Result<BtMesh> build_bt_mesh(const Primitive& fine, int target_triangles, const BtMeshOptions& options) {
    const int targets[] = {target_triangles};
    auto ladder = build_bt_mesh_ladder(fine, targets, options);
    if (!ladder) return ladder.error();
    return std::move(ladder->front());
}

BtMesh bt_mesh_from_procedural(const Primitive& mesh) {
    return bt_mesh_over(mesh, mesh.indices);
}

BtMesh bt_mesh_over(const Primitive& mesh, std::span<const uint32_t> indices) {
    const Welded welded = weld_positions(mesh.positions, 0.0f);
    // Only the welded vertices the triangles use become BT vertices (a base grid uses a few of the fine ones).
    BtMesh bt;
    std::vector<uint32_t> vertex_of(welded.first.size(), UINT32_MAX);
    std::vector<std::vector<uint32_t>> normal_from;
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        uint32_t w[3];
        for (int k = 0; k < 3; ++k) w[k] = welded.of_vertex[indices[t + size_t(k)]];
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
        for (int k = 0; k < 3; ++k) {
            if (vertex_of[w[k]] == UINT32_MAX) {
                vertex_of[w[k]] = uint32_t(bt.positions.size());
                bt.positions.push_back(mesh.positions[welded.first[w[k]]]);
                bt.source_vertex.push_back(welded.first[w[k]]);
                normal_from.emplace_back();
            }
            bt.indices.push_back(vertex_of[w[k]]);
            if (!mesh.normals.empty()) normal_from[vertex_of[w[k]]].push_back(indices[t + size_t(k)]);
        }
    }
    bt.normal_offset.push_back(0);
    for (const std::vector<uint32_t>& from : normal_from) {
        bt.normal_sources.insert(bt.normal_sources.end(), from.begin(), from.end());
        bt.normal_offset.push_back(uint32_t(bt.normal_sources.size()));
    }
    bt.normals.assign(bt.positions.size(), glm::vec3(0.0f));
    compute_bt_neighbors(bt);
    set_bt_normals(mesh, bt);
    return bt;
}

void set_bt_normals(const Primitive& fine, BtMesh& bt) {
    std::vector<glm::vec3> face_normal_sum(bt.positions.size(), glm::vec3(0.0f));
    for (size_t t = 0; t < bt.triangle_count(); ++t) {
        const uint32_t* tri = &bt.indices[3 * t];
        const glm::vec3 area2 =
            glm::cross(bt.positions[tri[1]] - bt.positions[tri[0]], bt.positions[tri[2]] - bt.positions[tri[0]]);
        for (int k = 0; k < 3; ++k) face_normal_sum[tri[k]] += area2;
    }
    const bool from_fine = !fine.normals.empty() && bt.normal_offset.size() == bt.positions.size() + 1;
    for (size_t v = 0; v < bt.positions.size(); ++v) {
        glm::vec3 n(0.0f);
        if (from_fine)
            for (uint32_t i = bt.normal_offset[v]; i < bt.normal_offset[v + 1]; ++i)
                n += fine.normals[bt.normal_sources[i]];
        if (!(glm::length(n) > 1e-6f)) n = face_normal_sum[v];
        bt.normals[v] = glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0.0f, 1.0f, 0.0f);
    }
}

Status repose_bt_mesh(const Primitive& fine, BtMesh& bt) {
    if (bt.source_vertex.size() != bt.positions.size())
        return Error::invalid("repose_bt_mesh: the BT mesh does not say which fine vertex each of its vertices is");
    for (uint32_t v : bt.source_vertex)
        if (v >= fine.positions.size())
            return Error::invalid("repose_bt_mesh: BT vertex source " + std::to_string(v) +
                                  " is past the fine mesh's " + std::to_string(fine.positions.size()) + " vertices");
    for (uint32_t v : bt.normal_sources)
        if (v >= fine.normals.size() && !fine.normals.empty())
            return Error::invalid("repose_bt_mesh: a BT normal source is past the fine mesh's normals");
    for (size_t v = 0; v < bt.positions.size(); ++v) bt.positions[v] = fine.positions[bt.source_vertex[v]];
    set_bt_normals(fine, bt);
    return ok();
}

}  // namespace nlbt
