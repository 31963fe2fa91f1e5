// The lake of Fig. 9.
#include "scenes/lake.hpp"

#include "scenes/scene_parts.hpp"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

namespace nlbt::samples {
namespace {

constexpr float kLakeHalf = 10.0f, kDepth = 2.5f, kBank = 0.4f;

float smooth(float a, float b, float x) {
    const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// The ground: flat bottom inside 3/4 of the lake, a bank rising above the water before the water's edge (so the
// edge is never seen), low hills further out. r is the square distance in lake half-widths.
float ground_height(float x, float z) {
    const float r = std::max(std::abs(x), std::abs(z)) / kLakeHalf;
    return -kDepth + (kDepth + kBank) * smooth(0.72f, 0.98f, r) + 2.2f * smooth(1.4f, 2.6f, r) +
           0.15f * std::sin(0.9f * x) * std::sin(0.7f * z) * smooth(0.0f, 0.6f, r);
}

// A height field over [-half, half]² with finite-difference normals and texcoords in world units / 2, as two
// primitives: the lake bed (triangles whose centre is inside the bank's top) and the land around it.
std::pair<Primitive, Primitive> ground(int cells, float half) {
    Primitive p;
    const float step = 2.0f * half / float(cells);
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i) {
            const float x = -half + step * float(i), z = -half + step * float(j);
            p.positions.push_back({x, ground_height(x, z), z});
            const float e = 0.05f;
            const float dx = (ground_height(x + e, z) - ground_height(x - e, z)) / (2.0f * e);
            const float dz = (ground_height(x, z + e) - ground_height(x, z - e)) / (2.0f * e);
            p.normals.push_back(glm::normalize(glm::vec3(-dx, 1.0f, -dz)));
            p.texcoords.push_back({0.5f * x, 0.5f * z});
            p.bounds.extend(p.positions.back());
        }
    Primitive land = p;
    const auto at = [&](int i, int j) { return uint32_t(j * (cells + 1) + i); };
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            const float x = -half + step * (float(i) + 0.5f), z = -half + step * (float(j) + 0.5f);
            Primitive& part = std::max(std::abs(x), std::abs(z)) < 1.05f * kLakeHalf ? p : land;
            part.indices.insert(part.indices.end(),
                                {at(i, j + 1), at(i + 1, j + 1), at(i + 1, j), at(i, j + 1), at(i + 1, j), at(i, j)});
        }
    return {std::move(p), std::move(land)};
}

}  // namespace

