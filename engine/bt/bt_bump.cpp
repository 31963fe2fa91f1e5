// Corner texture frames and per-triangle perturbation angles of a bump-mapped mirror's BT mesh.
#include "bt/bt_bump.hpp"

#include "bt/weld.hpp"
#include "scene/normal_map.hpp"
#include "shared/bump.glsl"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace nlbt {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kFlatTilt = 0.5f * kPi / 180.0f;

struct Corner {
    glm::vec2 uv{0.0f};
    glm::vec4 tangent{0.0f};
};

// Moves coordinate x by whole periods of the wrap mode to lie as close to `near` as it can.
float shifted(float x, float near, WrapMode mode) {
    if (mode == WrapMode::Repeat) return x + std::round(near - x);
    if (mode == WrapMode::MirroredRepeat) return x + 2.0f * std::round((near - x) * 0.5f);
    return x;
}

// The triangle a, b, c clipped to the box [lo, hi]: the clipped polygon's bounding box, false when nothing is left.
bool clipped_box(const glm::vec2 (&tri)[3], glm::vec2 lo, glm::vec2 hi, glm::vec2& out_lo, glm::vec2& out_hi) {
    std::vector<glm::vec2> poly(tri, tri + 3), next;
    for (int side = 0; side < 4; ++side) {
        const int axis = side / 2;
        const bool upper = side % 2 == 1;
        const float bound = upper ? hi[axis] : lo[axis];
        const auto inside = [&](glm::vec2 p) { return upper ? p[axis] <= bound : p[axis] >= bound; };
        next.clear();
        for (size_t i = 0; i < poly.size(); ++i) {
            const glm::vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
            if (inside(a)) next.push_back(a);
            if (inside(a) != inside(b)) {
                const float t = (bound - a[axis]) / (b[axis] - a[axis]);
                glm::vec2 x = a + t * (b - a);
                x[axis] = bound;
                next.push_back(x);
            }
        }
        poly.swap(next);
        if (poly.empty()) return false;
    }
    out_lo = out_hi = poly[0];
    for (const glm::vec2& p : poly) out_lo = glm::min(out_lo, p), out_hi = glm::max(out_hi, p);
    return true;
}

// Calls visit(v) with vectors v (decoded, scaled, not normalised) whose positive combinations hold every value a
// bilinear lookup inside the UV triangle can return. Inside one cell of four texel centres the lookup is bilinear
// in the position, so over a box it stays within the hull of its values at the box's corners: each cell the
// triangle meets gives the corners of the box around the part of the triangle inside it (grown by 1/64 texel for
// the float texel coordinates). A footprint as wide as the map (or not finite) gives every texel.
template <typename Visit>
void for_footprint(const glm::vec2 uv[3], int w, int h, const SceneTexture& texture, const std::vector<glm::vec3>& raw,
                   Visit&& visit) {
    glm::vec2 q[3];
    for (int k = 0; k < 3; ++k) q[k] = uv[k] * glm::vec2(float(w), float(h)) - 0.5f;
    const float lo_x = std::min({q[0].x, q[1].x, q[2].x}), hi_x = std::max({q[0].x, q[1].x, q[2].x});
    const float lo_y = std::min({q[0].y, q[1].y, q[2].y}), hi_y = std::max({q[0].y, q[1].y, q[2].y});
    if (!(hi_x - lo_x < float(w)) || !(hi_y - lo_y < float(h)) || !std::isfinite(lo_x + hi_x + lo_y + hi_y)) {
        for (const glm::vec3& v : raw) visit(v);
        return;
    }
    constexpr float kGrow = 1.0f / 64.0f;
    const auto fetch = [&](int i, int j) {
        return raw[size_t(wrap_texel(j, h, texture.wrap_t)) * size_t(w) + size_t(wrap_texel(i, w, texture.wrap_s))];
    };
    const int i0 = int(std::floor(lo_x - kGrow)), i1 = int(std::floor(hi_x + kGrow));
    const int j0 = int(std::floor(lo_y - kGrow)), j1 = int(std::floor(hi_y + kGrow));
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            // Cell (i, j): texel centres i, i + 1 by j, j + 1.
            glm::vec2 blo, bhi;
            if (!clipped_box(q, glm::vec2(float(i), float(j)) - kGrow, glm::vec2(float(i + 1), float(j + 1)) + kGrow,
                             blo, bhi))
                continue;
            blo = glm::clamp(blo - kGrow, glm::vec2(float(i), float(j)), glm::vec2(float(i + 1), float(j + 1)));
            bhi = glm::clamp(bhi + kGrow, glm::vec2(float(i), float(j)), glm::vec2(float(i + 1), float(j + 1)));
            const glm::vec3 t00 = fetch(i, j), t10 = fetch(i + 1, j), t01 = fetch(i, j + 1), t11 = fetch(i + 1, j + 1);
            for (float y : {blo.y, bhi.y})
                for (float x : {blo.x, bhi.x}) {
                    const float ax = x - float(i), ay = y - float(j);
                    visit(glm::mix(glm::mix(t00, t10, ax), glm::mix(t01, t11, ax), ay));
                }
        }
}

}  // namespace

