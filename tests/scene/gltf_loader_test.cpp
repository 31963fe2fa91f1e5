// Loader tests on the small files of tests/data/gltf/ (written by make_test_files.py): what each feature becomes.
#include <nlbt/gltf.hpp>
#include <nlbt/scene.hpp>
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace nlbt;

namespace {

Scene load(const std::string& name, std::vector<std::string>* warnings = nullptr) {
    LoadOptions options;
    options.warnings = warnings;
    auto scene = load_gltf(test::source_path("tests/data/gltf/" + name), options);
    if (!scene) FAIL(scene.error().message);
    return std::move(scene).value();
}

bool has_warning(const std::vector<std::string>& warnings, const std::string& fragment) {
    for (const auto& w : warnings)
        if (w.find(fragment) != std::string::npos) return true;
    return false;
}

void check_vec(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
    CHECK(a.x == doctest::Approx(b.x).epsilon(eps));
    CHECK(a.y == doctest::Approx(b.y).epsilon(eps));
    CHECK(a.z == doctest::Approx(b.z).epsilon(eps));
}

void check_vec4(const glm::vec4& a, const glm::vec4& b, double eps = 1e-5) {
    for (int i = 0; i < 4; ++i) CHECK(a[i] == doctest::Approx(b[i]).epsilon(eps));
}

const std::vector<uint32_t> kQuadIndices = {0, 1, 2, 0, 2, 3};

}  // namespace

TEST_CASE("indices of every component type read the same") {
    std::vector<std::string> warnings;
    const Scene scene = load("index_types.gltf", &warnings);
    CHECK(warnings.empty());
    REQUIRE(scene.meshes.size() == 3);
    for (const Mesh& mesh : scene.meshes) {
        REQUIRE(mesh.primitives.size() == 1);
        const Primitive& p = mesh.primitives[0];
        CHECK(p.indices == kQuadIndices);
        REQUIRE(p.positions.size() == 4);
        CHECK(p.normals.size() == 4);
        CHECK(p.texcoords.empty());
        check_vec(p.normals[2], {0, 0, 1});
        check_vec(p.bounds.min, {-0.5f, -0.5f, 0});
        check_vec(p.bounds.max, {0.5f, 0.5f, 0});
    }
    CHECK(scene.meshes[0].name == "quad_5121");
    CHECK(scene.meshes[2].name == "quad_5125");
    CHECK(scene.roots == std::vector<int>{0, 1, 2});
}

TEST_CASE("strips and fans become lists; points and lines are skipped with a warning") {
    std::vector<std::string> warnings;
    const Scene scene = load("modes.gltf", &warnings);
    REQUIRE(scene.meshes.size() == 1);
    const auto& prims = scene.meshes[0].primitives;
    REQUIRE(prims.size() == 3);
    CHECK(prims[0].indices == std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4});  // strip: odd triangles swap
    CHECK(prims[1].indices == std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0});  // fan around vertex 0
    CHECK(prims[2].indices == std::vector<uint32_t>{0, 1, 2, 3, 4, 5});           // non-indexed list
    CHECK(has_warning(warnings, "meshes[0].primitives[3]: POINTS"));
    CHECK(has_warning(warnings, "meshes[0].primitives[4]: LINES"));
}

TEST_CASE("missing normals become flat normals on un-welded vertices") {
    const Scene scene = load("no_normals.gltf");
    const auto& prims = scene.meshes[0].primitives;
    REQUIRE(prims.size() == 2);
    const Primitive& quad = prims[0];
    REQUIRE(quad.positions.size() == 6);
    CHECK(quad.indices == std::vector<uint32_t>{0, 1, 2, 3, 4, 5});
    for (const glm::vec3& n : quad.normals) check_vec(n, {0, 0, 1});
    // Vertex 3 repeats the file's vertex 0 (indices 0 1 2 0 2 3), with its texcoord.
    check_vec(quad.positions[3], quad.positions[0]);
    check_vec(quad.positions[5], {0, 1, 0});
    REQUIRE(quad.texcoords.size() == 6);
    CHECK(quad.texcoords[5].x == 0.0f);
    CHECK(quad.texcoords[5].y == 0.0f);
    CHECK(quad.texcoords[1].x == 1.0f);
    CHECK(quad.texcoords[1].y == 1.0f);
    for (const glm::vec3& n : prims[1].normals) check_vec(n, {0, 1, 0});
}

