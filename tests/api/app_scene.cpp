// The API tests' scene, built through the public scene graph.
#include "app_scene.hpp"

#include "test_scenes.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <doctest/doctest.h>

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

const glm::mat4 kView = glm::lookAt(glm::vec3(0.5f, 2.2f, 5.0f), glm::vec3(0.0f, 0.6f, 0.0f), glm::vec3(0, 1, 0));

FrameDesc app_frame() {
    FrameDesc d;
    d.width = kWidth;
    d.height = kHeight;
    d.view = kView;
    d.projection = clip_from_gl(glm::perspective(0.9f, float(kWidth) / float(kHeight), 0.1f, 50.0f));
    return d;
}

Image8 reference_of(const Scene& scene, const FrameDesc& desc, int max_depth) {
    EvaluateOptions eval;
    eval.time = desc.time;
    eval.aspect = float(desc.width) / float(desc.height);
    eval.node_transforms = desc.node_transforms;
    SceneFrame frame = evaluate_scene(scene, eval);
    if (desc.view) frame.camera.world = glm::inverse(*desc.view);
    if (desc.projection) frame.camera.projection_matrix = *desc.projection;
    frame.camera.jitter_ndc = 2.0f * desc.jitter_px / glm::vec2(float(desc.width), float(desc.height));
    if (desc.lights) frame.lights = *desc.lights;
    reference::ReferenceOptions o = options(desc.width, desc.height);
    o.max_depth = max_depth;
    auto image = reference::render_reference(scene, frame, o);
    REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
    return encode_srgb(*image);
}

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
