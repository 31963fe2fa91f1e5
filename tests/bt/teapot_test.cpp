// The Newell teapot tessellation: counts, topology, outward unit normals, the known bounding box.
#include "scenes/teapot.hpp"
#include "mesh_checks.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace nlbt {
namespace {

TEST_CASE("teapot: the patch data's borders meet (C0) within each part") {
    // Every patch edge must coincide with an edge of another patch of the same part, or be one of
    // the known boundaries: a typo in the data would open a gap.
    const auto& patches = teapot_patches();
    REQUIRE(patches.size() == 32);
    int boundary_edges = 0;
    for (size_t p = 0; p < patches.size(); ++p) {
        const auto edge = [&](size_t q, int e, int k) {
            const int r[4][2] = {{0, k}, {k, 3}, {3, 3 - k}, {3 - k, 0}};  // around the 4x4 grid
            return patches[q].points[size_t(r[e][0] * 4 + r[e][1])];
        };
        for (int e = 0; e < 4; ++e) {
            bool degenerate = true;
            for (int k = 1; k < 4; ++k) degenerate &= glm::distance(edge(p, e, k), edge(p, e, 0)) < 1e-6f;
            if (degenerate) continue;  // a pole row
            bool matched = false;
            for (size_t q = 0; q < patches.size() && !matched; ++q) {
                if (q == p || patches[q].part != patches[p].part) continue;
                for (int f = 0; f < 4 && !matched; ++f) {
                    bool same = true;
                    for (int k = 0; k < 4; ++k) same &= glm::distance(edge(p, e, k), edge(q, f, 3 - k)) < 1e-6f;
                    matched = same;
                }
            }
            if (!matched) boundary_edges++;
        }
    }
    // Rim inner edge (4), lid edge (4), handle and spout ends (2 halves x 2 ends each: 8).
    CHECK(boundary_edges == 16);
}

TEST_CASE("teapot: counts, topology and orientation at several resolutions") {
    for (int n : {2, 3, 4, 8}) {
        CAPTURE(n);
        const Primitive mesh = tessellate_teapot(n);
        CHECK(mesh.positions.size() == size_t(32 * n * n + 4 * n + 2));
        CHECK(mesh.normals.size() == mesh.positions.size());
        CHECK(mesh.triangle_count() == size_t(64 * n * n - 8 * n));
        const test::EdgeReport edges = test::edge_report(mesh.indices);
        CHECK(edges.boundary_edges == size_t(16 * n));
        CHECK(edges.non_manifold_edges == 0);
        CHECK(edges.inconsistent_edges == 0);
        for (const glm::vec3& nrm : mesh.normals) REQUIRE(std::abs(glm::length(nrm) - 1.0f) < 1e-5f);
        // Vertex normals agree with the winding of the triangles around them.
        for (size_t t = 0; t < mesh.indices.size(); t += 3) {
            const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                            c = mesh.positions[mesh.indices[t + 2]];
            const glm::vec3 face = glm::cross(b - a, c - a);
            REQUIRE(glm::length(face) > 0.0f);
            if (n >= 8) {  // coarser, the faces at the spout's curled tip turn too far
                for (int k = 0; k < 3; ++k) REQUIRE(glm::dot(face, mesh.normals[mesh.indices[t + size_t(k)]]) > 0.0f);
            }
        }
    }
}

TEST_CASE("teapot: normals point out of the pot") {
    // A point a little along an outward normal, looking further along it, sees an even number of
    // surfaces. The parts interpenetrate (the handle's and spout's ends sit inside the body), so
    // each is tested on its own: the body closed by its lid, the handle, the spout. The gap between
    // lid and rim, the tubes' open ends and the curled spout tip let a few rays slip through.
    std::vector<TeapotPart> parts;
    const Primitive mesh = tessellate_teapot(6, &parts);
    REQUIRE(parts.size() == mesh.triangle_count());
    for (TeapotPart part : {TeapotPart::Body, TeapotPart::Handle, TeapotPart::Spout}) {
        CAPTURE(int(part));
        Primitive piece;
        piece.positions = mesh.positions;
        std::vector<bool> used(mesh.positions.size(), false);
        for (size_t t = 0; t < parts.size(); ++t) {
            const bool body = parts[t] == TeapotPart::Body || parts[t] == TeapotPart::Lid;
            if (part == TeapotPart::Body ? !body : parts[t] != part) continue;
            for (int k = 0; k < 3; ++k) {
                piece.indices.push_back(mesh.indices[3 * t + size_t(k)]);
                used[mesh.indices[3 * t + size_t(k)]] = true;
            }
        }
        int tested = 0, outward = 0;
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            if (!used[v]) continue;
            const glm::vec3 dir = glm::normalize(mesh.normals[v] + glm::vec3(0.0123f, 0.0311f, 0.0207f));
            tested++;
            if (test::ray_crossings(piece, mesh.positions[v] + 1e-3f * mesh.normals[v], dir) % 2 == 0) outward++;
        }
        CHECK(double(outward) / double(tested) > 0.9);  // one flipped patch fails a quarter of a tube
    }
    // The poles: straight up at the lid's knob, straight down at the bottom.
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const glm::vec3 p = mesh.positions[v];
        if (glm::distance(p, glm::vec3(0, 3.15f, 0)) < 1e-5f) CHECK(mesh.normals[v].y > 0.9999f);
        if (glm::distance(p, glm::vec3(0, 0, 0)) < 1e-5f) CHECK(mesh.normals[v].y < -0.9999f);
    }
}

TEST_CASE("teapot: the known bounding box and mirror symmetry") {
    const Primitive mesh = tessellate_teapot(16);
    CHECK(mesh.bounds.min.x == doctest::Approx(-3.0).epsilon(1e-4));
    CHECK(mesh.bounds.max.x == doctest::Approx(3.434).epsilon(1e-3));
    CHECK(mesh.bounds.min.y == doctest::Approx(0.0).epsilon(1e-6));
    CHECK(mesh.bounds.max.y == doctest::Approx(3.15).epsilon(1e-4));
    CHECK(mesh.bounds.min.z == doctest::Approx(-2.0).epsilon(1e-4));
    CHECK(mesh.bounds.max.z == doctest::Approx(2.0).epsilon(1e-4));
    const Primitive coarse = tessellate_teapot(4);
    for (const glm::vec3& p : coarse.positions) {
        const glm::vec3 m(p.x, p.y, -p.z);
        float best = INFINITY;
        for (const glm::vec3& q : coarse.positions) best = std::min(best, glm::distance(m, q));
        REQUIRE(best < 1e-5f);
    }
}

TEST_CASE("teapot: tessellation timing") {
    for (int n : {8, 16, 32}) {
        const auto t0 = std::chrono::steady_clock::now();
        const Primitive mesh = tessellate_teapot(n);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::printf("[timing] tessellate_teapot(%d): %zu vertices, %zu triangles, %.2f ms\n", n, mesh.positions.size(),
                    mesh.triangle_count(), ms);
        CHECK(mesh.triangle_count() == size_t(64 * n * n - 8 * n));
    }
}

}  // namespace
}  // namespace nlbt
