// The photon reference of caustics (ReferenceOptions::caustics): the first directional light's photons traced through
// one refractor onto what lies behind it, splatted into shared/caustics.glsl's map.
#include "reference/tracer_impl.hpp"
#include "render/shading_data.hpp"

#include "shared/glsl_cpp.h"
#include "shared/shading.glsl"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

namespace nlbt::reference {

namespace {

// A deterministic jitter in [0, 1) per photon (an integer hash), so the map does not depend on the thread count.
float jitter(uint32_t a, uint32_t b) {
    uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    h *= 0x297A2D39u;
    h ^= h >> 15;
    return float(h >> 8) * (1.0f / 16777216.0f);
}

void splat(const glsl::CausticView& v, std::vector<float>& map, glm::vec3 p, float e) {
    const glsl::CausticTaps t = glsl::caustic_taps(v, p, 0);
    for (int i = 0; i < 4; ++i)
        if (t.index[i] >= 0) map[size_t(t.index[i])] += e * t.weight[i];
}

}  // namespace

float caustic_gather(const CausticMap& map, glm::vec3 p) {
    const glsl::CausticView& v = map.view;
    if (v.light.w == 0.0f || map.values.empty()) return 0.0f;
    float sum = 0.0f;
    for (int ds = -1; ds <= 1; ++ds) {
        const glsl::CausticTaps t = glsl::caustic_taps(v, p, ds);
        for (int i = 0; i < 4; ++i)
            if (t.index[i] >= 0) sum += t.weight[i] * float(map.values[size_t(t.index[i])]);
    }
    return sum / NLBT_CAUSTIC_SCALE;
}

const CausticMap& ReferenceTracer::caustic_map() const {
    return impl_->caustics;
}

void ReferenceTracer::Impl::trace_caustics(const SceneFrame& frame) {
    const auto t0 = std::chrono::steady_clock::now();
    caustics = CausticMap{};
    std::vector<Aabb> interfaces;
    for (const GeometryRecord& g : geometries) {
        if (g.kind != SurfaceKind::Refractor) continue;
        Aabb b;
        for (size_t i = 0; i + 1 < g.positions.size(); ++i) b.extend(g.positions[i]);  // the last one is padding
        interfaces.push_back(b);
    }
    const glsl::CausticView view =
        fit_caustic_view(frame, first_directional, interfaces, options.caustic_map_side, options.caustic_slabs);
    caustics.view = view;
    if (view.light.w == 0.0f) return;
    const int side = int(view.params.x), per = options.caustic_photons;
    const glm::mat4 to_world = glm::inverse(view.matrix);
    const glm::vec3 w(view.light);
    // Photons start above everything the light can meet: before the frame's bounds along the light.
    float start = 0.0f;
    for (int c = 0; c < 8; ++c) start = std::min(start, glsl::caustic_coord(view, frame.bounds.corner(c)).z);
    start -= 1.0f;
    const float photon_power = 1.0f / float(per * per);  // of a texel's light-plane area
    const int n = side * per;
    const size_t entries = size_t(side) * size_t(side) * size_t(view.params.y);
    const int threads = std::max(1, std::min<int>(int(std::thread::hardware_concurrency()), 8));
    std::vector<std::vector<float>> maps(size_t(threads), std::vector<float>(entries, 0.0f));
    std::vector<uint64_t> refracted(size_t(threads), 0), landed(size_t(threads), 0);
    std::vector<double> power(size_t(threads), 0.0);
    auto work = [&](int t) {
        for (int j = t; j < n; j += threads)
            for (int i = 0; i < n; ++i) {
                // The photon's place in the light plane (map clip coordinates), jittered in its cell.
                const float x = (float(i) + jitter(uint32_t(i), uint32_t(j))) / float(n) * 2.0f - 1.0f;
                const float y = (float(j) + jitter(uint32_t(j) + 7919u, uint32_t(i))) / float(n) * 2.0f - 1.0f;
                const glm::vec4 o = to_world * glm::vec4(x, y, start, 1.0f);
                const Ray ray{glm::vec3(o) / o.w, w, 0.0f, std::numeric_limits<float>::infinity()};
                const std::optional<RayHit> hit = intersect(ray, RTC_INVALID_GEOMETRY_ID, RTC_INVALID_GEOMETRY_ID);
                if (!hit || hit->kind != SurfaceKind::Refractor || !hit->front_face) continue;  // direct light or none
                const unsigned geometry = geometry_of_draw[size_t(hit->draw)];
                const float ior = geometries[geometry].material->ior;
                const Bounce b = specular_bounce(*hit, w, ior);
                if (b.total_internal_reflection) continue;
                const float transmitted =
                    options.fresnel ? 1.0f - glsl::fresnel_schlick(-glm::dot(w, hit->shading_normal), 1.0f, ior) : 1.0f;
                ++refracted[size_t(t)];
                const std::optional<RayHit> behind =
                    intersect(Ray{hit->position, b.direction, epsilon, std::numeric_limits<float>::infinity()},
                              geometry, hit->triangle);
                if (!behind || behind->kind == SurfaceKind::Mirror || behind->kind == SurfaceKind::Refractor) continue;
                const glm::vec3 c = glsl::caustic_coord(view, behind->position);
                if (c.z < 0.0f || c.z >= view.params.y) continue;
                ++landed[size_t(t)];
                power[size_t(t)] += double(photon_power * transmitted);
                splat(view, maps[size_t(t)], behind->position, photon_power * transmitted);
            }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (std::thread& th : pool) th.join();
    caustics.values.assign(entries, 0u);
    for (size_t e = 0; e < entries; ++e) {
        double sum = 0.0;
        for (const std::vector<float>& m : maps) sum += double(m[e]);
        caustics.values[e] = uint32_t(std::min(4.0e9, std::round(sum * double(NLBT_CAUSTIC_SCALE))));
    }
    caustics.photons = uint64_t(n) * uint64_t(n);
    for (int t = 0; t < threads; ++t) {
        caustics.refracted += refracted[size_t(t)];
        caustics.landed += landed[size_t(t)];
        caustics.splatted += power[size_t(t)];
    }
    caustics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace nlbt::reference
