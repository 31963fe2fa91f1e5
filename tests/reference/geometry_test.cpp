// Reference tracer geometry: hits, camera rays and pixel coverage, clipping, culling, winding, input checks.
#include "test_scenes.hpp"

#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

using namespace nlbt;
using namespace nlbt::test;
using reference::Ray;
using reference::ReferenceTracer;

namespace {

std::unique_ptr<ReferenceTracer> make_tracer(const TestScene& s, const reference::ReferenceOptions& o) {
    auto tracer = ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? "" : tracer.error().message));
    return std::move(tracer.value());
}

// 90 degrees vertical field of view: tan(yfov / 2) = 1, so at depth z a pixel row spans 2z / height.
constexpr float kRightAngle = 1.57079632679f;

}  // namespace

TEST_CASE("a ray hits a known triangle at a known t and barycentrics, after the draw's transform") {
    TestScene s;
    const int m = s.add_material(diffuse({1, 1, 1}));
    // Two triangles so the triangle index is checked too; the second is the one hit.
    Primitive p = triangle({10, 10, 0}, {11, 10, 0}, {10, 11, 0}, m);
    const Primitive t = triangle({0, 0, 0}, {2, 0, 0}, {0, 2, 0}, m);
    p.positions.insert(p.positions.end(), t.positions.begin(), t.positions.end());
    p.normals.insert(p.normals.end(), t.normals.begin(), t.normals.end());
    p.indices.insert(p.indices.end(), {3, 4, 5});
    s.add(triangle({0, 0, 9}, {1, 0, 9}, {0, 1, 9}, m));  // draw 0, elsewhere
    // World vertices (1,2,-5), (5,2,-5), (1,4,-5).
    s.add(p, glm::translate(glm::mat4(1.0f), {1, 2, -5}) * glm::scale(glm::mat4(1.0f), {2, 1, 1}));
    auto tracer = make_tracer(s, options(4, 4));

    // Direction of length 2: t is in units of it.
    const auto hit = tracer->intersect(Ray{{2, 2.5f, 0}, {0, 0, -2}, 0.0f, 100.0f});
    REQUIRE(hit.has_value());
    CHECK(hit->draw == 1);
    CHECK(hit->triangle == 1);
    CHECK(hit->t == doctest::Approx(2.5f));
    CHECK(hit->u == doctest::Approx(0.25f));
    CHECK(hit->v == doctest::Approx(0.25f));
    CHECK(hit->front_face);
    CHECK(hit->position.x == doctest::Approx(2.0f));
    CHECK(hit->position.y == doctest::Approx(2.5f));
    CHECK(hit->position.z == doctest::Approx(-5.0f));
    CHECK(hit->geometric_normal.z == doctest::Approx(1.0f));
    CHECK(hit->shading_normal.z == doctest::Approx(1.0f));

    // The hit must lie within [tnear, tfar].
    CHECK_FALSE(tracer->intersect(Ray{{2, 2.5f, 0}, {0, 0, -2}, 0.0f, 2.49f}).has_value());
    CHECK_FALSE(tracer->intersect(Ray{{2, 2.5f, 0}, {0, 0, -2}, 2.51f, 100.0f}).has_value());
    // Just outside the triangle's hypotenuse: u + v = 1.05.
    CHECK_FALSE(tracer->intersect(Ray{{3.1f, 3.0f, 0}, {0, 0, -1}, 0.0f, 100.0f}).has_value());
}

TEST_CASE("an unlit quad covers exactly the pixel rectangle it spans") {
    constexpr int kW = 64, kH = 48;
    TestScene s;
    const glm::vec3 color{0.2f, 0.4f, 0.6f};
    const int m = s.add_material(unlit(color));
    // Pixel columns [10, 30) and rows [5, 40) at depth 2 (aspect 4/3: a column spans 2 * 2 * 4/3 / 64).
    const float z = 2.0f, aspect = float(kW) / float(kH);
    auto col = [&](int i) { return (2.0f * float(i) / kW - 1.0f) * aspect * z; };
    auto row = [&](int j) { return (1.0f - 2.0f * float(j) / kH) * z; };
    s.add(quad_z(col(10), col(30), row(40), row(5), -z, m));
    s.frame.camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, kRightAngle);
    auto o = options(kW, kH);
    o.background = {0.1f, 0.0f, 0.0f, 0.5f};
    auto image = reference::render_reference(s.scene, s.frame, o);
    REQUIRE(image.has_value());
    REQUIRE(image->width == kW);
    REQUIRE(image->height == kH);
    int wrong = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const bool inside = x >= 10 && x < 30 && y >= 5 && y < 40;
            const glm::vec4 expected = inside ? glm::vec4(color, 1.0f) : o.background;
            const float* p = image->pixel(x, y);
            if (glm::vec4(p[0], p[1], p[2], p[3]) != expected) ++wrong;
        }
    CHECK(wrong == 0);
}

