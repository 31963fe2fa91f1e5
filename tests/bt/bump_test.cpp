// Bump maps on the CPU: tangent frames, the baked procedural bump, glTF round trips, and the BT mesh's per-triangle δ
// against the very rays the GPU's direction pass casts (shared/bump.glsl, evaluated here at random points).
#include "shared/bump.glsl"
#include "bt/bt_bump.hpp"
#include "bt/bt_mesh.hpp"
#include "scene/gltf_writer.hpp"
#include "scene/normal_map.hpp"
#include "scenes/glass_sphere.hpp"

#include <nlbt/gltf.hpp>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

using namespace nlbt;

namespace {

constexpr float kDeg = 3.14159265f / 180.0f;

// A square in the xz plane, normal +y, uv = (x, z) over [0, 1]^2, n x n quads.
Primitive grid(int n) {
    Primitive p;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float u = float(i) / float(n), v = float(j) / float(n);
            p.positions.emplace_back(u, 0.0f, v);
            p.normals.emplace_back(0.0f, 1.0f, 0.0f);
            p.texcoords.emplace_back(u, v);
        }
    const auto at = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)  // counter-clockwise seen from +y
            p.indices.insert(p.indices.end(),
                             {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    for (const glm::vec3& q : p.positions) p.bounds.extend(q);
    return p;
}

Scene one_mirror(Primitive p) {
    Scene s;
    Material m;
    m.metallic = 1.0f;
    m.roughness = 0.0f;
    s.materials.push_back(m);
    p.material = 0;
    s.meshes.push_back({"mirror", {p}});
    Node n;
    n.mesh = 0;
    s.nodes.push_back(n);
    s.roots = {0};
    return s;
}

float angle(glm::vec3 a, glm::vec3 b) {
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f));
}

}  // namespace

TEST_CASE("generated tangents run along u, their bitangents against v (glTF's convention)") {
    const Primitive p = grid(4);
    const std::vector<glm::vec4> t = primitive_tangents(p);
    REQUIRE(t.size() == p.positions.size());
    for (const glm::vec4& v : t) {
        CHECK(v.x == doctest::Approx(1.0f));
        CHECK(std::abs(v.y) < 1e-6f);
        CHECK(std::abs(v.z) < 1e-6f);
        // bitangent = w · cross(n, t) = w · cross(+y, +x) = -w z must be -dP/dv = -z.
        CHECK(v.w == 1.0f);
    }
    Primitive given = p;
    given.tangents.assign(p.positions.size(), glm::vec4(0, 0, 1, -1));
    CHECK(primitive_tangents(given) == given.tangents);  // a file's own tangents win
    Primitive bare = p;
    bare.texcoords.clear();
    CHECK(primitive_tangents(bare).empty());
}

TEST_CASE("the procedural bump tilts normals by up to its angle; bad fields are errors naming the field") {
    Scene s = one_mirror(grid(2));
    BumpField f;
    f.frequency = 3.0f;
    f.angle_degrees = 20.0f;
    auto t = add_procedural_bump(s, 0, f);
    REQUIRE(t.has_value());
    CHECK(s.materials[0].normal_texture == *t);
    const SceneImage& img = s.images[size_t(s.textures[size_t(*t)].image)];
    CHECK(img.width == bump_resolution(f));
    float largest = 0.0f;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) largest = std::max(largest, texel_tilt(img, x, y, 1.0f));
    CHECK(largest / kDeg == doctest::Approx(20.0f).epsilon(0.03));
    // The perturbed normal's tilt is the map's: the frame is orthonormal.
    const glm::vec3 ts = glm::normalize(glm::vec3(0.3f, -0.2f, 0.9f));
    const glm::vec3 n = glm::normalize(glm::vec3(0.1f, 1.0f, 0.2f));
    const glm::vec3 np = perturb_normal(n, glm::vec4(1, 0.3f, 0, -1), ts);
    CHECK(angle(np, n) == doctest::Approx(std::acos(ts.z)).epsilon(1e-4));
    for (BumpField bad : {BumpField{0.0f, 10.0f, 0}, BumpField{2.0f, 61.0f, 0}, BumpField{2.0f, 10.0f, -1}}) {
        auto e = add_procedural_bump(s, 0, bad);
        REQUIRE_FALSE(e.has_value());
        CHECK(e.error().message.find("add_procedural_bump: material 0") != std::string::npos);
    }
    CHECK_FALSE(add_procedural_bump(s, 3, f).has_value());
}

