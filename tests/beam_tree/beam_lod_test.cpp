// Geometry LOD (§4.7.2): chains over the primitive's own vertices, their error against the full surface, the
// per-(beam, object) density of a projected bounding box and the level it selects.
#include "tree_fixtures.hpp"

#include "scene/lod.hpp"
#include "scenes/teapot.hpp"
#include "shared/beam_prepare.glsl"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

namespace nlbt::test {
namespace {

double point_segment_distance(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b) {
    const glm::dvec3 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

// Distance from p to the triangle abc in double precision, another way than the engine's (which takes the
// closest-point regions): the plane's distance when p projects inside, else the nearest edge's.
float point_triangle_distance(glm::vec3 pf, glm::vec3 af, glm::vec3 bf, glm::vec3 cf) {
    const glm::dvec3 p(pf), a(af), b(bf), c(cf);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double n2 = glm::dot(n, n);
    if (n2 > 0.0) {
        const glm::dvec3 q = p - glm::dot(p - a, n) / n2 * n;
        const double wa = glm::dot(glm::cross(b - q, c - q), n), wb = glm::dot(glm::cross(c - q, a - q), n),
                     wc = glm::dot(glm::cross(a - q, b - q), n);
        if (wa >= 0.0 && wb >= 0.0 && wc >= 0.0) return float(std::abs(glm::dot(p - a, n)) / std::sqrt(n2));
    }
    return float(
        std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c), point_segment_distance(p, c, a)}));
}

// The largest distance from a vertex of the full mesh to the level's surface (brute force).
float vertex_deviation(const Primitive& prim, const LodLevel& level) {
    float worst = 0.0f;
    for (const glm::vec3& p : prim.positions) {
        float best = INFINITY;
        for (size_t t = 0; t < level.indices.size(); t += 3)
            best = std::min(
                best, point_triangle_distance(p, prim.positions[level.indices[t]], prim.positions[level.indices[t + 1]],
                                              prim.positions[level.indices[t + 2]]));
        worst = std::max(worst, best);
    }
    return worst;
}

// A C0 beam on the base (0,0,0), (1,0,0), (0,1,0) whose rays leave the point `eye` below it (a pinhole), or go
// straight up when eye is null; its base maps to texels (0,0), (scale,0), (0,scale).
struct TestBeam {
    glsl::BeamInfo info;
    AtlasRegion region;
};
TestBeam test_beam(const glm::vec3* eye, float scale) {
    glsl::Beam b{};
    const glm::vec3 p[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    for (int i = 0; i < 3; ++i) {
        b.base[i] = glm::vec4(p[i], 1.0f);
        b.dirs[i] = glm::vec4(eye ? p[i] - *eye : glm::vec3(0, 0, 1), 0.0f);
        b.normals[i] = glm::vec4(0, 0, 1, 0);
    }
    b.kind = glm::uvec4(NLBT_BEAM_C0, NLBT_BEAM_KEEP_LENGTHS, 0, 0);  // lengths kept: an exact pinhole
    TestBeam out;
    out.info = glsl::beam_prepare(b);
    out.region.corner = {glm::vec2(0, 0), glm::vec2(scale, 0), glm::vec2(0, scale)};
    return out;
}

Aabb box(glm::vec3 lo, glm::vec3 hi) {
    Aabb a;
    a.extend(lo);
    a.extend(hi);
    return a;
}

}  // namespace

TEST_CASE("an LOD chain shares the vertices, shrinks level by level and its error bounds the vertices' deviation") {
    for (const Primitive& prim : {tessellate_teapot(6), sphere_primitive(1.0f, 24, 48)}) {
        const LodChain chain = build_lod_chain(prim);
        CAPTURE(prim.triangle_count());
        REQUIRE(chain.levels.size() >= 4);
        CHECK(chain.levels[0].indices == prim.indices);
        CHECK(chain.levels[0].error == 0.0f);
        for (size_t l = 1; l < chain.levels.size(); ++l) {
            CAPTURE(l);
            const LodLevel& level = chain.levels[l];
            CHECK(level.triangle_count() * 10 <= chain.levels[l - 1].triangle_count() * 9);
            CHECK(level.error >= chain.levels[l - 1].error);
            for (uint32_t i : level.indices) REQUIRE(i < prim.positions.size());
            // The documented error bounds every vertex's distance to the level (measured here by brute force).
            const float deviation = vertex_deviation(prim, level);
            CHECK(deviation <= level.error * 1.0001f + 1e-6f);
            CHECK(deviation >= level.error * 0.5f);  // not a loose bound either (it is this or meshopt's estimate)
        }
    }
}

