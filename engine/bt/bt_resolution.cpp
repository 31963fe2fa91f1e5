// BT resolution from a normal-error bound: measure, then search the count.
#include "bt/bt_resolution.hpp"

#include "bt/weld.hpp"
#include "shared/beam_prepare.glsl"
#include "shared/glsl_cpp.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

namespace nlbt {

namespace {

struct Sample {
    float degrees, weight;
};

BtError summarize(std::vector<Sample>& samples) {
    BtError out;
    if (samples.empty()) return out;
    double total = 0.0, weighted = 0.0;
    for (const Sample& s : samples) {
        total += s.weight;
        weighted += double(s.weight) * s.degrees;
        out.max_degrees = std::max(out.max_degrees, s.degrees);
    }
    out.mean_degrees = float(weighted / total);
    std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.degrees < b.degrees; });
    double acc = 0.0;
    out.quantile_degrees = samples.back().degrees;
    for (const Sample& s : samples) {
        acc += s.weight;
        if (acc >= BtError::kQuantile * total) {
            out.quantile_degrees = s.degrees;
            break;
        }
    }
    return out;
}

float angle_degrees(glm::vec3 a, glm::vec3 b) {
    if (!(glm::dot(a, a) > 1e-12f) || !(glm::dot(b, b) > 1e-12f)) return 180.0f;  // no direction (or NaN): worst
    return glm::degrees(std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f)));
}

}  // namespace

BtMeshError measure_bt_error(const Primitive& fine, const BtMesh& bt, const FineToBtMap& map) {
    BtMeshError out;
    const size_t n = fine.positions.size();
    if (n == 0 || map.vertices.size() != n || fine.normals.size() != n) return out;

    // The smooth fine normal per position (split normals at a crease averaged, as build_bt_mesh does).
    const Welded welded = weld_positions(fine.positions, 1e-6f * bounds_diagonal(fine.positions));
    std::vector<glm::vec3> smooth(welded.first.size(), glm::vec3(0.0f));
    for (size_t v = 0; v < n; ++v) smooth[welded.of_vertex[v]] += fine.normals[v];

    // A third of each triangle's area to its corners.
    std::vector<float> weight(n, 0.0f);
    for (size_t t = 0; t + 2 < fine.indices.size(); t += 3) {
        const uint32_t a = fine.indices[t], b = fine.indices[t + 1], c = fine.indices[t + 2];
        const float area = 0.5f * glm::length(glm::cross(fine.positions[b] - fine.positions[a],
                                                         fine.positions[c] - fine.positions[a]));
        weight[a] += area / 3.0f;
        weight[b] += area / 3.0f;
        weight[c] += area / 3.0f;
    }

    // Incident directions about the fine normal, cosine-weighted over the hemisphere (what a random view sees
    // of each bit of surface): the centres of four equal-area rings of the unit disk lifted onto the
    // hemisphere, six azimuths each (staggered ring to ring), equal weights.
    constexpr int kRings = 4, kAzimuths = 6;
    const float min_sin = glsl::beam_clamp_sin(0);

    std::vector<Sample> normal_samples, reflection_samples;
    normal_samples.reserve(n);
    reflection_samples.reserve(n * kRings * kAzimuths);
    for (size_t v = 0; v < n; ++v) {
        const BtLocation& at = map.vertices[v];
        const glm::vec3 s = smooth[welded.of_vertex[v]];
        if (at.triangle < 0 || weight[v] <= 0.0f || glm::dot(s, s) < 1e-12f) continue;
        const glm::vec3 nf = glm::normalize(s);
        glm::vec3 corner[3], normal[3];
        for (int k = 0; k < 3; ++k) {
            const uint32_t i = bt.indices[3 * size_t(at.triangle) + size_t(k)];
            corner[k] = bt.positions[i];
            normal[k] = glm::normalize(bt.normals[i]);
        }
        const glm::vec3 blended = at.bary[0] * normal[0] + at.bary[1] * normal[1] + at.bary[2] * normal[2];
        if (glm::dot(blended, blended) < 1e-12f) continue;
        normal_samples.push_back({angle_degrees(blended, nf), weight[v]});

        // A tangent frame about the fine normal.
        const glm::vec3 t0 = glm::normalize(std::abs(nf.x) < 0.9f ? glm::cross(nf, glm::vec3(1, 0, 0))
                                                                  : glm::cross(nf, glm::vec3(0, 1, 0)));
        const glm::vec3 t1 = glm::cross(nf, t0);
        glm::vec3 nb = glm::cross(corner[1] - corner[0], corner[2] - corner[0]);
        nb = glm::dot(nb, nb) > 0.0f ? glm::normalize(nb) : nf;
        const float w = weight[v] / float(kRings * kAzimuths);
        for (int ring = 0; ring < kRings; ++ring) {
            const float radius = std::sqrt((float(ring) + 0.5f) / float(kRings));
            for (int azimuth = 0; azimuth < kAzimuths; ++azimuth) {
                const float phi = 6.2831853f * (float(azimuth) + 0.5f * float(ring & 1)) / float(kAzimuths);
                const glm::vec3 towards =
                    std::sqrt(1.0f - radius * radius) * nf + radius * (std::cos(phi) * t0 + std::sin(phi) * t1);
                const glm::vec3 d = -towards;  // the incident direction
                const glm::vec3 exact = glm::reflect(d, nf);
                glm::vec3 r[3];
                for (int k = 0; k < 3; ++k) r[k] = glm::reflect(d, normal[k]);
                // beam_prepare's base plane points to the side the directions leave to.
                const glm::vec3 side = glm::dot(r[0] + r[1] + r[2], nb) < 0.0f ? -nb : nb;
                glm::vec3 beam(0.0f);
                for (int k = 0; k < 3; ++k) beam += at.bary[k] * glsl::beam_clamp_direction(r[k], side, min_sin);
                const float error = glm::dot(beam, beam) < 1e-12f ? 180.0f : angle_degrees(beam, exact);
                reflection_samples.push_back({error, w});
            }
        }
    }
    out.normal = summarize(normal_samples);
    out.reflection = summarize(reflection_samples);
    return out;
}

