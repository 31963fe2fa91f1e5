// LOD chains by meshoptimizer's edge-collapse simplifier, and the per-(beam, object) choice of a level.
#include "scene/lod.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

namespace nlbt {

namespace {

// Distance from p to the triangle abc (the closest point by its Voronoi regions).
float point_triangle_distance(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return glm::length(ap);
    const glm::vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return glm::length(bp);
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
    const glm::vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return glm::length(cp);
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && d4 - d3 >= 0.0f && d5 - d6 >= 0.0f)
        return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
    const float denom = 1.0f / (va + vb + vc);
    return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

// The largest distance from a vertex of the full mesh to the level's surface: the level's error. Meshoptimizer's
// own figure is an estimate from its quadrics, which the measured deviation exceeds by up to half again on the
// teapot; this one is measured, through a uniform grid of the level's triangles searched in growing shells.
float vertex_deviation(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& level) {
    const size_t triangles = level.size() / 3;
    if (triangles == 0 || positions.empty()) return 0.0f;
    Aabb box;
    for (const glm::vec3& p : positions) box.extend(p);
    const glm::vec3 extent = glm::max(box.max - box.min, glm::vec3(1e-6f));
    const float cell = std::max({extent.x, extent.y, extent.z}) / std::max(1.0f, std::cbrt(float(triangles)));
    const glm::ivec3 n = glm::clamp(glm::ivec3(glm::ceil(extent / cell)), glm::ivec3(1), glm::ivec3(256));
    auto cell_of = [&](glm::vec3 p) {
        return glm::clamp(glm::ivec3(glm::floor((p - box.min) / cell)), glm::ivec3(0), n - 1);
    };
    auto flat = [&](glm::ivec3 c) { return size_t(c.x) + size_t(n.x) * (size_t(c.y) + size_t(n.y) * size_t(c.z)); };
    std::vector<std::vector<uint32_t>> grid(size_t(n.x) * size_t(n.y) * size_t(n.z));
    for (uint32_t t = 0; t < triangles; ++t) {
        const glm::vec3 a = positions[level[3 * t]], b = positions[level[3 * t + 1]], c = positions[level[3 * t + 2]];
        const glm::ivec3 lo = cell_of(glm::min(a, glm::min(b, c))), hi = cell_of(glm::max(a, glm::max(b, c)));
        for (int z = lo.z; z <= hi.z; ++z)
            for (int y = lo.y; y <= hi.y; ++y)
                for (int x = lo.x; x <= hi.x; ++x) grid[flat({x, y, z})].push_back(t);
    }
    const int max_ring = std::max({n.x, n.y, n.z});
    float worst = 0.0f;
    for (const glm::vec3& p : positions) {
        const glm::ivec3 c = cell_of(p);
        float best = INFINITY;
        for (int k = 0; k <= max_ring; ++k) {
            // The cells of ring k (Chebyshev distance k from c); past it, every triangle lies ≥ k cells away.
            for (int z = c.z - k; z <= c.z + k; ++z)
                for (int y = c.y - k; y <= c.y + k; ++y)
                    for (int x = c.x - k; x <= c.x + k; ++x) {
                        if (std::max({std::abs(x - c.x), std::abs(y - c.y), std::abs(z - c.z)}) != k) continue;
                        if (x < 0 || y < 0 || z < 0 || x >= n.x || y >= n.y || z >= n.z) continue;
                        for (uint32_t t : grid[flat({x, y, z})])
                            best = std::min(best, point_triangle_distance(p, positions[level[3 * t]],
                                                                          positions[level[3 * t + 1]],
                                                                          positions[level[3 * t + 2]]));
                    }
            if (best <= float(k) * cell) break;
        }
        worst = std::max(worst, best);
    }
    return worst;
}

}  // namespace

LodChain build_lod_chain(const Primitive& prim, const LodOptions& options) {
    LodChain chain;
    chain.levels.push_back({prim.indices, 0.0f});
    if (prim.positions.empty() || prim.indices.size() < 6) return chain;
    const float* positions = &prim.positions[0].x;
    const size_t vertex_count = prim.positions.size();
    const float scale = meshopt_simplifyScale(positions, vertex_count, sizeof(glm::vec3));
    std::vector<uint32_t> out(prim.indices.size());
    float previous_error = 0.0f;
    while (int(chain.levels.size()) < options.max_levels) {
        const size_t previous = chain.levels.back().indices.size();
        const size_t target = size_t(double(previous) * double(options.ratio)) / 3 * 3;
        if (target / 3 < options.min_triangles) break;
        // Every level from the full mesh, so its error is measured against the full surface, not the level before.
        // target_error 1 (the whole extent): the triangle count alone stops the simplifier.
        float relative = 0.0f;
        const size_t n = meshopt_simplify(out.data(), prim.indices.data(), prim.indices.size(), positions, vertex_count,
                                          sizeof(glm::vec3), target, 1.0f, 0, &relative);
        if (n == 0 || n > previous - previous / 10) break;
        LodLevel level;
        level.indices.assign(out.begin(), out.begin() + std::ptrdiff_t(n));
        level.error = std::max({previous_error, relative * scale, vertex_deviation(prim.positions, level.indices)});
        previous_error = level.error;
        chain.levels.push_back(std::move(level));
    }
    return chain;
}

int select_lod(const LodChain& chain, float world_scale, float texels_per_unit, float max_error_px) {
    if (!(texels_per_unit > 0.0f) || !std::isfinite(texels_per_unit) || !std::isfinite(world_scale)) return 0;
    int chosen = 0;
    for (size_t l = 1; l < chain.levels.size(); ++l) {
        if (chain.levels[l].error * world_scale * texels_per_unit > max_error_px) break;
        chosen = int(l);
    }
    return chosen;
}

float max_scale(const glm::mat4& world) {
    // The largest singular value of the upper 3×3: the square root of the largest eigenvalue of MᵀM, by the
    // closed form for symmetric 3×3 matrices.
    const glm::mat3 m(world);
    const glm::mat3 a = glm::transpose(m) * m;
    const double p1 = double(a[0][1]) * a[0][1] + double(a[0][2]) * a[0][2] + double(a[1][2]) * a[1][2];
    const double q = (double(a[0][0]) + a[1][1] + a[2][2]) / 3.0;
    double largest;
    if (p1 <= 1e-30 * (q * q + 1e-30)) {
        largest = std::max({double(a[0][0]), double(a[1][1]), double(a[2][2])});
    } else {
        const double d0 = a[0][0] - q, d1 = a[1][1] - q, d2 = a[2][2] - q;
        const double p = std::sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1) / 6.0);
        // B = (A - qI) / p; r = det(B) / 2, clamped to [-1, 1] against rounding.
        const double b00 = d0 / p, b11 = d1 / p, b22 = d2 / p;
        const double b01 = a[0][1] / p, b02 = a[0][2] / p, b12 = a[1][2] / p;
        const double det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
        const double r = std::clamp(det / 2.0, -1.0, 1.0);
        largest = q + 2.0 * p * std::cos(std::acos(r) / 3.0);
    }
    return float(std::sqrt(std::max(largest, 0.0)));
}

}  // namespace nlbt
