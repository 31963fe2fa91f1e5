// The fine-surface → BT-mesh map: shell projection, a triangle grid for the search, candidate lists.
#include "bt/fine_mapping.hpp"
#include "core/triangle_grid.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

namespace nlbt {
namespace {

// How far outside its triangle a location lies (0 inside).
float outside(const BtLocation& l) {
    return std::max(0.0f, -std::min({l.bary.x, l.bary.y, l.bary.z}));
}

bool better(const BtLocation& a, const BtLocation& b) {  // is a a better pick than b?
    constexpr float kInside = 1e-6f;
    const float oa = outside(a), ob = outside(b);
    if ((oa <= kInside) != (ob <= kInside)) return oa <= kInside;
    if (oa > kInside) return oa < ob;
    return std::abs(a.height) < std::abs(b.height);
}

struct VertexTriangles {  // CSR: the BT triangles around each BT vertex
    std::vector<uint32_t> offset, items;
    explicit VertexTriangles(const BtMesh& bt) : offset(bt.positions.size() + 1, 0) {
        for (uint32_t v : bt.indices) offset[v + 1]++;
        for (size_t v = 0; v < bt.positions.size(); ++v) offset[v + 1] += offset[v];
        items.resize(bt.indices.size());
        std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
        for (size_t i = 0; i < bt.indices.size(); ++i) items[fill[bt.indices[i]]++] = uint32_t(i / 3);
    }
    // Appends every triangle sharing a vertex with triangle t.
    void around(const BtMesh& bt, uint32_t t, std::vector<uint32_t>& out) const {
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = bt.indices[3 * t + uint32_t(k)];
            out.insert(out.end(), items.begin() + offset[v], items.begin() + offset[v + 1]);
        }
    }
};

void sort_unique(std::vector<uint32_t>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
}

// Outside locations come back clamped into their triangle (and renormalised).
BtLocation clamped(BtLocation l) {
    if (l.triangle >= 0 && outside(l) > 0.0f) {
        l.bary = glm::max(l.bary, glm::vec3(0.0f));
        l.bary /= l.bary.x + l.bary.y + l.bary.z;
    }
    return l;
}

// Barycentrics of point in the triangle raised to height h, (v_i + h n_i).
BtLocation at_height(const glm::dvec3& v0, const glm::dvec3& v1, const glm::dvec3& v2, const glm::dvec3& n0,
                     const glm::dvec3& n1, const glm::dvec3& n2, glm::vec3 point, double h, uint32_t triangle) {
    BtLocation out;
    out.triangle = int32_t(triangle);
    out.height = float(h);
    const glm::dvec3 a = v0 + h * n0, ea = (v1 + h * n1) - a, fa = (v2 + h * n2) - a, x = glm::dvec3(point) - a;
    const double ee = glm::dot(ea, ea), ef = glm::dot(ea, fa), ff = glm::dot(fa, fa);
    const double det = ee * ff - ef * ef;
    if (!(det > 1e-300)) {
        out.bary = glm::vec3(-1.0f);  // the raised triangle degenerates: nothing lands here
        return out;
    }
    const double xe = glm::dot(x, ea), xf = glm::dot(x, fa);
    const double b1 = (xe * ff - xf * ef) / det, b2 = (xf * ee - xe * ef) / det;
    out.bary = glm::vec3(float(1.0 - b1 - b2), float(b1), float(b2));
    return out;
}

}  // namespace

