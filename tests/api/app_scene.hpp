// A scene built in code the way an application builds one (nodes, meshes, materials, a light), for the API tests.
#pragma once

#include <nlbt/image.hpp>
#include <nlbt/renderer.hpp>
#include <nlbt/scene.hpp>

namespace nlbt::test {

// A textured floor, a red quad and a mirror sphere, each on its own node, lit by a sun, under the procedural sky.
struct AppScene {
    Scene scene;
    int sphere_node = -1, red_node = -1;
};

AppScene app_scene();

// The API tests' frame: 160x120, the application's view and (OpenGL-convention) projection.
constexpr int kWidth = 160, kHeight = 120;
extern const glm::mat4 kView;
FrameDesc app_frame();

// The Embree reference of the frame `desc` describes: the same evaluation, camera and transforms, built by hand.
Image8 reference_of(const Scene& scene, const FrameDesc& desc, int max_depth);

}  // namespace nlbt::test
