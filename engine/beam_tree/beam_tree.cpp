// build_beam_tree: input checks, BT meshes to world space, the levels, atlases, culling and the depth-first order.
#include "beam_tree/beam_tree_impl.hpp"
#include "core/clock.hpp"

#include "shared/beam_prepare.glsl"

#include <glm/gtc/matrix_access.hpp>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>

namespace nlbt {

using namespace beam_tree_detail;

namespace {

constexpr int kMaxDepth = 16;
constexpr float kMaxBumpDelta = 0.5235988f;  // 30°, the paper's cap

std::string where(const Scene& scene, const SceneFrame& frame, size_t i, int draw) {
    std::string s = "build_beam_tree: interface " + std::to_string(i) + " (draw " + std::to_string(draw);
    if (draw >= 0 && size_t(draw) < frame.draws.size()) {
        const DrawItem& d = frame.draws[size_t(draw)];
        if (d.node >= 0 && size_t(d.node) < scene.nodes.size())
            s += ", node '" + scene.nodes[size_t(d.node)].name + "'";
    }
    return s + ")";
}

Status check_options(const BeamTreeOptions& o) {
    if (o.max_depth < 0 || o.max_depth > kMaxDepth)
        return Error::invalid("build_beam_tree: max_depth must be 0.." + std::to_string(kMaxDepth) + ", got " +
                              std::to_string(o.max_depth));
    if (o.max_beams_per_level < 1) return Error::invalid("build_beam_tree: max_beams_per_level must be at least 1");
    if (!(o.aspect > 0.0f) || !std::isfinite(o.aspect))
        return Error::invalid("build_beam_tree: aspect must be positive, got " + std::to_string(o.aspect));
    if (o.parameterization == Parameterization::Bump &&
        (!(o.bump_delta >= 0.0f) || o.bump_delta > kMaxBumpDelta || !std::isfinite(o.bump_frequency) ||
         !std::isfinite(o.bump_phase)))
        return Error::invalid("build_beam_tree: bump_delta must be 0..30 degrees (0..0.5236 rad), got " +
                              std::to_string(o.bump_delta) + " rad");
    return ok();
}

Status check_interface(const Scene& scene, const SceneFrame& frame, const BeamInterface& in, size_t i,
                       std::vector<int>& interface_of_draw) {
    const std::string at = where(scene, frame, i, in.draw);
    if (in.draw < 0 || size_t(in.draw) >= frame.draws.size())
        return Error::invalid(at + ": the frame has " + std::to_string(frame.draws.size()) + " draws");
    if (interface_of_draw[size_t(in.draw)] >= 0)
        return Error::invalid(at + ": the draw is already interface " +
                              std::to_string(interface_of_draw[size_t(in.draw)]));
    if (in.kind != SurfaceKind::Mirror && in.kind != SurfaceKind::Refractor)
        return Error::invalid(at + ": only mirrors and refractors spawn beams");
    if (in.kind == SurfaceKind::Refractor && !(in.ior > 0.0f && std::isfinite(in.ior)))
        return Error::invalid(at + ": the index of refraction must be positive, got " + std::to_string(in.ior));
    if (in.bt_mesh == nullptr) return Error::invalid(at + ": no BT mesh");
    const BtMesh& m = *in.bt_mesh;
    if (m.indices.empty() || m.indices.size() % 3 != 0)
        return Error::invalid(at + ": the BT mesh has " + std::to_string(m.indices.size()) +
                              " indices (a positive multiple of 3 is needed)");
    if (m.normals.size() != m.positions.size())
        return Error::invalid(at + ": the BT mesh has " + std::to_string(m.normals.size()) + " normals for " +
                              std::to_string(m.positions.size()) + " vertices");
    if (m.neighbors.size() != m.indices.size())
        return Error::invalid(at + ": the BT mesh has no neighbours (compute_bt_neighbors fills them)");
    for (uint32_t v : m.indices)
        if (v >= m.positions.size())
            return Error::invalid(at + ": BT index " + std::to_string(v) + " out of range (" +
                                  std::to_string(m.positions.size()) + " vertices)");
    if (in.bump_delta) {
        if (in.bump_delta->size() != m.triangle_count())
            return Error::invalid(at + ": " + std::to_string(in.bump_delta->size()) + " bump angles for " +
                                  std::to_string(m.triangle_count()) + " BT triangles");
        for (float d : *in.bump_delta)
            if (!(d >= 0.0f) || !std::isfinite(d))
                return Error::invalid(at + ": a bump angle is negative or not finite");
    }
    interface_of_draw[size_t(in.draw)] = int(i);
    return ok();
}

// The BT mesh in world space for this frame.
Result<WorldInterface> to_world(const Scene& scene, const SceneFrame& frame, const BeamInterface& in, size_t i) {
    const DrawItem& draw = frame.draws[size_t(in.draw)];
    const BtMesh& m = *in.bt_mesh;
    WorldInterface w;
    w.draw = in.draw;
    w.kind = in.kind;
    w.ior = in.ior;
    w.mesh = &m;
    w.bump_delta = in.bump_delta;
    w.positions.resize(m.positions.size());
    w.normals.resize(m.normals.size());
    for (size_t v = 0; v < m.positions.size(); ++v) {
        w.positions[v] = glm::vec3(draw.world * glm::vec4(m.positions[v], 1.0f));
        const glm::vec3 n = draw.normal_matrix * m.normals[v];
        const float len = glm::length(n);
        if (!std::isfinite(w.positions[v].x + w.positions[v].y + w.positions[v].z) || !(len > 0.0f) ||
            !std::isfinite(len))
            return Error::invalid(where(scene, frame, i, in.draw) + ": BT vertex " + std::to_string(v) +
                                  " has a non-finite position or a zero normal in world space");
        w.normals[v] = n / len;
    }
    const size_t tris = m.triangle_count();
    w.face_normals.resize(tris);
    w.face_spheres.resize(tris);
    for (size_t t = 0; t < tris; ++t) {
        const glm::vec3 a = w.corner(t, 0), b = w.corner(t, 1), c = w.corner(t, 2);
        const glm::vec3 n = glm::cross(b - a, c - a);
        const float len = glm::length(n);
        // A mirrored transform turns the winding around: outward is the other side then.
        w.face_normals[t] = len > 0.0f ? (draw.mirrored ? -n : n) / len : glm::vec3(0.0f);
        const glm::vec3 centre = (a + b + c) / 3.0f;
        const float r = std::max({glm::distance(centre, a), glm::distance(centre, b), glm::distance(centre, c)});
        w.face_spheres[t] = glm::vec4(centre, r * 1.0001f + 1e-6f * glm::length(centre));
    }
    return w;
}

// Appends one level made of the candidates: beams, atlas, parent links.
Status add_level(BeamTree& tree, std::vector<Candidate>& candidates, int level,
                 const std::vector<WorldInterface>& interfaces, const BeamTreeOptions& options) {
    const std::string name = "build_beam_tree: level " + std::to_string(level);
    if (candidates.size() > options.max_beams_per_level)
        return Error::invalid(name + " needs " + std::to_string(candidates.size()) +
                              " beams, more than the budget of " + std::to_string(options.max_beams_per_level) +
                              " per level (BeamTreeOptions::max_beams_per_level)");
    auto atlas = layout_atlas(candidates.size(), options.atlas);
    if (!atlas)
        return Error::invalid(name + " (" + std::to_string(candidates.size()) + " beams): " + atlas.error().message);
    BeamLevel out;
    out.first = int(tree.beams.size());
    out.count = int(candidates.size());
    out.atlas = std::move(atlas.value());
    const Parameterization param = level == 1 ? options.parameterization : options.deep_parameterization;
    const unsigned kind = param == Parameterization::S3     ? NLBT_BEAM_S3
                          : param == Parameterization::Bump ? NLBT_BEAM_BUMP
                                                            : NLBT_BEAM_C0;
    for (size_t i = 0; i < candidates.size(); ++i) {
        const Candidate& c = candidates[i];
        const WorldInterface& wi = interfaces[size_t(c.interface)];
        TreeBeam b;
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = wi.vertex(size_t(c.triangle), k);
            const VertexDirection& d = c.dirs[size_t(k)];
            b.beam.base[k] = glm::vec4(wi.positions[v], 1.0f);
            b.beam.dirs[k] = glm::vec4(d.unit * d.length, 0.0f);
            b.beam.normals[k] = glm::vec4(wi.normals[v], 0.0f);
            if (d.tir) b.tir_mask |= 1u << k;
            tree.stats.tir_vertices += d.tir ? 1 : 0;
        }
        b.beam.bump = glm::vec4(options.bump_delta, options.bump_frequency, options.bump_phase, 0.0f);
        b.beam.kind = glm::uvec4(kind, NLBT_BEAM_KEEP_LENGTHS, 0u, 0u);
        // A normal-mapped mirror: C0 followed by its map's perturbation (§4.3.2), bounded by its triangle's δ.
        if (wi.bump_delta && wi.kind == SurfaceKind::Mirror && !c.reflection) {
            const float delta = (*wi.bump_delta)[size_t(c.triangle)];
            if (delta > 0.0f) {
                b.beam.bump = glm::vec4(delta, 0.0f, 0.0f, 0.0f);
                b.beam.kind = glm::uvec4(NLBT_BEAM_BUMP, NLBT_BEAM_MAPPED, 0u, 0u);
            }
        }
        b.info = glsl::beam_prepare(b.beam);
        b.parent = c.parent;
        b.level = level;
        b.interface = c.interface;
        b.draw = wi.draw;
        b.bt_triangle = c.triangle;
        b.region = int(i);
        b.medium = c.medium;
        b.fresnel_reflection = c.reflection;
        const int index = out.first + int(i);
        if (c.parent >= 0) {
            TreeBeam& p = tree.beams[size_t(c.parent)];
            if (p.child_count == 0) p.first_child = index;
            assert(p.first_child + p.child_count == index && "children of one parent must be contiguous");
            p.child_count += 1;
        }
        tree.beams.push_back(b);
    }
    tree.levels.push_back(std::move(out));
    tree.stats.beams_per_level.push_back(int(candidates.size()));
    return ok();
}

void post_order(const BeamTree& tree, int b, std::vector<int>& order) {
    const TreeBeam& beam = tree.beams[size_t(b)];
    for (int c = beam.first_child; c < beam.first_child + beam.child_count; ++c) post_order(tree, c, order);
    order.push_back(b);
}

}  // namespace