BtLocation project_to_bt_triangle(const BtMesh& bt, uint32_t triangle, glm::vec3 point) {
    const uint32_t* i = &bt.indices[3 * size_t(triangle)];
    const glm::dvec3 v0(bt.positions[i[0]]), v1(bt.positions[i[1]]), v2(bt.positions[i[2]]);
    const glm::dvec3 n0(bt.normals[i[0]]), n1(bt.normals[i[1]]), n2(bt.normals[i[2]]);
    const glm::dvec3 q = glm::dvec3(point) - v0, e1 = v1 - v0, e2 = v2 - v0, d1 = n1 - n0, d2 = n2 - n0;
    // X lies in the plane of the triangle raised to height h, (v_i + h n_i), when
    // (q - h n0) . ((e1 + h d1) x (e2 + h d2)) = 0: a cubic in h.
    const glm::dvec3 c0 = glm::cross(e1, e2), c1 = glm::cross(e1, d2) + glm::cross(d1, e2), c2 = glm::cross(d1, d2);
    const double k0 = glm::dot(q, c0), k1 = glm::dot(q, c1) - glm::dot(n0, c0), k2 = glm::dot(q, c2) - glm::dot(n0, c1),
                 k3 = -glm::dot(n0, c2);
    const double area2 = glm::length(c0);
    if (!(area2 > 0.0)) {
        BtLocation none;
        none.triangle = int32_t(triangle);
        none.bary = glm::vec3(-1.0f);  // a degenerate triangle holds nothing
        return none;
    }
    // Every real root in a generous window: the intervals between the cubic's turning points are
    // bisected, and the best root is picked like the candidates of locate_on_bt (inside first,
    // then the smallest |h|). Where the BT mesh does not resolve the curvature (a shell thicker
    // than the normals' focal distance) a point has several preimages; the smallest |h| is the
    // sheet nearest the BT surface.
    // The shell is no thicker than half the longest side: further roots are other sheets far away.
    const double window = 0.5 * std::max({glm::length(e1), glm::length(e2), glm::length(v2 - v1)});
    const auto f = [&](double h) { return ((k3 * h + k2) * h + k1) * h + k0; };
    double breaks[4] = {-window, 0.0, 0.0, 0.0};
    int count = 1;
    const double a2 = 3.0 * k3, a1 = 2.0 * k2, a0 = k1;  // f'(h) = a2 h^2 + a1 h + a0
    const double scale = std::abs(a2) * window * window + std::abs(a1) * window + std::abs(a0);
    if (std::abs(a2) * window * window > 1e-12 * scale) {
        const double disc = a1 * a1 - 4.0 * a2 * a0;
        if (disc > 0.0) {
            const double sq = std::sqrt(disc), qq = -0.5 * (a1 + (a1 >= 0.0 ? sq : -sq));
            double r1 = qq / a2, r2 = qq != 0.0 ? a0 / qq : r1;
            if (r1 > r2) std::swap(r1, r2);
            for (double r : {r1, r2})
                if (r > breaks[count - 1] && r < window) breaks[count++] = r;
        }
    } else if (a1 != 0.0) {
        const double r = -a0 / a1;
        if (r > -window && r < window) breaks[count++] = r;
    }
    breaks[count++] = window;
    BtLocation best;
    for (int k = 0; k + 1 < count; ++k) {
        double lo = breaks[k], hi = breaks[k + 1];
        const double flo = f(lo), fhi = f(hi);
        if (flo != 0.0 && fhi != 0.0 && (flo > 0.0) == (fhi > 0.0)) continue;
        const bool rising = flo < fhi;
        for (int it = 0; it < 64; ++it) {
            const double mid = 0.5 * (lo + hi);
            ((f(mid) < 0.0) == rising ? lo : hi) = mid;
        }
        const BtLocation l = at_height(v0, v1, v2, n0, n1, n2, point, 0.5 * (lo + hi), triangle);
        if (best.triangle < 0 || better(l, best)) best = l;
    }
    // No root nearby (far from the surface): the plain projection onto the triangle's plane.
    if (best.triangle < 0) best = at_height(v0, v1, v2, n0, n1, n2, point, k0 / area2, triangle);
    return best;
}

namespace {
// The best candidate by the rule of locate_on_bt, not clamped.
BtLocation pick(const BtMesh& bt, const uint32_t* candidates, size_t count, glm::vec3 point) {
    BtLocation best;
    for (size_t c = 0; c < count; ++c) {
        const BtLocation l = project_to_bt_triangle(bt, candidates[c], point);
        if (best.triangle < 0 || better(l, best)) best = l;
    }
    return best;
}
}  // namespace