Result<BtResolution> build_bt_mesh_for_error(const Primitive& fine, const BtResolutionOptions& options) {
    if (!(options.max_error_degrees > 0.0f) || !std::isfinite(options.max_error_degrees))
        return Error::invalid("BT error bound " + std::to_string(options.max_error_degrees) +
                              " degrees: must be above 0");
    if (options.min_triangles < 1 || options.max_triangles < options.min_triangles)
        return Error::invalid("BT triangle range " + std::to_string(options.min_triangles) + ".." +
                              std::to_string(options.max_triangles) + ": must be 1 <= min <= max");
    const int fine_count = int(fine.triangle_count());
    if (fine_count == 0) return Error::invalid("the fine mesh has no triangles");

    // The fine mesh is its own BT mesh when it is coarse enough.
    const auto own = [&]() -> Result<BtResolution> {
        BtResolution r;
        r.target = fine_count;
        r.mesh = bt_mesh_from_procedural(fine);
        auto map = map_fine_to_bt(fine, r.mesh);
        if (!map) return map.error();
        r.map = std::move(map).value();
        r.error = measure_bt_error(fine, r.mesh, r.map);
        r.bound_met = r.error.reflection.quantile_degrees <= options.max_error_degrees;
        r.builds = 1;
        return r;
    };
    if (fine_count <= options.min_triangles) return own();

    // The ladder of counts, rising by 2^(1/4) from min_triangles to the cap; the top rung is the fine mesh
    // itself where the cap allows it.
    const int cap = std::min(options.max_triangles, fine_count);
    std::vector<int> counts;
    for (double c = options.min_triangles; int(c) < cap; c *= 1.189207115)
        if (counts.empty() || int(c) > counts.back()) counts.push_back(int(c));
    counts.push_back(cap);
    const bool top_is_fine = cap == fine_count;
    std::vector<int> decimated(counts.begin(), counts.end() - (top_is_fine ? 1 : 0));
    std::reverse(decimated.begin(), decimated.end());
    std::vector<BtMesh> meshes;
    if (!decimated.empty()) {
        auto ladder = build_bt_mesh_ladder(fine, decimated, options.mesh);
        if (!ladder) return ladder.error();
        meshes = std::move(ladder).value();
        std::reverse(meshes.begin(), meshes.end());  // rising, as counts
        // Rungs below what the decimation reaches are dropped.
        counts.erase(counts.begin(), counts.begin() + std::ptrdiff_t(decimated.size() - meshes.size()));
    }

    int builds = 0;
    std::vector<std::optional<BtResolution>> tried(counts.size());
    const auto attempt = [&](size_t i) -> Status {
        if (tried[i]) return ok();
        if (i == meshes.size()) {  // the fine mesh itself
            auto r = own();
            if (!r) return r.error();
            tried[i] = std::move(r).value();
        } else {
            BtResolution r;
            r.target = counts[i];
            r.mesh = meshes[i];
            auto map = map_fine_to_bt(fine, r.mesh);
            if (!map) return map.error();
            r.map = std::move(map).value();
            r.error = measure_bt_error(fine, r.mesh, r.map);
            r.bound_met = r.error.reflection.quantile_degrees <= options.max_error_degrees;
            tried[i] = std::move(r);
        }
        ++builds;
        return ok();
    };
    // Bisection for the lowest rung that meets the bound (the error falls with the count, nearly: the result
    // is a rung that meets it with the rung below it failing).
    size_t lo = 0, hi = counts.size() - 1;
    NLBT_TRY(attempt(hi));
    if (tried[hi]->bound_met) {
        while (lo < hi) {
            const size_t mid = lo + (hi - lo) / 2;
            NLBT_TRY(attempt(mid));
            if (tried[mid]->bound_met)
                hi = mid;
            else
                lo = mid + 1;
        }
    }
    BtResolution result = std::move(*tried[hi]);
    result.builds = builds;
    return result;
}

}  // namespace nlbt