TEST_CASE("camera rays start at the near plane and end at the far plane") {
    TestScene s;
    const int near_m = s.add_material(unlit({1, 0, 0}));
    const int far_m = s.add_material(unlit({0, 1, 0}));
    s.add(quad_z(-0.1f, 0.1f, -0.1f, 0.1f, -1.0f, near_m));     // depth 1, small
    s.add(quad_z(-10.0f, 10.0f, -10.0f, 10.0f, -5.0f, far_m));  // depth 5, fills the view
    s.frame.camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, kRightAngle, 0.5f);
    auto centre = [&](float znear, std::optional<float> zfar) {
        s.frame.camera.znear = znear;
        s.frame.camera.zfar = zfar;
        auto tracer = make_tracer(s, options(2, 2));
        return tracer->trace(tracer->camera_ray(0, 0)).color;  // pixel (0,0) looks through (-0.5, 0.5) * depth
    };
    // Pixel (0, 0) of a 2x2 image looks along (-0.5, 0.5, -1): at depth 1 that is outside the small quad.
    auto tracer = make_tracer(s, options(2, 2));
    const Ray r = tracer->camera_ray(0, 0);
    CHECK(r.direction.x == doctest::Approx(-0.5f));
    CHECK(r.direction.y == doctest::Approx(0.5f));
    CHECK(r.direction.z == doctest::Approx(-1.0f));
    CHECK(r.tnear == doctest::Approx(0.5f));

    s.frame.draws[0].world = glm::translate(glm::mat4(1.0f), {-0.5f, 0.5f, 0.0f});  // now in front of pixel (0,0)
    CHECK(centre(0.5f, std::nullopt) == glm::vec3(1, 0, 0));
    CHECK(centre(1.5f, std::nullopt) == glm::vec3(0, 1, 0));  // near plane beyond the small quad
    CHECK(centre(0.5f, 4.0f) == glm::vec3(1, 0, 0));
    CHECK(centre(1.5f, 4.0f) == glm::vec3(0, 0, 0));  // both clipped: background
}

TEST_CASE("back faces of single-sided materials are culled, double-sided ones shade with the flipped normal") {
    TestScene s;
    const int behind = s.add_material(unlit({0, 1, 0}));
    const int single = s.add_material(diffuse({0.5f, 0.5f, 0.5f}));
    const int both = s.add_material(diffuse({0.5f, 0.5f, 0.5f}, true));
    const int glass = s.add_material(refractor(1.0f));  // ior 1: light goes straight through
    s.add(quad_z(-5, 5, -5, 5, -3, behind));
    // Facing away from the camera (-z), between it and the green quad.
    const Primitive away = quad({-1, -1, -1}, {0, 2, 0}, {2, 0, 0}, single);
    const int d = s.add(away);
    s.frame.camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, kRightAngle);
    s.frame.lights = {directional({0, 0, -1}, {1, 1, 1}, 2.0f)};  // shines from the camera side

    const Ray ray{{0, 0, 0}, {0, 0, -1}};
    {
        auto tracer = make_tracer(s, options(2, 2));
        const auto hit = tracer->intersect(ray);
        REQUIRE(hit.has_value());
        CHECK(hit->draw == 0);  // through the culled back face to the green quad
        CHECK(tracer->trace(ray).color == glm::vec3(0, 1, 0));
    }
    s.scene.meshes[size_t(s.frame.draws[size_t(d)].mesh)].primitives[0].material = both;
    {
        auto tracer = make_tracer(s, options(2, 2));
        const auto hit = tracer->intersect(ray);
        REQUIRE(hit.has_value());
        CHECK(hit->draw == d);
        CHECK_FALSE(hit->front_face);
        CHECK(hit->shading_normal.z == doctest::Approx(1.0f));  // vertex normals say -z; the back side is +z
        const float lit = 0.5f * NLBT_AMBIENT + 0.5f / 3.14159265f * 2.0f;
        CHECK(tracer->trace(ray).color.x == doctest::Approx(lit));
    }
    s.frame.lights = {directional({0, 0, 1}, {1, 1, 1}, 2.0f)};  // from behind the quad: only ambient
    {
        auto tracer = make_tracer(s, options(2, 2));
        CHECK(tracer->trace(ray).color.x == doctest::Approx(0.5f * NLBT_AMBIENT));
    }
    // Refractors are never culled, single-sided or not: the ray refracts (straight, ior 1) on to the green quad.
    s.scene.meshes[size_t(s.frame.draws[size_t(d)].mesh)].primitives[0].material = glass;
    {
        auto tracer = make_tracer(s, options(2, 2));
        const auto hit = tracer->intersect(ray);
        REQUIRE(hit.has_value());
        CHECK(hit->draw == d);
        const auto traced = tracer->trace(ray, true);
        CHECK(traced.color == glm::vec3(0, 1, 0));
        CHECK(traced.bounces == 1);
    }
}

