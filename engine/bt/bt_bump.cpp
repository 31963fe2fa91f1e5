// Corner texture frames and per-triangle perturbation angles of a bump-mapped mirror's BT mesh.
#include "bt/bt_bump.hpp"

#include "bt/weld.hpp"
#include "scene/normal_map.hpp"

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

// Whether the triangle a, b, c meets the closed box [lo, hi] (separating axes: the box's and the edges' normals).
bool meets_box(glm::vec2 a, glm::vec2 b, glm::vec2 c, glm::vec2 lo, glm::vec2 hi) {
    if (std::max({a.x, b.x, c.x}) < lo.x || std::min({a.x, b.x, c.x}) > hi.x) return false;
    if (std::max({a.y, b.y, c.y}) < lo.y || std::min({a.y, b.y, c.y}) > hi.y) return false;
    const glm::vec2 p[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
        const glm::vec2 e0 = p[k], e1 = p[(k + 1) % 3], other = p[(k + 2) % 3];
        const glm::vec2 n(e0.y - e1.y, e1.x - e0.x);
        if (n.x == 0.0f && n.y == 0.0f) continue;
        const float edge = glm::dot(n, e0), side = glm::dot(n, other) - edge;
        const float b0 = glm::dot(n, lo) - edge, b1 = glm::dot(n, glm::vec2(hi.x, lo.y)) - edge,
                    b2 = glm::dot(n, glm::vec2(lo.x, hi.y)) - edge, b3 = glm::dot(n, hi) - edge;
        // The box lies wholly on the side of the edge's line away from the triangle.
        if (side > 0.0f && std::max({b0, b1, b2, b3}) < 0.0f) return false;
        if (side < 0.0f && std::min({b0, b1, b2, b3}) > 0.0f) return false;
    }
    return true;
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

    // Tilt of every texel (after the scale), and per row its largest.
    const int w = map.width, h = map.height;
    std::vector<float> tilt(size_t(w) * size_t(h));
    std::vector<float> row_max(size_t(h), 0.0f);
    float all_max = 0.0f;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float t = texel_tilt(map, x, y, scale);
            tilt[size_t(y) * size_t(w) + size_t(x)] = t;
            row_max[size_t(y)] = std::max(row_max[size_t(y)], t);
            all_max = std::max(all_max, t);
        }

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

        // The texels a bilinear lookup inside the UV triangle reads: point p (texel-centre units) reads the 2x2 block
        // from floor(p), so texel (i, j) is read only if the triangle meets [i - 1, i + 1] x [j - 1, j + 1].
        glm::vec2 q[3];
        for (int k = 0; k < 3; ++k) q[k] = chosen[k].uv * glm::vec2(float(w), float(h)) - 0.5f;
        const float lo_x = std::min({q[0].x, q[1].x, q[2].x}), hi_x = std::max({q[0].x, q[1].x, q[2].x});
        const float lo_y = std::min({q[0].y, q[1].y, q[2].y}), hi_y = std::max({q[0].y, q[1].y, q[2].y});
        float worst = 0.0f;
        if (!(hi_x - lo_x < float(w)) || !(hi_y - lo_y < float(h)) || !std::isfinite(lo_x + hi_x + lo_y + hi_y)) {
            worst = all_max;  // the footprint spans a whole period (or is not finite): every texel may be read
        } else {
            const int i0 = int(std::floor(lo_x)), i1 = int(std::floor(hi_x)) + 1;
            const int j0 = int(std::floor(lo_y)), j1 = int(std::floor(hi_y)) + 1;
            for (int j = j0; j <= j1; ++j) {
                const int jj = wrap_texel(j, h, texture.wrap_t);
                if (row_max[size_t(jj)] <= worst) continue;
                for (int i = i0; i <= i1; ++i) {
                    const int ii = wrap_texel(i, w, texture.wrap_s);
                    const float a = tilt[size_t(jj) * size_t(w) + size_t(ii)];
                    if (a <= worst) continue;
                    if (meets_box(q[0], q[1], q[2], glm::vec2(float(i - 1), float(j - 1)),
                                  glm::vec2(float(i + 1), float(j + 1))))
                        worst = a;
                }
            }
        }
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
