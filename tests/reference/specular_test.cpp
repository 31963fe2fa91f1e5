// Reference tracer mirrors and refractors: mirror image equivalence, slab shift, total internal reflection, depth.
#include "test_scenes.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>

using namespace nlbt;
using namespace nlbt::test;
using reference::Ray;
using reference::ReferenceTracer;

namespace {

constexpr float kPi = 3.14159265f;

std::unique_ptr<ReferenceTracer> make_tracer(const TestScene& s, const reference::ReferenceOptions& o) {
    auto tracer = ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? "" : tracer.error().message));
    return std::move(tracer.value());
}

void check_vec(glm::vec3 a, glm::vec3 b, float eps = 1e-5f) {
    for (int c = 0; c < 3; ++c) CHECK(a[c] == doctest::Approx(b[c]).epsilon(eps).scale(1.0));
}

// Objects at z in [3.6, 6.5], behind a camera at z = 3 that looks down -z: seen only in a mirror at z = 0.
TestScene objects_behind_camera() {
    TestScene s;
    const int red = s.add_material(diffuse({0.9f, 0.2f, 0.1f}));
    const int blue = s.add_material(diffuse({0.1f, 0.3f, 0.9f}));
    const int green = s.add_material(unlit({0.1f, 0.8f, 0.2f}));
    // An open box (five faces, outward normals), a tilted unlit quad and a wall behind them.
    const glm::vec3 c{-1.3f, -1.0f, 3.6f};
    const float e = 1.4f;
    s.add(quad(c, {0, e, 0}, {e, 0, 0}, red));                        // z = 3.6, faces -z (towards the mirror)
    s.add(quad(c, {0, 0, e}, {0, e, 0}, red));                        // faces -x
    s.add(quad(c + glm::vec3(e, 0, 0), {0, e, 0}, {0, 0, e}, blue));  // faces +x
    s.add(quad(c, {e, 0, 0}, {0, 0, e}, blue));                       // faces -y
    s.add(quad(c + glm::vec3(0, e, 0), {0, 0, e}, {e, 0, 0}, red));   // faces +y
    s.add(quad({0.4f, -0.2f, 4.5f}, {-0.2f, 1.6f, 0.2f}, {1.6f, 0.5f, -0.9f}, green));  // tilted, faces the mirror
    s.add(quad({-3.0f, -2.0f, 6.5f}, {0, 4.0f, 0}, {6.0f, 0, 0}, blue));                // the wall, faces the mirror
    s.frame.lights = {point_light({0.5f, 1.5f, 2.0f}, {1, 1, 1}, 6.0f),
                      spot_light({-1.0f, -1.0f, 1.0f}, {0.3f, 0.4f, 1.0f}, 8.0f, 0.3f, 0.7f),
                      directional({0.2f, -0.5f, 1.0f}, {1.0f, 0.9f, 0.8f}, 0.7f)};
    s.frame.camera = look_at({0, 0, 3}, {0.1f, 0.1f, 0}, {0, 1, 0}, 0.8f);
    return s;
}

// A checkered floor, a wall, a diffuse and an unlit sphere under a point and a directional light.
TestScene room() {
    TestScene s;
    Material floor = diffuse({1, 1, 1});
    floor.base_color_texture = add_checker_texture(s.scene, 8, {230, 230, 230}, {60, 60, 70});
    s.add(quad({-4, 0, 2}, {8, 0, 0}, {0, 0, -10}, s.add_material(floor)));  // y = 0, faces +y
    s.add(quad_z(-4, 4, 0, 4, -8, s.add_material(diffuse({0.6f, 0.7f, 0.9f}))));
    s.add(sphere({-1.5f, 0.7f, -4.0f}, 0.7f, 32, 16, s.add_material(diffuse({0.9f, 0.3f, 0.2f}))));
    s.add(sphere({1.8f, 0.5f, -5.0f}, 0.5f, 24, 12, s.add_material(unlit({0.2f, 0.8f, 0.3f}))));
    s.frame.lights = {point_light({0.0f, 3.5f, -2.0f}, {1, 1, 1}, 15.0f),
                      directional({0.3f, -1.0f, -0.4f}, {1.0f, 0.95f, 0.9f}, 1.0f)};
    s.frame.camera = look_at({0, 1.6f, 2.5f}, {0, 0.8f, -4}, {0, 1, 0}, 0.9f);
    return s;
}

}  // namespace

