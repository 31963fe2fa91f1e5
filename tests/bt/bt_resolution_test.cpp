// BT resolution from a normal-error bound (bt/bt_resolution.hpp): the measure and the count search.
#include "bt/bt_resolution.hpp"
#include "scenes/teapot.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace nlbt;

namespace {

// A closed UV sphere with radial normals.
Primitive uv_sphere(int segments, int rings) {
    Primitive p;
    for (int r = 0; r <= rings; ++r) {
        const float theta = 3.14159265f * float(r) / float(rings);
        for (int s = 0; s <= segments; ++s) {
            const float phi = 6.2831853f * float(s) / float(segments);
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            p.positions.push_back(n);
            p.normals.push_back(n);
        }
    }
    const auto at = [&](int r, int s) { return uint32_t(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            if (r > 0) p.indices.insert(p.indices.end(), {at(r, s), at(r, s + 1), at(r + 1, s)});
            if (r + 1 < rings) p.indices.insert(p.indices.end(), {at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
        }
    p.bounds = {glm::vec3(-1.0f), glm::vec3(1.0f)};
    return p;
}

const Primitive& teapot() {
    static const Primitive mesh = tessellate_teapot(8);
    return mesh;
}

}  // namespace

// An ellipsoid (radii 1, 0.5, 1) with its exact normals: curved unevenly, unlike a sphere.
Primitive ellipsoid(int segments, int rings) {
    Primitive p = uv_sphere(segments, rings);
    for (size_t v = 0; v < p.positions.size(); ++v) {
        p.normals[v] = glm::normalize(p.positions[v] / glm::vec3(1.0f, 0.5f, 1.0f));
        p.positions[v] *= glm::vec3(1.0f, 0.5f, 1.0f);
    }
    return p;
}

BtMeshError error_at(const Primitive& fine, int target) {
    auto bt = build_bt_mesh(fine, target);
    REQUIRE(bt);
    auto map = map_fine_to_bt(fine, *bt);
    REQUIRE(map);
    return measure_bt_error(fine, *bt, *map);
}

TEST_CASE("bt resolution: the reflection error falls as the BT mesh gets finer; a sphere's blended normals are exact") {
    const Primitive sphere = uv_sphere(64, 32);
    float previous = 1e9f;
    for (int target : {64, 256, 1000}) {
        const BtMeshError e = error_at(sphere, target);
        MESSAGE("sphere -> " << target << ": normal q95 " << e.normal.quantile_degrees << ", reflection q95 "
                             << e.reflection.quantile_degrees << " mean " << e.reflection.mean_degrees);
        // The shell projection lands a sphere's points where the blended normal is the radial one.
        CHECK(e.normal.max_degrees < 0.1f);
        // But reflecting is quadratic in the normal: large triangles blend their corners' reflections badly.
        CHECK(e.reflection.quantile_degrees < previous);
        CHECK(e.reflection.mean_degrees <= e.reflection.max_degrees);
        previous = e.reflection.quantile_degrees;
    }
    CHECK(error_at(sphere, 64).reflection.quantile_degrees > 10.0f);
    CHECK(error_at(sphere, 1000).reflection.quantile_degrees < 1.0f);

    const Primitive egg = ellipsoid(32, 16);
    const BtMeshError coarse = error_at(egg, 128), fine = error_at(egg, 700);
    CHECK(coarse.normal.quantile_degrees > 2.0f);  // unlike the sphere, the blended normals err
    CHECK(fine.normal.quantile_degrees < coarse.normal.quantile_degrees);
    CHECK(fine.reflection.quantile_degrees < coarse.reflection.quantile_degrees);

    // A mesh as its own BT mesh makes no error.
    const BtMesh own = bt_mesh_from_procedural(egg);
    auto map = map_fine_to_bt(egg, own);
    REQUIRE(map);
    const BtMeshError none = measure_bt_error(egg, own, *map);
    CHECK(none.reflection.max_degrees < 0.1f);
}

TEST_CASE("bt resolution: one decimation pass reads back every rung of a ladder") {
    const Primitive& fine = teapot();
    const int targets[] = {1000, 500, 250, 120};
    auto ladder = build_bt_mesh_ladder(fine, targets);
    REQUIRE(ladder);
    REQUIRE(ladder->size() == 4);
    for (size_t i = 0; i < 4; ++i) {
        const size_t n = (*ladder)[i].triangle_count();
        CHECK((n == size_t(targets[i]) || n + 1 == size_t(targets[i])));
        CHECK((*ladder)[i].normals.size() == (*ladder)[i].positions.size());
    }
    // Close to building each count on its own.
    for (size_t i : {size_t(0), size_t(2)}) {
        auto map = map_fine_to_bt(fine, (*ladder)[i]);
        REQUIRE(map);
        const float from_ladder = measure_bt_error(fine, (*ladder)[i], *map).reflection.mean_degrees;
        const float direct = error_at(fine, targets[i]).reflection.mean_degrees;
        MESSAGE(targets[i] << " BT triangles: mean reflection error " << from_ladder << " (ladder), " << direct
                           << " (direct)");
        CHECK(from_ladder <= 1.25f * direct + 0.5f);
    }
    const int rising[] = {100, 200};
    CHECK(!build_bt_mesh_ladder(fine, rising));
    const int too_many[] = {100000};
    CHECK(!build_bt_mesh_ladder(fine, too_many));
}

TEST_CASE("bt resolution: the count is the coarsest rung that meets the bound, capped") {
    const Primitive sphere = uv_sphere(64, 32);
    BtResolutionOptions o;
    o.max_error_degrees = 2.0f;
    auto r = build_bt_mesh_for_error(sphere, o);
    REQUIRE(r);
    MESSAGE("sphere at 2 degrees: " << r->mesh.triangle_count() << " BT triangles, q95 "
                                    << r->error.reflection.quantile_degrees << ", " << r->builds << " maps");
    CHECK(r->bound_met);
    CHECK(r->error.reflection.quantile_degrees <= 2.0f);
    CHECK(r->mesh.triangle_count() < sphere.triangle_count() / 4);
    CHECK(r->builds <= 8);
    CHECK(r->map.vertices.size() == sphere.positions.size());
    // A rung lower (2^(1/4) fewer triangles, a little margin) does not meet it.
    CHECK(error_at(sphere, int(float(r->target) / 1.25f)).reflection.quantile_degrees > 2.0f);
    // A looser bound takes fewer triangles.
    o.max_error_degrees = 8.0f;
    auto loose = build_bt_mesh_for_error(sphere, o);
    REQUIRE(loose);
    CHECK(loose->mesh.triangle_count() < r->mesh.triangle_count());

    // The cap: the teapot's rim, spout and knob need more than 200 triangles.
    o.max_error_degrees = 2.0f;
    o.max_triangles = 200;
    auto capped = build_bt_mesh_for_error(teapot(), o);
    REQUIRE(capped);
    CHECK(!capped->bound_met);
    CHECK(capped->target == 200);
    CHECK(capped->builds == 1);

    // A flat mesh, or one coarse enough already, is its own BT mesh.
    Primitive quad;
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad.normals.assign(4, glm::vec3(0, 0, 1));
    quad.indices = {0, 1, 2, 0, 2, 3};
    auto flat = build_bt_mesh_for_error(quad);
    REQUIRE(flat);
    CHECK(flat->mesh.triangle_count() == 2);
    CHECK(flat->bound_met);

    // Bad options are errors that say which.
    BtResolutionOptions bad;
    bad.max_error_degrees = 0.0f;
    auto e1 = build_bt_mesh_for_error(sphere, bad);
    REQUIRE(!e1);
    CHECK(e1.error().message.find("error bound") != std::string::npos);
    bad = {};
    bad.min_triangles = 100;
    bad.max_triangles = 50;
    auto e2 = build_bt_mesh_for_error(sphere, bad);
    REQUIRE(!e2);
    CHECK(e2.error().message.find("range") != std::string::npos);
}
