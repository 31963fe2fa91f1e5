// Small pieces the built-in scenes are put together from: materials, meshes and root nodes appended to a Scene, a
// heading for things that move over the ground, a checker image.
#pragma once

#include <nlbt/scene.hpp>

#include <string>

namespace nlbt::samples {

// A size x size RGBA8 image of squares x squares light and dark squares.
SceneImage checker_image(int size, int squares);                                       // the floors' cream and blue
SceneImage checker_image(int size, int squares, glm::u8vec3 light, glm::u8vec3 dark);  // sRGB colours
// Appends and returns the index.
int add_material(Scene& s, const std::string& name, glm::vec4 color, float metallic, float roughness);
int add_mesh(Scene& s, const std::string& name, Primitive p);
// A root node showing `mesh` (-1: none).
int add_node(Scene& s, const std::string& name, int mesh);
// The scene's camera (yfov 0.75, near 0.1, far 200) on a root node at `position`, looking down -z pitched by `pitch`
// radians about x (negative: down).
void add_camera(Scene& s, glm::vec3 position, float pitch);
// The built-in scenes' sun: a directional light (3 lux, warm white) from above and the side, on a root node.
void add_sun(Scene& s);
// The rotation that turns +x (the models' forward) into the direction of travel on the xz plane.
glm::quat heading(glm::vec3 velocity);

}  // namespace nlbt::samples