TEST_CASE("a plane mirror shows what the mirrored copy of the scene shows without it") {
    constexpr int kSize = 96;
    const glm::mat4 reflect_z = glm::scale(glm::mat4(1.0f), {1.0f, 1.0f, -1.0f});

    TestScene with_mirror = objects_behind_camera();
    with_mirror.add(quad_z(-20, 20, -20, 20, 0, with_mirror.add_material(mirror())));

    // The copy: every object and light reflected through z = 0, so mirrored draws (winding flips) and no mirror.
    TestScene copy;
    copy.scene = objects_behind_camera().scene;
    const TestScene original = objects_behind_camera();
    copy.frame.camera = original.frame.camera;
    for (const DrawItem& d : original.frame.draws) copy.add_draw(d.mesh, reflect_z * d.world);
    for (WorldLight l : original.frame.lights) {
        l.position.z = -l.position.z;
        l.direction.z = -l.direction.z;
        copy.frame.lights.push_back(l);
    }
    REQUIRE(copy.frame.draws[0].mirrored);

    auto o = options(kSize, kSize);
    o.background = {0.02f, 0.02f, 0.05f, 0.0f};
    auto a = reference::render_reference(with_mirror.scene, with_mirror.frame, o);
    auto b = reference::render_reference(copy.scene, copy.frame, o);
    auto direct = reference::render_reference(original.scene, original.frame, o);
    REQUIRE(a.has_value());
    REQUIRE(b.has_value());
    REQUIRE(direct.has_value());
    const Image8 a8 = encode_srgb(*a), b8 = encode_srgb(*b), direct8 = encode_srgb(*direct);
    CHECK(write_png(test::artifact_dir() + "/reference_mirror.png", side_by_side(a8, b8)).has_value());

    // The objects are behind the camera: without the mirror nothing shows, so the match below is the mirror's.
    const ImageDifference nothing = compare_images(direct8, b8, 2);
    CHECK(nothing.fraction_over > 0.3);
    // Equal up to pixels on silhouettes, where the two float paths may round to different triangles.
    const ImageDifference d = compare_images(a8, b8, 1);
    MESSAGE("mirror vs mirrored copy: max diff " << d.max_channel_diff << ", over 1/255: " << d.fraction_over);
    CHECK(d.fraction_over <= 0.01);
    int edge_free_equal = 0, total = 0;
    for (int y = 1; y + 1 < kSize; ++y)
        for (int x = 1; x + 1 < kSize; ++x) {
            // A pixel whose 3x3 neighbourhood is uniform in the copy is not on an edge: it must match exactly.
            bool uniform = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    for (int c = 0; c < 3; ++c)
                        uniform &= std::abs(int(b8.pixel(x + dx, y + dy)[c]) - int(b8.pixel(x, y)[c])) <= 3;
            if (!uniform) continue;
            ++total;
            bool same = true;
            for (int c = 0; c < 3; ++c) same &= std::abs(a8.pixel(x, y)[c] - b8.pixel(x, y)[c]) <= 1;
            edge_free_equal += same;
        }
    CHECK(total > kSize * kSize / 2);
    CHECK(edge_free_equal == total);
}

