// Level-1 beams: planar mirrors are exact mirror images of the eye, curved mirrors reflect at every BT vertex,
// back-facing and off-screen triangles get no beam, shared vertices agree; scattering, projection, errors.
#include "tree_fixtures.hpp"

#include "bt/bt_mesh.hpp"
#include "scenes/teapot.hpp"

#include "shared/beam_prepare.glsl"
#include "shared/beam_ray.glsl"

#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <map>
#include <random>

namespace nlbt::test {
namespace {

glm::vec3 xyz(glm::vec4 v) {
    return glm::vec3(v);
}

float angle_between(glm::vec3 a, glm::vec3 b) {
    const float c = glm::dot(glm::normalize(a), glm::normalize(b));
    const float s = glm::length(glm::cross(glm::normalize(a), glm::normalize(b)));
    return std::atan2(s, c);
}

glm::vec3 reflect_about(glm::vec3 d, glm::vec3 n) {
    return d - 2.0f * glm::dot(d, n) * n;
}

// Barycentric sample points with ω on a grid of step 1/n (inside the base, corners included).
std::vector<glm::vec3> omega_grid(int n) {
    std::vector<glm::vec3> out;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) out.push_back(glm::vec3(float(i), float(j), float(n - i - j)) / float(n));
    return out;
}

struct PlanarSetup {
    TestScene scene;
    glm::vec3 point, normal, eye, virtual_eye;
};

PlanarSetup planar_mirror() {
    PlanarSetup s;
    const glm::mat4 world = trs({0.2f, -0.1f, 0.0f}, {0.3f, 1.0f, 0.2f}, 0.4f, {2.0f, 1.5f, 1.0f});
    s.scene.add("mirror", grid_primitive(1), SurfaceKind::Mirror, world);
    s.eye = {0.5f, 0.8f, 6.0f};
    s.scene.look_at(s.eye, {0.0f, 0.0f, 0.0f});
    s.point = glm::vec3(world * glm::vec4(0, 0, 0, 1));
    s.normal = glm::normalize(glm::transpose(glm::inverse(glm::mat3(world))) * glm::vec3(0, 0, 1));
    s.virtual_eye = s.eye - 2.0f * glm::dot(s.eye - s.point, s.normal) * s.normal;
    return s;
}

TEST_CASE("planar mirror: every ray of every child beam is the mirror image of an eye ray, through the virtual eye") {
    PlanarSetup s = planar_mirror();
    for (Parameterization param : {Parameterization::C0, Parameterization::S3}) {
        CAPTURE(int(param));
        BeamTreeOptions o;
        o.parameterization = param;
        auto tree = s.scene.build(o);
        REQUIRE(tree.has_value());
        REQUIRE(tree->beams.size() == 2);
        REQUIRE(tree->levels.size() == 1);
        CHECK(glm::distance(tree->eye, s.eye) < 1e-5f);
        float worst_angle = 0.0f, worst_miss = 0.0f, worst_origin = 0.0f, worst_unit_angle = 0.0f;
        for (const TreeBeam& b : tree->beams) {
            CHECK(b.level == 1);
            CHECK(b.parent == -1);
            for (int k = 0; k < 3; ++k) {
                // The vertex directions: reflected eye rays, as long as the path from the eye.
                const glm::vec3 p = xyz(b.beam.base[k]);
                const glm::vec3 d = xyz(b.beam.dirs[k]);
                CHECK(angle_between(d, reflect_about(p - s.eye, s.normal)) < 1e-6f);
                CHECK(glm::length(d) == doctest::Approx(glm::distance(p, s.eye)).epsilon(1e-5));
                CHECK(glm::distance(p - d, s.virtual_eye) < 2e-5f);
            }
            // The same beam with unit directions, to show what keeping the lengths buys.
            glsl::Beam unit_beam = b.beam;
            unit_beam.kind.y = 0u;
            const glsl::BeamInfo unit_info = glsl::beam_prepare(unit_beam);
            for (glm::vec3 w : omega_grid(8)) {
                const glsl::BeamRay r = glsl::beam_ray(b.info, w);
                const glm::vec3 p = glsl::beam_linear(b.info.base[0], b.info.base[1], b.info.base[2], w);
                worst_origin = std::max(worst_origin, glm::distance(r.origin, p));
                worst_angle = std::max(worst_angle, angle_between(r.dir, reflect_about(r.origin - s.eye, s.normal)));
                // Distance of the virtual eye from the ray's line.
                const glm::vec3 u = glm::normalize(r.dir);
                const glm::vec3 v = s.virtual_eye - r.origin;
                worst_miss = std::max(worst_miss, glm::length(v - glm::dot(v, u) * u));
                const glsl::BeamRay ru = glsl::beam_ray(unit_info, w);
                worst_unit_angle =
                    std::max(worst_unit_angle, angle_between(ru.dir, reflect_about(ru.origin - s.eye, s.normal)));
            }
        }
        MESSAGE("planar mirror, worst angle " << worst_angle << " rad, virtual-eye miss " << worst_miss
                                              << ", origin offset " << worst_origin
                                              << "; unit directions: " << worst_unit_angle << " rad");
        CHECK(worst_origin < 1e-5f);  // S3 positions reduce to the plane
        CHECK(worst_angle < 3e-6f);
        CHECK(worst_miss < 1e-4f);
        CHECK(worst_unit_angle > 100.0f * worst_angle);
    }
}

struct CurvedSetup {
    TestScene scene;
    int node = -1;
    glm::vec3 eye, target;
    float yfov = 0.6f;
};

// A sphere seen from close by and off-centre, so that part of its front is off-screen.
CurvedSetup sphere_mirror(SurfaceKind kind = SurfaceKind::Mirror) {
    CurvedSetup s;
    s.node = s.scene.add("ball", sphere_primitive(1.0f, 10, 20), kind,
                         trs({0.3f, 0.0f, 0.0f}, {1, 1, 0}, 0.3f, {1.2f, 1.2f, 1.2f}));
    s.eye = {0.3f, 0.2f, 3.2f};
    s.target = {1.3f, 0.0f, 0.0f};
    s.scene.look_at(s.eye, s.target, s.yfov);
    return s;
}

struct WorldBt {
    std::vector<glm::vec3> p, n;
    std::vector<uint32_t> idx;
};

WorldBt world_bt(const TestScene& scene, const DrawItem& draw, const BtMesh& bt) {
    WorldBt w;
    for (size_t v = 0; v < bt.positions.size(); ++v) {
        w.p.push_back(glm::vec3(draw.world * glm::vec4(bt.positions[v], 1.0f)));
        w.n.push_back(glm::normalize(draw.normal_matrix * bt.normals[v]));
    }
    w.idx = bt.indices;
    (void)scene;
    return w;
}

void check_reflected_vertices(const BeamTree& tree, const WorldBt& w, glm::vec3 eye) {
    std::map<uint32_t, glm::vec4> dir_of_vertex;
    int shared = 0;
    for (const TreeBeam& b : tree.beams) {
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = w.idx[3 * size_t(b.bt_triangle) + size_t(k)];
            REQUIRE(glm::distance(xyz(b.beam.base[k]), w.p[v]) < 1e-5f);
            CHECK(glm::distance(xyz(b.beam.normals[k]), w.n[v]) < 1e-5f);
            const glm::vec3 expected = reflect_about(glm::normalize(w.p[v] - eye), w.n[v]);
            CHECK(angle_between(xyz(b.beam.dirs[k]), expected) < 1e-5f);
            // Continuity: a vertex shared by adjacent beams gets one direction, bit for bit.
            const auto it = dir_of_vertex.find(v);
            if (it == dir_of_vertex.end()) {
                dir_of_vertex[v] = b.beam.dirs[k];
            } else {
                shared += 1;
                CHECK(it->second == b.beam.dirs[k]);
            }
        }
    }
    CHECK(shared > int(tree.beams.size()));
}