namespace {
// Whether a location inside its triangle is out of every other triangle's shell: a neighbour's shell leans over the
// shared edge by at most |height| times how far the normals of the vertices involved differ, so a point further
// inside (its smallest barycentric times the triangle's smallest altitude) than that is its triangle's alone. Two
// rings out nothing leans so far on a surface whose BT triangles are not folded.
bool beyond_neighbours(const BtMesh& bt, uint32_t t, const BtLocation& l) {
    glm::vec3 n[6];
    int count = 0;
    for (int k = 0; k < 3; ++k) n[count++] = bt.normals[bt.indices[3 * t + uint32_t(k)]];
    for (int k = 0; k < 3; ++k) {
        const int32_t across = bt.neighbors.empty() ? -1 : bt.neighbors[3 * t + uint32_t(k)];
        if (across < 0) continue;
        for (int j = 0; j < 3; ++j) {
            const uint32_t w = bt.indices[3 * size_t(across) + size_t(j)];
            if (w != bt.indices[3 * t] && w != bt.indices[3 * t + 1] && w != bt.indices[3 * t + 2])
                n[count++] = bt.normals[w];
        }
    }
    float spread = 0.0f;
    for (int i = 0; i < count; ++i)
        for (int j = i + 1; j < count; ++j) spread = std::max(spread, glm::distance(n[i], n[j]));
    const glm::vec3 a = bt.corner(t, 0), b = bt.corner(t, 1), c = bt.corner(t, 2);
    const float area2 = glm::length(glm::cross(b - a, c - a));
    const float longest = std::max({glm::distance(a, b), glm::distance(b, c), glm::distance(c, a)});
    const float altitude = longest > 0.0f ? area2 / longest : 0.0f;
    const float margin = std::min({l.bary.x, l.bary.y, l.bary.z}) * altitude;
    return 2.0f * std::abs(l.height) * spread < margin;
}

// The candidate lists from the vertices' locations (map.vertices).
void build_candidates(const Primitive& fine, const BtMesh& bt, const VertexTriangles& rings, FineToBtMap& map);
// Whether the BT mesh's parts apply to this fine mesh (a decimated BT mesh's, with every part holding triangles).
bool parts_apply(const Primitive& fine, const BtMesh& bt);
// map_fine_to_bt's search for fine vertex v, unclamped.
BtLocation search_from_nearest(const Primitive& fine, const BtMesh& bt, const TriangleGrid& grid,
                               const VertexTriangles& rings, bool by_part, size_t v);
}  // namespace

BtLocation locate_on_bt(const BtMesh& bt, const uint32_t* candidates, size_t count, glm::vec3 point) {
    return clamped(pick(bt, candidates, count, point));
}

glm::vec3 bt_surface_point(const BtMesh& bt, const BtLocation& where) {
    const size_t t = size_t(where.triangle);
    return where.bary.x * bt.corner(t, 0) + where.bary.y * bt.corner(t, 1) + where.bary.z * bt.corner(t, 2);
}

Result<FineToBtMap> map_fine_to_bt(const Primitive& fine, const BtMesh& bt) {
    if (bt.triangle_count() == 0) return Error::invalid("map_fine_to_bt: the BT mesh has no triangles");
    if (fine.positions.empty()) return Error::invalid("map_fine_to_bt: the fine mesh has no vertices");
    const TriangleGrid grid(bt.positions, bt.indices, fine.positions);
    // With parts known (a decimated BT mesh), each fine vertex stays on its own part: the lid's
    // edge must not land on the rim just below it, nor the handle's end on the body.
    const bool by_part = parts_apply(fine, bt);
    const VertexTriangles rings(bt);
    FineToBtMap map;
    map.vertices.resize(fine.positions.size());
    for (size_t v = 0; v < fine.positions.size(); ++v)
        map.vertices[v] = clamped(search_from_nearest(fine, bt, grid, rings, by_part, v));
    build_candidates(fine, bt, rings, map);
    return map;
}

namespace {
bool parts_apply(const Primitive& fine, const BtMesh& bt) {
    bool by_part =
        bt.fine_vertex_part.size() == fine.positions.size() && bt.triangle_part.size() == bt.triangle_count();
    if (by_part) {
        std::vector<bool> has_triangles;
        for (int32_t p : bt.triangle_part) {
            if (size_t(p) >= has_triangles.size()) has_triangles.resize(size_t(p) + 1, false);
            has_triangles[size_t(p)] = true;
        }
        for (int32_t p : bt.fine_vertex_part)
            by_part &= p < 0 || (size_t(p) < has_triangles.size() && has_triangles[size_t(p)]);
    }
    return by_part;
}

BtLocation search_from_nearest(const Primitive& fine, const BtMesh& bt, const TriangleGrid& grid,
                               const VertexTriangles& rings, bool by_part, size_t v) {
    // The shell projection lands close to the closest point: search the triangles around the
    // nearest one, widening while the best is still outside its triangle.
    uint32_t centre =
        grid.nearest(fine.positions[v], &bt.triangle_part, by_part ? bt.fine_vertex_part[v] : -1).triangle;
    BtLocation best;
    std::vector<uint32_t> near;
    for (int widen = 0; widen < 3; ++widen) {
        near.clear();
        rings.around(bt, centre, near);
        sort_unique(near);
        const BtLocation l = pick(bt, near.data(), near.size(), fine.positions[v]);
        if (best.triangle < 0 || better(l, best)) best = l;
        if (outside(best) <= 1e-6f || uint32_t(best.triangle) == centre) break;
        centre = uint32_t(best.triangle);
    }
    return best;
}
}  // namespace