TEST_CASE("glTF: TANGENT and the baked bump round-trip, NLBT_materials_bump bakes on load") {
    Primitive p = grid(2);
    p.tangents = primitive_tangents(p);
    Scene s = one_mirror(p);
    BumpField f;
    f.frequency = 2.0f;
    f.angle_degrees = 12.0f;
    f.resolution = 64;
    REQUIRE(add_procedural_bump(s, 0, f).has_value());
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "nlbt_bump_test";
    std::filesystem::create_directories(dir);
    const std::string file = (dir / "bump.gltf").string();
    GltfWriteOptions wo;
    wo.embed_buffers = true;
    REQUIRE(write_gltf(s, file, wo).has_value());
    auto back = load_gltf(file);
    REQUIRE_MESSAGE(back.has_value(), (back ? std::string() : back.error().message));
    const Primitive& q = back->meshes[0].primitives[0];
    CHECK(q.tangents == p.tangents);
    REQUIRE(back->materials[0].normal_texture >= 0);
    const SceneImage& a = s.images[0];
    const SceneImage& b = back->images[size_t(back->textures[size_t(back->materials[0].normal_texture)].image)];
    CHECK(a.width == b.width);
    CHECK(a.rgba == b.rgba);

    // The extension instead of a texture: the loader bakes the same map.
    nlohmann::json j;
    std::ifstream(file) >> j;
    j["materials"][0].erase("normalTexture");
    j["materials"][0]["extensions"]["NLBT_materials_bump"] = {
        {"frequency", 2.0}, {"angleDegrees", 12.0}, {"resolution", 64}};
    j["extensionsUsed"].push_back("NLBT_materials_bump");
    j.erase("textures");
    j.erase("images");
    j.erase("samplers");
    const std::string ext_file = (dir / "bump_ext.gltf").string();
    std::ofstream(ext_file) << j.dump();
    auto baked = load_gltf(ext_file);
    REQUIRE_MESSAGE(baked.has_value(), (baked ? std::string() : baked.error().message));
    REQUIRE(baked->materials[0].normal_texture >= 0);
    CHECK(baked->images[size_t(baked->textures[size_t(baked->materials[0].normal_texture)].image)].rgba == a.rgba);
    j["materials"][0]["extensions"]["NLBT_materials_bump"]["angleDegrees"] = 75.0;
    std::ofstream(ext_file) << j.dump();
    auto steep = load_gltf(ext_file);
    REQUIRE_FALSE(steep.has_value());
    CHECK(steep.error().message.find("angle_degrees must be within 0..60") != std::string::npos);
}