TEST_CASE(
    "curved mirror: directions reflect the eye rays about the BT normals; back-facing and off-screen triangles get no "
    "beam") {
    CurvedSetup s = sphere_mirror();
    const SceneFrame frame = s.scene.frame();
    auto tree = s.scene.build({});
    REQUIRE(tree.has_value());
    const BtMesh& bt = s.scene.bt_of_mesh(s.scene.mesh_of(s.node));
    const WorldBt w = world_bt(s.scene, frame.draws[0], bt);
    check_reflected_vertices(tree.value(), w, s.eye);

    // Independent classification with the camera rebuilt by glm::lookAt and the field of view.
    const glm::mat4 view = glm::lookAt(s.eye, s.target, glm::vec3(0, 1, 0));
    const float f = std::tan(0.5f * s.yfov);
    std::vector<bool> has_beam(bt.triangle_count(), false);
    for (const TreeBeam& b : tree->beams) {
        CHECK_FALSE(has_beam[size_t(b.bt_triangle)]);
        has_beam[size_t(b.bt_triangle)] = true;
    }
    int back = 0, off = 0, visible = 0;
    for (size_t t = 0; t < bt.triangle_count(); ++t) {
        glm::vec3 q[3], nv[3], ndc[3];
        for (int k = 0; k < 3; ++k) {
            q[k] = w.p[w.idx[3 * t + size_t(k)]];
            nv[k] = w.n[w.idx[3 * t + size_t(k)]];
            const glm::vec3 c = glm::vec3(view * glm::vec4(q[k], 1.0f));
            ndc[k] = glm::vec3(c.x / (-c.z * f), c.y / (-c.z * f), -c.z);
        }
        const glm::vec3 fn = glm::cross(q[1] - q[0], q[2] - q[0]);
        bool away = glm::dot(fn, s.eye - q[0]) <= 0.0f;
        for (int k = 0; k < 3; ++k) away = away && glm::dot(nv[k], s.eye - q[k]) <= 0.0f;
        bool right = true, left = true;
        for (int k = 0; k < 3; ++k) right = right && ndc[k].z > 0.1f && ndc[k].x > 1.02f;
        for (int k = 0; k < 3; ++k) left = left && ndc[k].z > 0.1f && ndc[k].x < -1.02f;
        const glm::vec3 cn = (ndc[0] + ndc[1] + ndc[2]) / 3.0f;
        if (away) {
            back += 1;
            CHECK_FALSE(has_beam[t]);
        } else if (right || left) {
            off += 1;
            CHECK_FALSE(has_beam[t]);
        } else if (glm::dot(fn, s.eye - q[0]) > 0.0f && std::abs(cn.x) < 0.98f && std::abs(cn.y) < 0.98f) {
            visible += 1;
            CHECK(has_beam[t]);
        }
    }
    MESSAGE("sphere BT " << bt.triangle_count() << " triangles: " << tree->beams.size() << " beams, " << back
                         << " back-facing, " << off << " off-screen, " << visible << " clearly visible");
    CHECK(back > 20);
    CHECK(off > 10);
    CHECK(visible > 20);
    CHECK(tree->stats.back_facing >= size_t(back));
    CHECK(tree->stats.outside_parent >= size_t(off));
}

