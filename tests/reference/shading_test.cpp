// Reference tracer shading against analytic values: Lambert under directional, point and spot lights, shadows.
#include "test_scenes.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace nlbt;
using namespace nlbt::test;
using reference::Ray;
using reference::ReferenceTracer;

namespace {

constexpr float kPi = 3.14159265f;
const glm::vec3 kAlbedo{0.8f, 0.6f, 0.4f};

// A large diffuse floor in the plane z = -1 facing +z (towards the origin), and a tracer over it.
struct Floor {
    TestScene s;
    Floor() { s.add(quad_z(-10, 10, -10, 10, -1, s.add_material(diffuse(kAlbedo)))); }
    std::unique_ptr<ReferenceTracer> tracer(bool shadows = false) {
        auto o = options(8, 8);
        o.shadows = shadows;
        auto t = ReferenceTracer::create(s.scene, s.frame, o);
        REQUIRE_MESSAGE(t.has_value(), (t ? "" : t.error().message));
        return std::move(t.value());
    }
};

// Radiance seen from the origin at floor point (x, y, -1).
glm::vec3 seen_at(const ReferenceTracer& tracer, float x, float y) {
    const auto r = tracer.trace(Ray{{0, 0, 0}, {x, y, -1}});
    REQUIRE(r.hit);
    return r.color;
}

void check_close(glm::vec3 actual, glm::vec3 expected) {
    for (int c = 0; c < 3; ++c) CHECK(actual[c] == doctest::Approx(expected[c]).epsilon(1e-5));
}

}  // namespace

TEST_CASE("Lambert under a directional light at a known angle gives the analytic value") {
    Floor f;
    const glm::vec3 color{1.0f, 0.5f, 0.25f};
    const float lux = 3.0f;
    for (float degrees : {0.0f, 30.0f, 60.0f, 89.0f, 120.0f}) {
        CAPTURE(degrees);
        const float theta = degrees * kPi / 180.0f;
        // Light travelling towards the floor, tilted by theta from its normal.
        f.s.frame.lights = {directional({std::sin(theta), 0.0f, -std::cos(theta)}, color, lux)};
        auto tracer = f.tracer();
        const float cosine = std::max(std::cos(theta), 0.0f);
        const glm::vec3 expected = kAlbedo * NLBT_AMBIENT + kAlbedo / kPi * color * lux * cosine;
        check_close(seen_at(*tracer, 0.2f, -0.3f), expected);
    }
}

TEST_CASE("a point light falls off with 1/d^2 inside its range window and vanishes beyond it") {
    Floor f;
    const float h = 0.5f, candela = 4.0f;
    for (float range : {0.0f, 1.2f}) {
        f.s.frame.lights = {point_light({0, 0, -1 + h}, {1, 1, 1}, candela, range)};
        auto tracer = f.tracer();
        for (float x : {0.0f, 0.5f, 1.0f, 1.5f}) {
            CAPTURE(range);
            CAPTURE(x);
            const float d2 = x * x + h * h, d = std::sqrt(d2);
            float window = 1.0f;
            if (range > 0.0f) window = std::max(0.0f, 1.0f - std::pow(d / range, 4.0f));
            const float cosine = h / d;
            const glm::vec3 expected = kAlbedo * NLBT_AMBIENT + kAlbedo / kPi * candela / d2 * window * cosine;
            check_close(seen_at(*tracer, x, 0.0f), expected);
        }
    }
    // Beyond the range only the ambient term is left.
    f.s.frame.lights = {point_light({0, 0, -1 + h}, {1, 1, 1}, candela, 1.2f)};
    check_close(seen_at(*f.tracer(), 1.5f, 0.0f), kAlbedo * NLBT_AMBIENT);
}

