// The frame loop of the method: beam tree → culled beam passes → atlas shading → composite.
#include "render/beam_renderer.hpp"
#include "core/clock.hpp"

#include "beam/beam_pass.hpp"
#include "beam/pair_pipeline.hpp"
#include "bt/bt_bump.hpp"
#include "bt/bt_resolution.hpp"
#include "bt/fine_mapping.hpp"
#include "render/atlas_shade.hpp"
#include "render/bump_beams.hpp"
#include "render/bump_directions.hpp"
#include "render/caustic_pass.hpp"
#include "render/eye_pass.hpp"
#include "render/frame_geometry.hpp"
#include "render/shading_data.hpp"

#include "shared/beam_bounds.glsl"
#include "shared/beam_ray.glsl"
#include "shared/composite_data.h"
#include "shared/shading.glsl"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <thread>

namespace nlbt {

namespace {

// A mirror primitive of the scene: its BT mesh and the map that textures it, and where they sit in the
// composite's static buffers.
struct MirrorPrimitive {
    int mesh = -1, primitive = -1;
    BtMesh bt;
    FineToBtMap map;
    size_t fine_vertices = 0, fine_indices = 0;  // the fine mesh's counts when built: a re-pose keeps them
    uint32_t fine_base = 0;                      // its offset table in the candidate buffer
    uint32_t bt_triangle_base = 0;
    // A normal-mapped mirror: corner frames and δ per BT triangle (empty vectors: smooth), its map and scale.
    BtBump bump;
    int normal_texture = -1;
    float normal_scale = 1.0f;
};

}  // namespace

// The public enum is the shaders' mode code.
static_assert(unsigned(Bounds::Paper) == NLBT_BOUND_PAPER && unsigned(Bounds::Hou) == NLBT_BOUND_HOU &&
              unsigned(Bounds::Full) == NLBT_BOUND_FULL && unsigned(Bounds::Tight) == NLBT_BOUND_TIGHT);

Status validate(const BeamOptions& o) {
    if (o.bt_triangles && *o.bt_triangles < 1)
        return Error::invalid("bt_triangles " + std::to_string(*o.bt_triangles) +
                              ": a mirror needs at least 1 BT triangle");
    if (!(o.bt_error_degrees > 0.0f) || !(o.bt_error_degrees < 90.0f))
        return Error::invalid("bt_error_degrees " + std::to_string(o.bt_error_degrees) +
                              ": the BT meshes' reflection error bound must be within (0, 90) degrees");
    if (o.bt_max_triangles < 1)
        return Error::invalid("bt_max_triangles " + std::to_string(o.bt_max_triangles) +
                              ": at least 1 BT triangle per mirror must be allowed");
    if (o.atlas_size < 16 || o.atlas_size > 16384)
        return Error::invalid("atlas_size " + std::to_string(o.atlas_size) +
                              ": the atlas side must be within 16..16384");
    if (o.max_beams < 1) return Error::invalid("max_beams 0: at least one beam must be allowed");
    if (o.caustics && !o.shadows)
        return Error::invalid(
            "caustics: light through refractors needs shadows (the refractor must block the light's "
            "straight path, or what lies behind it is lit twice)");
    if (o.caustics && (o.caustic_map_size < 16 || o.caustic_map_size > 4096))
        return Error::invalid("caustic_map_size " + std::to_string(o.caustic_map_size) +
                              ": the caustic map's side must be within 16..4096");
    if (o.shadows && (o.shadow_map_size < 16 || o.shadow_map_size > 16384))
        return Error::invalid("shadow_map_size " + std::to_string(o.shadow_map_size) +
                              ": the shadow map's side must be within 16..16384");
    if (o.max_depth < 1 || o.max_depth > BeamOptions::kMaxDepth)
        return Error::invalid("max_depth " + std::to_string(o.max_depth) +
                              ": the beam tree's depth must be within 1.." + std::to_string(BeamOptions::kMaxDepth));
    if (unsigned(o.bounding) > NLBT_BOUND_TIGHT)
        return Error::invalid("bounding: unknown bounding mode " + std::to_string(unsigned(o.bounding)));
    if (!(o.bump_split_degrees >= 0.1f && o.bump_split_degrees <= 60.0f))
        return Error::invalid("bump_split_degrees " + std::to_string(o.bump_split_degrees) +
                              ": a sub-beam's perturbation target must be within 0.1..60 degrees");
    if (!(o.lod_error_px > 0.0f) || !std::isfinite(o.lod_error_px))
        return Error::invalid("lod_error_px " + std::to_string(o.lod_error_px) +
                              ": the LOD error budget must be a positive number of texels");
    if (o.parameterization == Parameterization::Bump)
        return Error::invalid(
            "parameterization: bump-mapped beams are not part of the mirror renderer yet (use C0 "
            "or S3)");
    return ok();
}

BoundSource resolved_bound_source(const BeamOptions& options, const gpu::Device& device) {
    if (options.bound_source) return *options.bound_source;
    return device.info().features.software ? BoundSource::CpuTriangle : BoundSource::GpuPrepass;
}

struct BeamRenderer::Impl {
    gpu::Device* device = nullptr;
    const Scene* scene = nullptr;
    BeamOptions options;
    std::unique_ptr<EyePass> eye;
    std::unique_ptr<BeamPass> beams;
    std::unique_ptr<PairPipeline> pairs;
    std::unique_ptr<AtlasShadePass> shade;
    // GPU time of the beam pass, atlas shading and composite (null without timestamps).
    enum TimedStage : uint32_t { kTimedBeams, kTimedShade, kTimedComposite, kTimedBump, kTimedStages };
    std::unique_ptr<gpu::GpuTimer> timer;
    std::vector<MirrorPrimitive> mirrors;
    std::map<std::pair<int, int>, size_t> mirror_of;               // (mesh, primitive) → mirrors index
    std::vector<BtMeshInfo> bt_infos;                              // per mirror, as mirrors
    std::map<std::pair<int, int>, LodChain> lods;                  // (mesh, primitive) → its LOD chain (options.lod)
    std::unique_ptr<gpu::Buffer> fine, bt_vertices, bt_triangles;  // static
    std::unique_ptr<gpu::Buffer> mirror_draws, bt_regions, eye_counters;  // per frame
    // Shaded atlases: level L writes [L % 2] and reads its child level's from [(L + 1) % 2].
    std::array<std::unique_ptr<gpu::Texture>, 2> atlas_colors;
    // Per level below the first: its beams as their parents' shading finds them ([k]: level k + 2).
    std::vector<std::unique_ptr<gpu::Buffer>> child_ranges, child_beams;
    // Per level ([k]: level k + 1): its beams and regions, for the shading's environment along their rays.
    std::vector<std::unique_ptr<gpu::Buffer>> level_beams, level_regions;
    // Every beam of the frame's tree with its region, by tree index: the rays the shading and the composite look
    // pictures up along (Fresnel weights, the ray-matched lookup).
    std::unique_ptr<gpu::Buffer> tree_beams;
    std::vector<uint8_t> refractor_draw;  // per frame draw: 1 for a refractor (this frame's interfaces)
    BeamBatch::Draw::Sides own_sides(const TreeBeam& tb, const SceneFrame& frame) const;
    std::unique_ptr<gpu::Sampler> nearest;
    BeamTargets targets;
    // Caustics (options.caustics): the light beams' targets, their per-beam records, the splat.
    BeamTargets light_targets;
    std::unique_ptr<gpu::Buffer> light_beams, light_regions, light_shares;
    std::unique_ptr<CausticPass> caustic_pass;
    Status light_through_refractors(const SceneFrame& frame, const std::vector<BeamInterface>& interfaces,
                                    FrameGeometry& geometry, const std::vector<uint8_t>& mirror_draw,
                                    const std::vector<glsl::ShadeTriangle>& shade_triangles, BeamBatch& batch,
                                    BeamFrameStats& st, FrameReadbacks& pending);
    // Normal-mapped mirrors: the pass that writes their beams' rays, and the level's direction atlas it writes.
    std::unique_ptr<BumpDirectionPass> bump_pass;
    std::unique_ptr<gpu::Texture> directions;
    // The level being rendered: per region (tree beam) its sub-beams in the batch, [first, first + count) (count 0:
    // drawn whole).
    std::vector<uint32_t> sub_first, sub_count;
    // Per region: a split beam's cone of all its rays (append_sub_beams' `parent`), which culls for its sub-beams.
    std::vector<glsl::BeamInfo> sub_parent;