Result<BtBump> build_bt_bump(const Primitive& fine, const BtMesh& bt, const SceneImage& map,
                             const SceneTexture& texture, float scale) {
    if (fine.texcoords.size() != fine.positions.size())
        return Error::invalid("bump map: the mirror has no TEXCOORD_0 to place its normal map");
    if (map.width <= 0 || map.height <= 0 || map.rgba.size() != size_t(map.width) * size_t(map.height) * 4)
        return Error::invalid("bump map: the normal map image '" + map.name + "' has no pixels");
    const std::vector<glm::vec4> tangents = primitive_tangents(fine);

    // The fine vertices at each BT vertex: weld the BT vertices (first, so they represent) with the fine ones.
    std::vector<glm::vec3> all = bt.positions;
    all.insert(all.end(), fine.positions.begin(), fine.positions.end());
    const Welded welded = weld_positions(all, 1e-6f * bounds_diagonal(fine.positions));
    std::vector<std::vector<Corner>> copies(bt.positions.size());
    std::vector<int32_t> bt_of_weld(welded.first.size(), -1);
    for (size_t v = 0; v < bt.positions.size(); ++v) bt_of_weld[welded.of_vertex[v]] = int32_t(v);
    for (size_t f = 0; f < fine.positions.size(); ++f) {
        const int32_t v = bt_of_weld[welded.of_vertex[bt.positions.size() + f]];
        if (v < 0) continue;
        const Corner c{fine.texcoords[f], tangents[f]};
        auto& list = copies[size_t(v)];
        if (std::none_of(list.begin(), list.end(), [&](const Corner& o) { return o.uv == c.uv; })) list.push_back(c);
    }
    for (size_t v = 0; v < copies.size(); ++v)
        if (copies[v].empty())
            return Error::invalid("bump map: BT vertex " + std::to_string(v) + " lies on no vertex of the fine mesh");

    const int w = map.width, h = map.height;
    // Every texel decoded and scaled (2 x - 1, x and y times the scale), not normalised: what the filter mixes.
    std::vector<glm::vec3> raw(size_t(w) * size_t(h));
    for (size_t i = 0; i < raw.size(); ++i) {
        const uint8_t* p = &map.rgba[i * 4];
        glm::vec3 v = glm::vec3(p[0], p[1], p[2]) / 255.0f * 2.0f - 1.0f;
        raw[i] = glm::vec3(v.x * scale, v.y * scale, v.z);
    }
    // The direction of one such vector (no length: flat, bump_decode's fallback).

    BtBump out;
    const size_t n = bt.triangle_count();
    out.corner_uv.resize(3 * n);
    out.corner_tangent.resize(3 * n);
    out.delta.resize(n);
    for (size_t t = 0; t < n; ++t) {
        const uint32_t v[3] = {bt.indices[3 * t], bt.indices[3 * t + 1], bt.indices[3 * t + 2]};
        // Among the copies, the corners that lie closest together in UV space.
        float best = std::numeric_limits<float>::infinity();
        Corner chosen[3];
        for (const Corner& c0 : copies[v[0]]) {
            Corner pick[3] = {c0, {}, {}};
            float cost = 0.0f;
            for (int k = 1; k < 3; ++k) {
                float nearest = std::numeric_limits<float>::infinity();
                for (const Corner& c : copies[v[k]]) {
                    const glm::vec2 uv(shifted(c.uv.x, c0.uv.x, texture.wrap_s),
                                       shifted(c.uv.y, c0.uv.y, texture.wrap_t));
                    const float d = glm::length(uv - c0.uv);
                    if (d < nearest) {
                        nearest = d;
                        pick[k] = {uv, c.tangent};
                    }
                }
                cost += nearest;
            }
            if (cost < best) {
                best = cost;
                std::copy(pick, pick + 3, chosen);
            }
        }
        for (int k = 0; k < 3; ++k) {
            out.corner_uv[3 * t + size_t(k)] = chosen[k].uv;
            out.corner_tangent[3 * t + size_t(k)] = chosen[k].tangent;
        }

        const glm::vec2 uv[3] = {chosen[0].uv, chosen[1].uv, chosen[2].uv};
        float worst = 0.0f;
        for_footprint(uv, w, h, texture, raw, [&](glm::vec3 v) { worst = std::max(worst, tangent_tilt(v)); });
        // A footprint of flat texels makes a C0 beam. An 8-bit map cannot say "flat": (128, 128, 255) decodes to a
        // tilt of 0.32°, so tilts up to kFlatTilt count as none (those beams' rays then ignore them: at most 1°).
        const float delta = worst > kFlatTilt ? std::min(2.0f * worst + 1e-4f, kPi) : 0.0f;
        out.delta[t] = delta;
        out.max_delta = std::max(out.max_delta, delta);
        out.flat_triangles += delta == 0.0f ? 1 : 0;
    }
    return out;
}

}  // namespace nlbt