TEST_CASE("a spot light is full inside its inner cone, smooth between the cones, dark outside") {
    Floor f;
    const float h = 1.0f, candela = 5.0f;
    const float inner = 20.0f * kPi / 180.0f, outer = 40.0f * kPi / 180.0f;
    f.s.frame.lights = {spot_light({0, 0, -1 + h}, {0, 0, -1}, candela, inner, outer)};
    auto tracer = f.tracer();
    for (float degrees : {0.0f, 10.0f, 25.0f, 30.0f, 35.0f, 50.0f}) {
        CAPTURE(degrees);
        const float alpha = degrees * kPi / 180.0f;
        const float x = h * std::tan(alpha);
        const float d2 = x * x + h * h;
        const float c = std::cos(alpha);
        float cone = (c - std::cos(outer)) / (std::cos(inner) - std::cos(outer));
        cone = std::clamp(cone, 0.0f, 1.0f);
        if (degrees <= 20.0f) CHECK(cone == 1.0f);
        if (degrees >= 40.0f) CHECK(cone == 0.0f);
        const glm::vec3 expected = kAlbedo * NLBT_AMBIENT + kAlbedo / kPi * candela / d2 * cone * cone * c;
        check_close(seen_at(*tracer, x, 0.0f), expected);
    }
}

TEST_CASE("several lights add up; colours multiply per channel") {
    Floor f;
    f.s.frame.lights = {directional({0, 0, -1}, {1, 0, 0}, 2.0f), directional({0, 0, -1}, {0, 0, 1}, 1.0f)};
    check_close(seen_at(*f.tracer(), 0, 0), kAlbedo * NLBT_AMBIENT + kAlbedo / kPi * glm::vec3(2, 0, 1));
}

TEST_CASE("shadow rays are an option: off by default like the eye pass, on they darken occluded points only") {
    Floor f;
    const float candela = 2.0f;
    f.s.frame.lights = {point_light({0, 0, 0}, {1, 1, 1}, candela)};  // at the eye, 1 above the floor
    // A small occluder halfway, single-sided and facing away from the light: shadows ignore culling.
    f.s.add(quad({-0.1f, -0.1f, -0.5f}, {0, 0.2f, 0}, {0.2f, 0, 0}, f.s.add_material(unlit({1, 0, 0}))));
    const glm::vec3 lit_centre = kAlbedo * NLBT_AMBIENT + kAlbedo / kPi * candela;
    const float dx = 0.5f, d2 = 1.0f + dx * dx;
    const glm::vec3 lit_side = kAlbedo * NLBT_AMBIENT + kAlbedo / kPi * candela / d2 * (1.0f / std::sqrt(d2));

    auto plain = f.tracer(false);
    // The occluder's back faces the eye and is culled, so the eye sees the floor behind it.
    check_close(seen_at(*plain, 0, 0), lit_centre);
    check_close(seen_at(*plain, dx, 0), lit_side);
    auto shadowed = f.tracer(true);
    check_close(seen_at(*shadowed, 0, 0), kAlbedo * NLBT_AMBIENT);
    check_close(seen_at(*shadowed, dx, 0), lit_side);  // the floor does not shadow itself
    CHECK(shadowed->trace(Ray{{0, 0, 0}, {dx, 0, -1}}).rays == 2);
}

TEST_CASE("the eye-pass placeholder mode paints mirrors and refractors like the eye pass does today") {
    TestScene s;
    s.add(quad_z(-1, 1, -1, 1, -1, s.add_material(mirror())));
    s.add(quad_z(-1, 1, -1, 1, -2, s.add_material(refractor(1.5f))), glm::mat4(1.0f));
    auto o = options(4, 4);
    o.eye_pass_placeholders = true;
    auto tracer = ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE(tracer.has_value());
    CHECK((*tracer)->trace(Ray{{0, 0, 0}, {0, 0, -1}}).color == glm::vec3(0.85f, 0.25f, 0.85f));
    CHECK((*tracer)->trace(Ray{{0, 0, 0}, {0, 0, -1}, 1.5f}).color == glm::vec3(0.25f, 0.85f, 0.85f));
}
