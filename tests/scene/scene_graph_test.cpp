// Scene graph tests on scenes built in code: world transforms, normal matrices, cameras, lights, validation.
#include <nlbt/gltf.hpp>
#include <nlbt/scene.hpp>

#include <doctest/doctest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

using namespace nlbt;

namespace {

constexpr float kPi = 3.14159265358979f;

void check_vec(const glm::vec3& a, const glm::vec3& b, float eps = 1e-4f) {
    CHECK(a.x == doctest::Approx(b.x).epsilon(eps));
    CHECK(a.y == doctest::Approx(b.y).epsilon(eps));
    CHECK(a.z == doctest::Approx(b.z).epsilon(eps));
}

void check_mat(const glm::mat4& a, const glm::mat4& b) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) CHECK(a[c][r] == doctest::Approx(b[c][r]).epsilon(1e-4));
}

// A unit cube [-0.5, 0.5]^3 as one primitive (bounds left empty: evaluate computes them).
Mesh cube_mesh() {
    Mesh mesh;
    Primitive p;
    for (int i = 0; i < 8; ++i) {
        p.positions.push_back(glm::vec3(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f));
        p.normals.push_back(glm::normalize(p.positions.back()));
    }
    p.indices = {0, 1, 3, 0, 3, 2};
    mesh.primitives.push_back(p);
    return mesh;
}

int add_node(Scene& s, int parent, const Node& proto = {}) {
    Node n = proto;
    n.parent = parent;
    s.nodes.push_back(n);
    const int index = int(s.nodes.size()) - 1;
    if (parent >= 0)
        s.nodes[size_t(parent)].children.push_back(index);
    else
        s.roots.push_back(index);
    return index;
}

Scene one_cube(const glm::vec3& at) {
    Scene s;
    s.meshes.push_back(cube_mesh());
    Node n;
    n.mesh = 0;
    n.translation = at;
    add_node(s, -1, n);
    return s;
}

}  // namespace

TEST_CASE("world transforms compose through a hierarchy") {
    Scene s;
    s.meshes.push_back(cube_mesh());
    Node a, b, c;
    a.translation = {1, 0, 0};
    a.rotation = glm::angleAxis(kPi / 2, glm::vec3(0, 1, 0));
    b.scale = {2, 2, 2};
    b.translation = {0, 1, 0};
    c.matrix = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 3));
    c.mesh = 0;
    const int ia = add_node(s, -1, a);
    const int ib = add_node(s, ia, b);
    const int ic = add_node(s, ib, c);
    REQUIRE(validate_scene(s).has_value());

    const SceneFrame f = evaluate_scene(s, {});
    const glm::mat4 ma = glm::translate(glm::mat4(1.0f), a.translation) * glm::mat4_cast(a.rotation);
    const glm::mat4 mb = glm::translate(glm::mat4(1.0f), b.translation) * glm::scale(glm::mat4(1.0f), b.scale);
    check_mat(f.node_world[size_t(ia)], ma);
    check_mat(f.node_world[size_t(ib)], ma * mb);
    check_mat(f.node_world[size_t(ic)], ma * mb * *c.matrix);
    // (0,0,0) of c: up 3 in z, scaled to 6, lifted by 1, turned about y onto +x, moved by 1 in x.
    check_vec(glm::vec3(f.node_world[size_t(ic)][3]), {7, 1, 0});
    REQUIRE(f.draws.size() == 1);
    check_vec(f.draws[0].world_bounds.min, {6, 0, -1});
    check_vec(f.draws[0].world_bounds.max, {8, 2, 1});
    check_vec(f.bounds.max, {8, 2, 1});
}

TEST_CASE("normal matrix of a non-uniform scale keeps normals perpendicular to surfaces") {
    Scene s = one_cube({0, 0, 0});
    s.nodes[0].scale = {4, 1, 0.5f};
    s.nodes[0].rotation = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 3)));
    const SceneFrame f = evaluate_scene(s, {});
    REQUIRE(f.draws.size() == 1);
    const DrawItem& d = f.draws[0];
    const glm::mat3 m(d.world);
    check_mat(glm::mat4(d.normal_matrix), glm::mat4(glm::transpose(glm::inverse(m))));
    // A slanted plane x + y + z = 0: its tangents map with world, its normal with the normal matrix.
    const glm::vec3 n(1, 1, 1), t1(1, -1, 0), t2(0, 1, -1);
    const glm::vec3 wn = d.normal_matrix * n;
    CHECK(std::abs(glm::dot(wn, m * t1)) < 1e-4f);
    CHECK(std::abs(glm::dot(wn, m * t2)) < 1e-4f);
    CHECK(!d.mirrored);
}