TEST_CASE("curved mirror: the teapot's BT mesh, every parameterization") {
    TestScene scene;
    const Primitive fine = tessellate_teapot(6);
    const int node = scene.add("teapot", fine, SurfaceKind::Mirror, trs({0, -1.2f, 0}, {0, 1, 0}, 0.7f));
    auto bt = build_bt_mesh(fine, 600);
    REQUIRE(bt.has_value());
    scene.set_bt(node, bt.value());
    const glm::vec3 eye(1.0f, 2.5f, 7.0f);
    scene.look_at(eye, {0, 0, 0});
    const SceneFrame frame = scene.frame(1.5f);
    const WorldBt w = world_bt(scene, frame.draws[0], bt.value());
    size_t count = 0;
    for (Parameterization p : {Parameterization::C0, Parameterization::S3, Parameterization::Bump}) {
        BeamTreeOptions o;
        o.parameterization = p;
        o.bump_delta = 0.1f;
        auto tree = scene.build(o, 1.5f);
        REQUIRE(tree.has_value());
        check_reflected_vertices(tree.value(), w, eye);
        // The same beams whatever the parameterization; about half of the BT mesh faces the eye.
        if (count == 0) count = tree->beams.size();
        CHECK(tree->beams.size() == count);
        for (const TreeBeam& b : tree->beams) {
            CHECK(b.info.info.x == unsigned(p));
            CHECK((b.info.info.y & NLBT_BEAM_FLAG_DEGENERATE) == 0u);
        }
    }
    MESSAGE("teapot BT " << bt->triangle_count() << " triangles: " << count << " beams");
    CHECK(count > bt->triangle_count() * 4 / 10);
    CHECK(count < bt->triangle_count() * 7 / 10);
}