Result<std::vector<BeamInterface>> find_beam_interfaces(
    const Scene& scene, const SceneFrame& frame,
    const std::function<const BtMesh*(int mesh, int primitive)>& bt_mesh_of) {
    std::vector<BeamInterface> out;
    for (size_t d = 0; d < frame.draws.size(); ++d) {
        const DrawItem& draw = frame.draws[d];
        const Primitive& prim = scene.meshes[size_t(draw.mesh)].primitives[size_t(draw.primitive)];
        const Material& mat = scene.material(prim.material);
        const SurfaceKind kind = mat.kind();
        if (kind != SurfaceKind::Mirror && kind != SurfaceKind::Refractor) continue;
        BeamInterface in;
        in.draw = int(d);
        in.kind = kind;
        in.ior = mat.ior;
        in.bt_mesh = bt_mesh_of(draw.mesh, draw.primitive);
        if (in.bt_mesh == nullptr)
            return Error::invalid(
                "find_beam_interfaces: " + scene.source + ": node '" + scene.nodes[size_t(draw.node)].name +
                "', mesh '" + scene.meshes[size_t(draw.mesh)].name + "' primitive " + std::to_string(draw.primitive) +
                " is a " + (kind == SurfaceKind::Mirror ? "mirror" : "refractor") + " without a BT mesh");
        out.push_back(in);
    }
    return out;
}

