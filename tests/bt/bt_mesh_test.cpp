// The BT mesh: decimation counts and quality, errors, and the fine-surface → BT mapping.
#include "bt/bt_mesh.hpp"
#include "bt/fine_mapping.hpp"
#include "mesh_checks.hpp"
#include "scenes/creature.hpp"
#include "scenes/teapot.hpp"
#include "shared/bt_locate.glsl"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

namespace nlbt {
namespace {

float aspect_ratio(glm::vec3 a, glm::vec3 b, glm::vec3 c) {  // longest side over its height
    const float longest = std::max({glm::distance(a, b), glm::distance(b, c), glm::distance(c, a)});
    const float area2 = glm::length(glm::cross(b - a, c - a));
    return longest * longest / area2;
}

const Primitive& fine_teapot() {
    static const Primitive mesh = tessellate_teapot(8);
    return mesh;
}

TEST_CASE("bt mesh: the teapot decimates to the requested counts, welded, manifold, well shaped") {
    const Primitive& fine = fine_teapot();
    for (int target : {500, 1000, 2000}) {
        CAPTURE(target);
        const auto t0 = std::chrono::steady_clock::now();
        auto bt = build_bt_mesh(fine, target);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        REQUIRE(bt.has_value());
        std::printf("[timing] build_bt_mesh(teapot %zu -> %d): %zu triangles, %zu vertices, %.1f ms\n",
                    fine.triangle_count(), target, bt->triangle_count(), bt->positions.size(), ms);
        CHECK(bt->triangle_count() <= size_t(target));
        CHECK(bt->triangle_count() + 2 >= size_t(target));
        const test::EdgeReport edges = test::edge_report(bt->indices);
        CHECK(edges.non_manifold_edges == 0);
        CHECK(edges.inconsistent_edges == 0);
        // Welded: no two vertices at one place (the handle's touching point is the one exception).
        int coincident = 0;
        for (size_t a = 0; a < bt->positions.size(); ++a)
            for (size_t b = a + 1; b < bt->positions.size(); ++b)
                coincident += glm::distance(bt->positions[a], bt->positions[b]) < 1e-6f ? 1 : 0;
        CHECK(coincident <= 1);
        // Every BT vertex is a fine vertex and carries its normal.
        for (size_t v = 0; v < bt->positions.size(); ++v) {
            CHECK(std::abs(glm::length(bt->normals[v]) - 1.0f) < 1e-5f);
            float best = INFINITY;
            size_t at = 0;
            for (size_t f = 0; f < fine.positions.size(); ++f) {
                const float d = glm::distance(fine.positions[f], bt->positions[v]);
                if (d < best) best = d, at = f;
            }
            REQUIRE(best < 1e-6f);
            CHECK(glm::dot(fine.normals[at], bt->normals[v]) > 0.999f);
        }
        // Neighbours are mutual and share the edge.
        for (size_t t = 0; t < bt->triangle_count(); ++t) {
            for (int k = 0; k < 3; ++k) {
                const int32_t n = bt->neighbors[3 * t + size_t(k)];
                if (n < 0) continue;
                const bool back = bt->neighbors[3 * size_t(n)] == int32_t(t) ||
                                  bt->neighbors[3 * size_t(n) + 1] == int32_t(t) ||
                                  bt->neighbors[3 * size_t(n) + 2] == int32_t(t);
                CHECK(back);
            }
        }
        int well_shaped = 0;
        for (size_t t = 0; t < bt->triangle_count(); ++t)
            well_shaped += aspect_ratio(bt->corner(t, 0), bt->corner(t, 1), bt->corner(t, 2)) <= 6.0f ? 1 : 0;
        const double fraction = double(well_shaped) / double(bt->triangle_count());
        std::printf("[quality] %d BT triangles: %.1f%% with aspect ratio <= 6\n", target, 100.0 * fraction);
        CHECK(fraction > 0.95);
    }
}

TEST_CASE("bt mesh: the coarse surface approaches the fine one as triangles are added") {
    const Primitive& fine = fine_teapot();
    float previous = INFINITY;
    for (int target : {200, 500, 1000, 2000}) {
        CAPTURE(target);
        auto bt = build_bt_mesh(fine, target);
        REQUIRE(bt.has_value());
        const float d = test::hausdorff_like(fine, bt->positions, bt->indices);
        std::printf("[distance] %d BT triangles: Hausdorff-like distance %.4f (teapot height 3.15)\n", target, d);
        CHECK(d < previous);
        previous = d;
    }
    CHECK(previous < 0.05f);
}

TEST_CASE("bt mesh: requests it cannot meet are errors with the numbers") {
    const Primitive& fine = fine_teapot();
    auto zero = build_bt_mesh(fine, 0);
    REQUIRE_FALSE(zero.has_value());
    CHECK(zero.error().message.find("at least 1") != std::string::npos);
    auto many = build_bt_mesh(fine, 5000);
    REQUIRE_FALSE(many.has_value());
    CHECK(many.error().message.find("only 4032") != std::string::npos);
    CHECK(build_bt_mesh(Primitive{}, 10).has_value() == false);

    // A closed tetrahedron cannot lose a face without changing its topology.
    Primitive tetra;
    tetra.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    tetra.indices = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    auto two = build_bt_mesh(tetra, 2);
    REQUIRE_FALSE(two.has_value());
    INFO(two.error().message);
    CHECK(two.error().message.find("only to 4 ") != std::string::npos);
    auto same = build_bt_mesh(tetra, 4);
    REQUIRE(same.has_value());
    CHECK(same->triangle_count() == 4);

    Primitive bad = tetra;
    bad.positions[2].y = NAN;
    CHECK_FALSE(build_bt_mesh(bad, 4).has_value());
}

TEST_CASE("bt mesh: very coarse targets finish in the unconstrained pass or say why they cannot") {
    // Below ~64 triangles the aspect-ratio limit stops the first pass early and the second one finishes.
    for (int target : {1, 2, 8, 16, 24, 32, 48, 63}) {
        CAPTURE(target);
        auto bt = build_bt_mesh(fine_teapot(), target);
        if (bt) {
            CHECK(bt->triangle_count() <= size_t(target));
            CHECK(bt->triangle_count() + 1 >= size_t(target));
            CHECK(bt->normals.size() == bt->positions.size());
            CHECK(bt->triangle_part.size() == bt->triangle_count());
        } else {
            CHECK(bt.error().message.find("can be simplified only to") != std::string::npos);
        }
    }
}

TEST_CASE("bt mesh: a procedural mesh serves as its own BT mesh") {
    // A 4x4 grid of quads written with duplicated corners per quad, as a simulation might.
    Primitive grid;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            const uint32_t base = uint32_t(grid.positions.size());
            for (glm::vec2 c : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(1, 1), glm::vec2(0, 1)})
                grid.positions.push_back({float(x) + c.x, 0.1f * std::sin(float(x) + c.x), -(float(y) + c.y)});
            grid.indices.insert(grid.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    const BtMesh bt = bt_mesh_from_procedural(grid);
    CHECK(bt.positions.size() == 25);
    CHECK(bt.triangle_count() == 32);
    CHECK(test::edge_report(bt.indices).boundary_edges == 16);
    int interior_links = 0;
    for (int32_t n : bt.neighbors) interior_links += n >= 0 ? 1 : 0;
    CHECK(interior_links == 2 * (3 * 32 - 16) / 2);
    for (const glm::vec3& n : bt.normals) CHECK(n.y > 0.9f);
}

TEST_CASE("fine mapping: every fine vertex lands inside a BT triangle, on the fine surface's shell") {
    const Primitive& fine = fine_teapot();
    auto bt = build_bt_mesh(fine, 1000);
    REQUIRE(bt.has_value());
    const auto t0 = std::chrono::steady_clock::now();
    auto map = map_fine_to_bt(fine, *bt);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    REQUIRE(map.has_value());
    std::printf("[timing] map_fine_to_bt(%zu vertices onto 1000): %.1f ms, %zu of %zu fine triangles straddle\n",
                fine.positions.size(), ms, map->straddling_triangles, fine.triangle_count());
    REQUIRE(map->vertices.size() == fine.positions.size());
    int reconstructed = 0;
    for (size_t v = 0; v < fine.positions.size(); ++v) {
        const BtLocation& l = map->vertices[v];
        REQUIRE(l.triangle >= 0);
        REQUIRE(size_t(l.triangle) < bt->triangle_count());
        CHECK(std::min({l.bary.x, l.bary.y, l.bary.z}) >= 0.0f);
        CHECK(std::abs(l.bary.x + l.bary.y + l.bary.z - 1.0f) < 1e-5f);
        CHECK(std::abs(l.height) < 0.2f);  // the surfaces are 0.06 apart but at the spout tip and the rim lip
        // The vertex is where the shell says it is: on the BT point, raised along the normal.
        const uint32_t* i = &bt->indices[3 * size_t(l.triangle)];
        const glm::vec3 normal =
            l.bary.x * bt->normals[i[0]] + l.bary.y * bt->normals[i[1]] + l.bary.z * bt->normals[i[2]];
        reconstructed += glm::distance(bt_surface_point(*bt, l) + l.height * normal, fine.positions[v]) < 1e-4f;
    }
    // Where one BT triangle spans a tight curl (the rim's lip, the spout's tip) or a tube's end sticks
    // out past the coarse boundary, no shell holds the vertex and it is clamped onto the nearest one.
    std::printf("[mapping] %d of %zu fine vertices lie on the shell of their BT triangle\n", reconstructed,
                fine.positions.size());
    CHECK(double(reconstructed) / double(fine.positions.size()) > 0.95);
}

TEST_CASE("fine mapping: the map is continuous across BT edges") {
    const Primitive& fine = fine_teapot();
    auto bt = build_bt_mesh(fine, 1000);
    REQUIRE(bt.has_value());
    // On the ruled surface over an interior edge both triangles give the same point of the edge,
    // within the shell's thickness: edges whose end normals turn by more than 45 degrees (across the
    // thin tubes of handle and spout, the rim's lip, the spout's tip: one BT triangle across a curl)
    // have focal points right at the surface and are left out.
    int edges = 0, curled = 0, samples = 0, agree = 0;
    for (size_t t = 0; t < bt->triangle_count(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const int32_t other = bt->neighbors[3 * t + size_t(k)];
            if (other < int32_t(t)) continue;
            const uint32_t a = bt->indices[3 * t + size_t(k)], b = bt->indices[3 * t + size_t((k + 1) % 3)];
            if (glm::dot(bt->normals[a], bt->normals[b]) < 0.7071f) {
                curled++;
                continue;
            }
            edges++;
            const float length = glm::distance(bt->positions[a], bt->positions[b]);
            for (float lambda : {0.2f, 0.5f, 0.8f})
                for (float h : {-0.05f * length, 0.05f * length}) {
                    const glm::vec3 x = glm::mix(bt->positions[a], bt->positions[b], lambda) +
                                        h * glm::mix(bt->normals[a], bt->normals[b], lambda);
                    const BtLocation l1 = project_to_bt_triangle(*bt, uint32_t(t), x);
                    const BtLocation l2 = project_to_bt_triangle(*bt, uint32_t(other), x);
                    const glm::vec3 p1 = bt_surface_point(*bt, l1), p2 = bt_surface_point(*bt, l2);
                    const glm::vec3 on_edge = glm::mix(bt->positions[a], bt->positions[b], lambda);
                    samples++;
                    agree += glm::distance(p1, on_edge) < 1e-4f && glm::distance(p2, on_edge) < 1e-4f &&
                             std::abs(l1.height - h) < 1e-4f && std::abs(l2.height - h) < 1e-4f;
                }
        }
    }
    std::printf("[continuity] %d of %d edge samples agree; %d curled edges skipped of %d\n", agree, samples, curled,
                edges + curled);
    CHECK(edges > 1000);
    CHECK(double(agree) / double(samples) > 0.995);
}

TEST_CASE("fine mapping: per-fragment lookups cover every fine triangle and agree on shared fine edges") {
    const Primitive& fine = fine_teapot();
    auto bt = build_bt_mesh(fine, 1000);
    REQUIRE(bt.has_value());
    auto map = map_fine_to_bt(fine, *bt);
    REQUIRE(map.has_value());
    const auto lookup = [&](size_t t, glm::vec3 w) {
        const glm::vec3 x = w.x * fine.positions[fine.indices[3 * t]] + w.y * fine.positions[fine.indices[3 * t + 1]] +
                            w.z * fine.positions[fine.indices[3 * t + 2]];
        return locate_on_bt(*bt, map->candidates_of(t), map->candidate_count(t), x);
    };
    // Inside: the lookup agrees with a search over every BT triangle (up to the clamping at tube ends).
    std::vector<uint32_t> all(bt->triangle_count());
    for (size_t i = 0; i < all.size(); ++i) all[i] = uint32_t(i);
    int samples = 0, agree = 0;
    for (size_t t = 0; t < fine.triangle_count(); t += 3) {
        for (glm::vec3 w : {glm::vec3(1, 1, 1) / 3.0f, glm::vec3(0.6f, 0.2f, 0.2f), glm::vec3(0.1f, 0.1f, 0.8f)}) {
            const glm::vec3 x = w.x * fine.positions[fine.indices[3 * t]] +
                                w.y * fine.positions[fine.indices[3 * t + 1]] +
                                w.z * fine.positions[fine.indices[3 * t + 2]];
            const BtLocation global = locate_on_bt(*bt, all.data(), all.size(), x);
            samples++;
            agree += glm::distance(bt_surface_point(*bt, lookup(t, w)), bt_surface_point(*bt, global)) < 1e-4f;
        }
    }
    CHECK(double(agree) / double(samples) > 0.99);
    // Along a fine edge, both fine triangles look up the same BT points: no crack between them.
    std::map<std::pair<uint32_t, uint32_t>, std::pair<size_t, int>> first_side;
    int shared = 0, edge_samples = 0, edge_agree = 0;
    for (size_t t = 0; t < fine.triangle_count(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = fine.indices[3 * t + size_t(k)], b = fine.indices[3 * t + size_t((k + 1) % 3)];
            const auto key = std::make_pair(std::min(a, b), std::max(a, b));
            auto it = first_side.find(key);
            if (it == first_side.end()) {
                first_side[key] = {t, k};
                continue;
            }
            const auto [t0, k0] = it->second;
            shared++;
            for (float s : {0.25f, 0.5f, 0.75f}) {
                glm::vec3 w0(0.0f), w1(0.0f);
                // The point at parameter s from min(a, b) to max(a, b), in each triangle's corners.
                const uint32_t lo = key.first;
                const auto weights = [&](size_t tri, int edge) {
                    glm::vec3 w(0.0f);
                    const int i0 = edge, i1 = (edge + 1) % 3;
                    const bool forward = fine.indices[3 * tri + size_t(i0)] == lo;
                    w[i0] = forward ? 1.0f - s : s;
                    w[i1] = forward ? s : 1.0f - s;
                    return w;
                };
                w0 = weights(t0, k0);
                w1 = weights(t, k);
                const glm::vec3 p0 = bt_surface_point(*bt, lookup(t0, w0)), p1 = bt_surface_point(*bt, lookup(t, w1));
                edge_samples++;
                edge_agree += glm::distance(p0, p1) < 1e-4f;
            }
        }
    }
    std::printf(
        "[continuity] lookups: %d of %d inside samples match a global search, %d of %d fine-edge samples "
        "agree from both sides\n",
        agree, samples, edge_agree, edge_samples);
    CHECK(shared > 5000);
    CHECK(double(edge_agree) / double(edge_samples) > 0.995);
}

// Where the composite's float loop (eye_mirror.frag) over fine triangle t's candidates (shared/bt_locate.glsl) locates
// x.
BtLocation float_located(const BtMesh& bt, const FineToBtMap& map, size_t t, glm::vec3 x) {
    glm::vec4 best(-1.0f);
    int best_t = -1;
    for (size_t c = 0; c < map.candidate_count(t); ++c) {
        const uint32_t k = map.candidates_of(t)[c];
        glsl::BtTriangle tri{bt.corner(k, 0),
                             bt.corner(k, 1),
                             bt.corner(k, 2),
                             bt.normals[bt.indices[3 * k]],
                             bt.normals[bt.indices[3 * k + 1]],
                             bt.normals[bt.indices[3 * k + 2]]};
        const glm::vec4 l = glsl::bt_project(tri, x);
        if (best_t < 0 || glsl::bt_better(l, best)) best = l, best_t = int(k);
    }
    best = glsl::bt_clamped(best);
    BtLocation where;
    where.triangle = best_t;
    where.bary = glm::vec3(best.x, best.y, best.z);
    return where;
}

TEST_CASE("fine mapping: the composite's float shell projection (shared/bt_locate.glsl) agrees with the CPU's") {
    const Primitive& fine = fine_teapot();
    auto bt = build_bt_mesh(fine, 300);
    REQUIRE(bt.has_value());
    auto map = map_fine_to_bt(fine, *bt);
    REQUIRE(map.has_value());
    int samples = 0, same_triangle = 0, close = 0;
    float worst = 0.0f;
    for (size_t t = 0; t < fine.triangle_count(); t += 2) {
        for (glm::vec3 w : {glm::vec3(1, 1, 1) / 3.0f, glm::vec3(0.7f, 0.2f, 0.1f), glm::vec3(0.05f, 0.05f, 0.9f)}) {
            const glm::vec3 x = w.x * fine.positions[fine.indices[3 * t]] +
                                w.y * fine.positions[fine.indices[3 * t + 1]] +
                                w.z * fine.positions[fine.indices[3 * t + 2]];
            const BtLocation cpu = locate_on_bt(*bt, map->candidates_of(t), map->candidate_count(t), x);
            const BtLocation gpu = float_located(*bt, *map, t, x);
            ++samples;
            same_triangle += gpu.triangle == cpu.triangle;
            const float d = glm::distance(bt_surface_point(*bt, gpu), bt_surface_point(*bt, cpu));
            worst = std::max(worst, d);
            close += d < 1e-4f;
        }
    }
    MESSAGE(samples << " points: same BT triangle " << same_triangle << ", same point (1e-4) " << close
                    << ", worst distance " << worst);
    // Ties between triangles (a point on a BT edge) may go either way; the located point is the same then.
    CHECK(double(close) / double(samples) > 0.999);
    CHECK(worst < 1e-3f);
}

TEST_CASE("fine mapping: pruned candidate lists locate every point of a fine triangle as the full lists do") {
    const Primitive& fine = fine_teapot();
    for (size_t bt_triangles : {300u, 1000u}) {
        auto bt = build_bt_mesh(fine, bt_triangles);
        REQUIRE(bt.has_value());
        auto full = map_fine_to_bt(fine, *bt);
        REQUIRE(full.has_value());
        FineToBtMap pruned = *full;
        const size_t removed = prune_candidates(fine, *bt, pruned);
        CHECK(removed > full->candidates.size() / 3);
        CHECK(pruned.candidates.size() + removed == full->candidates.size());
        // Points the pruning's 15-point grid does not hold (a finer, shifted grid), in every straddling triangle.
        int samples = 0, same = 0, float_off_full = 0, float_off_pruned = 0;
        float worst = 0.0f;
        for (size_t t = 0; t < fine.triangle_count(); ++t) {
            if (full->candidate_count(t) < 2) continue;
            const glm::vec3 a = fine.positions[fine.indices[3 * t]], b = fine.positions[fine.indices[3 * t + 1]],
                            c = fine.positions[fine.indices[3 * t + 2]];
            for (int i = 0; i < 7; ++i)
                for (int j = 0; i + j < 7; ++j) {
                    const float u = (float(i) + 0.3f) / 7.6f, v = (float(j) + 0.3f) / 7.6f;
                    const glm::vec3 x = a + u * (b - a) + v * (c - a);
                    const BtLocation l0 = locate_on_bt(*bt, full->candidates_of(t), full->candidate_count(t), x);
                    const BtLocation l1 = locate_on_bt(*bt, pruned.candidates_of(t), pruned.candidate_count(t), x);
                    const float d = glm::distance(bt_surface_point(*bt, l0), bt_surface_point(*bt, l1));
                    worst = std::max(worst, d);
                    ++samples;
                    same += d < 1e-5f;
                    // The composite's float loop (shared/bt_locate.glsl) against the CPU's location, over each list.
                    const glm::vec3 p0 = bt_surface_point(*bt, l0);
                    float_off_full += glm::distance(bt_surface_point(*bt, float_located(*bt, *full, t, x)), p0) > 1e-3f;
                    float_off_pruned +=
                        glm::distance(bt_surface_point(*bt, float_located(*bt, pruned, t, x)), p0) > 1e-3f;
                }
        }
        MESSAGE(bt_triangles << " BT triangles: " << removed << " of " << full->candidates.size()
                             << " candidates removed; " << same << " of " << samples
                             << " points located alike, worst distance " << worst
                             << "; the float loop off by > 1e-3 at " << float_off_full << " (full lists) and "
                             << float_off_pruned << " (pruned)");
        CHECK(samples > 10000);
        CHECK(same == samples);
        CHECK(float_off_pruned <= float_off_full);
    }
}

// A deforming surface keeps its BT mesh's topology: re-posed, the BT mesh and the followed map are what building
// them afresh at the new pose gives.
void check_same_map(const Primitive& fine, const BtMesh& bt, const FineToBtMap& followed) {
    auto fresh = map_fine_to_bt(fine, bt);
    REQUIRE(fresh.has_value());
    REQUIRE(followed.vertices.size() == fresh->vertices.size());
    float worst = 0.0f;
    for (size_t v = 0; v < fine.positions.size(); ++v) {
        // Two triangles may both hold a vertex on their shared edge: compare the located points.
        worst = std::max(
            worst, glm::distance(bt_surface_point(bt, followed.vertices[v]), bt_surface_point(bt, fresh->vertices[v])));
    }
    CHECK(worst < 1e-4f);
    // Every fine triangle's candidates hold the BT triangles its corners land on.
    for (size_t t = 0; t < fine.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            const int32_t tri = followed.vertices[fine.indices[3 * t + size_t(k)]].triangle;
            const uint32_t* c = followed.candidates_of(t);
            CHECK(std::find(c, c + followed.candidate_count(t), uint32_t(tri)) != c + followed.candidate_count(t));
        }
}

TEST_CASE("bt mesh: re-posed at the pose it was built at, a BT mesh is the one built") {
    const Primitive& fine = fine_teapot();
    auto bt = build_bt_mesh(fine, 600);
    REQUIRE(bt.has_value());
    BtMesh again = *bt;
    for (glm::vec3& p : again.positions) p = glm::vec3(0.0f);
    for (glm::vec3& n : again.normals) n = glm::vec3(0.0f);
    REQUIRE(repose_bt_mesh(fine, again).has_value());
    REQUIRE(again.positions.size() == bt->positions.size());
    for (size_t v = 0; v < again.positions.size(); ++v) {
        CHECK(again.positions[v] == bt->positions[v]);
        CHECK(glm::distance(again.normals[v], bt->normals[v]) < 1e-6f);
    }
    CHECK(again.indices == bt->indices);
}

TEST_CASE("bt mesh: a deforming water grid moves its base grid, and its fine map follows") {
    samples::WaterRig rig;
    rig.cells = 24;
    rig.base_every = 3;
    rig.half = 5.0f;
    rig.waves = {{glm::normalize(glm::vec2(1.0f, 0.4f)), 3.0f, 0.08f, 1.0f, 0.0f},
                 {glm::normalize(glm::vec2(-0.3f, 1.0f)), 2.2f, 0.05f, 0.8f, 1.0f}};
    Primitive water = samples::make_water(rig);
    REQUIRE(water.bt_indices.size() == size_t(8 * 8 * 6));
    BtMesh bt = bt_mesh_over(water, water.bt_indices);
    CHECK(bt.triangle_count() == 128u);
    CHECK(bt.positions.size() == 81u);
    auto map = map_fine_to_bt(water, bt);
    REQUIRE(map.has_value());
    for (float t : {0.05f, 0.4f, 1.7f}) {
        CAPTURE(t);
        samples::pose_water(water, rig, t);
        REQUIRE(repose_bt_mesh(water, bt).has_value());
        // Every BT vertex sits on the moved fine vertex it is, with the fine normal there (a grid vertex's normal
        // sums the same analytic normal once per corner).
        for (size_t v = 0; v < bt.positions.size(); ++v) {
            CHECK(bt.positions[v] == water.positions[bt.source_vertex[v]]);
            CHECK(glm::distance(bt.normals[v], water.normals[bt.source_vertex[v]]) < 1e-5f);
        }
        const BtMesh fresh = bt_mesh_over(water, water.bt_indices);
        CHECK(fresh.indices == bt.indices);
        const auto t0 = std::chrono::steady_clock::now();
        REQUIRE(follow_fine_to_bt(water, bt, *map).has_value());
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::printf("[timing] follow (water %zu vertices onto %zu): %.2f ms, %zu searched again\n",
                    water.positions.size(), bt.triangle_count(), ms, map->research_vertices);
        check_same_map(water, bt, *map);
    }
    // A map of another mesh is refused, naming the counts.
    FineToBtMap other;
    other.vertices.resize(3);
    other.candidate_offset.resize(2);
    auto refused = follow_fine_to_bt(water, bt, other);
    REQUIRE_FALSE(refused.has_value());
    CHECK(refused.error().message.find("3 vertices") != std::string::npos);
}

TEST_CASE("bt mesh: a decimated mirror that deforms keeps its BT topology and its map follows") {
    Primitive fine = fine_teapot();
    auto bt = build_bt_mesh(fine, 500);
    REQUIRE(bt.has_value());
    auto map = map_fine_to_bt(fine, *bt);
    REQUIRE(map.has_value());
    const Primitive rest = fine;
    for (float t : {0.3f, 0.6f}) {
        CAPTURE(t);
        // A squash and a twist about the vertical axis, growing with t.
        for (size_t v = 0; v < fine.positions.size(); ++v) {
            const glm::vec3 p = rest.positions[v];
            const float a = 0.15f * t * p.y;
            const glm::vec3 q(std::cos(a) * p.x - std::sin(a) * p.z, p.y * (1.0f - 0.1f * t),
                              std::sin(a) * p.x + std::cos(a) * p.z);
            fine.positions[v] = q;
            const glm::vec3 n = rest.normals[v];
            fine.normals[v] = glm::normalize(glm::vec3(std::cos(a) * n.x - std::sin(a) * n.z, n.y / (1.0f - 0.1f * t),
                                                       std::sin(a) * n.x + std::cos(a) * n.z));
        }
        const auto t0 = std::chrono::steady_clock::now();
        REQUIRE(repose_bt_mesh(fine, *bt).has_value());
        REQUIRE(follow_fine_to_bt(fine, *bt, *map).has_value());
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::printf("[timing] repose + follow (teapot %zu vertices onto 500): %.1f ms\n", fine.positions.size(), ms);
        for (size_t v = 0; v < bt->positions.size(); ++v)
            CHECK(bt->positions[v] == fine.positions[bt->source_vertex[v]]);
        check_same_map(fine, *bt, *map);
    }
}

}  // namespace
}  // namespace nlbt
