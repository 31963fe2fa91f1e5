// A scene built in code the way an application builds one (nodes, meshes, materials, a light), for the API tests.
#pragma once

#include <nlbt/scene.hpp>

namespace nlbt::test {

// A textured floor, a red quad and a mirror sphere, each on its own node, lit by a sun, under the procedural sky.
struct AppScene {
    Scene scene;
    int sphere_node = -1, red_node = -1;
};

AppScene app_scene();

}  // namespace nlbt::test