TEST_CASE("a glass slab shifts a ray sideways by h sin(theta - theta_t) / cos(theta_t) and keeps its direction") {
    const float h = 0.4f, ior = 1.5f;
    TestScene s;
    const int glass = s.add_material(refractor(ior));
    s.add(quad_z(-5, 5, -5, 5, 0, glass));                     // top face, +z
    s.add(quad({-5, -5, -h}, {0, 10, 0}, {10, 0, 0}, glass));  // bottom face, -z
    const glm::vec3 receiver_color{0.3f, 0.6f, 0.9f};
    s.add(quad_z(-10, 10, -10, 10, -h - 1.0f, s.add_material(unlit(receiver_color))));
    auto tracer = make_tracer(s, options(4, 4));
    for (float degrees : {0.0f, 20.0f, 40.0f, 70.0f}) {
        CAPTURE(degrees);
        const float theta = degrees * kPi / 180.0f;
        const glm::vec3 d{std::sin(theta), 0.0f, -std::cos(theta)};
        const Ray ray{{0, 0, 1}, d};
        const auto r = tracer->trace(ray, true);
        CHECK(r.color == receiver_color);
        REQUIRE(r.path.size() == 3);
        CHECK(r.path[0].hit.front_face);        // entering
        CHECK_FALSE(r.path[1].hit.front_face);  // leaving
        CHECK_FALSE(r.path[0].total_internal_reflection);
        // Snell inside: sin(theta_t) = sin(theta) / ior.
        const float theta_t = std::asin(std::sin(theta) / ior);
        CHECK(r.path[0].outgoing.x == doctest::Approx(std::sin(theta_t)).epsilon(1e-5));
        check_vec(r.path[1].outgoing, d);
        // Lateral shift: distance from the exit point to the unrefracted line.
        const glm::vec3 exit = r.path[1].hit.position;
        const glm::vec3 off_line = (exit - ray.origin) - glm::dot(exit - ray.origin, d) * d;
        const float shift = h * std::sin(theta - theta_t) / std::cos(theta_t);
        CHECK(glm::length(off_line) == doctest::Approx(shift).epsilon(1e-4));
        CHECK(r.path[2].hit.position.x ==
              doctest::Approx(std::tan(theta) * (1.0f + 1.0f) + h * std::tan(theta_t)).epsilon(1e-4));
    }
}

// Fresnel (ReferenceOptions::fresnel): a slab under a sky of one colour and over a receiver of another; each interface
// splits the path by Schlick's term, the reflected branch traced on its own. At normal incidence R0 = 0.04: the
// receiver is seen through both faces (0.96²) plus the paths that bounce inside and leave upwards... (two bounces
// more, below 1e-3 here), the sky by the top face's reflection (0.04) and, through the bottom face's reflection, by
// 0.96 · 0.04 · 0.96.
TEST_CASE("Fresnel: a glass slab reflects R(θ) by Schlick's term and transmits the rest, every branch traced") {
    const float h = 0.4f, ior = 1.5f;
    TestScene s;
    const int glass = s.add_material(refractor(ior));
    s.add(quad_z(-50, 50, -50, 50, 0, glass));                     // top face, +z
    s.add(quad({-50, -50, -h}, {0, 100, 0}, {100, 0, 0}, glass));  // bottom face, -z
    const glm::vec3 receiver{0.2f, 0.6f, 0.9f}, sky{1.0f, 0.5f, 0.1f};
    s.add(quad_z(-100, 100, -100, 100, -h - 1.0f, s.add_material(unlit(receiver))));
    s.add(quad({-100, -100, 5}, {0, 200, 0}, {200, 0, 0}, s.add_material(unlit(sky))));  // z = 5, faces -z
    reference::ReferenceOptions o = options(4, 4);
    o.max_depth = 3;
    o.exceeded = reference::ExceededShading::Black;
    const auto plain = make_tracer(s, o);
    o.fresnel = true;
    const auto fresnel = make_tracer(s, o);
    for (float degrees : {0.0f, 30.0f, 60.0f}) {
        CAPTURE(degrees);
        const float theta = degrees * kPi / 180.0f;
        const Ray ray{{0, 0, 1}, {std::sin(theta), 0.0f, -std::cos(theta)}};
        CHECK(plain->trace(ray).color == receiver);  // pure refraction
        const float f_top = glsl::fresnel_schlick(std::cos(theta), 1.0f, ior);
        const float cos_inside = std::cos(std::asin(std::sin(theta) / ior));
        const float f_bottom = glsl::fresnel_schlick(cos_inside, ior, 1.0f);
        CHECK(f_bottom == doctest::Approx(f_top).epsilon(1e-5));  // Schlick on the denser side: the same either way
        // Depth 3: top (reflect → sky | refract) → bottom (refract → receiver | reflect) → top from inside (refract →
        // sky | reflect: beyond the depth, black).
        const glm::vec3 expected =
            f_top * sky + (1.0f - f_top) * ((1.0f - f_bottom) * receiver + f_bottom * (1.0f - f_top) * sky);
        const auto r = fresnel->trace(ray);
        check_vec(r.color, expected, 1e-4f);
        if (degrees == 0.0f) CHECK(f_top == doctest::Approx(0.04f));
    }
    CHECK(glsl::fresnel_schlick(0.0f, 1.0f, ior) == doctest::Approx(1.0f));  // grazing
    CHECK(glsl::fresnel_schlick(0.5f, ior, 1.0f) == 1.0f);                   // beyond the critical angle: total
}