TEST_CASE("a mirrored draw keeps its front faces front: winding flips with det < 0") {
    TestScene s;
    const int m = s.add_material(diffuse({1, 1, 1}));
    // Facing +z in object space; scale x by -1 turns the world-space winding clockwise as seen from +z.
    const int d = s.add(quad_z(-1, 1, -1, 1, 0, m),
                        glm::translate(glm::mat4(1.0f), {0, 0, -2}) * glm::scale(glm::mat4(1.0f), {-1, 1, 1}));
    REQUIRE(s.frame.draws[size_t(d)].mirrored);
    auto tracer = make_tracer(s, options(2, 2));
    const auto front = tracer->intersect(Ray{{0.3f, 0.2f, 0}, {0, 0, -1}});
    REQUIRE(front.has_value());
    CHECK(front->front_face);
    CHECK(front->geometric_normal.z == doctest::Approx(1.0f));
    CHECK(front->shading_normal.z == doctest::Approx(1.0f));
    CHECK_FALSE(tracer->intersect(Ray{{0.3f, 0.2f, -4}, {0, 0, 1}}).has_value());  // from behind: culled

    s.frame.draws[size_t(d)].mirrored = false;  // a wrong flag shows: now the visible side is the other one
    auto wrong = make_tracer(s, options(2, 2));
    CHECK_FALSE(wrong->intersect(Ray{{0.3f, 0.2f, 0}, {0, 0, -1}}).has_value());
}

TEST_CASE("rendering is deterministic whatever the number of threads, and counts its rays") {
    TestScene s;
    const int m = s.add_material(diffuse({0.7f, 0.5f, 0.3f}));
    s.add(quad_z(-1, 1, -1, 1, -2, m));
    s.frame.camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.0f);
    s.frame.lights = {point_light({0.3f, 0.4f, -1.0f}, {1, 1, 1}, 2.0f)};
    auto o = options(40, 30);
    o.threads = 1;
    reference::RenderStats one_stats, many_stats;
    auto one = reference::render_reference(s.scene, s.frame, o, &one_stats);
    o.threads = 3;
    auto many = reference::render_reference(s.scene, s.frame, o, &many_stats);
    REQUIRE(one.has_value());
    REQUIRE(many.has_value());
    CHECK(one->rgba == many->rgba);
    CHECK(one_stats.rays == 40 * 30);  // no mirrors, no shadows: one ray per pixel
    CHECK(many_stats.rays == 40 * 30);
}

TEST_CASE("bad frames and options come back as errors that say where") {
    TestScene s;
    const int m = s.add_material(diffuse({1, 1, 1}));
    s.add(quad_z(-1, 1, -1, 1, -2, m));
    CHECK(ReferenceTracer::create(s.scene, s.frame, options(8, 8)).has_value());

    auto error_of = [&](const TestScene& t, const reference::ReferenceOptions& o) {
        auto r = ReferenceTracer::create(t.scene, t.frame, o);
        REQUIRE_FALSE(r.has_value());
        CHECK(r.error().kind == ErrorKind::InvalidInput);
        return r.error().message;
    };
    CHECK(error_of(s, options(0, 8)).find("image size 0x8") != std::string::npos);
    {
        TestScene t = s;
        t.frame.draws[0].mesh = 7;
        CHECK(error_of(t, options(8, 8)).find("draws[0]: mesh 7 out of range") != std::string::npos);
    }
    {
        TestScene t = s;
        t.scene.meshes[0].primitives[0].indices[4] = 9;
        CHECK(error_of(t, options(8, 8)).find("draws[0]: index 4 is 9") != std::string::npos);
    }
    {
        TestScene t = s;
        t.scene.meshes[0].primitives[0].normals.pop_back();
        CHECK(error_of(t, options(8, 8)).find("3 normals for 4 positions") != std::string::npos);
    }
    {
        TestScene t = s;
        t.scene.materials[0].base_color_texture = 0;
        CHECK(error_of(t, options(8, 8)).find("materials[0]: base colour texture 0 out of range") != std::string::npos);
    }
    {
        TestScene t = s;
        t.frame.lights.assign(NLBT_MAX_LIGHTS + 1, directional({0, 0, -1}, {1, 1, 1}, 1.0f));
        CHECK(error_of(t, options(8, 8)).find("lights") != std::string::npos);
    }
    {
        TestScene t = s;
        t.frame.camera.zfar = t.frame.camera.znear;
        CHECK(error_of(t, options(8, 8)).find("zfar") != std::string::npos);
    }
    {
        TestScene t = s;
        t.frame.draws[0].world[3][0] = std::nanf("");
        CHECK(error_of(t, options(8, 8)).find("draws[0]: world matrix is not finite") != std::string::npos);
    }
}