    Status build_mirrors();
    // Packs every mirror's BT mesh and candidate lists into the composite's buffers (fine, bt_vertices,
    // bt_triangles) and sets their offsets.
    Status upload_mirrors();
    // A deforming mirror: its BT mesh and fine map follow the fine surface (repose_bt_mesh, follow_fine_to_bt).
    Status repose_mirror(size_t index);
    // Per beam of the tree, the triangles of each object its culling kept: the object's LOD level chosen for that
    // beam (options.lod), else its full mesh. Mirrors are always drawn in full: a hit on one finds its child beam
    // through the fine triangle's BT candidates.
    using ObjectRanges = std::vector<std::vector<FrameGeometry::Range>>;
    ObjectRanges object_ranges(const BeamTree& tree, const SceneFrame& frame, FrameGeometry& geometry,
                               const std::vector<uint8_t>& mirror_draw, BeamFrameStats& st) const;
    // One level's beams' draws in the tree's depth-first order: whole culled objects (the pair pipeline culls
    // their triangles on the GPU), or runs of the triangles that the CPU's per-triangle test keeps.
    void whole_object_draws(const BeamTree& tree, int level, const SceneFrame& frame, FrameGeometry& geometry,
                            const ObjectRanges& objects, BeamBatch& batch, BeamFrameStats& st) const;
    void cull_triangles(const BeamTree& tree, int level, const SceneFrame& frame, FrameGeometry& geometry,
                        const ObjectRanges& objects, const std::vector<glsl::ShadeTriangle>& shade_triangles,
                        BeamBatch& batch, BeamFrameStats& st) const;
    // Renders one level's beams into targets (hits, depth).
    Status render_level(const BeamTree& tree, int level, const SceneFrame& frame, FrameGeometry& geometry,
                        const ObjectRanges& objects, const std::vector<glsl::ShadeTriangle>& shade_triangles,
                        BeamBatch& batch, BeamFrameStats& st, FrameReadbacks& pending, BeamTargets& into);
    // Everything of a frame but its picture's way out: the tree, the levels, the eye pass with the composite,
    // submitted without a wait; what the GPU counts goes to `pending`.
    Status draw_frame(const SceneFrame& frame, int width, int height, BeamFrameStats& st, FrameReadbacks& pending);
    // Normal-mapped mirrors' beams of the level (NLBT_BEAM_FLAG_MAPPED): their rays into the direction atlas.
    // Split ones (BeamOptions::bump_split) into their sub-beams, appended to the batch after the level's beams.
    Status bump_directions(const BeamTree& tree, int level, const SceneFrame& frame, BeamBatch& batch,
                           BeamFrameStats& st);
    // Uploads how level `level`'s beams find their children (level + 1) for its shading.
    Status upload_children(const BeamTree& tree, int level);
    Status ensure_buffer(std::unique_ptr<gpu::Buffer>& b, size_t bytes, const char* name) {
        bytes = std::max<size_t>(bytes, 16);
        if (b && b->desc().size >= bytes) return ok();
        auto r = device->create_buffer({bytes + bytes / 4, gpu::BufferUsageStorage, name});
        if (!r) return r.error();
        b = std::move(r).value();
        return ok();
    }
    Status upload(std::unique_ptr<gpu::Buffer>& b, const void* data, size_t bytes, const char* name) {
        NLBT_TRY(ensure_buffer(b, bytes, name));
        if (bytes) device->write_buffer(*b, 0, data, bytes);
        return ok();
    }
};

Status BeamRenderer::Impl::build_mirrors() {
    mirrors.clear();
    mirror_of.clear();
    bt_infos.clear();
    for (size_t m = 0; m < scene->meshes.size(); ++m) {
        const Mesh& mesh = scene->meshes[m];
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Primitive& prim = mesh.primitives[p];
            // Refractors get BT meshes as mirrors do: the tree refracts (and with Fresnel also reflects) through them.
            const SurfaceKind kind = scene->material(prim.material).kind();
            if (kind != SurfaceKind::Mirror && kind != SurfaceKind::Refractor) continue;
            MirrorPrimitive mp;
            mp.mesh = int(m);
            mp.primitive = int(p);
            const size_t fine_triangles = prim.indices.size() / 3;
            const auto failed = [&](const Error& e) {
                return Error::invalid("mirror mesh '" + mesh.name + "' primitive " + std::to_string(p) + ": " +
                                      e.message);
            };
            BtMeshInfo info;
            info.mesh = int(m);
            info.primitive = int(p);
            info.fine_triangles = fine_triangles;
            mp.fine_vertices = prim.positions.size();
            mp.fine_indices = prim.indices.size();
            if (!prim.bt_indices.empty()) {
                mp.bt = bt_mesh_over(prim, prim.bt_indices);
                if (mp.bt.triangle_count() == 0)
                    return failed(Error::invalid("bt_indices: every BT triangle collapses (welded corners)"));
                auto map = map_fine_to_bt(prim, mp.bt);
                if (!map) return failed(map.error());
                mp.map = std::move(map).value();
                const BtMeshError error = measure_bt_error(prim, mp.bt, mp.map);
                info.given = true;
                info.error_degrees = error.reflection.quantile_degrees;
                info.mean_error_degrees = error.reflection.mean_degrees;
            } else if (!options.bt_triangles) {
                BtResolutionOptions ro;
                ro.max_error_degrees = options.bt_error_degrees;
                ro.max_triangles = options.bt_max_triangles;
                ro.min_triangles = std::min(ro.min_triangles, ro.max_triangles);
                auto chosen = build_bt_mesh_for_error(prim, ro);
                if (!chosen) return failed(chosen.error());
                mp.bt = std::move(chosen->mesh);
                mp.map = std::move(chosen->map);
                info.chosen = true;
                info.bound_met = chosen->bound_met;
                info.error_degrees = chosen->error.reflection.quantile_degrees;
                info.mean_error_degrees = chosen->error.reflection.mean_degrees;
            } else {
                if (fine_triangles <= size_t(*options.bt_triangles)) {
                    mp.bt = bt_mesh_from_procedural(prim);  // coarse enough already: its own BT mesh
                } else {
                    auto bt = build_bt_mesh(prim, *options.bt_triangles);
                    if (!bt) return failed(bt.error());
                    mp.bt = std::move(bt).value();
                }
                auto map = map_fine_to_bt(prim, mp.bt);
                if (!map) return failed(map.error());
                mp.map = std::move(map).value();
                const BtMeshError error = measure_bt_error(prim, mp.bt, mp.map);
                info.error_degrees = error.reflection.quantile_degrees;
                info.mean_error_degrees = error.reflection.mean_degrees;
            }
            // The composite's per-pixel loop runs over the candidate lists (a deforming mirror's are rebuilt each
            // frame by follow_fine_to_bt, unpruned).
            prune_candidates(prim, mp.bt, mp.map);
            info.bt_triangles = mp.bt.triangle_count();
            const Material& material = scene->material(prim.material);
            if (kind == SurfaceKind::Mirror && material.normal_texture >= 0) {
                const SceneTexture& tex = scene->textures[size_t(material.normal_texture)];
                auto bump = build_bt_bump(prim, mp.bt, scene->images[size_t(tex.image)], tex, material.normal_scale);
                if (!bump) return failed(bump.error());
                mp.bump = std::move(bump).value();
                mp.normal_texture = material.normal_texture;
                mp.normal_scale = material.normal_scale;
                info.bump = true;
                info.bump_max_delta_degrees = mp.bump.max_delta * 57.29578f;
                info.bump_flat_triangles = mp.bump.flat_triangles;
            }
            bt_infos.push_back(info);
            mirror_of[{mp.mesh, mp.primitive}] = mirrors.size();
            mirrors.push_back(std::move(mp));
        }
    }
    return upload_mirrors();
}

Status BeamRenderer::Impl::upload_mirrors() {
    std::vector<uint32_t> fine_data;
    std::vector<glm::vec4> vertices;
    std::vector<glm::uvec4> triangles;
    for (MirrorPrimitive& mp : mirrors) {
        {
            // Candidate buffer: the offset table (absolute indices), then the candidates.
            mp.fine_base = uint32_t(fine_data.size());
            const uint32_t list_base = mp.fine_base + uint32_t(mp.map.candidate_offset.size());
            for (uint32_t o : mp.map.candidate_offset) fine_data.push_back(list_base + o);
            fine_data.insert(fine_data.end(), mp.map.candidates.begin(), mp.map.candidates.end());
            const uint32_t vbase = uint32_t(vertices.size() / 2);
            for (size_t v = 0; v < mp.bt.positions.size(); ++v) {
                vertices.emplace_back(mp.bt.positions[v], 1.0f);
                vertices.emplace_back(mp.bt.normals[v], 0.0f);
            }
            mp.bt_triangle_base = uint32_t(triangles.size());
            for (size_t t = 0; t < mp.bt.triangle_count(); ++t)
                triangles.emplace_back(vbase + mp.bt.indices[3 * t], vbase + mp.bt.indices[3 * t + 1],
                                       vbase + mp.bt.indices[3 * t + 2], 0u);
        }
    }
    NLBT_TRY(upload(fine, fine_data.data(), fine_data.size() * sizeof(uint32_t), "fine-to-BT candidates"));
    NLBT_TRY(upload(bt_vertices, vertices.data(), vertices.size() * sizeof(glm::vec4), "BT vertices"));
    NLBT_TRY(upload(bt_triangles, triangles.data(), triangles.size() * sizeof(glm::uvec4), "BT triangles"));
    return ok();
}