Result<BeamTree> build_beam_tree(const Scene& scene, const SceneFrame& frame, std::span<const BeamInterface> interfaces,
                                 const BeamTreeOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    NLBT_TRY(check_options(options));
    std::vector<int> interface_of_draw(frame.draws.size(), -1);
    for (size_t i = 0; i < interfaces.size(); ++i)
        NLBT_TRY(check_interface(scene, frame, interfaces[i], i, interface_of_draw));
    std::vector<WorldInterface> world;
    for (size_t i = 0; i < interfaces.size(); ++i) {
        auto w = to_world(scene, frame, interfaces[i], i);
        if (!w) return w.error();
        world.push_back(std::move(w.value()));
    }
    std::vector<size_t> draw_triangles(frame.draws.size());
    for (size_t d = 0; d < frame.draws.size(); ++d) {
        const DrawItem& draw = frame.draws[d];
        draw_triangles[d] = scene.meshes[size_t(draw.mesh)].primitives[size_t(draw.primitive)].triangle_count();
    }

    BeamTree tree;
    EyeBeam eye;
    eye.eye = glm::vec3(frame.camera.world[3]);
    eye.view_projection = frame.camera.projection(options.aspect) * frame.camera.view();
    // An application's projection may be infinite or reverse-Z: culling by its far plane is left out (conservative).
    eye.far_plane = frame.camera.zfar.has_value() && !frame.camera.projection_matrix;
    if (options.light) {
        // The light's window as an orthographic frustum: x, y as the caustic map's, depth from a slab above the top.
        const glsl::CausticView& v = *options.light;
        eye.parallel = true;
        eye.direction = glm::normalize(glm::vec3(v.light));
        glm::mat4 clip = v.matrix;
        clip = glm::row(clip, 2, glm::row(v.matrix, 2) + glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
        eye.view_projection = clip;
        eye.far_plane = false;
        const glm::vec4 origin = glm::inverse(v.matrix) * glm::vec4(0.0f, 0.0f, -1.0f, 1.0f);
        eye.eye = glm::vec3(origin) / origin.w;
    }
    tree.eye = eye.eye;
    double cull_ms = 0.0;
    int next_group = 0;
    for (int level = 1; level <= options.max_depth; ++level) {
        std::vector<Candidate> candidates =
            level == 1 ? eye_children(eye, world, options.fresnel, tree.stats)
                       : beam_children(tree, tree.levels.back(), world, interface_of_draw, options.fresnel, tree.stats);
        if (candidates.empty()) break;
        if (level > 1) blend_directions(candidates, tree, world, options.blend);
        NLBT_TRY(add_level(tree, candidates, level, world, options));
        next_group = assign_groups(tree, tree.levels.back(), world, next_group);
        const auto c0 = std::chrono::steady_clock::now();
        cull_level(tree, tree.levels.back(), frame, draw_triangles);
        cull_ms += ms_since(c0);
    }
    if (!tree.levels.empty()) {
        const BeamLevel& top = tree.levels.front();
        for (int b = top.first; b < top.first + top.count; ++b) post_order(tree, b, tree.render_order);
    }
    tree.stats.cull_ms = cull_ms;
    tree.stats.build_ms = ms_since(t0) - cull_ms;
    return tree;
}

}  // namespace nlbt