TEST_CASE("interleaved accessors, normalized integers and sparse accessors") {
    const Scene scene = load("layout.gltf");
    const auto& prims = scene.meshes[0].primitives;
    REQUIRE(prims.size() == 2);
    const Primitive& a = prims[0];
    REQUIRE(a.positions.size() == 3);
    check_vec(a.positions[1], {1, 0, 0});
    check_vec(a.positions[2], {0, 1, 0});
    for (const glm::vec3& n : a.normals) check_vec(n, {0, 0, 1});
    CHECK(a.texcoords[1].x == 1.0f);
    CHECK(a.texcoords[1].y == 1.0f);
    CHECK(a.texcoords[2].x == doctest::Approx(32768.0 / 65535.0));
    CHECK(a.indices == std::vector<uint32_t>{0, 1, 2});

    const Primitive& b = prims[1];
    REQUIRE(b.positions.size() == 4);
    check_vec(b.positions[1], {1, 0, 0});
    check_vec(b.positions[2], {5, 5, 5});  // the sparse substitution
    check_vec(b.positions[3], {0, 1, 0});
    for (const glm::vec3& n : b.normals) check_vec(n, {0, 0, 1});  // all from sparse values
    CHECK(b.texcoords[1].x == 1.0f);
    CHECK(b.texcoords[2].y == doctest::Approx(128.0 / 255.0));
    CHECK(b.indices == kQuadIndices);
    check_vec(b.bounds.max, {5, 5, 5});
}

TEST_CASE("node transforms: TRS, matrix, hierarchy and the default scene") {
    const Scene scene = load("transforms.gltf");
    REQUIRE(scene.nodes.size() == 5);
    CHECK(scene.roots == std::vector<int>{0, 2, 3});  // "scene": 1
    const Node& trs = scene.nodes[0];
    check_vec(trs.translation, {1, 2, 3});
    check_vec(trs.scale, {2, 2, 2});
    CHECK(trs.rotation.z == doctest::Approx(std::sqrt(0.5)));
    CHECK(trs.rotation.w == doctest::Approx(std::sqrt(0.5)));
    CHECK(!trs.matrix);
    CHECK(trs.children == std::vector<int>{1});
    CHECK(scene.nodes[1].parent == 0);
    REQUIRE(scene.nodes[1].matrix);
    CHECK((*scene.nodes[1].matrix)[3].x == 1.0f);

    const SceneFrame frame = evaluate_scene(scene, {});
    // Child origin: its matrix moves it to (1,0,0); the parent scales by 2, turns 90 degrees about z, moves.
    check_vec(glm::vec3(frame.node_world[1][3]), {1, 4, 3});
    REQUIRE(frame.draws.size() == 4);  // node 4 is not in the default scene
    CHECK(frame.draws[0].node == 0);
    CHECK(frame.draws[1].node == 1);
    CHECK(frame.draws[2].node == 2);
    CHECK(frame.draws[2].mirrored);
    CHECK(!frame.draws[3].mirrored);
    CHECK(frame.draws[3].normal_matrix[0][0] == doctest::Approx(0.5));
    CHECK(frame.draws[3].normal_matrix[1][1] == doctest::Approx(1.0));
    check_vec(frame.draws[1].world_bounds.min, {0, 3, 3});
    check_vec(frame.draws[1].world_bounds.max, {2, 5, 3});
}

TEST_CASE("cameras and KHR_lights_punctual lights") {
    std::vector<std::string> warnings;
    const Scene scene = load("cameras_lights.gltf", &warnings);
    CHECK(has_warning(warnings, "cameras[2]: orthographic"));
    REQUIRE(scene.cameras.size() == 3);
    CHECK(scene.cameras[0].yfov == doctest::Approx(0.6));
    CHECK(scene.cameras[0].znear == doctest::Approx(0.05));
    REQUIRE(scene.cameras[0].zfar);
    CHECK(*scene.cameras[0].zfar == doctest::Approx(50));
    REQUIRE(scene.cameras[0].aspect_ratio);
    CHECK(*scene.cameras[0].aspect_ratio == doctest::Approx(1.5));
    CHECK(!scene.cameras[1].zfar);
    CHECK(!scene.cameras[1].aspect_ratio);
    CHECK(scene.nodes[1].camera == -1);  // the orthographic one is dropped

    REQUIRE(scene.lights.size() == 3);
    CHECK(scene.lights[0].type == LightType::Directional);
    check_vec(scene.lights[0].color, {1, 0.5f, 0.25f});
    CHECK(scene.lights[0].intensity == 2.0f);
    CHECK(scene.lights[1].type == LightType::Point);
    REQUIRE(scene.lights[1].range);
    CHECK(*scene.lights[1].range == 10.0f);
    CHECK(!scene.lights[0].range);
    CHECK(scene.lights[2].type == LightType::Spot);
    CHECK(scene.lights[2].inner_cone_angle == doctest::Approx(0.2));
    CHECK(scene.lights[2].outer_cone_angle == doctest::Approx(0.6));

    const SceneFrame frame = evaluate_scene(scene, {});
    // Depth-first from the roots: nodes 0, 1 (orthographic: skipped), 2 (cameras[1]) before root 3.
    CHECK(!frame.camera.is_default);
    CHECK(frame.camera.yfov == doctest::Approx(1.0));
    CHECK(!frame.camera.zfar);
    check_vec(glm::vec3(frame.camera.world[3]), {0, 0, 5});
    CHECK(!frame.default_lights);
    REQUIRE(frame.lights.size() == 3);
    check_vec(frame.lights[0].direction, {0, -1, 0});
    check_vec(frame.lights[1].position, {1, 2, 3});
    CHECK(frame.lights[1].range == 10.0f);
    CHECK(frame.lights[0].range == 0.0f);
    check_vec(frame.lights[2].position, {0, 4, 0});
    check_vec(frame.lights[2].direction, {0, -1, 0});
    CHECK(frame.lights[2].inner_cone_cos == doctest::Approx(std::cos(0.2)));
    CHECK(frame.lights[2].outer_cone_cos == doctest::Approx(std::cos(0.6)));
    CHECK(frame.lights[2].intensity == 7.0f);
}