Status follow_fine_to_bt(const Primitive& fine, const BtMesh& bt, FineToBtMap& map) {
    if (map.vertices.size() != fine.positions.size() || map.candidate_offset.size() != fine.triangle_count() + 1)
        return Error::invalid("follow_fine_to_bt: the map was made for another fine mesh (" +
                              std::to_string(map.vertices.size()) + " vertices, the mesh has " +
                              std::to_string(fine.positions.size()) + ")");
    if (bt.triangle_count() == 0) return Error::invalid("follow_fine_to_bt: the BT mesh has no triangles");
    const VertexTriangles rings(bt);
    std::vector<uint32_t> near, lost;
    for (size_t v = 0; v < fine.positions.size(); ++v) {
        // Where the vertex was: its triangle and the ring around it, walking on while the best lies outside.
        int32_t start = map.vertices[v].triangle;
        if (start < 0 || size_t(start) >= bt.triangle_count())
            return Error::invalid("follow_fine_to_bt: fine vertex " + std::to_string(v) + " has no BT triangle");
        uint32_t centre = uint32_t(start);
        // Most vertices stay inside the triangle they were on: one projection, when no neighbour's shell can reach
        // the point (else the neighbourhood decides by the rule, smallest |height|).
        BtLocation best = project_to_bt_triangle(bt, centre, fine.positions[v]);
        // Inside a triangle, or the best of its own neighbourhood (a boundary).
        bool settled = outside(best) <= 1e-6f && beyond_neighbours(bt, centre, best);
        for (int walk = 0; walk < 8 && !settled; ++walk) {
            near.clear();
            rings.around(bt, centre, near);
            sort_unique(near);
            const BtLocation l = pick(bt, near.data(), near.size(), fine.positions[v]);
            if (best.triangle < 0 || better(l, best)) best = l;
            settled = outside(best) <= 1e-6f || uint32_t(best.triangle) == centre;
            centre = uint32_t(best.triangle);
        }
        // Outside every triangle of its neighbourhood: moved further than the walk reaches, or onto a part of the
        // shell the walk cannot see from where it was (or off a boundary); searched again from scratch below.
        if (!settled || outside(best) > 1e-4f) lost.push_back(uint32_t(v));
        map.vertices[v] = best;
    }
    if (!lost.empty()) {
        const TriangleGrid grid(bt.positions, bt.indices, fine.positions);
        const bool by_part = parts_apply(fine, bt);
        for (uint32_t v : lost) {
            const BtLocation l = search_from_nearest(fine, bt, grid, rings, by_part, v);
            if (better(l, map.vertices[v])) map.vertices[v] = l;
        }
    }
    for (BtLocation& l : map.vertices) l = clamped(l);
    map.research_vertices = lost.size();
    build_candidates(fine, bt, rings, map);
    return ok();
}

namespace {
// Whether some (u, v) with u, v >= 0, u + v <= 1 has w0 + u wu + v wv >= -slack in every coordinate: the fine
// triangle clipped by the three half-planes (Sutherland–Hodgman on its parameter triangle).
bool linear_region_nonempty(glm::vec3 w0, glm::vec3 wu, glm::vec3 wv, float slack) {
    glm::vec2 poly[8] = {glm::vec2(0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 1.0f)};
    int n = 3;
    for (int c = 0; c < 3 && n > 0; ++c) {
        const auto f = [&](glm::vec2 p) { return w0[c] + p.x * wu[c] + p.y * wv[c] + slack; };
        glm::vec2 out[8];
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const glm::vec2 p = poly[i], q = poly[(i + 1) % n];
            const float fp = f(p), fq = f(q);
            if (fp >= 0.0f) out[m++] = p;
            if ((fp >= 0.0f) != (fq >= 0.0f) && m < 8) out[m++] = p + (fp / (fp - fq)) * (q - p);
        }
        n = m;
        for (int i = 0; i < n; ++i) poly[i] = out[i];
    }
    return n > 0;
}
}  // namespace

