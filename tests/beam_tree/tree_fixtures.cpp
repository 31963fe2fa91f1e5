// Scenes built in code for the beam-tree tests (see tree_fixtures.hpp).
#include "tree_fixtures.hpp"

#include <nlbt/gltf.hpp>

#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace nlbt::test {
namespace {

constexpr float kPi = 3.14159265f;

void finish(Primitive& p) {
    p.bounds = Aabb{};
    for (const glm::vec3& v : p.positions) p.bounds.extend(v);
}

// Rows of (segments + 1) vertices from position(i, j) and normal(i, j), two triangles per cell.
Primitive lattice(int rings, int segments, const auto& position, const auto& normal) {
    Primitive p;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segments; ++j) {
            p.positions.push_back(position(i, j));
            p.normals.push_back(normal(i, j));
        }
    const auto at = [&](int i, int j) { return uint32_t(i * (segments + 1) + j); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j)
            p.indices.insert(p.indices.end(),
                             {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    // Wind every triangle counter-clockwise seen from the side its vertex normals point to.
    for (size_t t = 0; t < p.indices.size(); t += 3) {
        const glm::vec3 a = p.positions[p.indices[t]], b = p.positions[p.indices[t + 1]],
                        c = p.positions[p.indices[t + 2]];
        const glm::vec3 n = p.normals[p.indices[t]] + p.normals[p.indices[t + 1]] + p.normals[p.indices[t + 2]];
        if (glm::dot(glm::cross(b - a, c - a), n) < 0.0f) std::swap(p.indices[t + 1], p.indices[t + 2]);
    }
    finish(p);
    return p;
}

}  // namespace

glm::mat4 trs(glm::vec3 t, glm::vec3 axis, float angle, glm::vec3 s) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
    m = glm::rotate(m, angle, glm::normalize(axis));
    return glm::scale(m, s);
}

Primitive grid_primitive(int n) {
    // Counter-clockwise seen from +z: x then y.
    Primitive p = lattice(
        n, n,
        [&](int i, int j) {
            return glm::vec3(-1.0f + 2.0f * float(j) / float(n), -1.0f + 2.0f * float(i) / float(n), 0.0f);
        },
        [](int, int) { return glm::vec3(0.0f, 0.0f, 1.0f); });
    return p;
}

Primitive sphere_primitive(float r, int rings, int segments) {
    const auto dir = [&](int i, int j) {
        const float th = kPi * float(i) / float(rings), ph = 2.0f * kPi * float(j % segments) / float(segments);
        return glm::vec3(std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph));
    };
    Primitive p = lattice(
        rings, segments, [&](int i, int j) { return r * dir(i, j); }, dir);
    // Weld the seam and the poles, as a BT mesh must be, and drop the pole slivers.
    const BtMesh welded = bt_mesh_from_procedural(p);
    Primitive out;
    out.positions = welded.positions;
    out.normals = welded.normals;
    out.indices = welded.indices;
    finish(out);
    return out;
}

Primitive cap_primitive(float r, float angle, int rings, int segments, bool concave) {
    // Polar angle from +z in [0, angle]; the centre of the sphere at -r z (convex) or +r z (concave), so
    // the cap's apex is at the origin either way.
    const float sign = concave ? -1.0f : 1.0f;
    const auto dir = [&](int i, int j) {
        const float th = angle * float(i) / float(rings), ph = 2.0f * kPi * float(j % segments) / float(segments);
        return glm::vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    };
    Primitive p = lattice(
        rings, segments,
        [&](int i, int j) {
            const glm::vec3 d = dir(i, j);
            return glm::vec3(r * d.x, r * d.y, sign * (r * d.z - r));
        },
        [&](int i, int j) {
            const glm::vec3 d = dir(i, j);
            return concave ? glm::vec3(-d.x, -d.y, d.z) : d;  // the side facing +z
        });
    const BtMesh welded = bt_mesh_from_procedural(p);
    Primitive out;
    out.positions = welded.positions;
    out.normals = welded.normals;
    out.indices = welded.indices;
    finish(out);
    return out;
}