TEST_CASE("materials, textures, samplers and images (external and embedded)") {
    std::vector<std::string> warnings;
    const Scene scene = load("materials.gltf", &warnings);
    CHECK(has_warning(warnings, "TEXCOORD_1"));
    REQUIRE(scene.materials.size() == 6);
    const Material& factors = scene.materials[0];
    CHECK(factors.name == "factors");
    check_vec4(factors.base_color, {0.8f, 0.2f, 0.1f, 1.0f});
    CHECK(factors.metallic == 0.25f);
    CHECK(factors.roughness == 0.75f);
    CHECK(factors.double_sided);
    CHECK(factors.kind() == SurfaceKind::Diffuse);
    const Material& textured = scene.materials[1];
    CHECK(textured.base_color_texture == 0);
    CHECK(textured.base_color_texcoord == 0);
    CHECK(textured.normal_texture == 1);
    CHECK(textured.normal_scale == 0.5f);
    CHECK(!textured.double_sided);
    CHECK(scene.materials[2].kind() == SurfaceKind::Unlit);
    CHECK(scene.materials[3].kind() == SurfaceKind::Refractor);
    CHECK(scene.materials[3].transmission == 1.0f);
    CHECK(scene.materials[3].ior == doctest::Approx(1.33));
    CHECK(scene.materials[2].ior == 1.5f);
    CHECK(scene.materials[4].kind() == SurfaceKind::Mirror);
    CHECK(scene.materials[5].base_color_texcoord == 1);

    REQUIRE(scene.meshes[0].primitives.size() == 7);
    CHECK(scene.meshes[0].primitives[6].material == -1);
    const Material& fallback = scene.material(-1);
    check_vec4(fallback.base_color, glm::vec4(1.0f));
    CHECK(fallback.metallic == 1.0f);
    CHECK(fallback.roughness == 1.0f);
    CHECK(fallback.kind() == SurfaceKind::Diffuse);
    CHECK(&scene.material(3) == &scene.materials[3]);

    REQUIRE(scene.textures.size() == 2);
    CHECK(scene.textures[0].image == 0);
    CHECK(scene.textures[0].mag == FilterMode::Nearest);
    CHECK(scene.textures[0].min == FilterMode::Nearest);  // NEAREST_MIPMAP_LINEAR at level 0
    CHECK(scene.textures[0].wrap_s == WrapMode::ClampToEdge);
    CHECK(scene.textures[0].wrap_t == WrapMode::MirroredRepeat);
    CHECK(scene.textures[1].mag == FilterMode::Linear);
    CHECK(scene.textures[1].wrap_s == WrapMode::Repeat);

    REQUIRE(scene.images.size() == 2);
    const SceneImage& checker = scene.images[0];
    REQUIRE(checker.width == 2);
    REQUIRE(checker.height == 2);
    const std::vector<uint8_t> expected = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128};
    CHECK(checker.rgba == expected);  // top row first
    CHECK(scene.images[1].name == "flat_normal");
    CHECK(scene.images[1].rgba == std::vector<uint8_t>{128, 128, 255, 255});
}

