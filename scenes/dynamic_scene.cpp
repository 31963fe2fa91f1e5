// The Fig. 1 scene (mirror teapot, walking creature, butterflies) as a function of time.
#include "scenes/dynamic_scene.hpp"

#include "scenes/scene_parts.hpp"
#include "scenes/teapot.hpp"

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <string>

namespace nlbt::samples {
namespace {

constexpr float kPi = 3.14159265f;

struct ScaleSettings {
    int teapot_segments;
    int floor_cells;
    float creature_detail;
    int butterfly_detail;
    int butterflies;
};

// Paper: 12.4K teapot + 2K floor + 44.8K creature + 24 x 780 butterflies = 78.0K triangles.
ScaleSettings settings_for(SceneScale scale) {
    if (scale == SceneScale::Paper) return {14, 32, 4.38f, 4, 24};
    return {4, 4, 0.6f, 1, 5};
}

Primitive floor_grid(int cells, float half, float repeats) {
    Primitive p;
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i) {
            const float u = float(i) / float(cells), v = float(j) / float(cells);
            p.positions.push_back({-half + 2.0f * half * u, 0.0f, -half + 2.0f * half * v});
            p.normals.push_back({0.0f, 1.0f, 0.0f});
            p.texcoords.push_back({u * repeats, v * repeats});
            p.bounds.extend(p.positions.back());
        }
    const auto at = [&](int i, int j) { return uint32_t(j * (cells + 1) + i); };
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i)
            // Counter-clockwise seen from above (+y): x then -z.
            p.indices.insert(p.indices.end(),
                             {at(i, j + 1), at(i + 1, j + 1), at(i + 1, j), at(i, j + 1), at(i + 1, j), at(i, j)});
    return p;
}

}  // namespace

size_t MirrorTeapotScene::triangle_count() const {
    size_t n = 0;
    for (const Mesh& m : scene.meshes)
        for (const Primitive& p : m.primitives) n += p.triangle_count();
    return n;
}

std::vector<int> MirrorTeapotScene::deforming_meshes() const {
    std::vector<int> meshes;
    if (creature_mesh >= 0) meshes.push_back(creature_mesh);
    meshes.insert(meshes.end(), butterfly_meshes.begin(), butterfly_meshes.end());
    if (water_mesh >= 0) meshes.push_back(water_mesh);
    meshes.insert(meshes.end(), fish_meshes.begin(), fish_meshes.end());
    return meshes;
}

MirrorTeapotScene build_mirror_teapot_scene(const TeapotSceneOptions& options) {
    const ScaleSettings settings = settings_for(options.scale);
    MirrorTeapotScene out;
    Scene& s = out.scene;
    s.source = options.scale == SceneScale::Paper ? "mirror_teapot(paper)" : "mirror_teapot(small)";

    const int mirror = add_material(s, "mirror", glm::vec4(1.0f), 1.0f, 0.0f);
    const int floor_material = add_material(s, "checker floor", glm::vec4(1.0f), 0.0f, 1.0f);
    s.images.push_back(checker_image(64, 2));
    SceneTexture texture;
    texture.image = 0;
    s.textures.push_back(texture);
    s.materials[size_t(floor_material)].base_color_texture = 0;
    const int hide = add_material(s, "creature", glm::vec4(0.45f, 0.28f, 0.16f, 1.0f), 0.0f, 0.8f);
    const glm::vec4 wing_colors[3] = {
        {0.95f, 0.45f, 0.05f, 1.0f}, {0.15f, 0.35f, 0.95f, 1.0f}, {0.95f, 0.85f, 0.1f, 1.0f}};
    int wings[3];
    for (int c = 0; c < 3; ++c) {
        wings[c] = add_material(s, "butterfly " + std::to_string(c), wing_colors[c], 0.0f, 0.6f);
        s.materials[size_t(wings[c])].double_sided = true;  // wings are single sheets
    }

    Primitive teapot = tessellate_teapot(settings.teapot_segments);
    teapot.material = mirror;
    out.teapot_mesh = add_mesh(s, "teapot", std::move(teapot));
    add_node(s, "teapot", out.teapot_mesh);

    Primitive floor = floor_grid(settings.floor_cells, 20.0f, 10.0f);
    floor.material = floor_material;
    out.floor_mesh = add_mesh(s, "floor", std::move(floor));
    add_node(s, "floor", out.floor_mesh);

    Primitive creature = make_creature(settings.creature_detail, out.creature);
    creature.material = hide;
    out.creature_mesh = add_mesh(s, "creature", std::move(creature));
    out.creature_node = add_node(s, "creature", out.creature_mesh);

    const int count = options.butterflies >= 0 ? options.butterflies : settings.butterflies;
    for (int b = 0; b < count; ++b) {
        ButterflyRig rig;
        Primitive mesh = make_butterfly(settings.butterfly_detail, rig);
        // Independent wing beats: phases and rates spread by the golden ratio.
        rig.phase = 2.0f * kPi * std::fmod(0.618034f * float(b), 1.0f);
        rig.rate = 3.0f + 1.5f * std::fmod(0.381966f * float(b) + 0.2f, 1.0f);
        mesh.material = wings[b % 3];
        const std::string name = "butterfly " + std::to_string(b);
        const int mesh_index = add_mesh(s, name, std::move(mesh));
        out.butterfly_meshes.push_back(mesh_index);
        out.butterfly_nodes.push_back(add_node(s, name, mesh_index));
        out.butterflies.push_back(rig);
    }

    add_camera(s, {0.0f, 4.5f, 15.0f}, -0.2f);  // looks down a little
    add_sun(s);

    update_mirror_teapot_scene(out, 0.0f);
    return out;
}