BeamRenderer::Impl::ObjectRanges BeamRenderer::Impl::object_ranges(const BeamTree& tree, const SceneFrame& frame,
                                                                   FrameGeometry& geometry,
                                                                   const std::vector<uint8_t>& mirror_draw,
                                                                   BeamFrameStats& st) const {
    ObjectRanges out(tree.beams.size());
    for (int b : tree.render_order) {
        const TreeBeam& tb = tree.beams[size_t(b)];
        const BeamLevel& level = tree.levels.at(size_t(tb.level - 1));
        for (uint32_t d : tree.draws_of(size_t(b))) {
            // The beam's own interface (kept in the list of a beam inside its refractor) has its own draw, with the
            // fine triangles under the base left out (whole_object_draws, cull_triangles).
            if (int(d) == tb.draw) continue;
            int lod = 0;
            if (const LodChain* chain = geometry.chain(d); chain && chain->levels.size() > 1 && !mirror_draw[d]) {
                const DrawItem& item = frame.draws[d];
                const float density =
                    beam_box_density(tb.info, level.atlas.regions[size_t(tb.region)], item.world_bounds);
                lod = select_lod(*chain, max_scale(item.world), density, options.lod_error_px);
            }
            out[size_t(b)].push_back(geometry.range(d, lod));
            if (lod > 0) {
                ++st.lod_object_pairs;
                st.lod_pairs_saved += geometry.range(d, 0).count() - out[size_t(b)].back().count();
            }
        }
    }
    return out;
}

// The sides of its own refractor a beam's rays may hit: those facing the medium they travel in. Its rays start on the
// BT triangle, a chord under the fine surface, so they cross that surface near their base from the other side (an
// exit beam leaving a glass sphere meets its outer skin from inside at once); those crossings are not hits. (A
// mirror is one-sided already, and any of its sides may face another part of it.)
BeamBatch::Draw::Sides BeamRenderer::Impl::own_sides(const TreeBeam& tb, const SceneFrame& frame) const {
    if (size_t(tb.draw) >= refractor_draw.size() || !refractor_draw[size_t(tb.draw)])
        return BeamBatch::Draw::Sides::Both;
    const bool inside = tb.medium == tb.interface;
    const bool mirrored = glm::determinant(glm::mat3(frame.draws[size_t(tb.draw)].world)) < 0.0f;
    // The outside is the side the counter-clockwise winding faces, unless the transform mirrors.
    return inside == mirrored ? BeamBatch::Draw::Sides::CounterClockwise : BeamBatch::Draw::Sides::Clockwise;
}

void BeamRenderer::Impl::whole_object_draws(const BeamTree& tree, int level, const SceneFrame& frame,
                                            FrameGeometry& geometry, const ObjectRanges& objects, BeamBatch& batch,
                                            BeamFrameStats& st) const {
    for (int b : tree.render_order) {
        const TreeBeam& tb = tree.beams[size_t(b)];
        if (tb.level != level) continue;
        const uint32_t region = uint32_t(tb.region);
        for (const FrameGeometry::Range& r : objects[size_t(b)]) {
            st.pairs_after_object_cull += r.count();
            BeamBatch::Draw draw{region, r.first, r.count()};
            draw.cull = true;
            batch.draws.push_back(draw);
        }
        // The beam's own reflector, without the fine triangles that may land on its base (see cull_triangles).
        const DrawItem& own = frame.draws[size_t(tb.draw)];
        const MirrorPrimitive& mp = mirrors[mirror_of.at({own.mesh, own.primitive})];
        const FrameGeometry::Range r = geometry.range(size_t(tb.draw), 0);
        BeamBatch::Draw draw{region, r.first, r.count()};
        draw.cull = true;
        draw.exclude_bt = uint32_t(tb.bt_triangle);
        draw.exclude_lists = mp.fine_base;
        draw.sides = own_sides(tb, frame);
        st.pairs_after_object_cull += draw.count;
        batch.draws.push_back(draw);
    }
}