TEST_CASE("animation channels: linear, step, cubic spline, slerp") {
    std::vector<std::string> warnings;
    const Scene scene = load("animation.gltf", &warnings);
    CHECK(has_warning(warnings, "'weights' channels are not supported"));
    REQUIRE(scene.animations.size() == 1);
    const auto& ch = scene.animations[0].channels;
    REQUIRE(ch.size() == 5);

    CHECK(ch[0].interpolation == Interpolation::Linear);
    check_vec(glm::vec3(sample_channel(ch[0], 0.5f)), {0.5f, 0, 0});
    check_vec(glm::vec3(sample_channel(ch[0], 1.5f)), {1, 1, 0});
    check_vec(glm::vec3(sample_channel(ch[0], -1.0f)), {0, 0, 0});  // clamped to the first key
    check_vec(glm::vec3(sample_channel(ch[0], 7.0f)), {1, 2, 0});   // and to the last

    // 90 degrees about z over one second: a quarter of the way is 22.5 degrees (slerp, not normalized lerp).
    const float a = 3.14159265f / 16.0f;  // half of 22.5 degrees
    check_vec4(sample_channel(ch[1], 0.25f), {0, 0, std::sin(a), std::cos(a)}, 1e-4);

    CHECK(ch[2].interpolation == Interpolation::Step);
    check_vec(glm::vec3(sample_channel(ch[2], 0.99f)), {1, 1, 1});
    check_vec(glm::vec3(sample_channel(ch[2], 1.0f)), {2, 2, 2});

    // Cubic Hermite at s = 0.5 with dt = 2: 0.5 * v0 + 0.125 * dt * out0 + 0.5 * v1 - 0.125 * dt * in1.
    CHECK(ch[3].interpolation == Interpolation::CubicSpline);
    CHECK(ch[3].values.size() == 6);
    check_vec(glm::vec3(sample_channel(ch[3], 1.0f)), {1.75f, 0, 0});
    check_vec(glm::vec3(sample_channel(ch[3], 2.0f)), {2, 0, 0});

    // The second key is -q: the short way is still 45 degrees about z at the midpoint.
    const glm::vec4 mid = sample_channel(ch[4], 0.5f);
    const float half = 3.14159265f / 8.0f;
    const float sign = mid.w < 0 ? -1.0f : 1.0f;
    check_vec4(sign * mid, {0, 0, std::sin(half), std::cos(half)}, 1e-4);

    EvaluateOptions at;
    at.time = 0.5f;
    const SceneFrame frame = evaluate_scene(scene, at);
    check_vec(glm::vec3(frame.node_world[0][3]), {0.5f, 0, 0});
    // mover turned 45 degrees about z: its x axis is (cos 45, sin 45, 0).
    check_vec(glm::normalize(glm::vec3(frame.node_world[0][0])), {std::sqrt(0.5f), std::sqrt(0.5f), 0});
    check_vec(glm::vec3(frame.node_world[1][0]), {1, 0, 0});  // step: still the first key
}

TEST_CASE("a GLB with its BIN chunk and an image in a bufferView") {
    std::vector<std::string> warnings;
    const Scene scene = load("box.glb", &warnings);
    CHECK(warnings.empty());
    REQUIRE(scene.meshes.size() == 1);
    const Primitive& p = scene.meshes[0].primitives[0];
    CHECK(p.positions.size() == 24);
    CHECK(p.triangle_count() == 12);
    CHECK(p.texcoords.size() == 24);
    REQUIRE(scene.images.size() == 1);
    CHECK(scene.images[0].width == 2);
    CHECK(scene.images[0].rgba[4] == 0);  // texel (1, 0) is black
    CHECK(scene.images[0].rgba[0] == 255);
    CHECK(scene.materials[0].base_color_texture == 0);
    const SceneFrame frame = evaluate_scene(scene, {});
    CHECK(!frame.camera.is_default);
    CHECK(frame.default_lights);
}

TEST_CASE("the image-test scenes load cleanly and hold what their tests expect") {
    struct Expect {
        const char* file;
        size_t lights;
        SurfaceKind kind;  // one kind that must occur
    };
    for (const Expect& e :
         {Expect{"unlit_shapes.gltf", 0, SurfaceKind::Unlit}, Expect{"unlit_textured.gltf", 0, SurfaceKind::Unlit},
          Expect{"lit_scene.gltf", 2, SurfaceKind::Diffuse}, Expect{"mirror_plane.gltf", 2, SurfaceKind::Mirror}}) {
        CAPTURE(e.file);
        std::vector<std::string> warnings;
        const Scene scene = load(e.file, &warnings);
        CHECK(warnings.empty());
        CHECK(scene.lights.size() == e.lights);
        bool found = false;
        for (const Material& m : scene.materials) found = found || m.kind() == e.kind;
        CHECK(found);
        const SceneFrame frame = evaluate_scene(scene, {});
        CHECK(!frame.camera.is_default);
        CHECK(!frame.draws.empty());
        // Everything drawn is in front of the camera.
        const glm::mat4 view = frame.camera.view();
        for (const DrawItem& d : frame.draws) CHECK((view * glm::vec4(d.world_bounds.max, 1.0f)).z < 0.0f);
    }
    const Scene textured = load("unlit_textured.gltf");
    REQUIRE(textured.images.size() == 1);
    CHECK(textured.images[0].width == 8);
    CHECK(textured.images[0].rgba[0] == 255);  // top-left texel red
    CHECK(textured.images[0].rgba[1] == 0);
    CHECK(textured.textures[0].mag == FilterMode::Nearest);
}
