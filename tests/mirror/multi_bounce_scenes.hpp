// The scenes of the multiple-bounce tests: two mirror spheres that see each other, a glass sphere in a room.
#pragma once

#include "test_scenes.hpp"

namespace nlbt::test {

// Two smooth mirror spheres side by side in a lit room (checkered floor, coloured walls): each shows the other, and
// the other's picture of itself at depth 3.
TestScene two_spheres();
// A glass sphere (ior 1.5) before a checkered floor and coloured walls: refracted beams enter it at level 1 and leave
// through its far side at level 2.
TestScene glass_sphere();
// The two mirror spheres without walls under an equirectangular environment map (Environment::Map): a smooth
// 128 x 64 map (bands by latitude, a hue turn by longitude, radiance above 1 near the zenith).
TestScene two_spheres_under_map();
// One mirror sphere in the lit room under the sky, bumped by add_procedural_bump(frequency, angle_degrees):
// bump-mapped reflection.
TestScene bump_sphere(float frequency, float angle_degrees);
// A mirror sphere beside a diffuse ball in the lit room: the ball's shadow on the floor and the wall, seen directly
// and in the mirror (shadows of the directional light).
TestScene shadowed_room();

}  // namespace nlbt::test