TEST_CASE("refractor: Snell's law at every BT vertex, entering the sphere; total internal reflection from inside") {
    CurvedSetup s = sphere_mirror(SurfaceKind::Refractor);
    auto tree = s.scene.build({});
    REQUIRE(tree.has_value());
    REQUIRE(tree->beams.size() > 20);
    for (const TreeBeam& b : tree->beams) {
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 d = glm::normalize(xyz(b.beam.base[k]) - s.eye), n = xyz(b.beam.normals[k]);
            const glm::vec3 t = glm::normalize(xyz(b.beam.dirs[k]));
            if (glm::dot(d, n) >= 0.0f) continue;  // silhouette vertex seen from behind
            CHECK(glm::dot(t, n) < 0.0f);
            CHECK(glm::length(glm::cross(t, n)) == doctest::Approx(glm::length(glm::cross(d, n)) / 1.5f).epsilon(1e-4));
            CHECK(glm::dot(glm::cross(d, n), glm::cross(t, n)) > -1e-6f);  // same plane of incidence, same side
        }
    }
    CHECK(tree->stats.tir_vertices == 0);
    // Leaving glass at 60° from the normal: beyond the critical angle (41.8°), so reflected.
    const glm::vec3 n(0, 0, 1), d(std::sin(1.047f), 0.0f, std::cos(1.047f));
    const ScatterResult tir = scatter_direction(d, n, SurfaceKind::Refractor, 1.5f, true);
    CHECK(tir.total_internal_reflection);
    CHECK(glm::distance(tir.direction, glm::vec3(d.x, 0.0f, -d.z)) < 1e-6f);
    const ScatterResult out =
        scatter_direction(glm::normalize(glm::vec3(0.3f, 0.0f, 1.0f)), n, SurfaceKind::Refractor, 1.5f, true);
    CHECK_FALSE(out.total_internal_reflection);
    CHECK(out.direction.x == doctest::Approx(1.5f * 0.3f / std::sqrt(1.09f)).epsilon(1e-5));
    // Entering at a silhouette whose smooth normal turned away: refracted as if grazing, into the glass.
    const ScatterResult graze = scatter_direction(d, n, SurfaceKind::Refractor, 1.5f, false);
    CHECK_FALSE(graze.total_internal_reflection);
    CHECK(graze.direction.z < 0.0f);
    const ScatterResult m = scatter_direction(d, -n, SurfaceKind::Mirror, 1.0f);
    CHECK(glm::distance(m.direction, glm::vec3(d.x, 0.0f, -d.z)) < 1e-6f);
}

TEST_CASE("project_onto_beam recovers ω and t on C0 (also outside the base), S3 and bump beams") {
    // C0 beams of a convex mirror are diverging: one projection, also where ω extrapolates. S3 patches
    // fold when extrapolated and bump rays cross each other, so those are checked inside the base, and
    // bump only for reproducing the point (another (ω, t) may see it too).
    CurvedSetup s = sphere_mirror();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (Parameterization p : {Parameterization::C0, Parameterization::S3, Parameterization::Bump}) {
        CAPTURE(int(p));
        BeamTreeOptions o;
        o.parameterization = p;
        o.bump_delta = 0.05f;
        auto tree = s.scene.build(o);
        REQUIRE(tree.has_value());
        const float reach = p == Parameterization::C0 ? 0.2f : 0.0f;
        float worst = 0.0f, worst_residual = 0.0f;
        int checked = 0, exact = 0;
        for (size_t i = 0; i < tree->beams.size(); i += 3) {
            const glsl::BeamInfo& info = tree->beams[i].info;
            const float size = glm::distance(glm::vec3(info.base[0]), glm::vec3(info.base[1]));
            for (int n = 0; n < 6; ++n) {
                float a = -reach + (1.0f + 2.0f * reach) * u(rng), b = -reach + (1.0f + 2.0f * reach) * u(rng);
                if (a + b > 1.0f + reach) a = 1.0f - a, b = 1.0f - b;  // keep ω3 ≥ -reach
                const glm::vec3 w(a, b, 1.0f - a - b);
                const float t = 0.5f + 4.0f * u(rng);
                const glsl::BeamRay r = glsl::beam_ray(info, w);
                const glm::vec3 q = r.origin + t * r.dir;
                const BeamProjection pr = project_onto_beam(info, q);
                checked += 1;
                if (!pr.exact) continue;
                exact += 1;
                const glsl::BeamRay found = glsl::beam_ray(info, pr.omega);
                worst_residual = std::max(worst_residual, glm::distance(found.origin + pr.t * found.dir, q) / size);
                if (p == Parameterization::Bump) continue;
                worst = std::max(worst, glm::length(pr.omega - w));
                CHECK(pr.t == doctest::Approx(t).epsilon(1e-3));
            }
        }
        MESSAGE("projection: " << exact << " of " << checked << " found, worst |Δω| " << worst
                               << ", worst residual / base size " << worst_residual);
        CHECK(worst < 1e-4f);
        CHECK(worst_residual < 1e-3f);
        CHECK(exact >= (p == Parameterization::Bump ? checked * 8 / 10 : checked));
    }
}