TEST_CASE("a BT triangle's δ bounds every perturbed ray of its beam; seams keep their corners together") {
    // A mirror sphere with a UV seam and poles, its BT mesh decimated, a bump of 15°.
    Scene s = one_mirror(samples::uv_sphere({0, 0, 0}, 1.0f, 48, 24));
    BumpField f;
    f.frequency = 4.0f;
    f.angle_degrees = 15.0f;
    REQUIRE(add_procedural_bump(s, 0, f).has_value());
    const Primitive& fine = s.meshes[0].primitives[0];
    auto bt = build_bt_mesh(fine, 150);
    REQUIRE(bt.has_value());
    const SceneTexture& tex = s.textures[0];
    const SceneImage& img = s.images[0];
    auto bump = build_bt_bump(fine, *bt, img, tex, 1.0f);
    REQUIRE_MESSAGE(bump.has_value(), (bump ? std::string() : bump.error().message));
    REQUIRE(bump->delta.size() == bt->triangle_count());
    CHECK(bump->max_delta <= 2.0f * 15.5f * kDeg);
    CHECK(bump->max_delta >= 2.0f * 10.0f * kDeg);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const glm::vec3 eye(0.3f, 0.8f, 3.0f);
    size_t samples = 0;
    float worst_ratio = 0.0f;
    for (size_t t = 0; t < bt->triangle_count(); ++t) {
        glm::vec2 lo(1e9f), hi(-1e9f);
        for (int k = 0; k < 3; ++k) {
            lo = glm::min(lo, bump->corner_uv[3 * t + size_t(k)]);
            hi = glm::max(hi, bump->corner_uv[3 * t + size_t(k)]);
        }
        glm::vec3 p[3], n[3], d[3];
        bool polar = false;
        for (int k = 0; k < 3; ++k) polar |= std::abs(bt->positions[bt->indices[3 * t + size_t(k)]].y) > 0.8f;
        // Away from the poles (where a BT triangle may fan over a wide range of u), no triangle spans the seam the
        // long way round.
        if (!polar) CHECK(hi.x - lo.x < 0.5f);
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = bt->indices[3 * t + size_t(k)];
            p[k] = bt->positions[v];
            n[k] = bt->normals[v];
            d[k] = glm::normalize(glm::reflect(p[k] - eye, n[k]));
        }
        for (int i = 0; i < 40; ++i) {
            float a = unit(rng), b = unit(rng);
            if (a + b > 1.0f) a = 1.0f - a, b = 1.0f - b;
            const glm::vec3 w(1.0f - a - b, a, b);
            // The direction pass's arithmetic (passes/bump_directions.frag), on the CPU.
            const glm::vec3 dl = w.x * d[0] + w.y * d[1] + w.z * d[2];
            const glm::vec3 nl = glm::normalize(w.x * n[0] + w.y * n[1] + w.z * n[2]);
            const glm::vec4* tg = &bump->corner_tangent[3 * t];
            const glm::vec3 tl = w.x * glm::vec3(tg[0]) + w.y * glm::vec3(tg[1]) + w.z * glm::vec3(tg[2]);
            const glm::vec2* uv = &bump->corner_uv[3 * t];
            const glm::vec2 at = w.x * uv[0] + w.y * uv[1] + w.z * uv[2];
            const glm::vec3 ts = glsl::bump_decode(glm::vec3(sample_texture(img, tex, at, false)), 1.0f);
            const glm::vec3 np = glsl::bump_perturb_normal(nl, glm::vec4(tl, tg[0].w), ts);
            const glm::vec3 ray = glsl::bump_reflect(dl, nl, np);
            const float turn = angle(ray, dl);
            CHECK(turn <= bump->delta[t] + 1e-5f);
            if (bump->delta[t] > 0.0f) worst_ratio = std::max(worst_ratio, turn / bump->delta[t]);
            ++samples;
        }
    }
    MESSAGE(samples << " rays; the largest turn is " << 100.0f * worst_ratio << " % of its triangle's δ; max δ "
                    << bump->max_delta / kDeg << "°");
    CHECK(worst_ratio > 0.5f);  // the bound is not loose by a factor of two

    // A flat map: every triangle is a C0 beam.
    Scene flat = one_mirror(samples::uv_sphere({0, 0, 0}, 1.0f, 24, 12));
    REQUIRE(add_procedural_bump(flat, 0, BumpField{4.0f, 0.0f, 64}).has_value());
    auto flat_bt = build_bt_mesh(flat.meshes[0].primitives[0], 100);
    REQUIRE(flat_bt.has_value());
    auto none = build_bt_bump(flat.meshes[0].primitives[0], *flat_bt, flat.images[0], flat.textures[0], 1.0f);
    REQUIRE(none.has_value());
    CHECK(none->max_delta == 0.0f);
    CHECK(none->flat_triangles == flat_bt->triangle_count());
}
