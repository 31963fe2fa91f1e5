// Scenes built in code for the reference tracer tests: quads, triangles, materials, lights and cameras.
#pragma once

#include <nlbt/scene.hpp>
#include "reference/reference_renderer.hpp"
#include "shared/glsl_cpp.h"
#include "shared/shading.glsl"  // NLBT_AMBIENT

#include <glm/glm.hpp>

namespace nlbt::test {

// A scene and one evaluated frame of it, filled by hand (no loader, no evaluate_scene).
struct TestScene {
    Scene scene;
    SceneFrame frame;

    int add_material(const Material& m);
    int add_mesh(const Primitive& p);
    // A draw of `mesh` with `world`, its normal matrix and mirrored flag derived from it. Returns its index.
    int add_draw(int mesh, const glm::mat4& world = glm::mat4(1.0f));
    // Shortcut: mesh + draw.
    int add(const Primitive& p, const glm::mat4& world = glm::mat4(1.0f));
};

// A rectangle with corners c, c + a, c + a + b, c + b, counter-clockwise about (and with vertex normals along)
// normalize(cross(a, b)). uv (0,0) at c, (1,0) at c + a, (0,1) at c + b.
Primitive quad(glm::vec3 c, glm::vec3 a, glm::vec3 b, int material);
// Quad facing +z in the plane z = z0 spanning [x0, x1] x [y0, y1]; uv (0,0) at the top-left corner (x0, y1).
Primitive quad_z(float x0, float x1, float y0, float y1, float z0, int material);
Primitive triangle(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, int material);
// A closed UV sphere with smooth (radial) vertex normals, triangles counter-clockwise seen from outside.
Primitive sphere(glm::vec3 centre, float radius, int segments, int rings, int material);
// An n x n checkerboard of two sRGB colours, as image + nearest-filtered texture; returns the texture index.
int add_checker_texture(Scene& scene, int n, glm::u8vec3 a, glm::u8vec3 b);

Material unlit(glm::vec3 color);
Material diffuse(glm::vec3 color, bool double_sided = false);
Material mirror(bool double_sided = false);
Material refractor(float ior);

WorldLight directional(glm::vec3 direction, glm::vec3 color, float lux);
WorldLight point_light(glm::vec3 position, glm::vec3 color, float candela, float range = 0.0f);
WorldLight spot_light(glm::vec3 position, glm::vec3 direction, float candela, float inner_angle, float outer_angle);

// Camera at eye looking at target (no roll), yfov in radians.
CameraView look_at(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float yfov, float znear = 0.01f);

reference::ReferenceOptions options(int width, int height);

// A flat square of water (ior 1.33; y = 0, 4 across) over a diffuse bed 1 below it (8 across), one directional light
// travelling along `light`, a camera 7 above the bed looking down; optionally an opaque square (0.6 across) 1 above
// the water's centre. World bounds filled.
TestScene flat_pond(glm::vec3 light, bool occluder);

}  // namespace nlbt::test
