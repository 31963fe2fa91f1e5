// The Fig. 1 scene, fully dynamic: a mirror teapot, a walking creature and butterflies over a floor.
#pragma once

#include <nlbt/scene.hpp>
#include "scenes/creature.hpp"

#include <vector>

namespace nlbt::samples {

enum class SceneScale {
    Small,  // about 2.4K triangles: for tests
    Paper,  // about 78K triangles, the count of the paper's Table 3 for Fig. 1
};

struct TeapotSceneOptions {
    SceneScale scale = SceneScale::Small;
    int butterflies = -1;  // -1: by scale (5 small, 24 paper)
    // Scenes with a bump-mapped mirror (Fig. 7): its procedural bump; angle_degrees 0 leaves the mirror smooth
    // (no normal map at all).
    BumpField bump{6.0f, 8.0f, 0};
    // The lake (Fig. 9, build_lake_scene): which of the paper's views its camera takes, 'a' (the water reflecting
    // the birds, at a grazing angle), 'b' (looking down through it at the fish), 'c' (the whale and the bed: caustics)
    // or 'd' (the bed under the gulls: their shadows through the water).
    char view = 'a';
};

// The scene and what update_mirror_teapot_scene needs to find its moving parts again.
struct MirrorTeapotScene {
    Scene scene;
    int teapot_mesh = -1, floor_mesh = -1, creature_mesh = -1;
    int creature_node = -1;
    CreatureRig creature;
    std::vector<int> butterfly_meshes, butterfly_nodes;
    std::vector<ButterflyRig> butterflies;
    // The lake's (build_lake_scene; -1 and empty elsewhere): the water surface and the fish under it.
    int water_mesh = -1;
    WaterRig water;
    std::vector<int> fish_meshes, fish_nodes;
    std::vector<FishRig> fish;
    // The butterflies' loops moved by bird_offset with their heights scaled by bird_height, and their meshes by
    // bird_scale (the lake's gulls are the butterflies' rig, larger and lower).
    glm::vec3 bird_offset{0.0f};
    float bird_height = 1.0f, bird_scale = 1.0f;

    size_t triangle_count() const;
    // The meshes whose vertices update_mirror_teapot_scene rewrites (the creature's, the butterflies', the water's
    // and the fish's):
    // what a renderer must re-upload after each pose (BeamRenderer::update_meshes).
    std::vector<int> deforming_meshes() const;
};

// Builds the scene posed at t = 0. The teapot (Newell's, tessellated) is a perfect mirror (metallic
// 1, roughness 0) standing at the origin; the floor is a 40 x 40 grid with a procedural checker
// texture; the creature walks a circle of radius 7.5 around the teapot; each butterfly flies its
// own loop with its own wing-beat phase and rate. One camera, one directional light. y up.
MirrorTeapotScene build_mirror_teapot_scene(const TeapotSceneOptions& options = {});

// Poses everything at time t (seconds): rewrites the creature's and every butterfly's vertex
// positions, normals and bounds, and their nodes' transforms. Nothing is cached from an earlier
// pose: any t may follow any other.
void update_mirror_teapot_scene(MirrorTeapotScene& scene, float t);

}  // namespace nlbt::samples