TEST_CASE("mirrored flag follows the sign of the world determinant") {
    Scene s;
    s.meshes.push_back(cube_mesh());
    Node flip;
    flip.scale = {-1, 1, 1};
    flip.mesh = 0;
    const int parent = add_node(s, -1, flip);
    const int child = add_node(s, parent, flip);  // flipped twice: not mirrored
    Node squash;
    squash.scale = {1, 0, 1};  // singular: normal matrix must stay finite
    squash.mesh = 0;
    add_node(s, -1, squash);
    const SceneFrame f = evaluate_scene(s, {});
    REQUIRE(f.draws.size() == 3);
    CHECK(f.draws[0].node == parent);
    CHECK(f.draws[0].mirrored);
    CHECK(f.draws[1].node == child);
    CHECK(!f.draws[1].mirrored);
    CHECK(!f.draws[2].mirrored);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) CHECK(std::isfinite(f.draws[2].normal_matrix[c][r]));
    // Mirrored in x: a +x normal must still come out pointing along -x, where the surface now faces.
    check_vec(f.draws[0].normal_matrix * glm::vec3(1, 0, 0), {-1, 0, 0});
}

TEST_CASE("default camera frames the bounds; default light shines from over its shoulder") {
    const glm::vec3 center(1, 2, 3);
    const Scene s = one_cube(center);
    for (float aspect : {1.0f, 0.5f, 2.0f}) {
        CAPTURE(aspect);
        EvaluateOptions o;
        o.aspect = aspect;
        const SceneFrame f = evaluate_scene(s, o);
        CHECK(f.camera.is_default);
        CHECK(f.camera.yfov == doctest::Approx(kPi / 4));
        const float radius = std::sqrt(3.0f) / 2;
        const float half = std::min(kPi / 8, std::atan(std::tan(kPi / 8) * aspect));
        check_vec(glm::vec3(f.camera.world[3]), center + glm::vec3(0, 0, radius / std::sin(half)));
        // Looking along -z: the camera's z axis is world +z.
        check_vec(glm::vec3(f.camera.world[2]), {0, 0, 1});
        // Every corner of the bounds projects inside the picture and within the depth range.
        const glm::mat4 vp = f.camera.projection(aspect) * f.camera.view();
        for (int i = 0; i < 8; ++i) {
            const glm::vec3 p = center + glm::vec3(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
            const glm::vec4 clip = vp * glm::vec4(p, 1.0f);
            const glm::vec3 ndc = glm::vec3(clip) / clip.w;
            CHECK(std::abs(ndc.x) <= 1.0f);
            CHECK(std::abs(ndc.y) <= 1.0f);
            CHECK(ndc.z >= 0.0f);
            CHECK(ndc.z <= 1.0f);
        }
        CHECK(f.default_lights);
        REQUIRE(f.lights.size() == 1);
        const WorldLight& l = f.lights[0];
        CHECK(l.type == LightType::Directional);
        CHECK(l.intensity == doctest::Approx(3.14159));
        check_vec(l.color, {1, 1, 1});
        // From the upper left behind the camera: pointing right, down and into the scene.
        CHECK(l.direction.x > 0.0f);
        CHECK(l.direction.y < 0.0f);
        CHECK(l.direction.z < 0.0f);
        CHECK(glm::length(l.direction) == doctest::Approx(1.0));
    }
    const SceneFrame empty = evaluate_scene(Scene{}, {});
    CHECK(empty.camera.is_default);
    CHECK(std::isfinite(empty.camera.world[3].z));
}

TEST_CASE("the first camera in depth-first order of the roots is used") {
    Scene s;
    s.cameras.resize(2);
    s.cameras[0].yfov = 0.3f;
    s.cameras[1].yfov = 0.9f;
    Node a, b, c;
    c.camera = 0;
    b.camera = 1;
    b.translation = {0, 0, 4};
    b.scale = {3, 3, 3};  // scale must not leak into the view
    const int ia = add_node(s, -1, a);
    add_node(s, ia, b);
    add_node(s, -1, c);
    REQUIRE(validate_scene(s).has_value());
    const SceneFrame f = evaluate_scene(s, {});
    CHECK(!f.camera.is_default);
    CHECK(f.camera.yfov == doctest::Approx(0.9));
    check_mat(f.camera.view(), glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -4)));
}

TEST_CASE("projection: right-handed, depth 0..1, NDC y down, finite and infinite far planes") {
    CameraView cam;
    cam.yfov = kPi / 2;
    cam.znear = 0.5f;
    cam.zfar = 10.0f;
    auto ndc = [&](const glm::vec3& p, float aspect) {
        const glm::vec4 c = cam.projection(aspect) * glm::vec4(p, 1.0f);
        return glm::vec3(c) / c.w;
    };
    CHECK(ndc({0, 0, -0.5f}, 1).z == doctest::Approx(0.0));
    CHECK(ndc({0, 0, -10}, 1).z == doctest::Approx(1.0));
    CHECK(ndc({0, 1, -1}, 1).y == doctest::Approx(-1.0));  // above the axis: top of the picture
    CHECK(ndc({1, 0, -1}, 1).x == doctest::Approx(1.0));
    CHECK(ndc({2, 0, -1}, 2).x == doctest::Approx(1.0));  // aspect widens x
    cam.zfar.reset();
    CHECK(ndc({0, 0, -0.5f}, 1).z == doctest::Approx(0.0));
    CHECK(ndc({0, 0, -1e6f}, 1).z == doctest::Approx(1.0).epsilon(1e-5));
    CHECK(ndc({0, 0, -1}, 1).z < 1.0f);
}

