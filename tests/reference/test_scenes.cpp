// Hand-built scenes for the reference tracer tests.
#include "test_scenes.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <utility>

namespace nlbt::test {

int TestScene::add_material(const Material& m) {
    scene.materials.push_back(m);
    return int(scene.materials.size()) - 1;
}

int TestScene::add_mesh(const Primitive& p) {
    Mesh mesh;
    mesh.primitives.push_back(p);
    scene.meshes.push_back(mesh);
    return int(scene.meshes.size()) - 1;
}

int TestScene::add_draw(int mesh, const glm::mat4& world) {
    DrawItem d;
    d.mesh = mesh;
    d.primitive = 0;
    d.world = world;
    d.normal_matrix = glm::transpose(glm::inverse(glm::mat3(world)));
    d.mirrored = glm::determinant(glm::mat3(world)) < 0.0f;
    frame.draws.push_back(d);
    return int(frame.draws.size()) - 1;
}

int TestScene::add(const Primitive& p, const glm::mat4& world) {
    return add_draw(add_mesh(p), world);
}

Primitive quad(glm::vec3 c, glm::vec3 a, glm::vec3 b, int material) {
    Primitive p;
    const glm::vec3 n = glm::normalize(glm::cross(a, b));
    p.positions = {c, c + a, c + a + b, c + b};
    p.normals = {n, n, n, n};
    p.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = material;
    for (const glm::vec3& v : p.positions) p.bounds.extend(v);
    return p;
}

Primitive quad_z(float x0, float x1, float y0, float y1, float z0, int material) {
    // Edges +x then +y make the normal +z; v runs downwards (glTF), so uv (0,0) is the top-left corner.
    Primitive p = quad({x0, y0, z0}, {x1 - x0, 0, 0}, {0, y1 - y0, 0}, material);
    p.texcoords = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    return p;
}

Primitive triangle(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, int material) {
    Primitive p;
    const glm::vec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    p.positions = {p0, p1, p2};
    p.normals = {n, n, n};
    p.indices = {0, 1, 2};
    p.material = material;
    for (const glm::vec3& v : p.positions) p.bounds.extend(v);
    return p;
}

Primitive sphere(glm::vec3 centre, float radius, int segments, int rings, int material) {
    Primitive p;
    p.material = material;
    for (int j = 0; j <= rings; ++j)
        for (int i = 0; i <= segments; ++i) {
            const float theta = 3.14159265f * float(j) / float(rings);
            const float phi = 2.0f * 3.14159265f * float(i) / float(segments);
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            p.positions.push_back(centre + radius * n);
            p.normals.push_back(n);
            p.texcoords.push_back({float(i) / float(segments), float(j) / float(rings)});
        }
    auto vertex = [&](int i, int j) { return uint32_t(j * (segments + 1) + i); };
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
        const glm::vec3 n = glm::cross(p.positions[b] - p.positions[a], p.positions[c] - p.positions[a]);
        if (glm::dot(n, n) < 1e-12f) return;  // the collapsed triangles at the poles
        if (glm::dot(n, p.positions[a] - centre) < 0.0f) std::swap(b, c);
        p.indices.insert(p.indices.end(), {a, b, c});
    };
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < segments; ++i) {
            add(vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1));
            add(vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1));
        }
    for (const glm::vec3& v : p.positions) p.bounds.extend(v);
    return p;
}

int add_checker_texture(Scene& scene, int n, glm::u8vec3 a, glm::u8vec3 b) {
    SceneImage image;
    image.width = n;
    image.height = n;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const glm::u8vec3 c = (x + y) % 2 ? b : a;
            image.rgba.insert(image.rgba.end(), {c.x, c.y, c.z, uint8_t(255)});
        }
    scene.images.push_back(image);
    SceneTexture t;
    t.image = int(scene.images.size()) - 1;
    t.mag = FilterMode::Nearest;
    t.min = FilterMode::Nearest;
    scene.textures.push_back(t);
    return int(scene.textures.size()) - 1;
}

Material unlit(glm::vec3 color) {
    Material m;
    m.base_color = glm::vec4(color, 1.0f);
    m.unlit = true;
    return m;
}

Material diffuse(glm::vec3 color, bool double_sided) {
    Material m;
    m.base_color = glm::vec4(color, 1.0f);
    m.metallic = 0.0f;
    m.roughness = 1.0f;
    m.double_sided = double_sided;
    return m;
}

Material mirror(bool double_sided) {
    Material m;
    m.metallic = 1.0f;
    m.roughness = 0.0f;
    m.double_sided = double_sided;
    return m;
}

Material refractor(float ior) {
    Material m;
    m.metallic = 0.0f;
    m.roughness = 0.0f;
    m.transmission = 1.0f;
    m.ior = ior;
    return m;
}

WorldLight directional(glm::vec3 direction, glm::vec3 color, float lux) {
    WorldLight l;
    l.type = LightType::Directional;
    l.direction = glm::normalize(direction);
    l.color = color;
    l.intensity = lux;
    return l;
}

WorldLight point_light(glm::vec3 position, glm::vec3 color, float candela, float range) {
    WorldLight l;
    l.type = LightType::Point;
    l.position = position;
    l.color = color;
    l.intensity = candela;
    l.range = range;
    return l;
}

WorldLight spot_light(glm::vec3 position, glm::vec3 direction, float candela, float inner_angle, float outer_angle) {
    WorldLight l;
    l.type = LightType::Spot;
    l.position = position;
    l.direction = glm::normalize(direction);
    l.intensity = candela;
    l.inner_cone_cos = std::cos(inner_angle);
    l.outer_cone_cos = std::cos(outer_angle);
    return l;
}

CameraView look_at(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float yfov, float znear) {
    CameraView c;
    c.world = glm::inverse(glm::lookAt(eye, target, up));
    c.yfov = yfov;
    c.znear = znear;
    return c;
}

reference::ReferenceOptions options(int width, int height) {
    reference::ReferenceOptions o;
    o.width = width;
    o.height = height;
    return o;
}

// A flat square of water (y = 0, 4 across) over a diffuse bed 1 below it (8 across), the light travelling along
// `light`; optionally an opaque square (0.6 across) 1 above the water's centre.
TestScene flat_pond(glm::vec3 light, bool occluder) {
    TestScene s;
    Material water = refractor(1.33f);
    s.add(quad({-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, s.add_material(water)));
    s.add(quad({-4, -1, 4}, {8, 0, 0}, {0, 0, -8}, s.add_material(diffuse({0.8f, 0.8f, 0.8f}))));
    if (occluder)
        s.add(quad({-0.3f, 1, 0.3f}, {0.6f, 0, 0}, {0, 0, -0.6f}, s.add_material(diffuse({0.2f, 0.2f, 0.2f}, true))));
    s.frame.lights = {directional(glm::normalize(light), {1, 1, 1}, 3.0f)};
    s.frame.camera = look_at({0.0f, 6.0f, 0.01f}, {0, 0, 0}, {0, 0, -1}, 1.2f);
    for (DrawItem& d : s.frame.draws) {
        for (const glm::vec3& p : s.scene.meshes[size_t(d.mesh)].primitives[0].positions)
            d.world_bounds.extend(glm::vec3(d.world * glm::vec4(p, 1.0f)));
        s.frame.bounds.extend(d.world_bounds);
    }
    return s;
}

}  // namespace nlbt::test
