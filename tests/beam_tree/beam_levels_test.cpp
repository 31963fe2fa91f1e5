// Level-2 beams: two facing mirrors (planar: exact through the doubly mirrored eye; curved: Eq. 5 blending
// agrees across shared vertices), a refractor's exit beams, and the depth-first order over the tree.
#include "tree_fixtures.hpp"

#include "shared/beam_ray.glsl"

#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <set>

namespace nlbt::test {
namespace {

glm::vec3 xyz(glm::vec4 v) {
    return glm::vec3(v);
}

float angle_between(glm::vec3 a, glm::vec3 b) {
    return std::atan2(glm::length(glm::cross(glm::normalize(a), glm::normalize(b))),
                      glm::dot(glm::normalize(a), glm::normalize(b)));
}

glm::vec3 mirror_point(glm::vec3 x, glm::vec3 p, glm::vec3 n) {
    return x - 2.0f * glm::dot(x - p, n) * n;
}

// Structure every tree must have: levels, parent links, contiguous children, a post-order.
void check_structure(const BeamTree& tree) {
    size_t total = 0;
    for (size_t l = 0; l < tree.levels.size(); ++l) {
        const BeamLevel& lv = tree.levels[l];
        CHECK(lv.first == int(total));
        CHECK(lv.atlas.regions.size() == size_t(lv.count));
        total += size_t(lv.count);
        for (int b = lv.first; b < lv.first + lv.count; ++b) {
            const TreeBeam& beam = tree.beams[size_t(b)];
            CHECK(beam.level == int(l) + 1);
            CHECK(beam.region == b - lv.first);
            if (l == 0) CHECK(beam.parent == -1);
            if (l > 0) {
                REQUIRE(beam.parent >= 0);
                const TreeBeam& p = tree.beams[size_t(beam.parent)];
                CHECK(p.level == int(l));
                CHECK(b >= p.first_child);
                CHECK(b < p.first_child + p.child_count);
            }
        }
    }
    CHECK(total == tree.beams.size());
    // Post-order: each beam once, after all of its children.
    REQUIRE(tree.render_order.size() == tree.beams.size());
    std::vector<int> position(tree.beams.size(), -1);
    for (size_t i = 0; i < tree.render_order.size(); ++i) {
        REQUIRE(position[size_t(tree.render_order[i])] < 0);
        position[size_t(tree.render_order[i])] = int(i);
    }
    for (size_t b = 0; b < tree.beams.size(); ++b) {
        const TreeBeam& beam = tree.beams[b];
        for (int c = beam.first_child; c < beam.first_child + beam.child_count; ++c)
            CHECK(position[size_t(c)] < position[b]);
        // Depth-first: a beam's subtree is one contiguous run ending at the beam.
        if (beam.child_count > 0) CHECK(position[b] - position[size_t(beam.first_child)] >= beam.child_count);
    }
}

TEST_CASE("two facing planar mirrors, depth 4: every level's rays pass exactly through its mirrored eye") {
    TestScene s;
    // A at z = 0 facing +z; B at z = 4 facing -z (rotated half a turn about y), both 3 x 3 grids.
    s.add("A", grid_primitive(3), SurfaceKind::Mirror, trs({0, 0, 0}, {0, 1, 0}, 0.0f, {2.0f, 2.0f, 1.0f}));
    s.add("B", grid_primitive(3), SurfaceKind::Mirror,
          trs({0.3f, 0, 4.0f}, {0, 1, 0}, 3.14159265f, {4.0f, 4.0f, 1.0f}));
    const glm::vec3 eye(0.2f, 0.4f, 2.5f);
    s.look_at(eye, {0, 0, 0}, 0.9f);
    BeamTreeOptions o;
    o.max_depth = 4;
    auto tree = s.build(o);
    REQUIRE(tree.has_value());
    check_structure(tree.value());
    REQUIRE(tree->levels.size() == 4);                             // the mirrors see each other at every level
    const glm::vec3 e1 = mirror_point(eye, {0, 0, 0}, {0, 0, 1});  // A's virtual eye
    const glm::vec3 e2 = mirror_point(e1, {0, 0, 4}, {0, 0, -1});  // then B's
    const glm::vec3 e3 = mirror_point(e2, {0, 0, 0}, {0, 0, 1});
    const glm::vec3 e4 = mirror_point(e3, {0, 0, 4}, {0, 0, -1});
    MESSAGE("beams per level: " << tree->levels[0].count << " + " << tree->levels[1].count << " + "
                                << tree->levels[2].count << " + " << tree->levels[3].count);
    float worst[4] = {0, 0, 0, 0};
    std::set<int> groups2;
    int keeps_a = 0;
    for (const TreeBeam& b : tree->beams) {
        const glm::vec3 virt = b.level == 1 ? e1 : b.level == 2 ? e2 : b.level == 3 ? e3 : e4;
        if (b.level == 1) CHECK(b.interface == 0);  // B is behind the camera
        if (b.level == 2) {
            CHECK(b.interface == 1);
            groups2.insert(b.group);
            // B's beams that see A keep it (drawn with the placeholder colour at depth 2), never B itself.
            for (uint32_t d : tree->draws_of(size_t(&b - tree->beams.data()))) {
                CHECK(int(d) != b.draw);
                keeps_a += int(d) == tree->beams[0].draw ? 1 : 0;
            }
        }
        for (int i = 0; i <= 6; ++i)
            for (int j = 0; i + j <= 6; ++j) {
                const glm::vec3 w = glm::vec3(float(i), float(j), float(6 - i - j)) / 6.0f;
                const glsl::BeamRay r = glsl::beam_ray(b.info, w);
                // The ray's line passes through the virtual eye, which lies behind its origin.
                const glm::vec3 u = glm::normalize(r.dir), v = virt - r.origin;
                worst[b.level - 1] = std::max(worst[b.level - 1], glm::length(v - glm::dot(v, u) * u) / glm::length(v));
                CHECK(glm::dot(v, u) < 0.0f);
            }
    }
    MESSAGE("relative miss of the virtual eye per level: " << worst[0] << ", " << worst[1] << ", " << worst[2] << ", "
                                                           << worst[3]);
    CHECK(worst[0] < 1e-5f);
    CHECK(worst[1] < 1e-4f);
    CHECK(worst[2] < 1e-4f);
    CHECK(worst[3] < 1e-4f);
    CHECK(groups2.size() == 1);  // one connected group on B
    CHECK(keeps_a > 10);
}

// The paper's mode (DirectionBlend::Eq5): one direction per (group, vertex), so every child beam of a group agrees with
// its neighbours whichever parent spawned it. The default (Covering, then a fit per parent) keeps that only within
// one parent's children — each parent's rays want their own linear field behind a lens — checked below too.
TEST_CASE("two facing curved mirrors: Eq. 5 blends level-2 directions so adjacent beams agree at shared vertices") {
    TestScene s;
    s.add("A", cap_primitive(2.0f, 0.7f, 4, 12, false), SurfaceKind::Mirror, trs({0, 0, 0}));
    s.add("B", cap_primitive(3.0f, 0.8f, 5, 14, true), SurfaceKind::Mirror,
          trs({0.2f, 0.1f, 3.5f}, {0, 1, 0}, 3.14159265f));
    const glm::vec3 eye(0.3f, 0.5f, 2.0f);
    s.look_at(eye, {0, 0, 0}, 1.0f);
    BeamTreeOptions o;
    o.max_depth = 2;
    {
        // Covering + fit: bit for bit at the vertices one parent's children share.
        auto tree = s.build(o);
        REQUIRE(tree.has_value());
        const BtMesh& bt_b = s.bt_of_mesh(1);
        std::map<std::pair<int, uint32_t>, glm::vec4> seen;
        size_t shared = 0;
        const BeamLevel& l2 = tree->levels.at(1);
        for (int i = l2.first; i < l2.first + l2.count; ++i) {
            const TreeBeam& b = tree->beams[size_t(i)];
            for (int k = 0; k < 3; ++k) {
                const auto key = std::make_pair(b.parent, bt_b.indices[3 * size_t(b.bt_triangle) + size_t(k)]);
                const auto it = seen.find(key);
                if (it == seen.end()) {
                    seen[key] = b.beam.dirs[k];
                } else {
                    CHECK(it->second == b.beam.dirs[k]);
                    ++shared;
                }
            }
        }
        CHECK(shared > 20);
    }
    o.blend = DirectionBlend::Eq5;
    for (Parameterization p : {Parameterization::C0, Parameterization::S3}) {
        CAPTURE(int(p));
        o.parameterization = p;
        auto tree = s.build(o);
        REQUIRE(tree.has_value());
        check_structure(tree.value());
        REQUIRE(tree->levels.size() == 2);
        const SceneFrame frame = s.frame();
        const BtMesh& bt_b = s.bt_of_mesh(1);
        // Per (group, BT vertex): the blended direction, and what each parent alone gives there.
        std::map<std::pair<int, uint32_t>, glm::vec4> blended;
        std::map<std::pair<int, uint32_t>, std::vector<glm::vec3>> alone;
        std::map<std::pair<int, uint32_t>, std::set<int>> parents;
        const BeamLevel& l2 = tree->levels[1];
        REQUIRE(l2.count > 10);
        for (int i = l2.first; i < l2.first + l2.count; ++i) {
            const TreeBeam& b = tree->beams[size_t(i)];
            REQUIRE(b.interface == 1);
            const TreeBeam& parent = tree->beams[size_t(b.parent)];
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = bt_b.indices[3 * size_t(b.bt_triangle) + size_t(k)];
                const auto key = std::make_pair(b.group, v);
                const auto it = blended.find(key);
                if (it == blended.end())
                    blended[key] = b.beam.dirs[k];
                else
                    CHECK(it->second == b.beam.dirs[k]);  // continuity, bit for bit
                if (parents[key].insert(b.parent).second) {
                    const glm::vec3 q = xyz(b.beam.base[k]);
                    const glm::vec3 d = glm::normalize(beam_ray_through(parent.info, q).direction);
                    alone[key].push_back(
                        scatter_direction(d, xyz(b.beam.normals[k]), SurfaceKind::Mirror, 1.0f).direction);
                }
            }
        }
        // Where several parents meet, the blend is a positive combination of their directions: within
        // their spread of each; and it really is a blend somewhere.
        int several = 0, moved = 0;
        for (const auto& [key, dirs] : alone) {
            if (dirs.size() < 2) continue;
            several += 1;
            float spread = 0.0f;
            for (const glm::vec3& a : dirs)
                for (const glm::vec3& b : dirs) spread = std::max(spread, angle_between(a, b));
            const glm::vec3 d = xyz(blended[key]);
            bool differs = false;
            for (const glm::vec3& a : dirs) {
                CHECK(angle_between(d, a) <= spread + 1e-5f);
                differs = differs || angle_between(d, a) > 1e-6f;
            }
            moved += differs ? 1 : 0;
        }
        MESSAGE("level 1: " << tree->levels[0].count << " beams, level 2: " << l2.count
                            << "; vertices seen by several parents: " << several << ", moved by blending: " << moved);
        CHECK(several > 5);
        CHECK(moved > 0);
        (void)frame;
    }
}

TEST_CASE("refractor: beams entering a glass sphere keep it and spawn exit beams on its far side") {
    TestScene s;
    s.add("glass", sphere_primitive(1.0f, 8, 16), SurfaceKind::Refractor, trs({0, 0, 0}), 1.5f);
    s.add("floor", grid_primitive(2), SurfaceKind::Diffuse, trs({0, -1.5f, 0}, {1, 0, 0}, -1.5707963f, {4, 4, 1}));
    const glm::vec3 eye(0.0f, 0.6f, 4.0f);
    s.look_at(eye, {0, 0, 0}, 0.7f);
    BeamTreeOptions o;
    o.max_depth = 2;
    auto tree = s.build(o);
    REQUIRE(tree.has_value());
    check_structure(tree.value());
    REQUIRE(tree->levels.size() == 2);
    for (int i = 0; i < tree->levels[0].count; ++i) {
        const TreeBeam& b = tree->beams[size_t(i)];
        CHECK(b.medium == 0);  // inside the glass
        bool keeps_self = false;
        for (uint32_t d : tree->draws_of(size_t(i))) keeps_self = keeps_self || int(d) == b.draw;
        CHECK(keeps_self);
    }
    int exits = 0, tir = 0;
    for (int i = tree->levels[1].first; i < tree->levels[1].first + tree->levels[1].count; ++i) {
        const TreeBeam& b = tree->beams[size_t(i)];
        CHECK(b.interface == 0);
        CHECK(b.bt_triangle != tree->beams[size_t(b.parent)].bt_triangle);
        if (b.tir_mask == 0) CHECK(b.medium == -1);
        if (b.medium == -1) exits += 1;
        if (b.tir_mask != 0) tir += 1;
    }
    MESSAGE("glass sphere: " << tree->levels[0].count << " entering beams, " << tree->levels[1].count
                             << " exit beams; leaving " << exits << ", with totally reflected corners " << tir);
    CHECK(exits > 10);
    // The exit beams carry their parents' rays: where a parent's ray lands on one of its children, the child's field
    // there is the ray scattered about the blended BT normals (what the fit aims at), far closer than Eq. 5 alone.
    const auto landed_error = [&](const BeamTree& t) {
        double sum = 0.0;
        int count = 0;
        for (int p = 0; p < t.levels[0].count; ++p) {
            const TreeBeam& parent = t.beams[size_t(p)];
            for (int i = 0; i < 6; ++i)
                for (int j = 0; i + j < 6; ++j) {
                    const glm::vec3 w((float(i) + 0.5f) / 6.5f, (float(j) + 0.5f) / 6.5f, 0.0f);
                    const glsl::BeamRay ray = glsl::beam_ray(parent.info, glm::vec3(w.x, w.y, 1.0f - w.x - w.y));
                    const TreeBeam* best = nullptr;
                    glsl::BeamHit hit{};
                    for (int c = parent.first_child; c < parent.first_child + parent.child_count; ++c) {
                        const TreeBeam& child = t.beams[size_t(c)];
                        const glsl::BeamHit h = glsl::beam_intersect(ray, xyz(child.beam.base[0]),
                                                                     xyz(child.beam.base[1]), xyz(child.beam.base[2]));
                        if (h.hit && h.t > 1e-4f && (!best || h.t < hit.t)) {
                            best = &child;
                            hit = h;
                        }
                    }
                    if (!best) continue;
                    const glm::vec3 b(1.0f - hit.uv.x - hit.uv.y, hit.uv.x, hit.uv.y);
                    glm::vec3 n(0.0f);
                    for (int k = 0; k < 3; ++k) n += b[k] * glm::normalize(xyz(best->beam.normals[k]));
                    const ScatterResult exact = scatter_direction(glm::normalize(ray.dir), glm::normalize(n),
                                                                  SurfaceKind::Refractor, 1.5f, true);
                    sum += angle_between(glsl::beam_direction(best->info, b), exact.direction);
                    ++count;
                }
        }
        return count > 0 ? float(sum / count) * 57.29578f : 180.0f;
    };
    const float fitted = landed_error(*tree);
    o.blend = DirectionBlend::Eq5;
    auto eq5 = s.build(o);
    REQUIRE(eq5.has_value());
    const float paper = landed_error(*eq5);
    MESSAGE("exit directions where the parents' rays land: " << fitted << " deg mean (Eq. 5: " << paper << ")");
    // This sphere is coarse (8 x 16 segments, its own BT mesh): one far-side triangle spans a strongly curved exit
    // field, which a linear field per child follows to 13 deg (Eq. 5: 57).
    CHECK(fitted < 16.0f);
    CHECK(fitted < 0.3f * paper);
}

}  // namespace
}  // namespace nlbt::test
