// The scenes of the multiple-bounce tests (tests/mirror/multi_bounce_test.cpp, mirror_cross_test.cpp).
#include "multi_bounce_scenes.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

namespace nlbt::test {
namespace {

// A checkered floor at y = -1 and three coloured walls (back red, left green, right yellow), open towards the camera
// and the sky: draws 1 + n .. 4 + n after the n objects added before.
void add_room(TestScene& t) {
    Material floor = diffuse({1, 1, 1});
    floor.base_color_texture = add_checker_texture(t.scene, 8, {230, 220, 200}, {40, 60, 140});
    const int floor_m = t.add_material(floor);
    t.add(quad({-8, -1, 8}, {16, 0, 0}, {0, 0, -16}, floor_m));
    t.add(quad({-8, -1, -6}, {16, 0, 0}, {0, 8, 0}, t.add_material(diffuse({0.8f, 0.2f, 0.2f}))));
    t.add(quad({-5, -1, 8}, {0, 0, -16}, {0, 8, 0}, t.add_material(diffuse({0.2f, 0.7f, 0.3f}))));
    t.add(quad({5, -1, -8}, {0, 0, 16}, {0, 8, 0}, t.add_material(diffuse({0.9f, 0.8f, 0.2f}))));
}

// The light, and the world bounds every draw needs for culling.
void finish(TestScene& t) {
    t.frame.lights = {directional(glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f)), {1, 1, 1}, 3.0f)};
    for (DrawItem& d : t.frame.draws) {
        for (const glm::vec3& p : t.scene.meshes[size_t(d.mesh)].primitives[0].positions)
            d.world_bounds.extend(glm::vec3(d.world * glm::vec4(p, 1.0f)));
        t.frame.bounds.extend(d.world_bounds);
    }
}

}  // namespace

// Two smooth mirror spheres side by side in a lit room (checkered floor, coloured walls): each shows the other, and
// the other's picture of itself at depth 3.
TestScene two_spheres() {
    TestScene t;
    const int mirror_m = t.add_material(mirror());
    t.add(sphere({-1.15f, 0, 0}, 1.0f, 64, 32, mirror_m));
    t.add(sphere({1.15f, 0, 0}, 1.0f, 64, 32, mirror_m));
    add_room(t);
    t.frame.camera = look_at({0.0f, 0.9f, 4.2f}, {0, 0, 0}, {0, 1, 0}, 0.75f);
    finish(t);
    return t;
}

// A glass sphere (ior 1.5) before a checkered floor and coloured walls: refracted beams enter it at level 1 and leave
// through its far side at level 2.
TestScene glass_sphere() {
    TestScene t;
    const int glass = t.add_material(refractor(1.5f));
    t.add(sphere({0, 0, 0}, 1.0f, 64, 32, glass));
    add_room(t);
    t.add(quad({-1.5f, -1, -2.5f}, {1, 0, 0}, {0, 1.2f, 0}, t.add_material(diffuse({0.3f, 0.5f, 0.9f}))));
    t.frame.camera = look_at({0.3f, 0.6f, 3.2f}, {0, 0, 0}, {0, 1, 0}, 0.75f);
    finish(t);
    return t;
}

TestScene bump_sphere(float frequency, float angle_degrees) {
    TestScene t;
    const int mirror_m = t.add_material(mirror());
    t.add(sphere({0, 0, 0}, 1.0f, 64, 32, mirror_m));
    add_room(t);
    t.add(quad({-1.5f, -1, -2.5f}, {1, 0, 0}, {0, 1.2f, 0}, t.add_material(diffuse({0.3f, 0.5f, 0.9f}))));
    BumpField field;
    field.frequency = frequency;
    field.angle_degrees = angle_degrees;
    const auto added = add_procedural_bump(t.scene, mirror_m, field);
    REQUIRE_MESSAGE(added.has_value(), (added ? std::string() : added.error().message));
    t.frame.camera = look_at({0.3f, 0.5f, 3.4f}, {0, 0, 0}, {0, 1, 0}, 0.75f);
    // Under the sky: the perturbed rays that leave the room read it (the atlas sky pass takes them from the
    // direction pass).
    t.scene.environment = Environment::Sky;
    finish(t);
    t.frame.environment = Environment::Sky;
    return t;
}

TestScene two_spheres_under_map() {
    TestScene t = two_spheres();
    ImageF map(128, 64);
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            const float lon = 6.2831853f * (float(x) + 0.5f) / float(map.width);
            const float lat = (float(y) + 0.5f) / float(map.height);
            float* p = map.pixel(x, y);
            p[0] = 0.5f + 0.4f * std::cos(lon) + 1.5f * std::max(0.0f, 0.3f - lat);
            p[1] = 0.5f + 0.4f * std::sin(lon);
            p[2] = 0.2f + 0.6f * lat;
            p[3] = 1.0f;
        }
    t.scene.environment = Environment::Map;
    t.scene.environment_map = map;
    t.frame.environment = Environment::Map;
    t.frame.draws.resize(3);  // no walls (the spheres and the floor stay): the map shows behind the spheres
    return t;
}

TestScene shadowed_room() {
    TestScene t;
    t.add(sphere({1.3f, 0, -0.4f}, 1.0f, 64, 32, t.add_material(mirror())));
    t.add(sphere({-1.4f, 0.3f, 0.9f}, 0.6f, 48, 24, t.add_material(diffuse({0.9f, 0.5f, 0.15f}))));
    add_room(t);
    t.frame.camera = look_at({0.0f, 1.4f, 4.6f}, {0, -0.3f, 0}, {0, 1, 0}, 0.8f);
    finish(t);
    return t;
}

}  // namespace nlbt::test