size_t prune_candidates(const Primitive& fine, const BtMesh& bt, FineToBtMap& map) {
    constexpr int kSteps = 3;  // grid points (i, j, kSteps - i - j): 10
    constexpr int kPoints = (kSteps + 1) * (kSteps + 2) / 2;
    constexpr float kInside = 1e-6f;
    const auto index = [](int i, int j) { return i * (2 * kSteps + 3 - i) / 2 + j; };  // row i holds kSteps-i+1
    const auto largest_change = [](glm::vec3 p, glm::vec3 q) {
        const glm::vec3 d = glm::abs(p - q);
        return std::max({d.x, d.y, d.z});
    };
    // Per candidate entry: whether it stays. Fine triangles are independent: handed out in blocks to all cores.
    std::vector<uint8_t> keep(map.candidates.size(), 1);
    std::atomic<size_t> next{0};
    constexpr size_t kBlock = 256;
    auto work = [&] {
        std::vector<glm::vec3> bary;  // per candidate and grid point
        for (size_t begin = next.fetch_add(kBlock); begin < fine.triangle_count(); begin = next.fetch_add(kBlock)) {
            for (size_t t = begin; t < std::min(begin + kBlock, fine.triangle_count()); ++t) {
                const uint32_t* list = map.candidates_of(t);
                const size_t count = map.candidate_count(t);
                if (count < 2) continue;
                const glm::vec3 a = fine.positions[fine.indices[3 * t]], b = fine.positions[fine.indices[3 * t + 1]],
                                c = fine.positions[fine.indices[3 * t + 2]];
                bary.assign(count * kPoints, glm::vec3(0.0f));
                bool every_point_inside = true;
                for (int i = 0; i <= kSteps; ++i)
                    for (int j = 0; i + j <= kSteps; ++j) {
                        const float u = float(i) / kSteps, v = float(j) / kSteps;
                        const glm::vec3 x = a + u * (b - a) + v * (c - a);
                        bool inside = false;
                        for (size_t k = 0; k < count; ++k) {
                            const glm::vec3 w = project_to_bt_triangle(bt, list[k], x).bary;
                            bary[k * kPoints + size_t(index(i, j))] = w;
                            inside |= std::min({w.x, w.y, w.z}) >= -kInside;
                        }
                        every_point_inside &= inside;
                    }
                if (!every_point_inside) continue;  // the rule's fallback may pick any candidate: keep them all
                for (size_t k = 0; k < count; ++k) {
                    const glm::vec3* w = &bary[k * kPoints];
                    // The barycentrics as linear functions of (u, v) through the corners' values, and how far the
                    // grid's values depart from them (the projection's curvature across the fine triangle).
                    const glm::vec3 w0 = w[index(0, 0)], wu = w[index(kSteps, 0)] - w0, wv = w[index(0, kSteps)] - w0;
                    float bend = 0.0f;
                    for (int i = 0; i <= kSteps; ++i)
                        for (int j = 0; i + j <= kSteps; ++j) {
                            const glm::vec3 lin = w0 + (float(i) / kSteps) * wu + (float(j) / kSteps) * wv;
                            bend = std::max(bend, largest_change(w[index(i, j)], lin));
                        }
                    keep[map.candidate_offset[t] + k] =
                        linear_region_nonempty(w0, wu, wv, kInside + 2.0f * bend + 1e-5f);
                }
            }
        }
    };
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < std::max(1u, std::thread::hardware_concurrency()); ++k) pool.emplace_back(work);
    work();
    for (std::thread& th : pool) th.join();

    std::vector<uint32_t> offset{0}, kept;
    offset.reserve(map.candidate_offset.size());
    kept.reserve(map.candidates.size());
    size_t straddling = 0;
    for (size_t t = 0; t < fine.triangle_count(); ++t) {
        const size_t first = kept.size();
        for (uint32_t e = map.candidate_offset[t]; e < map.candidate_offset[t + 1]; ++e)
            if (keep[e]) kept.push_back(map.candidates[e]);
        straddling += kept.size() - first > 1;
        offset.push_back(uint32_t(kept.size()));
    }
    const size_t removed = map.candidates.size() - kept.size();
    map.candidates = std::move(kept);
    map.candidate_offset = std::move(offset);
    map.straddling_triangles = straddling;
    return removed;
}

namespace {
void build_candidates(const Primitive& fine, const BtMesh& bt, const VertexTriangles& rings, FineToBtMap& map) {
    map.candidate_offset.clear();
    map.candidates.clear();
    map.straddling_triangles = 0;
    map.candidate_offset.push_back(0);
    std::vector<uint32_t> list;
    for (size_t t = 0; t < fine.triangle_count(); ++t) {
        list.clear();
        for (int k = 0; k < 3; ++k) list.push_back(uint32_t(map.vertices[fine.indices[3 * t + size_t(k)]].triangle));
        sort_unique(list);
        if (list.size() > 1) {
            // Corners in different triangles: the fine triangle may cross any triangle around them.
            const std::vector<uint32_t> corners = list;
            for (uint32_t c : corners) rings.around(bt, c, list);
            sort_unique(list);
            map.straddling_triangles++;
        }
        map.candidates.insert(map.candidates.end(), list.begin(), list.end());
        map.candidate_offset.push_back(uint32_t(map.candidates.size()));
    }
}
}  // namespace

}  // namespace nlbt
