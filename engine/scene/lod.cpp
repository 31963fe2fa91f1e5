// LOD chains by meshoptimizer's edge-collapse simplifier, and the per-(beam, object) choice of a level.
#include "scene/lod.hpp"

#include "core/triangle_grid.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

namespace nlbt {

namespace {

// The largest distance from a vertex of the full mesh to the level's surface: the level's error. Meshoptimizer's
// own figure is an estimate from its quadrics, which the measured deviation exceeds by up to half again on the
// teapot; this one is measured.
float vertex_deviation(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& level) {
    if (level.size() < 3 || positions.empty()) return 0.0f;
    const TriangleGrid grid(positions, level, positions);
    float worst = 0.0f;
    for (const glm::vec3& p : positions) worst = std::max(worst, grid.nearest(p).distance);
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
