// Tessellation of the Newell teapot's Bézier patches (data: third_party/newell_teapot).
#include "scenes/teapot.hpp"

#include <cassert>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace nlbt {
namespace {

constexpr int kPatchIndices[32 * 16] = {
#include "newell_teapot/patches.inc"
};
constexpr double kControlPoints[] = {
#include "newell_teapot/vertices.inc"
};

// Patch order of the data file: rim, upper body, lower body (4 each), handle, spout, lid top,
// lid lower (4 each), bottom (4).
TeapotPart part_of_patch(int patch) {
    if (patch < 12) return TeapotPart::Body;
    if (patch < 16) return TeapotPart::Handle;
    if (patch < 20) return TeapotPart::Spout;
    if (patch < 28) return TeapotPart::Lid;
    return TeapotPart::Body;
}

void bernstein(double t, double b[4], double db[4]) {
    const double s = 1.0 - t;
    b[0] = s * s * s;
    b[1] = 3.0 * t * s * s;
    b[2] = 3.0 * t * t * s;
    b[3] = t * t * t;
    db[0] = -3.0 * s * s;
    db[1] = 3.0 * s * s - 6.0 * t * s;
    db[2] = 6.0 * t * s - 3.0 * t * t;
    db[3] = 3.0 * t * t;
}

struct SurfacePoint {
    glm::dvec3 position;
    glm::dvec3 du, dv;
};

SurfacePoint evaluate(const TeapotPatch& patch, double u, double v) {
    double bu[4], dbu[4], bv[4], dbv[4];
    bernstein(u, bu, dbu);
    bernstein(v, bv, dbv);
    SurfacePoint s{glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            const glm::dvec3 p(patch.points[size_t(i * 4 + j)]);
            s.position += bv[i] * bu[j] * p;
            s.du += bv[i] * dbu[j] * p;
            s.dv += dbv[i] * bu[j] * p;
        }
    }
    return s;
}

// At the poles a whole row of control points coincides, dP/du is zero and the cross product says
// nothing; a point a hair towards the patch's middle has a well-defined normal that tends to the
// pole's as the offset shrinks.
glm::dvec3 outward_normal(const TeapotPatch& patch, double u, double v) {
    SurfacePoint s = evaluate(patch, u, v);
    glm::dvec3 n = glm::cross(s.du, s.dv);
    if (glm::length(n) < 1e-9) {
        constexpr double kNudge = 1e-4;
        s = evaluate(patch, u + (u < 0.5 ? kNudge : -kNudge), v + (v < 0.5 ? kNudge : -kNudge));
        n = glm::cross(s.du, s.dv);
    }
    return glm::normalize(n);
}

// Welds points of one part closer than kWeld (the data's shared borders evaluate to within
// rounding of each other) by hashing them into cells of that size and checking the neighbours.
class Welder {
public:
    uint32_t find_or_add(int part, const glm::dvec3& p) {
        const glm::ivec3 cell = glm::ivec3(glm::floor(p / kWeld));
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto range = cells_.equal_range(key(part, cell + glm::ivec3(dx, dy, dz)));
                    for (auto it = range.first; it != range.second; ++it)
                        if (glm::distance(points_[it->second], p) < kWeld) return it->second;
                }
        const uint32_t index = uint32_t(points_.size());
        points_.push_back(p);
        cells_.emplace(key(part, cell), index);
        return index;
    }
    const std::vector<glm::dvec3>& points() const { return points_; }

private:
    static constexpr double kWeld = 1e-7;
    static uint64_t key(int part, glm::ivec3 c) {
        // A hash, not an identity: two cells sharing a key only cost a distance check.
        return (uint64_t(part) << 60) ^ (uint64_t(uint32_t(c.x)) * 73856093u) ^ (uint64_t(uint32_t(c.y)) << 21) ^
               (uint64_t(uint32_t(c.z)) << 40);
    }
    std::vector<glm::dvec3> points_;
    std::unordered_multimap<uint64_t, uint32_t> cells_;
};

}  // namespace

const std::array<TeapotPatch, 32>& teapot_patches() {
    static const std::array<TeapotPatch, 32> patches = [] {
        std::array<TeapotPatch, 32> out{};
        for (int p = 0; p < 32; ++p) {
            out[size_t(p)].part = part_of_patch(p);
            for (int k = 0; k < 16; ++k) {
                const double* c = &kControlPoints[size_t(kPatchIndices[p * 16 + k] - 1) * 3];
                // z up -> y up, keeping the frame right-handed: (x, y, z) -> (x, z, -y).
                out[size_t(p)].points[size_t(k)] = glm::vec3(float(c[0]), float(c[2]), float(-c[1]));
            }
        }
        return out;
    }();
    return patches;
}

Primitive tessellate_teapot(int segments_per_patch, std::vector<TeapotPart>* triangle_parts) {
    assert(segments_per_patch >= 2);
    if (triangle_parts) triangle_parts->clear();
    const int n = segments_per_patch;
    Welder welder;
    std::vector<glm::dvec3> normal_sum;
    std::vector<uint32_t> indices;
    std::vector<uint32_t> grid(size_t(n + 1) * size_t(n + 1));
    for (const TeapotPatch& patch : teapot_patches()) {
        for (int i = 0; i <= n; ++i) {
            for (int j = 0; j <= n; ++j) {
                const double u = double(j) / n, v = double(i) / n;
                const uint32_t index = welder.find_or_add(int(patch.part), evaluate(patch, u, v).position);
                if (index == normal_sum.size()) normal_sum.emplace_back(0.0);
                normal_sum[index] += outward_normal(patch, u, v);
                grid[size_t(i) * size_t(n + 1) + size_t(j)] = index;
            }
        }
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                const auto at = [&](int r, int c) { return grid[size_t(r) * size_t(n + 1) + size_t(c)]; };
                const uint32_t a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
                // (a, b, c) runs along u then v, so it faces along du x dv: outward, counter-clockwise.
                for (const auto& t : {std::array<uint32_t, 3>{a, b, c}, std::array<uint32_t, 3>{a, c, d}}) {
                    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;  // collapsed at a pole
                    indices.insert(indices.end(), t.begin(), t.end());
                    if (triangle_parts) triangle_parts->push_back(patch.part);
                }
            }
        }
    }
    Primitive out;
    out.positions.reserve(welder.points().size());
    out.normals.reserve(welder.points().size());
    for (size_t v = 0; v < welder.points().size(); ++v) {
        out.positions.push_back(glm::vec3(welder.points()[v]));
        out.normals.push_back(glm::vec3(glm::normalize(normal_sum[v])));
        out.bounds.extend(out.positions.back());
    }
    out.indices = std::move(indices);
    return out;
}

}  // namespace nlbt