TEST_CASE("errors: budget, atlas size, missing or malformed BT meshes, bad options") {
    CurvedSetup s = sphere_mirror();
    BeamTreeOptions o;
    o.max_beams_per_level = 3;
    auto over = s.scene.build(o);
    REQUIRE_FALSE(over.has_value());
    MESSAGE(over.error().message);
    CHECK(over.error().kind == ErrorKind::InvalidInput);
    CHECK(over.error().message.find("level 1 needs") != std::string::npos);
    CHECK(over.error().message.find("budget of 3") != std::string::npos);

    o = {};
    o.atlas.width = o.atlas.height = 40;
    auto small = s.scene.build(o);
    REQUIRE_FALSE(small.has_value());
    MESSAGE(small.error().message);
    CHECK(small.error().message.find("level 1") != std::string::npos);
    CHECK(small.error().message.find("smallest square atlas that fits is") != std::string::npos);
    // The size it names does fit.
    const std::string& msg = small.error().message;
    const int side = std::stoi(msg.substr(msg.rfind(' ') + 1));
    o.atlas.width = o.atlas.height = side;
    CHECK(s.scene.build(o).has_value());

    const SceneFrame frame = s.scene.frame();
    auto none = find_beam_interfaces(s.scene.scene(), frame, [](int, int) -> const BtMesh* { return nullptr; });
    REQUIRE_FALSE(none.has_value());
    CHECK(none.error().message.find("node 'ball'") != std::string::npos);
    CHECK(none.error().message.find("without a BT mesh") != std::string::npos);

    std::vector<BeamInterface> in = s.scene.interfaces(frame);
    BtMesh broken = *in[0].bt_mesh;
    broken.normals.pop_back();
    std::vector<BeamInterface> bad = in;
    bad[0].bt_mesh = &broken;
    auto e1 = build_beam_tree(s.scene.scene(), frame, bad, {});
    REQUIRE_FALSE(e1.has_value());
    CHECK(e1.error().message.find("normals for") != std::string::npos);
    bad = in;
    bad[0].draw = 7;
    CHECK_FALSE(build_beam_tree(s.scene.scene(), frame, bad, {}).has_value());
    bad = in;
    bad.push_back(in[0]);
    auto twice = build_beam_tree(s.scene.scene(), frame, bad, {});
    REQUIRE_FALSE(twice.has_value());
    CHECK(twice.error().message.find("already interface 0") != std::string::npos);
    bad = in;
    bad[0].kind = SurfaceKind::Diffuse;
    CHECK_FALSE(build_beam_tree(s.scene.scene(), frame, bad, {}).has_value());
    bad = in;
    bad[0].bt_mesh = nullptr;
    CHECK_FALSE(build_beam_tree(s.scene.scene(), frame, bad, {}).has_value());

    o = {};
    o.max_depth = -1;
    CHECK_FALSE(build_beam_tree(s.scene.scene(), frame, in, o).has_value());
    o = {};
    o.parameterization = Parameterization::Bump;
    o.bump_delta = 0.7f;  // 40°
    auto bump = build_beam_tree(s.scene.scene(), frame, in, o);
    REQUIRE_FALSE(bump.has_value());
    CHECK(bump.error().message.find("bump_delta") != std::string::npos);
    o = {};
    o.max_depth = 0;
    auto empty = build_beam_tree(s.scene.scene(), frame, in, o);
    REQUIRE(empty.has_value());
    CHECK(empty->beams.empty());
}

}  // namespace
}  // namespace nlbt::test