void update_mirror_teapot_scene(MirrorTeapotScene& out, float t) {
    Scene& s = out.scene;
    if (out.creature_mesh >= 0) {
        pose_creature(s.meshes[size_t(out.creature_mesh)].primitives[0], out.creature, t);
        // The creature walks a circle around the teapot, counter-clockwise seen from above.
        const float walk = 0.3f * t, radius = 7.5f;
        Node& creature = s.nodes[size_t(out.creature_node)];
        creature.translation = {radius * std::cos(walk), 0.0f, -radius * std::sin(walk)};
        creature.rotation = heading({-std::sin(walk), 0.0f, -std::cos(walk)});
    }
    if (out.water_mesh >= 0) pose_water(s.meshes[size_t(out.water_mesh)].primitives[0], out.water, t);
    for (size_t f = 0; f < out.fish.size(); ++f) {
        const FishRig& rig = out.fish[f];
        pose_fish(s.meshes[size_t(out.fish_meshes[f])].primitives[0], rig, t);
        // A school circling under the water, each fish on its own radius and depth.
        const float k = float(f);
        const float loop_radius =
            rig.loop_radius > 0.0f ? rig.loop_radius : 2.0f + 4.5f * std::fmod(0.7548777f * k + 0.1f, 1.0f);
        const float speed = rig.speed != 0.0f
                                ? rig.speed
                                : (0.22f + 0.12f * std::fmod(0.5698403f * k, 1.0f)) * (f % 3 == 2 ? -1.0f : 1.0f);
        const float angle = speed * t + 2.0f * kPi * std::fmod(0.618034f * k, 1.0f);
        const float depth = (rig.depth < 0.0f ? rig.depth : -0.7f - 0.9f * std::fmod(0.4142136f * k, 1.0f)) +
                            0.08f * std::sin(0.9f * t + k);
        Node& node = s.nodes[size_t(out.fish_nodes[f])];
        node.translation = {loop_radius * std::cos(angle), depth, -loop_radius * std::sin(angle)};
        node.rotation = heading(speed * glm::vec3(-std::sin(angle), 0.0f, -std::cos(angle)));
    }

    for (size_t b = 0; b < out.butterflies.size(); ++b) {
        const ButterflyRig& rig = out.butterflies[b];
        pose_butterfly(s.meshes[size_t(out.butterfly_meshes[b])].primitives[0], rig, t);
        // Each its own loop: radius, height, speed and direction differ with the index.
        const float k = float(b);
        const float loop_radius = 3.5f + 4.0f * std::fmod(0.7548777f * k, 1.0f);
        const float speed = (0.25f + 0.25f * std::fmod(0.5698403f * k, 1.0f)) * (b % 2 == 0 ? 1.0f : -1.0f);
        const float angle = speed * t + 2.0f * kPi * std::fmod(0.618034f * k, 1.0f);
        const float height = 2.2f + 2.5f * std::fmod(0.4142136f * k, 1.0f) + 0.35f * std::sin(1.3f * t + k);
        const glm::vec3 position(loop_radius * std::cos(angle), height, -loop_radius * std::sin(angle));
        const glm::vec3 velocity = speed * glm::vec3(-std::sin(angle), 0.0f, -std::cos(angle));
        Node& node = s.nodes[size_t(out.butterfly_nodes[b])];
        node.translation = out.bird_offset + glm::vec3(position.x, out.bird_height * position.y, position.z);
        node.rotation = heading(velocity);
        node.scale = glm::vec3(out.bird_scale);
    }
}

}  // namespace nlbt::samples