MirrorTeapotScene build_lake_scene(const TeapotSceneOptions& options) {
    const bool paper = options.scale == SceneScale::Paper;
    MirrorTeapotScene out;
    Scene& s = out.scene;
    s.source = paper ? "lake(paper)" : "lake(small)";
    s.environment = Environment::Sky;

    const int water_material = add_material(s, "water", glm::vec4(1.0f), 0.0f, 0.0f);
    s.materials[size_t(water_material)].transmission = 1.0f;
    s.materials[size_t(water_material)].ior = 1.33f;
    // Checkered ground: what refraction bends and reflection mirrors shows in the squares' edges.
    const int sand = add_material(s, "sand", glm::vec4(1.0f), 0.0f, 1.0f);
    const int grass = add_material(s, "grass", glm::vec4(1.0f), 0.0f, 1.0f);
    s.images.push_back(checker_image(64, 2, {150, 135, 100}, {80, 70, 55}));
    s.images.push_back(checker_image(64, 2, {120, 170, 70}, {60, 110, 45}));
    for (int k = 0; k < 2; ++k) {
        SceneTexture texture;
        texture.image = k;
        s.textures.push_back(texture);
    }
    s.materials[size_t(sand)].base_color_texture = 0;
    s.materials[size_t(grass)].base_color_texture = 1;
    const int gull = add_material(s, "gull", glm::vec4(0.92f, 0.92f, 0.95f, 1.0f), 0.0f, 0.6f);
    s.materials[size_t(gull)].double_sided = true;
    const glm::vec4 fish_colors[3] = {
        {0.95f, 0.4f, 0.08f, 1.0f}, {0.75f, 0.78f, 0.85f, 1.0f}, {0.9f, 0.75f, 0.1f, 1.0f}};
    int fish_materials[3];
    for (int c = 0; c < 3; ++c)
        fish_materials[c] = add_material(s, "fish " + std::to_string(c), fish_colors[c], 0.0f, 0.7f);

    // Waves from three directions, wavelengths several BT cells long (the base grid interpolates their normals).
    out.water.half = kLakeHalf;
    out.water.cells = paper ? 96 : 48;
    out.water.base_every = paper ? 3 : 2;
    out.water.waves = {{glm::normalize(glm::vec2(1.0f, 0.3f)), 7.0f, 0.03f, 1.1f, 0.0f},
                       {glm::normalize(glm::vec2(-0.4f, 1.0f)), 5.3f, 0.02f, 0.9f, 1.3f},
                       {glm::normalize(glm::vec2(0.7f, -0.8f)), 4.1f, 0.012f, 0.8f, 2.1f}};
    Primitive water = make_water(out.water);
    water.material = water_material;
    out.water_mesh = out.teapot_mesh = add_mesh(s, "water", std::move(water));
    add_node(s, "water", out.water_mesh);

    auto [bed, land] = ground(paper ? 96 : 48, 30.0f);
    bed.material = sand;
    land.material = grass;
    out.floor_mesh = add_mesh(s, "lake bed", std::move(bed));
    s.meshes[size_t(out.floor_mesh)].primitives.push_back(std::move(land));
    add_node(s, "lake bed", out.floor_mesh);

    const int fish = paper ? 16 : 6;
    for (int f = 0; f < fish; ++f) {
        FishRig rig;
        Primitive mesh = make_fish(paper ? 3 : 1, 0.8f + 0.4f * std::fmod(0.381966f * float(f), 1.0f), rig);
        rig.phase = 6.2831853f * std::fmod(0.618034f * float(f), 1.0f);
        rig.rate = 1.2f + 0.8f * std::fmod(0.2763932f * float(f) + 0.3f, 1.0f);
        mesh.material = fish_materials[f % 3];
        const std::string name = "fish " + std::to_string(f);
        const int mesh_index = add_mesh(s, name, std::move(mesh));
        out.fish_meshes.push_back(mesh_index);
        out.fish_nodes.push_back(add_node(s, name, mesh_index));
        out.fish.push_back(rig);
    }

    // A whale (Fig. 9c): a fish 3.5 long, slow, near the bed, grey.
    {
        FishRig rig;
        Primitive mesh = make_fish(paper ? 4 : 2, 3.5f, rig);
        rig.rate = 0.5f;
        rig.loop_radius = 3.0f;
        rig.depth = -1.6f;
        rig.speed = 0.08f;
        mesh.material = add_material(s, "whale", glm::vec4(0.45f, 0.5f, 0.58f, 1.0f), 0.0f, 0.8f);
        const int mesh_index = add_mesh(s, "whale", std::move(mesh));
        out.fish_meshes.push_back(mesh_index);
        out.fish_nodes.push_back(add_node(s, "whale", mesh_index));
        out.fish.push_back(rig);
    }

    // Gulls low over the far half of the lake, where the camera of view a sees their reflections.
    out.bird_scale = 1.6f;
    out.bird_height = 0.5f;
    out.bird_offset = {0.0f, 0.0f, -2.5f};
    const int birds = options.butterflies >= 0 ? options.butterflies : paper ? 12 : 4;
    for (int b = 0; b < birds; ++b) {
        ButterflyRig rig;
        Primitive mesh = make_butterfly(paper ? 4 : 1, rig);
        rig.phase = 6.2831853f * std::fmod(0.618034f * float(b), 1.0f);
        rig.rate = 1.4f + 0.6f * std::fmod(0.381966f * float(b) + 0.2f, 1.0f);  // slower beats than a butterfly's
        mesh.material = gull;
        const std::string name = "gull " + std::to_string(b);
        const int mesh_index = add_mesh(s, name, std::move(mesh));
        out.butterfly_meshes.push_back(mesh_index);
        out.butterfly_nodes.push_back(add_node(s, name, mesh_index));
        out.butterflies.push_back(rig);
    }

    switch (options.view) {
        case 'b': add_camera(s, {0.0f, 6.5f, 7.0f}, -0.95f); break;   // down into the water: the fish
        case 'c': add_camera(s, {-0.8f, 3.4f, 6.6f}, -0.95f); break;  // the whale and the bed: caustics
        case 'd': add_camera(s, {-1.0f, 7.5f, 2.5f}, -1.25f); break;  // the bed under the gulls: their shadows
        default: add_camera(s, {0.0f, 1.5f, 12.0f}, -0.1f); break;    // low over the water: reflections
    }
    add_sun(s);

    update_mirror_teapot_scene(out, 0.0f);
    return out;
}

}  // namespace nlbt::samples