TEST_CASE("lights take position and -z direction from their node") {
    Scene s;
    s.lights.resize(1);
    s.lights[0].type = LightType::Spot;
    s.lights[0].range = 4.0f;
    Node n;
    n.light = 0;
    n.translation = {1, 2, 3};
    n.rotation = glm::angleAxis(kPi / 2, glm::vec3(0, 1, 0));  // -z turns to -x
    add_node(s, -1, n);
    const SceneFrame f = evaluate_scene(s, {});
    CHECK(!f.default_lights);
    REQUIRE(f.lights.size() == 1);
    check_vec(f.lights[0].position, {1, 2, 3});
    check_vec(f.lights[0].direction, {-1, 0, 0});
    CHECK(f.lights[0].range == 4.0f);
    CHECK(f.lights[0].outer_cone_cos == doctest::Approx(std::cos(0.7853982)));
}

TEST_CASE("sample_channel edge cases") {
    AnimationChannel ch;
    ch.times = {1.0f};
    ch.values = {glm::vec4(3, 4, 5, 0)};
    CHECK(sample_channel(ch, 0.0f).y == 4.0f);
    CHECK(sample_channel(ch, 9.0f).z == 5.0f);
    ch.times = {0.0f, 1.0f};
    ch.values = {glm::vec4(0), glm::vec4(2)};
    CHECK(sample_channel(ch, std::nanf("")).x == 0.0f);
    CHECK(sample_channel(ch, 0.25f).x == doctest::Approx(0.5));
}

TEST_CASE("validate_scene rejects broken scenes built in code") {
    const Scene good = one_cube({0, 0, 0});
    REQUIRE(validate_scene(good).has_value());
    auto expect = [](const Scene& s, const char* fragment) {
        auto status = validate_scene(s);
        REQUIRE(!status.has_value());
        CHECK(status.error().kind == ErrorKind::InvalidInput);
        CHECK_MESSAGE(status.error().message.find(fragment) != std::string::npos, status.error().message);
    };
    {
        Scene s = good;
        s.meshes[0].primitives[0].indices.push_back(8);
        s.meshes[0].primitives[0].indices.insert(s.meshes[0].primitives[0].indices.end(), {0, 1});
        expect(s, "index 8 at 6 is out of range");
    }
    {
        Scene s = good;
        s.meshes[0].primitives[0].positions[3].y = std::nanf("");
        expect(s, "position 3 is not finite");
    }
    {
        Scene s = good;
        s.meshes[0].primitives[0].normals.pop_back();
        expect(s, "7 normals for 8 positions");
    }
    {
        Scene s = good;
        s.source = "made.gltf";
        s.nodes[0].mesh = 4;
        expect(s, "made.gltf: nodes[0]: mesh 4 does not exist");
    }
    {
        Scene s;  // 0 -> 1 -> 2 -> 1: nodes 1 and 2 form a cycle below root 0
        s.nodes.resize(3);
        s.nodes[0].children = {1};
        s.nodes[1].parent = 0;
        s.nodes[1].children = {2};
        s.nodes[2].parent = 1;
        s.nodes[2].children = {1};
        s.roots = {0};
        expect(s, "a node with two parents");
        s.nodes[0].children.clear();
        s.nodes[1].parent = 2;
        expect(s, "the node graph has a cycle (parent -> child): nodes[1] -> nodes[2] -> nodes[1]");
    }
    {
        Scene s = good;
        s.roots.push_back(0);
        expect(s, "roots: nodes[0] is listed twice");
    }
    {
        Scene s = good;
        s.materials.resize(1);
        s.materials[0].roughness = 2.0f;
        expect(s, "materials[0]: metallic, roughness and transmission must be within 0..1");
    }
    {
        Scene s = good;
        s.lights.resize(1);
        s.lights[0].type = LightType::Spot;
        s.lights[0].inner_cone_angle = 0.8f;
        expect(s, "spot cone angles");
    }
    {
        Scene s = good;
        AnimationChannel ch;
        ch.node = 0;
        ch.times = {0.0f, 0.0f};
        ch.values = {glm::vec4(0), glm::vec4(1)};
        s.animations.push_back({"a", {ch}});
        expect(s, "key times are not strictly increasing at key 1");
    }
}