Primitive box_primitive() {
    Primitive p;
    for (int axis = 0; axis < 3; ++axis)
        for (float s : {-1.0f, 1.0f}) {
            glm::vec3 n(0.0f);
            n[axis] = s;
            const glm::vec3 u = glm::vec3(n.y, n.z, n.x), v = glm::cross(n, u);
            const uint32_t base = uint32_t(p.positions.size());
            for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
                p.positions.push_back(n + c.x * u + c.y * v);
                p.normals.push_back(n);
            }
            p.indices.insert(p.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    finish(p);
    return p;
}

TestScene::TestScene() {
    scene_.source = "test scene";
    const auto material = [&](const char* name, float metallic, float roughness) {
        Material m;
        m.name = name;
        m.metallic = metallic;
        m.roughness = roughness;
        scene_.materials.push_back(m);
        return int(scene_.materials.size()) - 1;
    };
    materials_[int(SurfaceKind::Diffuse)] = material("diffuse", 0.0f, 1.0f);
    materials_[int(SurfaceKind::Mirror)] = material("mirror", 1.0f, 0.0f);
    look_at({0, 0, 5}, {0, 0, 0});
}

int TestScene::add(const std::string& name, Primitive p, SurfaceKind kind, const glm::mat4& world, float ior) {
    int material = materials_[int(kind)];
    if (kind == SurfaceKind::Refractor) {
        Material m;
        m.name = name + " glass";
        m.transmission = 1.0f;
        m.ior = ior;
        scene_.materials.push_back(m);
        material = int(scene_.materials.size()) - 1;
    }
    p.material = material;
    Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(p);
    scene_.meshes.push_back(std::move(mesh));
    const int mesh_index = int(scene_.meshes.size()) - 1;
    if (kind == SurfaceKind::Mirror || kind == SurfaceKind::Refractor)
        bt_[mesh_index] = std::make_unique<BtMesh>(bt_mesh_from_procedural(p));
    Node n;
    n.name = name;
    n.mesh = mesh_index;
    n.matrix = world;
    scene_.nodes.push_back(n);
    scene_.roots.push_back(int(scene_.nodes.size()) - 1);
    return int(scene_.nodes.size()) - 1;
}

void TestScene::set_bt(int node, BtMesh bt) {
    bt_[mesh_of(node)] = std::make_unique<BtMesh>(std::move(bt));
}

void TestScene::look_at(glm::vec3 eye, glm::vec3 target, float yfov, float znear) {
    if (camera_node_ < 0) {
        Camera c;
        c.name = "camera";
        scene_.cameras.push_back(c);
        Node n;
        n.name = "camera";
        n.camera = 0;
        scene_.nodes.push_back(n);
        camera_node_ = int(scene_.nodes.size()) - 1;
        scene_.roots.insert(scene_.roots.begin(), camera_node_);
    }
    scene_.cameras[0].yfov = yfov;
    scene_.cameras[0].znear = znear;
    scene_.cameras[0].zfar = 500.0f;
    // Camera to world: looks down -z with +y up (lookAt gives world to camera).
    const glm::vec3 up = std::abs(glm::normalize(target - eye).y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    scene_.nodes[size_t(camera_node_)].matrix = glm::inverse(glm::lookAt(eye, target, up));
}

SceneFrame TestScene::frame(float aspect) const {
    REQUIRE(validate_scene(scene_).has_value());
    EvaluateOptions o;
    o.aspect = aspect;
    return evaluate_scene(scene_, o);
}

std::vector<BeamInterface> TestScene::interfaces(const SceneFrame& frame) const {
    auto in = find_beam_interfaces(scene_, frame, [&](int mesh, int) -> const BtMesh* {
        const auto it = bt_.find(mesh);
        return it == bt_.end() ? nullptr : it->second.get();
    });
    REQUIRE(in.has_value());
    return in.value();
}

Result<BeamTree> TestScene::build(const BeamTreeOptions& options, float aspect) const {
    const SceneFrame f = frame(aspect);
    const std::vector<BeamInterface> in = interfaces(f);
    BeamTreeOptions o = options;
    o.aspect = aspect;
    return build_beam_tree(scene_, f, in, o);
}

std::vector<glm::vec3> world_triangles(const Scene& scene, const DrawItem& draw) {
    const Primitive& p = scene.meshes[size_t(draw.mesh)].primitives[size_t(draw.primitive)];
    std::vector<glm::vec3> out;
    for (uint32_t i : p.indices) out.push_back(glm::vec3(draw.world * glm::vec4(p.positions[i], 1.0f)));
    return out;
}

}  // namespace nlbt::test