TEST_CASE("a right-angle prism reflects totally inside above the critical angle and refracts below it") {
    // Cross-section in x, z: (-1, 0), (1, 0), (1, -2). A ray down the z axis enters the top face square on,
    // meets the hypotenuse at 45 degrees and, when reflected, leaves square through the face x = 1.
    auto prism = [](float ior, TestScene& s) {
        const int glass = s.add_material(refractor(ior));
        s.add(quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, glass));   // top, normal +z
        s.add(quad({1, -1, 0}, {0, 0, -2}, {0, 2, 0}, glass));   // x = 1, normal +x
        s.add(quad({-1, -1, 0}, {0, 2, 0}, {2, 0, -2}, glass));  // hypotenuse x + z + 1 = 0, normal -(1, 0, 1)
    };
    TestScene s;
    prism(1.5f, s);
    const glm::vec3 receiver_color{0.9f, 0.7f, 0.1f};
    s.add(quad({3, -5, -6}, {0, 0, 10}, {0, 10, 0}, s.add_material(unlit(receiver_color))));  // x = 3, faces -x
    const glm::vec3 hyp_normal = glm::normalize(glm::cross(glm::vec3(0, 2, 0), glm::vec3(2, 0, -2)));
    REQUIRE(hyp_normal.x < 0.0f);  // outward: away from the glass
    {
        auto tracer = make_tracer(s, options(4, 4));
        const auto r = tracer->trace(Ray{{0, 0, 1}, {0, 0, -1}}, true);
        REQUIRE(r.path.size() == 4);
        CHECK(r.path[1].total_internal_reflection);
        CHECK_FALSE(r.path[1].hit.front_face);
        check_vec(r.path[1].hit.position, {0, 0, -1});
        check_vec(r.path[1].outgoing, {1, 0, 0});
        check_vec(r.path[2].outgoing, {1, 0, 0});
        check_vec(r.path[3].hit.position, {3, 0, -1});
        CHECK(r.color == receiver_color);
    }
    // ior 1.3: critical angle 50.3 degrees > 45, so the ray leaves through the hypotenuse by Snell's law.
    s.scene.materials[0].ior = 1.3f;
    {
        auto tracer = make_tracer(s, options(4, 4));
        const auto r = tracer->trace(Ray{{0, 0, 1}, {0, 0, -1}}, true);
        REQUIRE(r.path.size() >= 2);
        CHECK_FALSE(r.path[1].total_internal_reflection);
        const float sin_t = 1.3f * std::sin(kPi / 4);
        CHECK(glm::dot(r.path[1].outgoing, hyp_normal) == doctest::Approx(std::sqrt(1 - sin_t * sin_t)).epsilon(1e-5));
        // In the plane of incidence, bent away from the normal.
        CHECK(r.path[1].outgoing.y == doctest::Approx(0.0f).scale(1.0).epsilon(1e-6));
        CHECK(r.path[1].outgoing.z < -0.7071f);
    }
}

