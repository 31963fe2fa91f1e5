// The API tests' scene, built through the public scene graph.
#include "app_scene.hpp"

#include "test_scenes.hpp"

namespace nlbt::test {

namespace {

int add_node(Scene& scene, int mesh, const glm::vec3& translation) {
    Node node;
    node.mesh = mesh;
    node.translation = translation;
    scene.nodes.push_back(node);
    scene.roots.push_back(int(scene.nodes.size()) - 1);
    return int(scene.nodes.size()) - 1;
}

int add_mesh(Scene& scene, Primitive p) {
    Mesh mesh;
    mesh.primitives.push_back(std::move(p));
    scene.meshes.push_back(std::move(mesh));
    return int(scene.meshes.size()) - 1;
}

int add_material(Scene& scene, const Material& m) {
    scene.materials.push_back(m);
    return int(scene.materials.size()) - 1;
}

}  // namespace

AppScene app_scene() {
    AppScene a;
    Scene& s = a.scene;
    s.environment = Environment::Sky;
    Material floor = diffuse(glm::vec3(1.0f), true);
    floor.base_color_texture = add_checker_texture(s, 8, {230, 230, 230}, {40, 60, 160});
    const int floor_m = add_material(s, floor);
    const int red_m = add_material(s, diffuse(glm::vec3(0.9f, 0.15f, 0.1f), true));
    const int mirror_m = add_material(s, mirror());
    add_node(s, add_mesh(s, quad(glm::vec3(-4, 0, 4), glm::vec3(8, 0, 0), glm::vec3(0, 0, -8), floor_m)), {});
    a.red_node =
        add_node(s, add_mesh(s, quad(glm::vec3(-0.6f, 0, 0), glm::vec3(1.2f, 0, 0), glm::vec3(0, 1.5f, 0), red_m)),
                 glm::vec3(-1.6f, 0.0f, -1.0f));
    a.sphere_node = add_node(s, add_mesh(s, sphere(glm::vec3(0), 0.8f, 24, 12, mirror_m)), glm::vec3(0.6f, 0.8f, 0.0f));
    for (Mesh& m : s.meshes)
        for (Primitive& p : m.primitives)
            for (const glm::vec3& v : p.positions) p.bounds.extend(v);
    Light sun;
    sun.type = LightType::Directional;
    sun.intensity = 2.5f;
    s.lights.push_back(sun);
    Node light;
    light.light = 0;
    light.rotation = glm::quat(glm::vec3(-0.9f, 0.4f, 0.0f));
    s.nodes.push_back(light);
    s.roots.push_back(int(s.nodes.size()) - 1);
    return a;
}

}  // namespace nlbt::test
