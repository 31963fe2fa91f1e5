// Small pieces the built-in scenes are put together from.
#include "scenes/scene_parts.hpp"

#include <glm/gtc/quaternion.hpp>

#include <cmath>

namespace nlbt::samples {

SceneImage checker_image(int size, int squares) {
    return checker_image(size, squares, {230, 225, 210}, {40, 60, 110});
}

SceneImage checker_image(int size, int squares, glm::u8vec3 light_color, glm::u8vec3 dark_color) {
    SceneImage image;
    image.name = "checker";
    image.width = image.height = size;
    image.rgba.resize(size_t(size) * size_t(size) * 4);
    const int square = size / squares;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool light = ((x / square) + (y / square)) % 2 == 0;
            uint8_t* p = &image.rgba[(size_t(y) * size_t(size) + size_t(x)) * 4];
            const glm::u8vec3 c = light ? light_color : dark_color;
            p[0] = c.r;
            p[1] = c.g;
            p[2] = c.b;
            p[3] = 255;
        }
    return image;
}

int add_material(Scene& s, const std::string& name, glm::vec4 color, float metallic, float roughness) {
    Material m;
    m.name = name;
    m.base_color = color;
    m.metallic = metallic;
    m.roughness = roughness;
    s.materials.push_back(m);
    return int(s.materials.size()) - 1;
}

int add_node(Scene& s, const std::string& name, int mesh) {
    Node n;
    n.name = name;
    n.mesh = mesh;
    s.nodes.push_back(n);
    s.roots.push_back(int(s.nodes.size()) - 1);
    return int(s.nodes.size()) - 1;
}

int add_mesh(Scene& s, const std::string& name, Primitive p) {
    Mesh m;
    m.name = name;
    m.primitives.push_back(std::move(p));
    s.meshes.push_back(std::move(m));
    return int(s.meshes.size()) - 1;
}

void add_camera(Scene& s, glm::vec3 position, float pitch) {
    Camera camera;
    camera.name = "camera";
    camera.yfov = 0.75f;
    camera.znear = 0.1f;
    camera.zfar = 200.0f;
    s.cameras.push_back(camera);
    Node node;
    node.name = "camera";
    node.camera = int(s.cameras.size()) - 1;
    node.translation = position;
    node.rotation = glm::angleAxis(pitch, glm::vec3(1.0f, 0.0f, 0.0f));
    s.nodes.push_back(node);
    s.roots.push_back(int(s.nodes.size()) - 1);
}

void add_sun(Scene& s) {
    Light sun;
    sun.name = "sun";
    sun.type = LightType::Directional;
    sun.intensity = 3.0f;
    sun.color = {1.0f, 0.96f, 0.9f};
    s.lights.push_back(sun);
    Node node;
    node.name = "sun";
    node.light = int(s.lights.size()) - 1;
    // Directional lights shine down their node's -z: tilt it to come from above and the side.
    node.rotation =
        glm::angleAxis(0.5f, glm::vec3(0.0f, 1.0f, 0.0f)) * glm::angleAxis(-1.0f, glm::vec3(1.0f, 0.0f, 0.0f));
    s.nodes.push_back(node);
    s.roots.push_back(int(s.nodes.size()) - 1);
}

// Heading that turns +x (the models' forward) into the direction of travel on the xz plane.
glm::quat heading(glm::vec3 velocity) {
    return glm::angleAxis(std::atan2(-velocity.z, velocity.x), glm::vec3(0.0f, 1.0f, 0.0f));
}

}  // namespace nlbt::samples