TEST_CASE("paths longer than max_depth end as ExceededShading says; each bounce is one more ray") {
    // The eye ray goes down -z, mirror 1 at the origin sends it to +x, mirror 2 at x = 3 sends it up +z to a red quad.
    TestScene s;
    const int m = s.add_material(mirror());
    s.add(quad({-0.5f, -0.5f, 0.5f}, {1, 0, -1}, {0, 1, 0}, m));  // normal (1, 0, 1)/sqrt2
    s.add(quad({2.5f, -0.5f, -0.5f}, {1, 0, 1}, {0, 1, 0}, m));   // normal (-1, 0, 1)/sqrt2
    const glm::vec3 red{1, 0, 0};
    s.add(quad({2.5f, -0.5f, 3}, {0, 1, 0}, {1, 0, 0}, s.add_material(unlit(red))));  // z = 3, faces -z
    const Ray ray{{0, 0, 5}, {0, 0, -1}};
    for (int depth = 0; depth <= 3; ++depth) {
        CAPTURE(depth);
        auto o = options(4, 4);
        o.max_depth = depth;
        o.exceeded = reference::ExceededShading::Black;
        const auto r = make_tracer(s, o)->trace(ray, true);
        CHECK(r.hit);
        if (depth >= 2) {
            CHECK(r.color == red);
            CHECK(r.bounces == 2);
            CHECK(r.rays == 3);
            CHECK_FALSE(r.depth_exceeded);
            check_vec(r.path[2].hit.position, {3, 0, 3});
        } else {
            CHECK(r.color == glm::vec3(0.0f));
            CHECK(r.depth_exceeded);
            CHECK(r.bounces == depth);
            CHECK(r.rays == uint64_t(depth) + 1);
        }
    }
    // Two facing mirrors: the ray bounces exactly max_depth times, then the path is cut.
    TestScene hall;
    const int hm = hall.add_material(mirror());
    hall.add(quad_z(-1, 1, -1, 1, -1, hm));
    hall.add(quad({-1, -1, 1}, {0, 2, 0}, {2, 0, 0}, hm));
    auto o = options(4, 4);
    o.max_depth = 8;
    o.exceeded = reference::ExceededShading::Black;
    const auto r = make_tracer(hall, o)->trace(Ray{{0.1f, 0.2f, 0}, {0, 0, -1}});
    CHECK(r.depth_exceeded);
    CHECK(r.bounces == 8);
    CHECK(r.rays == 9);
    CHECK(r.color == glm::vec3(0.0f));
    // Placeholder: the cut path shows the placeholder of the mirror it reached instead.
    o.exceeded = reference::ExceededShading::Placeholder;
    const auto p = make_tracer(hall, o)->trace(Ray{{0.1f, 0.2f, 0}, {0, 0, -1}});
    CHECK(p.depth_exceeded);
    CHECK(p.color == glsl::placeholder_color(NLBT_KIND_MIRROR));
    // BaseColor (the default, the beam renderer's fallback): the mirror it reached, shaded as a diffuse surface of
    // its base colour — without lights, the ambient term alone.
    o.exceeded = reference::ExceededShading::BaseColor;
    const auto b = make_tracer(hall, o)->trace(Ray{{0.1f, 0.2f, 0}, {0, 0, -1}});
    CHECK(b.depth_exceeded);
    CHECK(b.rays == 9);
    REQUIRE(hall.frame.lights.empty());
    check_vec(b.color, glm::vec3(mirror().base_color) * NLBT_AMBIENT);
}