TEST_CASE("a mesh that cannot be simplified keeps level 0 alone") {
    const Primitive cube = box_primitive();
    const LodChain chain = build_lod_chain(cube);
    REQUIRE(!chain.levels.empty());
    CHECK(chain.levels.size() == 1);
    Primitive empty;
    CHECK(build_lod_chain(empty).levels.size() == 1);
}

TEST_CASE("select_lod: the coarsest level within the texel budget, full detail without a projection") {
    LodChain chain;
    chain.levels = {{{}, 0.0f}, {{}, 0.01f}, {{}, 0.04f}, {{}, 0.2f}};
    CHECK(select_lod(chain, 1.0f, 0.0f, 1.0f) == 0);  // no usable projection
    CHECK(select_lod(chain, 1.0f, INFINITY, 1.0f) == 0);
    CHECK(select_lod(chain, 1.0f, NAN, 1.0f) == 0);
    CHECK(select_lod(chain, 1.0f, 1000.0f, 1.0f) == 0);  // 0.01 × 1000 = 10 texels: too coarse
    CHECK(select_lod(chain, 1.0f, 100.0f, 1.0f) == 1);   // 1 texel
    CHECK(select_lod(chain, 1.0f, 20.0f, 1.0f) == 2);    // 0.8 texel
    CHECK(select_lod(chain, 1.0f, 1.0f, 1.0f) == 3);
    CHECK(select_lod(chain, 4.0f, 20.0f, 1.0f) == 1);  // the draw's scale enlarges the error
    CHECK(select_lod(chain, 1.0f, 20.0f, 4.0f) == 3);  // a larger budget
}

TEST_CASE("max_scale is the largest stretch of the transform") {
    CHECK(max_scale(glm::mat4(1.0f)) == doctest::Approx(1.0f));
    CHECK(max_scale(trs({5, 6, 7}, glm::normalize(glm::vec3(1, 2, 3)), 0.7f, {2, 3, 0.5f})) == doctest::Approx(3.0f));
    // A shear: compare with the stretch of many directions.
    glm::mat4 m(1.0f);
    m[1][0] = 1.5f;
    m[2][1] = -0.7f;
    float sampled = 0.0f;
    for (int i = 0; i < 20000; ++i) {
        const float a = 6.2831853f * float(i / 200) / 100.0f, b = 3.14159265f * float(i % 200) / 199.0f;
        const glm::vec3 d(std::sin(b) * std::cos(a), std::sin(b) * std::sin(a), std::cos(b));
        sampled = std::max(sampled, glm::length(glm::mat3(m) * d));
    }
    CHECK(max_scale(m) >= sampled * 0.9999f);
    CHECK(max_scale(m) <= sampled * 1.001f);
}

TEST_CASE("beam_box_density: texels per world unit of a box seen through a beam") {
    SUBCASE("parallel rays: the base's own scale, whatever the distance") {
        const TestBeam b = test_beam(nullptr, 100.0f);
        CHECK(beam_box_density(b.info, b.region, box({0.2f, 0.2f, 3.0f}, {0.4f, 0.3f, 3.5f})) ==
              doctest::Approx(100.0f).epsilon(1e-3));
    }
    SUBCASE("a pinhole: the scale falls with the distance from the eye, the near face counts") {
        const glm::vec3 eye(0.25f, 0.25f, -1.0f);
        const TestBeam b = test_beam(&eye, 100.0f);
        // The base is 1 above the eye; a face at height 3 above the eye is seen at a third of the scale.
        CHECK(beam_box_density(b.info, b.region, box({0.2f, 0.2f, 2.0f}, {0.3f, 0.3f, 4.0f})) ==
              doctest::Approx(100.0f / 3.0f).epsilon(1e-3));
        CHECK(beam_box_density(b.info, b.region, box({0.2f, 0.2f, 9.0f}, {0.3f, 0.3f, 9.5f})) ==
              doctest::Approx(10.0f).epsilon(1e-3));
    }
    SUBCASE("a box reaching behind the base has no density: full detail") {
        const TestBeam b = test_beam(nullptr, 100.0f);
        CHECK(beam_box_density(b.info, b.region, box({0.2f, 0.2f, -1.0f}, {0.4f, 0.3f, 1.0f})) == 0.0f);
        CHECK(beam_box_density(b.info, b.region, Aabb{}) == 0.0f);
    }
}

}  // namespace nlbt::test