void BeamRenderer::Impl::cull_triangles(const BeamTree& tree, int level, const SceneFrame& frame,
                                        FrameGeometry& geometry, const ObjectRanges& objects,
                                        const std::vector<glsl::ShadeTriangle>& shade_triangles, BeamBatch& batch,
                                        BeamFrameStats& st) const {
    // Kept triangles go out as runs; gaps of a few culled triangles are drawn anyway, which costs less than
    // another draw.
    std::vector<glm::vec4> spheres(shade_triangles.size());
    for (size_t t = 0; t < spheres.size(); ++t)
        spheres[t] = glsl::beam_triangle_sphere(glm::vec3(shade_triangles[t].p[0]), glm::vec3(shade_triangles[t].p[1]),
                                                glm::vec3(shade_triangles[t].p[2]));
    // Per triangle the counter-clockwise normal and the sides rays may hit (BeamBatch::triangles' w), for the
    // back-face test against each beam's cone (beam_may_face).
    std::vector<glm::vec4> facing(shade_triangles.size());
    for (size_t t = 0; t < facing.size(); ++t) {
        const glm::vec3 a(batch.triangles[3 * t]), b(batch.triangles[3 * t + 1]), c(batch.triangles[3 * t + 2]);
        facing[t] = glm::vec4(glm::cross(b - a, c - a), batch.triangles[3 * t].w);
    }
    // Clusters: aligned blocks of kCluster triangles of the frame's list, boxed once a frame. A beam first tests
    // a cluster's sphere against its cone, then the box (beam_box_empty), and only then the cluster's own
    // triangles: most triangles inside a beam's cone are still out of its reach (85 % at the paper's scale), and
    // they come in runs. A block may straddle two objects; its box then holds both parts, which only costs
    // rejections.
    constexpr uint32_t kCluster = 32;
    struct Cluster {
        glm::vec3 lo{INFINITY}, hi{-INFINITY};
    };
    std::vector<Cluster> clusters((shade_triangles.size() + kCluster - 1) / kCluster);
    for (size_t t = 0; t < shade_triangles.size(); ++t) {
        Cluster& c = clusters[t / kCluster];
        for (int k = 0; k < 3; ++k) {
            c.lo = glm::min(c.lo, glm::vec3(shade_triangles[t].p[k]));
            c.hi = glm::max(c.hi, glm::vec3(shade_triangles[t].p[k]));
        }
    }
    // Per beam, the verdict on the cluster of the triangle asked about last (the runs go through a cluster in order).
    struct ClusterTest {
        const glsl::BeamInfo* beam;
        const std::vector<Cluster>* clusters;
        const uint32_t* parent = nullptr;  // a sub-beam's: its beam's verdicts (parent_masks)
        size_t index = SIZE_MAX;
        bool reachable = false;
        size_t rejected = 0;  // triangles of the ranges asked about that lay in rejected clusters
        bool operator()(uint32_t t) {
            if (t / kCluster != index) {
                index = t / kCluster;
                const Cluster& c = (*clusters)[index];
                const glm::vec3 centre = 0.5f * (c.lo + c.hi);
                reachable = (!parent || parent[index] != 0) &&
                            glsl::beam_may_reach(*beam, centre, glm::length(c.hi - centre)) &&
                            !glsl::beam_box_empty(*beam, c.lo, c.hi);
            }
            if (!reachable) ++rejected;
            return reachable;
        }
        // Where t's cluster was rejected, the end of it (capped at `end`): emit_runs steps over the rest at once.
        uint32_t rejected_until(uint32_t t, uint32_t end) {
            if ((*this)(t)) return t;
            const uint32_t stop = std::min(end, uint32_t((t / kCluster + 1) * kCluster));
            rejected += stop - t - 1;
            return stop;
        }
    };
    constexpr uint32_t kGap = 4;
    // keep(t): 0 culled (may still be drawn inside a run), 1 drawn, 2 must not be drawn. skip(t): where t's cluster
    // is rejected, the triangle after it (its triangles count as keep's `out` each: 0 or 2), else t.
    auto emit_runs = [](std::vector<BeamBatch::Draw>& draws, uint32_t region, uint32_t first, uint32_t end,
                        BeamBatch::Draw::Sides sides, int out, auto&& skip, auto&& keep) {
        const auto emit = [&](uint32_t from, uint32_t to) {
            BeamBatch::Draw d{region, from, to - from};
            d.sides = sides;
            draws.push_back(d);
        };
        uint32_t run = 0, run_end = 0;
        bool open = false;
        for (uint32_t t = first; t < end; ++t) {
            // A rejected cluster: its triangles would each answer `out`, which only closes a run (2) or lets the gap
            // grow (0), so it is stepped over as one.
            if (const uint32_t after = skip(t); after > t) {
                if (out == 2 && open) {
                    emit(run, run_end);
                    open = false;
                }
                t = after - 1;
                continue;
            }
            const int k = keep(t);
            if (k == 2 && open) {
                emit(run, run_end);
                open = false;
            }
            if (k != 1) continue;
            if (open && t - run_end <= kGap) {
                run_end = t + 1;
                continue;
            }
            if (open) emit(run, run_end);
            run = t;
            run_end = t + 1;
            open = true;
        }
        if (open) emit(run, run_end);
    };
    struct Job {
        const TreeBeam* beam;
        FrameGeometry::Range own;    // its reflector's full triangles
        const glsl::BeamInfo* info;  // the beam's, or one of its sub-beams' (bump_split)
        uint32_t region;             // the batch beam the draws render
        // A sub-beam's: per cluster, a bit per triangle that its beam's rays can reach (0: the cluster is out).
        const uint32_t* parent = nullptr;
    };
    auto cull_beam = [&](const Job& job, std::vector<BeamBatch::Draw>& draws, size_t& after_object_cull,
                         size_t& cluster_rejected) {
        const TreeBeam& tb = *job.beam;
        const uint32_t region = job.region;
        const glsl::BeamInfo& info = *job.info;
        ClusterTest cluster{&info, &clusters, job.parent};
        // Its cluster first, then the triangle's own sphere and facing.
        auto reachable = [&](uint32_t t) {
            const glsl::ShadeTriangle& st = shade_triangles[t];
            if (job.parent && ((job.parent[t / kCluster] >> (t % kCluster)) & 1u) == 0u) return false;
            return cluster(t) &&
                   glsl::beam_may_reach_triangle(info, spheres[t], glm::vec3(st.p[0]), glm::vec3(st.p[1]),
                                                 glm::vec3(st.p[2])) &&
                   glsl::beam_may_face(info, glm::vec3(facing[t]), facing[t].w);
        };
        for (const FrameGeometry::Range& r : objects[size_t(&tb - tree.beams.data())]) {
            after_object_cull += r.count();
            emit_runs(
                draws, region, r.first, r.end, BeamBatch::Draw::Sides::Both, 0,
                [&](uint32_t t) { return cluster.rejected_until(t, r.end); },
                [&](uint32_t t) { return reachable(t) ? 1 : 0; });
        }
        // The beam's own reflector, so that it sees its other parts (the spout in the body, the knob in the
        // lid): a mirror in a mirror, shown by the next level's beams (or the fallback beyond the last level). Rays
        // start on the coarse BT triangle, under the fine surface that bulges over it, so the fine triangles that may
        // land on the base itself are left out: those the beam's rays would cross at t ≈ 0. (Leaving out the base's
        // whole vertex ring too loses the knob seen in the lid and gains nothing: no false hit showed on the teapot
        // with the base alone.)
        const DrawItem& own = frame.draws[size_t(tb.draw)];
        const MirrorPrimitive& mp = mirrors[mirror_of.at({own.mesh, own.primitive})];
        const uint32_t base = uint32_t(tb.bt_triangle);
        const FrameGeometry::Range own_range = job.own;
        const uint32_t own_first = own_range.first;
        after_object_cull += own_range.count();
        // Of the rest, only what reaches into the half-space the rays leave into (SelfReach: the tree's rule
        // for the child beams on the beam's own reflector). A rule, not a cull: a triangle it leaves out is never
        // drawn, not even inside a run (where it could be hit at t ≈ 0 like the base's own).
        const SelfReach self = self_reach(tb);
        // Out of reach (a rejected cluster): never drawn, so no run need hold it.
        const auto own_skip = [&](uint32_t t) { return cluster.rejected_until(t, own_range.end); };
        emit_runs(draws, region, own_first, own_range.end, own_sides(tb, frame), 2, own_skip, [&](uint32_t t) {
            const size_t f = t - own_first;
            for (size_t c = 0; c < mp.map.candidate_count(f); ++c)
                if (mp.map.candidates_of(f)[c] == base) return 2;
            const glsl::ShadeTriangle& st = shade_triangles[t];
            if (!self.reaches(glm::vec3(st.p[0]), glm::vec3(st.p[1]), glm::vec3(st.p[2]))) return 2;
            return reachable(t) ? 1 : 0;
        });
        cluster_rejected += cluster.rejected;
    };
    // Split beams (bump sub-beams): the clusters and their triangles that the cone of all their rays can reach, once
    // for their sub-beams (on the Fig. 7 sample: cull 47 -> 24 ms with the clusters stepped over below).
    std::vector<const TreeBeam*> split;
    for (int b : tree.render_order) {
        const TreeBeam& tb = tree.beams[size_t(b)];
        if (tb.level == level && !sub_count.empty() && sub_count[size_t(tb.region)] > 0) split.push_back(&tb);
    }
    static_assert(kCluster == 32, "a cluster's triangles are the bits of one mask");
    std::vector<std::vector<uint32_t>> parent_masks(sub_count.size());
    const size_t hw = std::max(1u, std::thread::hardware_concurrency());
    {
        std::atomic<size_t> next{0};
        auto work = [&] {
            for (size_t i = next++; i < split.size(); i = next++) {
                const TreeBeam& tb = *split[i];
                std::vector<uint32_t>& masks = parent_masks[size_t(tb.region)];
                masks.assign(clusters.size(), 0u);
                const glsl::BeamInfo& parent = sub_parent[size_t(tb.region)];
                // The triangles first..end − 1 of one cluster.
                const auto test = [&](uint32_t first, uint32_t end) {
                    const Cluster& c = clusters[first / kCluster];
                    const glm::vec3 centre = 0.5f * (c.lo + c.hi);
                    if (!glsl::beam_may_reach(parent, centre, glm::length(c.hi - centre))) return;
                    uint32_t& mask = masks[first / kCluster];
                    for (uint32_t t = first; t < end; ++t) {
                        const glsl::ShadeTriangle& st = shade_triangles[t];
                        if (glsl::beam_may_reach_triangle(parent, spheres[t], glm::vec3(st.p[0]), glm::vec3(st.p[1]),
                                                          glm::vec3(st.p[2])))
                            mask |= 1u << (t % kCluster);
                    }
                };
                const auto test_range = [&](const FrameGeometry::Range& r) {
                    for (uint32_t t = r.first; t < r.end;) {
                        const uint32_t next = std::min(r.end, (t / kCluster + 1) * kCluster);
                        test(t, next);
                        t = next;
                    }
                };
                for (const FrameGeometry::Range& r : objects[size_t(&tb - tree.beams.data())]) test_range(r);
                test_range(geometry.range(size_t(tb.draw), 0));
            }
        };
        const size_t threads = split.size() < 8 ? 1 : hw;
        std::vector<std::thread> pool;
        for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
        work();
        for (std::thread& th : pool) th.join();
    }
    // Beams split over the cores, the draws joined in the tree's order afterwards.
    std::vector<Job> order;
    for (int b : tree.render_order) {
        const TreeBeam& tb = tree.beams[size_t(b)];
        if (tb.level != level) continue;
        const FrameGeometry::Range own = geometry.range(size_t(tb.draw), 0);
        const uint32_t subs = sub_count.empty() ? 0u : sub_count[size_t(tb.region)];
        if (subs == 0) order.push_back({&tb, own, &tb.info, uint32_t(tb.region)});
        for (uint32_t k = 0; k < subs; ++k) {
            const uint32_t i = sub_first[size_t(tb.region)] + k;
            order.push_back({&tb, own, &batch.beams[i], i, parent_masks[size_t(tb.region)].data()});
        }
    }
    const size_t threads = order.size() < 16 ? 1 : hw;
    std::vector<std::vector<BeamBatch::Draw>> draws(threads);
    std::vector<size_t> after_object_cull(threads, 0), cluster_rejected(threads, 0);
    auto work = [&](size_t t) {
        for (size_t i = order.size() * t / threads; i < order.size() * (t + 1) / threads; ++i)
            cull_beam(order[i], draws[t], after_object_cull[t], cluster_rejected[t]);
    };
    std::vector<std::thread> pool;
    for (size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (std::thread& th : pool) th.join();
    for (size_t t = 0; t < threads; ++t) {
        batch.draws.insert(batch.draws.end(), draws[t].begin(), draws[t].end());
        st.pairs_after_object_cull += after_object_cull[t];
        st.pairs_cluster_empty += cluster_rejected[t];
    }
}

BeamRenderer::BeamRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BeamRenderer::~BeamRenderer() = default;

const BeamOptions& BeamRenderer::options() const {
    return impl_->options;
}

Result<std::vector<uint32_t>> BeamRenderer::read_caustic_map(glsl::CausticView& view) const {
    const Impl& s = *impl_;
    view = s.eye->caustic_view();
    if (view.light.w == 0.0f || !s.caustic_pass || !s.caustic_pass->map()) return std::vector<uint32_t>{};
    const size_t entries = size_t(view.params.x) * size_t(view.params.x) * size_t(view.params.y);
    std::vector<uint32_t> values(entries);
    s.device->read_buffer(*s.caustic_pass->map(), 0, entries * sizeof(uint32_t), values.data());
    return values;
}

std::span<const BtMeshInfo> BeamRenderer::bt_meshes() const {
    return impl_->bt_infos;
}

Result<std::unique_ptr<BeamRenderer>> BeamRenderer::create(gpu::Device& device, const Scene& scene,
                                                           const BeamOptions& options) {
    NLBT_TRY(validate(options));
    const uint32_t max_size = device.info().max_texture_size;
    if (max_size && uint32_t(options.atlas_size) > max_size)
        return Error::invalid("atlas_size " + std::to_string(options.atlas_size) + ": this device's textures end at " +
                              std::to_string(max_size));
    auto im = std::make_unique<Impl>();
    im->device = &device;
    im->scene = &scene;
    im->options = options;
    auto eye = EyePass::create(device, scene);
    if (!eye) return eye.error();
    im->eye = std::move(eye).value();
    im->eye->set_shadows(options.shadows ? options.shadow_map_size : 0);
    NLBT_TRY(im->build_mirrors());
    im->timer = gpu::GpuTimer::create(device, Impl::kTimedStages);
    if (options.lod)
        for (size_t m = 0; m < scene.meshes.size(); ++m)
            for (size_t p = 0; p < scene.meshes[m].primitives.size(); ++p)
                im->lods[{int(m), int(p)}] = build_lod_chain(scene.meshes[m].primitives[p]);
    if (!im->mirrors.empty()) {
        const bool pair_pipeline = options.raster == BeamOptions::Raster::PairPipeline;
        if (pair_pipeline) {
            auto pp = PairPipeline::create(device);
            if (!pp) return pp.error();
            im->pairs = std::move(pp).value();
        } else {
            auto bp = BeamPass::create(device);
            if (!bp) return bp.error();
            im->beams = std::move(bp).value();
        }
        auto sp = AtlasShadePass::create(device, scene);
        if (!sp) return sp.error();
        im->shade = std::move(sp).value();
        const uint32_t a = uint32_t(options.atlas_size);
        auto t = BeamTargets::create(device, a, a, false);
        if (!t) return t.error();
        im->targets = std::move(t).value();
        // One shaded atlas for a one-level tree, two to alternate between levels for deeper ones.
        for (int k = 0; k < (options.max_depth > 1 ? 2 : 1); ++k) {
            auto c = device.create_texture({a, a, gpu::Format::RGBA32Float,
                                            gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "shaded atlas"});
            if (!c) return c.error();
            im->atlas_colors[size_t(k)] = std::move(c).value();
        }
        auto s = device.create_sampler(
            {gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge, gpu::AddressMode::ClampToEdge});
        if (!s) return s.error();
        im->nearest = std::move(s).value();
        if (options.caustics) {
            auto lt = BeamTargets::create(device, a, a, false);
            if (!lt) return lt.error();
            im->light_targets = std::move(lt).value();
            auto cp = CausticPass::create(device);
            if (!cp) return cp.error();
            im->caustic_pass = std::move(cp).value();
        }
        if (std::any_of(im->mirrors.begin(), im->mirrors.end(),
                        [](const MirrorPrimitive& m) { return m.normal_texture >= 0; })) {
            if (pair_pipeline)
                return Error::invalid(
                    "raster: the pair pipeline does not render normal-mapped mirrors yet; use the "
                    "hardware raster (BeamOptions::Raster::Hardware)");
            auto bp = BumpDirectionPass::create(device, scene);
            if (!bp) return bp.error();
            im->bump_pass = std::move(bp).value();
            auto d =
                device.create_texture({a, a, gpu::Format::RGBA32Float,
                                       gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "bump directions"});
            if (!d) return d.error();
            im->directions = std::move(d).value();
        }
    }
    return std::unique_ptr<BeamRenderer>(new BeamRenderer(std::move(im)));
}

Status BeamRenderer::update_meshes(std::span<const int> meshes) {
    Impl& s = *impl_;
    bool mirror_changed = false;
    for (int m : meshes) {
        NLBT_TRY(s.eye->update_mesh(m));
        for (const MirrorPrimitive& mp : s.mirrors) mirror_changed |= mp.mesh == m;
    }
    // A deforming mirror: its BT mesh keeps its topology and moves with the fine surface (§4.4's animation
    // coherence; the paper's water moves its base mesh the same way), and its fine map follows.
    if (!mirror_changed) return ok();
    for (size_t i = 0; i < s.mirrors.size(); ++i)
        if (std::find(meshes.begin(), meshes.end(), s.mirrors[i].mesh) != meshes.end()) NLBT_TRY(s.repose_mirror(i));
    return s.upload_mirrors();
}

Status BeamRenderer::Impl::repose_mirror(size_t index) {
    MirrorPrimitive& mp = mirrors[index];
    const Mesh& mesh = scene->meshes[size_t(mp.mesh)];
    const Primitive& prim = mesh.primitives[size_t(mp.primitive)];
    const std::string where =
        "update_meshes: mirror mesh '" + mesh.name + "' primitive " + std::to_string(mp.primitive);
    if (prim.positions.size() != mp.fine_vertices || prim.indices.size() != mp.fine_indices)
        return Error::invalid(where + " has " + std::to_string(prim.positions.size()) + " vertices and " +
                              std::to_string(prim.indices.size()) + " indices, built with " +
                              std::to_string(mp.fine_vertices) + " and " + std::to_string(mp.fine_indices) +
                              ": a deforming mesh keeps its counts");
    for (size_t v = 0; v < prim.positions.size(); ++v)
        if (!std::isfinite(prim.positions[v].x) || !std::isfinite(prim.positions[v].y) ||
            !std::isfinite(prim.positions[v].z))
            return Error::invalid(where + ": position " + std::to_string(v) + " is not finite");
    const auto failed = [&](const Error& e) { return Error{e.kind, where + ": " + e.message}; };
    if (Status st = repose_bt_mesh(prim, mp.bt); !st) return failed(st.error());
    if (Status st = follow_fine_to_bt(prim, mp.bt, mp.map); !st) return failed(st.error());
    if (mp.normal_texture >= 0) {
        const SceneTexture& tex = scene->textures[size_t(mp.normal_texture)];
        auto bump = build_bt_bump(prim, mp.bt, scene->images[size_t(tex.image)], tex, mp.normal_scale);
        if (!bump) return failed(bump.error());
        mp.bump = std::move(bump).value();
    }
    ++bt_infos[index].reposes;
    return ok();
}

Status BeamRenderer::Impl::render_level(const BeamTree& tree, int level, const SceneFrame& frame,
                                        FrameGeometry& geometry, const ObjectRanges& objects,
                                        const std::vector<glsl::ShadeTriangle>& shade_triangles, BeamBatch& batch,
                                        BeamFrameStats& st, FrameReadbacks& pending, BeamTargets& into) {
    // The level's beams, one region each (a beam's region index is its index in the level), and their culled draws
    // in the tree's depth-first order.
    const BeamLevel& lv = tree.levels.at(size_t(level - 1));
    batch.beams.assign(size_t(lv.count), glsl::BeamInfo{});
    batch.regions.assign(size_t(lv.count), glsl::BeamRegion{});
    batch.draws.clear();
    for (int k = 0; k < lv.count; ++k) {
        const TreeBeam& tb = tree.beams[size_t(lv.first + k)];
        batch.beams[size_t(tb.region)] = tb.info;
        batch.regions[size_t(tb.region)] = beam_region(lv.atlas.regions[size_t(tb.region)]);
    }
    const auto t_bump = Clock::now();
    NLBT_TRY(bump_directions(tree, level, frame, batch, st));
    st.ms.bump += ms_since(t_bump);
    // The tree culls whole objects; within the objects a beam keeps, single triangles are culled by the same
    // test on their own bounding spheres (a floor is one object that every beam sees, yet each beam sees only
    // a few of its triangles): on the GPU by the pair pipeline, else here.
    const auto t_cull = Clock::now();
    if (pairs) {
        whole_object_draws(tree, level, frame, geometry, objects, batch, st);
    } else {
        cull_triangles(tree, level, frame, geometry, objects, shade_triangles, batch, st);
    }
    size_t drawn = 0;
    for (const BeamBatch::Draw& d : batch.draws) drawn += d.count;
    const double cull_ms = ms_since(t_cull);
    st.ms.cull += cull_ms;
    const auto t_beams = Clock::now();
    const gpu::TimerStage beams_timer{timer.get(), kTimedBeams};
    if (pairs) {
        PairDraw draw;
        draw.timer = beams_timer;
        draw.mode = unsigned(options.bounding);
        draw.quick = options.quick_bound;
        auto rendered = pairs->render(batch, fine.get(), draw, into);
        if (!rendered) return rendered.error();
        for (uint64_t px : rendered->bounding_px) st.fragments += px;
        st.pairs_drawn += rendered->pairs;  // after the GPU's culling
        st.pairs_quick += rendered->quick;
        st.pairs_large += rendered->large;
        st.pair_resubmits += rendered->resubmits;
        st.pair_pipeline = true;
    } else {
        st.pairs_drawn += drawn;
        NLBT_TRY(beams->upload(batch));
        BeamDraw draw;
        draw.mode = unsigned(options.bounding);
        draw.source = resolved_bound_source(options, *device);
        draw.read_polygons = false;
        draw.quick = options.quick_bound;
        draw.compute_small = options.compute_small;
        draw.timer = beams_timer;
        draw.defer_counters = true;
        draw.directions = directions.get();
        auto rendered = beams->render(draw, into);
        if (!rendered) return rendered.error();
        for (uint64_t px : rendered->bounding_px) st.fragments += px;
        if (rendered->counters) {
            const size_t nbeams = batch.beams.size();
            pending.add(rendered->counters, rendered->counter_words * 4,
                        [level, nbeams](const std::vector<uint8_t>& b, BeamFrameStats& f) {
                            uint64_t sum = 0;
                            for (uint64_t px : beam_fragments(reinterpret_cast<const uint32_t*>(b.data()), nbeams))
                                sum += px;
                            f.fragments += sum;
                            if (size_t(level) <= f.fragments_per_level.size())
                                f.fragments_per_level[size_t(level - 1)] += sum;
                        });
        }
        st.ms.bounds += rendered->bound_ms;
        st.pairs_quick += rendered->quick;
        st.pairs_quick_empty += rendered->quick_empty;
        st.pairs_compute += rendered->compute_pairs;
        st.compute_boxes += rendered->compute_boxes;
    }
    st.ms.beams += ms_since(t_beams);
    return ok();
}

Status BeamRenderer::Impl::light_through_refractors(const SceneFrame& frame,
                                                    const std::vector<BeamInterface>& interfaces,
                                                    FrameGeometry& geometry, const std::vector<uint8_t>& mirror_draw,
                                                    const std::vector<glsl::ShadeTriangle>& shade_triangles,
                                                    BeamBatch& batch, BeamFrameStats& st, FrameReadbacks& pending) {
    eye->set_caustics({}, nullptr);
    if (!caustic_pass) return ok();
    const int light = first_directional_light(frame);
    std::vector<BeamInterface> refractors;
    std::vector<Aabb> bounds;
    for (const BeamInterface& in : interfaces)
        if (in.kind == SurfaceKind::Refractor) {
            refractors.push_back(in);
            bounds.push_back(frame.draws[size_t(in.draw)].world_bounds);
        }
    if (light < 0 || refractors.empty()) return ok();
    const glsl::CausticView view = fit_caustic_view(frame, light, bounds, options.caustic_map_size, 64);
    if (view.light.w == 0.0f) return ok();
    // Level 1 of a tree rooted at the light: each refractor BT triangle facing it refracts the light into a beam.
    BeamTreeOptions topt;
    topt.max_depth = 1;
    topt.parameterization = Parameterization::C0;
    topt.max_beams_per_level = options.max_beams;
    topt.atlas.width = topt.atlas.height = options.atlas_size;
    topt.light = &view;
    auto tree = build_beam_tree(*scene, frame, refractors, topt);
    if (!tree) return Error{tree.error().kind, "caustics: the light's beams: " + tree.error().message};
    LightBeams lb;
    if (!tree->levels.empty() && tree->levels[0].count > 0) {
        const BeamLevel& lv = tree->levels[0];
        const ObjectRanges objects = object_ranges(*tree, frame, geometry, mirror_draw, st);
        NLBT_TRY(render_level(*tree, 1, frame, geometry, objects, shade_triangles, batch, st, pending, light_targets));
        // Per beam: the transmitted share at its base corners (Fresnel) and its base's area across the light.
        const glm::vec3 l(view.light);
        std::vector<glm::vec4> shares(size_t(lv.count));
        for (int k = 0; k < lv.count; ++k) {
            const TreeBeam& tb = tree->beams[size_t(lv.first + k)];
            const glm::vec3 b0 = glsl::beam_xyz(tb.beam.base[0]), b1 = glsl::beam_xyz(tb.beam.base[1]),
                            b2 = glsl::beam_xyz(tb.beam.base[2]);
            const float ior = refractors[size_t(tb.interface)].ior;
            glm::vec4 share(1.0f, 1.0f, 1.0f, 0.5f * std::abs(glm::dot(glm::cross(b1 - b0, b2 - b0), l)));
            if (options.fresnel)
                for (int c = 0; c < 3; ++c)
                    share[c] = 1.0f - glsl::fresnel_schlick(std::abs(glm::dot(glsl::beam_xyz(tb.beam.normals[c]), l)),
                                                            1.0f, ior);
            shares[size_t(tb.region)] = share;
        }
        NLBT_TRY(upload(light_beams, batch.beams.data(), size_t(lv.count) * sizeof(glsl::BeamInfo), "light beams"));
        NLBT_TRY(upload(light_regions, batch.regions.data(), size_t(lv.count) * sizeof(glsl::BeamRegion),
                        "light beam regions"));
        NLBT_TRY(upload(light_shares, shares.data(), shares.size() * sizeof(glm::vec4), "light beam shares"));
        // The texels a region owns (the beam pass's rule: centre inside the base), the same for every region above
        // (below) its cell's diagonal: the layout repeats them by translation.
        const AtlasLayout& layout = lv.atlas;
        for (int parity = 0; parity < 2; ++parity) {
            const AtlasRegion& region = layout.regions[size_t(std::min(parity, lv.count - 1))];
            const glsl::BeamRegion r = beam_region(region);
            const glm::vec2 lo =
                glm::min(glm::min(glm::vec2(r.p12.x, r.p12.y), glm::vec2(r.p12.z, r.p12.w)), glm::vec2(r.p3.x, r.p3.y));
            const glm::vec2 hi =
                glm::max(glm::max(glm::vec2(r.p12.x, r.p12.y), glm::vec2(r.p12.z, r.p12.w)), glm::vec2(r.p3.x, r.p3.y));
            uint32_t owned = 0;
            for (int y = int(std::floor(lo.y)) - 1; y <= int(std::ceil(hi.y)); ++y)
                for (int x = int(std::floor(lo.x)) - 1; x <= int(std::ceil(hi.x)); ++x) {
                    const glm::vec3 w =
                        glsl::beam_omega_2d(glm::vec2(float(x), float(y)) + 0.5f, glm::vec2(r.p12.x, r.p12.y),
                                            glm::vec2(r.p12.z, r.p12.w), glm::vec2(r.p3.x, r.p3.y));
                    owned += w.x >= 0.0f && w.y >= 0.0f && w.z >= 0.0f ? 1u : 0u;
                }
            lb.owned[parity] = owned;
        }
        lb.hits = light_targets.hits.get();
        lb.beams = light_beams.get();
        lb.regions = light_regions.get();
        lb.shares = light_shares.get();
        lb.count = uint32_t(lv.count);
        lb.cell = uint32_t(layout.cell);
        lb.columns = uint32_t(layout.cell > 0 ? layout.width / layout.cell : 0);
        st.light_beams = size_t(lv.count);
    }
    lb.scratch = atlas_colors[0].get();  // overwritten by the shading of the eye's levels afterwards
    return caustic_pass->splat(*eye, frame, view, shade_triangles, lb);
}

Status BeamRenderer::Impl::bump_directions(const BeamTree& tree, int level, const SceneFrame& frame, BeamBatch& batch,
                                           BeamFrameStats& st) {
    const BeamLevel& lv = tree.levels.at(size_t(level - 1));
    sub_first.assign(size_t(lv.count), 0);
    sub_count.assign(size_t(lv.count), 0);
    sub_parent.assign(size_t(lv.count), glsl::BeamInfo{});
    if (!bump_pass) return ok();
    struct Mapped {
        const TreeBeam* tb;
        BumpSurface surface;
        int normal_texture;
        SubBeams subs;
    };
    std::vector<Mapped> mapped;
    for (int k = 0; k < lv.count; ++k) {
        const TreeBeam& tb = tree.beams[size_t(lv.first + k)];
        if ((tb.info.info.y & NLBT_BEAM_FLAG_MAPPED) == 0u) continue;
        const DrawItem& d = frame.draws[size_t(tb.draw)];
        const MirrorPrimitive& mp = mirrors[mirror_of.at({d.mesh, d.primitive})];
        const SceneTexture& tex = scene->textures[size_t(mp.normal_texture)];
        mapped.push_back({&tb,
                          {&mp.bt, &mp.bump, &d, mp.normal_scale, &scene->images[size_t(tex.image)], &tex},
                          mp.normal_texture,
                          {}});
    }
    st.bump_beams += mapped.size();
    std::vector<glsl::BumpBeam> records;
    std::vector<int> maps;
    if (!options.bump_split) {
        for (const Mapped& m : mapped) {
            records.push_back(
                whole_bump_record(*m.tb, batch.regions[size_t(m.tb->region)], m.surface, uint32_t(m.tb->region)));
            maps.push_back(m.normal_texture);
        }
    } else {
        // Each beam's sub-beams on its own (a pass over its region's texels), over the cores; then numbered in
        // order after the level's beams.
        const float target = options.bump_split_degrees * 0.017453293f;
        std::atomic<size_t> next{0};
        auto work = [&] {
            for (size_t i = next++; i < mapped.size(); i = next++) {
                Mapped& m = mapped[i];
                append_sub_beams(*m.tb, batch.regions[size_t(m.tb->region)], m.surface, target, lv.atlas.leg, m.subs,
                                 &sub_parent[size_t(m.tb->region)]);
            }
        };
        const size_t threads = mapped.size() < 8 ? 1 : std::max(1u, std::thread::hardware_concurrency());
        std::vector<std::thread> pool;
        for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
        work();
        for (std::thread& th : pool) th.join();
        for (Mapped& m : mapped) {
            const uint32_t first = uint32_t(batch.beams.size());
            sub_first[size_t(m.tb->region)] = first;
            sub_count[size_t(m.tb->region)] = uint32_t(m.subs.beams.size());
            for (glsl::BumpBeam& r : m.subs.records) r.owner.x += float(first);
            batch.beams.insert(batch.beams.end(), m.subs.beams.begin(), m.subs.beams.end());
            batch.regions.insert(batch.regions.end(), m.subs.regions.begin(), m.subs.regions.end());
            records.insert(records.end(), m.subs.records.begin(), m.subs.records.end());
            maps.insert(maps.end(), m.subs.records.size(), m.normal_texture);
            st.bump_sub_beams += m.subs.beams.size();
        }
    }
    if (records.empty()) return ok();
    return bump_pass->render(records, maps, *directions, {timer.get(), kTimedBump});
}

Status BeamRenderer::Impl::upload_children(const BeamTree& tree, int level) {
    // Per beam of `level` (by region), its children sorted by (draw, BT triangle), as ChildBeam records with their
    // regions in the next level's atlas.
    const BeamLevel& lv = tree.levels.at(size_t(level - 1));
    const BeamLevel& next = tree.levels.at(size_t(level));
    std::vector<glsl::ChildRange> ranges(size_t(std::max(lv.count, 1)));
    std::vector<glsl::ChildBeam> list;
    list.reserve(size_t(next.count));
    for (int k = 0; k < lv.count; ++k) {
        const TreeBeam& parent = tree.beams[size_t(lv.first + k)];
        const uint32_t first = uint32_t(list.size());
        for (int c = parent.first_child; c < parent.first_child + parent.child_count; ++c) {
            const TreeBeam& child = tree.beams[size_t(c)];
            const glsl::BeamRegion r = beam_region(next.atlas.regions[size_t(child.region)]);
            glsl::ChildBeam cb{};
            cb.key =
                glm::uvec4(uint32_t(child.draw), uint32_t(child.bt_triangle), child.fresnel_reflection ? 1u : 0u, 0u);
            cb.p12 = r.p12;
            cb.p3 = r.p3;
            cb.p3.z = float(c + 1);  // its ShadeBeam (tree_beams) + 1
            list.push_back(cb);
        }
        std::sort(list.begin() + first, list.end(), [](const glsl::ChildBeam& a, const glsl::ChildBeam& b) {
            return a.key.x != b.key.x ? a.key.x < b.key.x : a.key.y != b.key.y ? a.key.y < b.key.y : a.key.z < b.key.z;
        });
        ranges[size_t(parent.region)].range =
            glm::uvec4(first, uint32_t(list.size()) - first, uint32_t(lv.first + k + 1), 0u);
    }
    if (child_ranges.size() < size_t(level)) {
        child_ranges.resize(size_t(level));
        child_beams.resize(size_t(level));
    }
    NLBT_TRY(upload(child_ranges[size_t(level - 1)], ranges.data(), ranges.size() * sizeof(glsl::ChildRange),
                    "child ranges"));
    NLBT_TRY(upload(child_beams[size_t(level - 1)], list.data(), list.size() * sizeof(glsl::ChildBeam), "child beams"));
    return ok();
}

Result<ImageF> BeamRenderer::render(const SceneFrame& frame, int width, int height, BeamFrameStats* stats) {
    Impl& s = *impl_;
    BeamFrameStats local;
    BeamFrameStats& st = stats ? *stats : local;
    const auto t_total = Clock::now();
    FrameReadbacks pending;
    NLBT_TRY(s.draw_frame(frame, width, height, st, pending));
    if (stats) st.bt_meshes = s.bt_infos;
    // The picture's readback waits for the whole frame; the statistics' readbacks have then arrived.
    const auto t_read = Clock::now();
    ImageF image = s.eye->read_image();
    pending.finish(*s.device, st, true);
    st.ms.composite += ms_since(t_read);
    st.ms.total = ms_since(t_total);
    return image;
}

Status BeamRenderer::render_to(const SceneFrame& frame, int width, int height, const BeamOutput& output,
                               BeamFrameStats& st, FrameReadbacks& pending) {
    Impl& s = *impl_;
    if (!output.color) return Error::invalid("render_to: no colour target");
    if (s.pairs)
        return Error::invalid(
            "raster PairPipeline: the pair pipeline reads its list sizes back inside the frame (a CPU wait); "
            "frames recorded into an application's targets use Raster::Hardware (Auto)");
    const auto t_total = Clock::now();
    NLBT_TRY(s.draw_frame(frame, width, height, st, pending));
    st.bt_meshes = s.bt_infos;
    const auto t_out = Clock::now();
    NLBT_TRY(s.eye->output(*output.color, output.depth, output.reverse_depth, output.reflections_only));
    st.ms.composite += ms_since(t_out);
    st.ms.total = ms_since(t_total);
    return ok();
}

Status BeamRenderer::Impl::draw_frame(const SceneFrame& frame, int width, int height, BeamFrameStats& st,
                                      FrameReadbacks& pending) {
    Impl& s = *this;
    st = BeamFrameStats{};
    st.lod = s.options.lod;
    const auto t_total = Clock::now();
    if (width <= 0 || height <= 0)
        return Error::invalid("image size " + std::to_string(width) + "x" + std::to_string(height) +
                              " is not a picture");
    for (size_t i = 0; i < frame.draws.size(); ++i) {
        const DrawItem& d = frame.draws[i];
        const Primitive& p = s.scene->meshes[size_t(d.mesh)].primitives[size_t(d.primitive)];
        // The beam tree culls whole objects by these bounds: an empty one would drop the object from every
        // reflection without a word (evaluate_scene, and so the public API, always fills them).
        if (d.world_bounds.empty() && p.triangle_count() > 0)
            return Error::invalid("SceneFrame::draws[" + std::to_string(i) + "].world_bounds is empty (mesh " +
                                  std::to_string(d.mesh) + ", primitive " + std::to_string(d.primitive) +
                                  "): evaluate_scene fills it");
        st.scene_triangles += p.triangle_count();
    }

    // The shadow map first: every level's shading and the composite read it.
    NLBT_TRY(s.eye->draw_shadow_map(frame));
    auto interfaces = find_beam_interfaces(*s.scene, frame, [&](int mesh, int primitive) -> const BtMesh* {
        const auto it = s.mirror_of.find({mesh, primitive});
        return it == s.mirror_of.end() ? nullptr : &s.mirrors[it->second].bt;
    });
    if (!interfaces) return interfaces.error();
    for (BeamInterface& in : *interfaces) {
        const DrawItem& d = frame.draws[size_t(in.draw)];
        const MirrorPrimitive& mp = s.mirrors[s.mirror_of.at({d.mesh, d.primitive})];
        if (mp.normal_texture >= 0) in.bump_delta = &mp.bump.delta;
    }
    if (interfaces->empty()) {
        const auto t0 = Clock::now();
        NLBT_TRY(s.eye->draw(frame, width, height));
        st.ms.composite = ms_since(t0);
        st.ms.total = ms_since(t_total);
        return ok();
    }
    std::vector<uint8_t> mirror_draw(frame.draws.size(), 0);
    for (const BeamInterface& in : *interfaces) mirror_draw[size_t(in.draw)] = 1;
    s.refractor_draw.assign(frame.draws.size(), 0);
    for (const BeamInterface& in : *interfaces)
        if (in.kind == SurfaceKind::Refractor) s.refractor_draw[size_t(in.draw)] = 1;

    // 1. The beam tree (CPU), with the culling of whole objects.
    BeamTreeOptions topt;
    topt.max_depth = s.options.max_depth;
    topt.fresnel = s.options.fresnel;
    topt.parameterization = s.options.parameterization;
    topt.max_beams_per_level = s.options.max_beams;
    topt.atlas.width = topt.atlas.height = s.options.atlas_size;
    topt.aspect = float(width) / float(height);
    auto tree = build_beam_tree(*s.scene, frame, *interfaces, topt);
    if (!tree) {
        std::string msg = tree.error().message;
        if (msg.find("budget") != std::string::npos)
            msg = "max_beams " + std::to_string(s.options.max_beams) + ": " + msg;
        else if (msg.find("atlas") != std::string::npos)
            msg = "atlas_size " + std::to_string(s.options.atlas_size) + ": " + msg;
        return Error{tree.error().kind, msg};
    }
    st.ms.tree = tree->stats.build_ms;
    st.ms.cull = tree->stats.cull_ms;
    st.beams_per_level = tree->stats.beams_per_level;
    st.beams = tree->beams.size();
    st.pairs_before_cull = tree->stats.triangle_pairs;
    {
        std::vector<glsl::ShadeBeam> records(std::max<size_t>(tree->beams.size(), 1));
        for (const BeamLevel& lv : tree->levels)
            for (int k = 0; k < lv.count; ++k) {
                const TreeBeam& tb = tree->beams[size_t(lv.first + k)];
                records[size_t(lv.first + k)] = {tb.info, beam_region(lv.atlas.regions[size_t(tb.region)])};
            }
        NLBT_TRY(s.upload(s.tree_beams, records.data(), records.size() * sizeof(glsl::ShadeBeam), "tree beams"));
    }

    // 2. The frame's scene triangles in world space, per draw, for the beam passes and the shading; the LOD levels
    // the beams choose are added as they are asked for.
    BeamBatch batch;
    std::vector<glsl::ShadeTriangle> shade_triangles;
    std::vector<const LodChain*> chains;
    if (!s.lods.empty())
        for (const DrawItem& d : frame.draws) {
            const auto it = s.lods.find({d.mesh, d.primitive});
            chains.push_back(it == s.lods.end() ? nullptr : &it->second);
        }
    FrameGeometry geometry(*s.scene, frame, std::move(chains), batch, shade_triangles);
    const auto t_objects = Clock::now();
    const BeamRenderer::Impl::ObjectRanges objects = s.object_ranges(*tree, frame, geometry, mirror_draw, st);
    st.ms.cull += ms_since(t_objects);

    // Every mirror draw's BT triangles and world → object map: for the composite, and for the shading of levels
    // whose beams see mirrors.
    std::vector<glsl::MirrorDrawData> mirror_draws(std::max<size_t>(frame.draws.size(), 1));
    std::vector<glsl::BeamRegion> regions;
    std::vector<uint32_t> region_base(frame.draws.size(), 0);
    EyeComposite comp;
    comp.composited.assign(frame.draws.size(), 0);
    for (const BeamInterface& in : *interfaces) {
        const DrawItem& d = frame.draws[size_t(in.draw)];
        const auto it = s.mirror_of.find({d.mesh, d.primitive});
        if (it == s.mirror_of.end()) continue;
        const MirrorPrimitive& mp = s.mirrors[it->second];
        region_base[size_t(in.draw)] = uint32_t(regions.size());
        glsl::BeamRegion none{};
        none.p3.w = -1.0f;
        const bool fresnel = s.options.fresnel && in.kind == SurfaceKind::Refractor;
        // A Fresnel refractor's reflections' regions follow its refractions'.
        regions.insert(regions.end(), mp.bt.triangle_count() * (fresnel ? 2 : 1), none);
        glsl::MirrorDrawData& md = mirror_draws[size_t(in.draw)];
        md.info = glm::uvec4(mp.fine_base, mp.bt_triangle_base, region_base[size_t(in.draw)], 1u);
        const bool refracts = in.kind == SurfaceKind::Refractor;
        md.optics = glm::uvec4(
            fresnel ? uint32_t(mp.bt.triangle_count()) : 0u, refracts ? glm::floatBitsToUint(in.ior) : 0u,
            (refracts ? NLBT_OPTICS_REFRACTOR : 0u) | (s.options.ray_matched ? NLBT_OPTICS_MATCHED : 0u), 0u);
        const glm::mat4 to_object = glm::inverse(d.world);
        for (int r = 0; r < 3; ++r) md.to_object[r] = glm::row(to_object, r);
        comp.composited[size_t(in.draw)] = 1;
    }
    NLBT_TRY(s.upload(s.mirror_draws, mirror_draws.data(), mirror_draws.size() * sizeof(glsl::MirrorDrawData),
                      "mirror draws"));

    // 3. The levels from the deepest up: beams into the atlas, then its shading, which reads the level below.
    if (s.timer) s.timer->begin_frame();
    s.shade->begin_frame();
    // Light through refractors first (caustics): every level's shading gathers its photons.
    NLBT_TRY(
        s.light_through_refractors(frame, *interfaces, geometry, mirror_draw, shade_triangles, batch, st, pending));
    const int depth = int(tree->levels.size());
    const auto shaded = [&](int level) { return s.atlas_colors[s.atlas_colors[1] ? size_t(level) % 2 : 0].get(); };
    st.fragments_per_level.assign(size_t(depth), 0);
    st.pairs_per_level.assign(size_t(depth), 0);
    for (int level = depth; level >= 1; --level) {
        const uint64_t fragments_before = st.fragments;
        const size_t pairs_before = st.pairs_drawn;
        NLBT_TRY(
            s.render_level(*tree, level, frame, geometry, objects, shade_triangles, batch, st, pending, s.targets));
        st.fragments_per_level[size_t(level - 1)] = st.fragments - fragments_before;
        st.pairs_per_level[size_t(level - 1)] = st.pairs_drawn - pairs_before;
        const auto t_shade = Clock::now();
        AtlasLevel m;
        m.tree_beams = s.tree_beams.get();
        m.ray_matched = s.options.ray_matched;
        // The environment's draw reads them.
        if (frame.environment != Environment::Black) {
            if (s.level_beams.size() < size_t(level)) {
                s.level_beams.resize(size_t(level));
                s.level_regions.resize(size_t(level));
            }
            NLBT_TRY(s.upload(s.level_beams[size_t(level - 1)], batch.beams.data(),
                              batch.beams.size() * sizeof(glsl::BeamInfo), "level beams"));
            NLBT_TRY(s.upload(s.level_regions[size_t(level - 1)], batch.regions.data(),
                              batch.regions.size() * sizeof(glsl::BeamRegion), "level regions"));
            m.beams = s.level_beams[size_t(level - 1)].get();
            m.regions = s.level_regions[size_t(level - 1)].get();
            m.beam_count = uint32_t(tree->levels[size_t(level - 1)].count);  // not the sub-beams after them
        }
        const AtlasLayout& layout = tree->levels[size_t(level - 1)].atlas;
        m.cell = uint32_t(layout.cell);
        m.columns = uint32_t(layout.cell > 0 ? layout.width / layout.cell : 0);
        m.mirror_draws = s.mirror_draws.get();
        m.fine_candidates = s.fine.get();
        m.bt_vertices = s.bt_vertices.get();
        m.bt_triangles = s.bt_triangles.get();
        m.placeholders = s.options.placeholders;
        m.fresnel = s.options.fresnel;
        m.directions = s.directions.get();
        if (level < depth) {
            NLBT_TRY(s.upload_children(*tree, level));
            m.child_ranges = s.child_ranges[size_t(level - 1)].get();
            m.child_beams = s.child_beams[size_t(level - 1)].get();
            m.child_atlas = shaded(level + 1);
        }
        // The beam pass's depth is spent: the shading reuses it to classify the texels.
        NLBT_TRY(s.shade->shade(*s.eye, frame, shade_triangles, *s.targets.hits, *shaded(level), *s.targets.depth, &m,
                                {s.timer.get(), Impl::kTimedShade}));
        st.ms.shade += ms_since(t_shade);
    }

    // 4. The composite: every mirror draw's BT triangles → their level-1 beams' regions this frame.
    const auto t_comp = Clock::now();
    const BeamLevel& top = tree->levels.at(0);
    for (int k = 0; k < top.count; ++k) {
        const TreeBeam& tb = tree->beams[size_t(top.first + k)];
        const size_t reflections = tb.fresnel_reflection ? size_t(mirror_draws[size_t(tb.draw)].optics.x) : 0;
        glsl::BeamRegion& r = regions[region_base[size_t(tb.draw)] + reflections + size_t(tb.bt_triangle)];
        r = beam_region(top.atlas.regions[size_t(tb.region)]);
        r.p3.z = float(top.first + k + 1);  // its ShadeBeam (tree_beams) + 1
    }
    NLBT_TRY(s.upload(s.bt_regions, regions.data(), regions.size() * sizeof(glsl::BeamRegion), "BT regions"));
    const uint32_t zeros[4] = {0, 0, 0, 0};
    NLBT_TRY(s.upload(s.eye_counters, zeros, sizeof(zeros), "composite counters"));
    comp.mirror_draws = s.mirror_draws.get();
    comp.fine_candidates = s.fine.get();
    comp.bt_vertices = s.bt_vertices.get();
    comp.bt_triangles = s.bt_triangles.get();
    comp.bt_regions = s.bt_regions.get();
    comp.tree_beams = s.tree_beams.get();
    comp.counters = s.eye_counters.get();
    comp.atlas = shaded(1);
    comp.atlas_sampler = s.nearest.get();
    NLBT_TRY(s.eye->draw(frame, width, height, nullptr, &comp, {s.timer.get(), Impl::kTimedComposite}));
    // What the GPU counted comes back later, without a wait (FrameReadbacks).
    if (s.timer) {
        gpu::GpuTimer::Later later = s.timer->read_later(*s.device);
        const size_t bytes = size_t(later.values) * 8;
        pending.add(later.readback, bytes,
                    [later = std::move(later)](const std::vector<uint8_t>& b, BeamFrameStats& f) {
                        const std::vector<double> gpu = later.stage_ms(reinterpret_cast<const uint64_t*>(b.data()));
                        f.gpu_ms.beams = gpu[Impl::kTimedBeams];
                        f.gpu_ms.shade = gpu[Impl::kTimedShade];
                        f.gpu_ms.composite = gpu[Impl::kTimedComposite];
                        f.gpu_ms.bump = gpu[Impl::kTimedBump];
                        f.gpu_timed = true;
                    });
    }
    pending.add(s.device->read_buffer_later(*s.eye_counters, 0, sizeof(uint32_t)), sizeof(uint32_t),
                [](const std::vector<uint8_t>& b, BeamFrameStats& f) {
                    uint32_t unmapped = 0;
                    std::memcpy(&unmapped, b.data(), sizeof unmapped);
                    f.unmapped_mirror_px = unmapped;
                });
    uint32_t texel_queries = 0;
    const gpu::Readback texels_read = s.shade->covered_texels_later(texel_queries);
    pending.add(texels_read, size_t(texel_queries) * 8, [](const std::vector<uint8_t>& b, BeamFrameStats& f) {
        uint64_t covered = 0;
        for (size_t i = 0; i + 8 <= b.size(); i += 8) {
            uint64_t n = 0;
            std::memcpy(&n, b.data() + i, 8);
            covered += n;
        }
        f.covered_px = covered;
    });
    const uint64_t texels = uint64_t(s.options.atlas_size) * uint64_t(s.options.atlas_size);
    st.atlas_bytes = texels * (16 + 4) + texels * 16 * (s.atlas_colors[1] ? 2 : 1) + (s.directions ? texels * 16 : 0);
    st.ms.composite = ms_since(t_comp);
    st.ms.total = ms_since(t_total);
    return ok();
}

}  // namespace nlbt