TEST_CASE("interpolated normals that would send a reflection below the surface fall back to the flat normal") {
    TestScene s;
    Primitive p = quad_z(-1, 1, -1, 1, 0, s.add_material(mirror()));
    const glm::vec3 tilted = glm::normalize(glm::vec3(1.0f, 0.0f, 0.2f));
    p.normals.assign(4, tilted);
    const int steep = s.add(p);
    p.normals.assign(4, glm::normalize(glm::vec3(0.1f, 0.0f, 1.0f)));
    s.add(p, glm::translate(glm::mat4(1.0f), {10, 0, 0}));
    auto tracer = make_tracer(s, options(4, 4));

    auto bounce = [&](glm::vec3 origin, glm::vec3 d) {
        const auto r = tracer->trace(Ray{origin, d}, true);
        REQUIRE(r.path.size() >= 1);
        CHECK((r.path[0].hit.draw == steep) == (origin.x < 5.0f));
        return r.path[0].outgoing;
    };
    const float s2 = std::sqrt(0.5f);
    // Normal facing away from the ray (d . n > 0): the flat reflection.
    check_vec(bounce({-1, 0, 1}, glm::normalize(glm::vec3(1, 0, -1))), {s2, 0, s2});
    // d . n < 0 but the reflection about n points below the plane: the flat reflection.
    check_vec(bounce({1, 0, 1}, glm::normalize(glm::vec3(-1, 0, -1))), {-s2, 0, s2});
    // A mild tilt: the reflection about the interpolated normal itself.
    const glm::vec3 d = glm::normalize(glm::vec3(-1, 0, -1));
    const glm::vec3 expected = glm::reflect(d, glm::normalize(glm::vec3(0.1f, 0.0f, 1.0f)));
    REQUIRE(expected.z > 0.0f);
    check_vec(bounce({11, 0, 1}, d), expected);
}

TEST_CASE("a closed refractor of ior 1 is invisible, interpolated normals and all") {
    const TestScene plain = room();
    TestScene glass = room();
    glass.add(sphere({0.3f, 0.9f, -2.5f}, 0.8f, 24, 12, glass.add_material(refractor(1.0f))));
    auto o = options(96, 72);
    auto a = reference::render_reference(plain.scene, plain.frame, o);
    auto b = reference::render_reference(glass.scene, glass.frame, o);
    REQUIRE(a.has_value());
    REQUIRE(b.has_value());
    const ImageDifference d = compare_images(encode_srgb(*a), encode_srgb(*b), 1);
    MESSAGE("ior 1 sphere vs none: max diff " << d.max_channel_diff << ", over 1/255: " << d.fraction_over);
    CHECK(d.fraction_over <= 0.002);
    // ... while an ior of 1.5 does change the picture.
    glass.scene.materials.back().ior = 1.5f;
    auto c = reference::render_reference(glass.scene, glass.frame, o);
    REQUIRE(c.has_value());
    CHECK(compare_images(encode_srgb(*a), encode_srgb(*c), 1).fraction_over > 0.05);
}

TEST_CASE("rays per second on a small scene with mirror, glass and shadows (measured, reported)") {
    TestScene s = room();
    s.add(sphere({0.9f, 0.8f, -3.0f}, 0.8f, 48, 24, s.add_material(mirror())));
    s.add(sphere({-0.6f, 0.5f, -1.5f}, 0.5f, 48, 24, s.add_material(refractor(1.5f))));
    size_t triangles = 0;
    for (const Mesh& m : s.scene.meshes) triangles += m.primitives[0].triangle_count();
    auto o = options(128, 96);
    o.shadows = true;
    reference::RenderStats stats;
    auto image = reference::render_reference(s.scene, s.frame, o, &stats);
    REQUIRE(image.has_value());
    CHECK(write_png(test::artifact_dir() + "/reference_showcase.png", encode_srgb(*image)).has_value());
    // At least a primary ray per pixel; at most all bounces plus a shadow ray per light at the end of each path.
    CHECK(stats.rays >= 128u * 96u);
    CHECK(stats.rays <= (1u + 8u + 2u) * 128u * 96u);
    MESSAGE("reference: " << triangles << " triangles, " << stats.rays << " rays in " << stats.seconds
                          << " s = " << double(stats.rays) / stats.seconds << " rays/s");
}
