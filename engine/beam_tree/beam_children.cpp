// Child beams of the eye and of nonlinear beams (§4.5): which BT triangles, their vertex directions, Eq. 5.
#include "beam_tree/beam_tree_impl.hpp"

#include "shared/beam_bounds.glsl"
#include "shared/beam_prepare.glsl"
#include "shared/beam_ray.glsl"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

namespace nlbt::beam_tree_detail {
namespace {

// A triangle entirely on the outer side of one plane of the view frustum (clip space, depth [0, 1]).
// Each test is a half-space in world space through the eye, so points behind the eye are handled too.
bool outside_frustum(const glm::vec4 c[3], bool far_plane) {
    const auto all = [&](auto&& out) { return out(c[0]) && out(c[1]) && out(c[2]); };
    if (all([](glm::vec4 p) { return p.x < -p.w; }) || all([](glm::vec4 p) { return p.x > p.w; })) return true;
    if (all([](glm::vec4 p) { return p.y < -p.w; }) || all([](glm::vec4 p) { return p.y > p.w; })) return true;
    if (all([](glm::vec4 p) { return p.z < 0.0f; })) return true;
    return far_plane && all([](glm::vec4 p) { return p.z > p.w; });
}

// Does the triangle face rays arriving with unit directions u[k] at its corners? Its plane, or the smooth
// surface at one corner: a silhouette triangle whose plane turns away may still carry visible fine surface.
// Rays inside a refractor meet its surface from within (`inside`).
bool faces(const WorldInterface& wi, size_t t, const glm::vec3 u[3], bool inside) {
    const float side = inside ? -1.0f : 1.0f;
    const glm::vec3 nf = side * wi.face_normals[t];
    for (int k = 0; k < 3; ++k) {
        if (glm::dot(nf, u[k]) < 0.0f || side * glm::dot(wi.normals[wi.vertex(t, k)], u[k]) < 0.0f) return true;
    }
    return false;
}

VertexDirection scatter_vertex(const WorldInterface& wi, uint32_t v, glm::vec3 unit, float length, bool inside) {
    const ScatterResult s = scatter_direction(unit, wi.normals[v], wi.kind, wi.ior, inside);
    return {s.direction, length, s.total_internal_reflection};
}

// The Fresnel reflection beside a refractor's candidate: the same parent rays, mirrored about the same normals.
Candidate fresnel_sibling(const Candidate& refracted, const WorldInterface& wi,
                          const std::array<glm::vec3, 3>& incoming, bool inside) {
    Candidate r = refracted;
    r.reflection = true;
    for (int k = 0; k < 3; ++k) {
        const uint32_t v = wi.vertex(size_t(refracted.triangle), k);
        const ScatterResult s =
            scatter_direction(incoming[size_t(k)], wi.normals[v], SurfaceKind::Mirror, wi.ior, inside);
        r.dirs[size_t(k)].unit = s.direction;
        r.dirs[size_t(k)].tir = false;
    }
    r.medium = refracted.parent_medium;
    return r;
}

// The medium of a child beam on interface f (TreeBeam::medium) from its parent's and its vertices' TIR.
int child_medium(const WorldInterface& wi, int f, int parent_medium, const std::array<VertexDirection, 3>& d,
                 bool reflection = false) {
    if (wi.kind != SurfaceKind::Refractor || reflection) return parent_medium;
    const int tir = int(d[0].tir) + int(d[1].tir) + int(d[2].tir);
    if (tir >= 2) return parent_medium;  // mostly reflected: stays where it was
    return parent_medium == f ? -1 : f;  // refracted: leaves f, or enters it
}

// The Eq. 5 weight: area of the triangle's projection (corners at ω) that lies on the parent's base.
float projected_area(const glsl::BeamInfo& info, const glm::vec3 w[3]) {
    glsl::BeamPoly poly = glsl::beam_poly_empty();
    for (int k = 0; k < 3; ++k) poly.v[k] = glm::vec2(w[k].x, w[k].y);
    poly.count = 3;
    poly = glsl::beam_poly_clip(poly, glm::vec2(1.0f, 0.0f), 0.0f);
    poly = glsl::beam_poly_clip(poly, glm::vec2(0.0f, 1.0f), 0.0f);
    poly = glsl::beam_poly_clip(poly, glm::vec2(-1.0f, -1.0f), -1.0f);
    if (poly.count < 3) return 0.0f;
    const glm::vec3 p1 = glsl::beam_xyz(info.base[0]), p2 = glsl::beam_xyz(info.base[1]),
                    p3 = glsl::beam_xyz(info.base[2]);
    const float base_area = 0.5f * glm::length(glm::cross(p2 - p1, p3 - p1));
    return std::abs(glsl::beam_poly_area(poly)) * 2.0f * base_area;  // the base is 1/2 in (ω1, ω2)
}

// What a parent beam gives one BT vertex: its ω on the parent's base, the parent's ray there, scattered.
struct ParentView {
    glm::vec3 omega{0.0f};
    glm::vec3 parent_unit{0.0f};
    VertexDirection dir;
};

ParentView view_from_parent(const TreeBeam& parent, float path_scale, const WorldInterface& wi, uint32_t v,
                            bool inside) {
    const glm::vec3 q = wi.positions[v];
    const BeamRayThrough ray = beam_ray_through(parent.info, q);
    const BeamProjection& pr = ray.projection;
    const glm::vec3 d = ray.direction, o = ray.origin;
    ParentView pv;
    pv.omega = pr.omega;
    pv.parent_unit = glm::normalize(d);
    // The parent's |d(ω)| interpolates its path lengths (scaled to a mean of 1 by beam_prepare).
    pv.dir = scatter_vertex(wi, v, pv.parent_unit, glm::length(d) * path_scale + glm::distance(q, o), inside);
    pv.dir.outside = pr.exact ? std::max(0.0f, -std::min({pr.omega.x, pr.omega.y, pr.omega.z})) : INFINITY;
    return pv;
}

// Solves the n x n system a x = b (3 right-hand sides) by Gaussian elimination with partial pivoting; a and b are
// overwritten, b with x. False when a is singular.
bool solve_dense(std::vector<double>& a, std::vector<glm::dvec3>& b, size_t n) {
    for (size_t col = 0; col < n; ++col) {
        size_t pivot = col;
        for (size_t r = col + 1; r < n; ++r)
            if (std::abs(a[r * n + col]) > std::abs(a[pivot * n + col])) pivot = r;
        if (!(std::abs(a[pivot * n + col]) > 1e-12)) return false;
        if (pivot != col) {
            for (size_t c = 0; c < n; ++c) std::swap(a[col * n + c], a[pivot * n + c]);
            std::swap(b[col], b[pivot]);
        }
        for (size_t r = col + 1; r < n; ++r) {
            const double f = a[r * n + col] / a[col * n + col];
            if (f == 0.0) continue;
            for (size_t c = col; c < n; ++c) a[r * n + c] -= f * a[col * n + c];
            b[r] -= f * b[col];
        }
    }
    for (size_t r = n; r-- > 0;) {
        glm::dvec3 x = b[r];
        for (size_t c = r + 1; c < n; ++c) x -= a[r * n + c] * b[c];
        b[r] = x / a[r * n + r];
    }
    return true;
}

// The rays of a level's parents scatter exactly where they land; a child's C0 field (its vertex directions blended by
// barycentrics) should match them there. Covering gives a vertex the rays that pass through it where some parent's
// base holds it, Eq. 5 elsewhere extrapolates a parent's field — and far outside a base (a glass sphere's exit beams:
// up to 2.6 base sizes) that ray is arbitrary while the same child's inside carries real rays. Nor is one direction
// per vertex right for every parent: behind a lens the exit field turns fast across one far-side BT triangle, and the
// part of it each parent's rays reach wants its own linear field (one shared field per vertex, fitted to all parents'
// rays, measured 25.6 deg mean error on the glass sphere, against 3.6 per parent and 13.5 with Covering alone). So per
// parent, the vectors (unit × length, as the C0 field blends them) its children give their vertices are fitted in
// the least-squares sense to the exact scattering of 36 of its rays (a barycentric grid over its base): each ray
// meets the nearest of the parent's children at barycentrics b and reflects or refracts there (by the child's kind)
// about the blended BT normals, and Σ b_k d_k should be that direction at the length the field has there, so an
// exact field (a planar mirror's) stays as it is. One vector per (parent, vertex, kind, verdict), so a parent's
// children stay continuous among themselves; a small ridge term keeps each near its Covering / Eq. 5 vector, which
// decides where no ray lands. A child's verdict on total internal reflection is its landed rays' majority (its
// corners' own come from extrapolated rays), and only rays of that verdict count. Last, corners pointing to the far
// side of the child's base plane from its landed rays are clamped onto their side (else beam_prepare would flip the
// whole beam to their side and clamp the true corners).
void fit_directions(std::vector<Candidate>& candidates, const BeamTree& tree,
                    const std::vector<WorldInterface>& interfaces) {
    std::map<int, std::vector<size_t>> by_parent;
    for (size_t i = 0; i < candidates.size(); ++i) by_parent[candidates[i].parent].push_back(i);
    constexpr int kGrid = 8;
    struct Sample {
        size_t member;
        glm::vec3 b;
        ScatterResult exact;
    };
    for (const auto& [parent_index, members] : by_parent) {
        if (parent_index < 0) continue;
        // The parent's rays, where they land and how they scatter there.
        const glsl::BeamInfo& info = tree.beams[size_t(parent_index)].info;
        std::vector<Sample> samples;
        std::vector<std::array<int, 2>> votes(members.size(), {0, 0});
        for (int gi = 0; gi < kGrid; ++gi)
            for (int gj = 0; gi + gj < kGrid; ++gj) {
                const glm::vec3 omega((float(gi) + 1.0f / 3.0f) / float(kGrid),
                                      (float(gj) + 1.0f / 3.0f) / float(kGrid),
                                      1.0f - (float(gi + gj) + 2.0f / 3.0f) / float(kGrid));
                const glsl::BeamRay ray = glsl::beam_ray(info, omega);
                if (glm::dot(ray.dir, ray.dir) < 1e-24f) continue;
                size_t best = SIZE_MAX;
                glsl::BeamHit hit{};
                for (size_t m = 0; m < members.size(); ++m) {
                    const Candidate& c = candidates[members[m]];
                    const WorldInterface& wi = interfaces[size_t(c.interface)];
                    const glsl::BeamHit h =
                        glsl::beam_intersect(ray, wi.corner(size_t(c.triangle), 0), wi.corner(size_t(c.triangle), 1),
                                             wi.corner(size_t(c.triangle), 2));
                    if (h.hit && h.t > 1e-4f && (best == SIZE_MAX || h.t < hit.t)) {
                        best = m;
                        hit = h;
                    }
                }
                if (best == SIZE_MAX) continue;
                const Candidate& c = candidates[members[best]];
                const WorldInterface& wi = interfaces[size_t(c.interface)];
                const glm::vec3 b(1.0f - hit.uv.x - hit.uv.y, hit.uv.x, hit.uv.y);
                glm::vec3 normal(0.0f);
                for (int k = 0; k < 3; ++k) normal += b[k] * wi.normals[wi.vertex(size_t(c.triangle), k)];
                if (glm::dot(normal, normal) < 1e-12f) continue;
                // Every child of the parent on that triangle (a refraction and its Fresnel reflection), by its kind.
                for (size_t m = 0; m < members.size(); ++m) {
                    const Candidate& cm = candidates[members[m]];
                    if (cm.interface != c.interface || cm.triangle != c.triangle) continue;
                    const ScatterResult exact = scatter_direction(glm::normalize(ray.dir), glm::normalize(normal),
                                                                  cm.reflection ? SurfaceKind::Mirror : wi.kind, wi.ior,
                                                                  cm.parent_medium == cm.interface);
                    samples.push_back({m, b, exact});
                    votes[m][exact.total_internal_reflection ? 1 : 0] += 1;
                }
            }
        if (samples.empty()) continue;
        // Each child's verdict on total internal reflection: its landed rays' majority (the corners' own verdicts come
        // from extrapolated rays where no parent holds them); a child no ray lands on keeps its corners'.
        std::vector<int> verdict(members.size());
        for (size_t m = 0; m < members.size(); ++m) {
            const Candidate& c = candidates[members[m]];
            verdict[m] = votes[m][0] + votes[m][1] > 0
                             ? int(votes[m][1] > votes[m][0])
                             : int(int(c.dirs[0].tir) + int(c.dirs[1].tir) + int(c.dirs[2].tir) >= 2);
        }
        // The unknowns: one direction per (interface, vertex, kind, verdict) of the parent's children.
        std::map<std::array<int, 4>, size_t> unknown;
        std::vector<std::array<size_t, 3>> slot(members.size());
        for (size_t m = 0; m < members.size(); ++m) {
            const Candidate& c = candidates[members[m]];
            for (int k = 0; k < 3; ++k) {
                const int v = int(interfaces[size_t(c.interface)].vertex(size_t(c.triangle), k));
                slot[m][size_t(k)] =
                    unknown.emplace(std::array<int, 4>{c.interface, v, int(c.reflection), verdict[m]}, unknown.size())
                        .first->second;
            }
        }
        const size_t n = unknown.size();
        std::vector<double> a(n * n, 0.0);
        std::vector<glm::dvec3> rhs(n, glm::dvec3(0.0)), prior(n, glm::dvec3(0.0));
        std::vector<int> prior_count(n, 0);
        // The unknowns are the full vertex vectors (unit × length: the C0 field blends them, NLBT_BEAM_KEEP_LENGTHS),
        // and a landed ray's target keeps the length the field has there, so a field that is exact already (a planar
        // mirror's: every ray through the virtual eye) stays as it is.
        const auto vector_of = [](const VertexDirection& d) { return glm::dvec3(d.unit) * double(d.length); };
        for (size_t m = 0; m < members.size(); ++m)
            for (int k = 0; k < 3; ++k) {
                prior[slot[m][size_t(k)]] += vector_of(candidates[members[m]].dirs[size_t(k)]);
                prior_count[slot[m][size_t(k)]] += 1;
            }
        for (const Sample& smp : samples) {
            if (int(smp.exact.total_internal_reflection) != verdict[smp.member]) continue;
            const Candidate& c = candidates[members[smp.member]];
            glm::dvec3 current(0.0);
            for (int k = 0; k < 3; ++k) current += double(smp.b[k]) * vector_of(c.dirs[size_t(k)]);
            const glm::dvec3 target = glm::length(current) * glm::dvec3(smp.exact.direction);
            for (int k = 0; k < 3; ++k) {
                const size_t u = slot[smp.member][size_t(k)];
                rhs[u] += double(smp.b[k]) * target;
                for (int l = 0; l < 3; ++l)
                    a[u * n + slot[smp.member][size_t(l)]] += double(smp.b[k]) * double(smp.b[l]);
            }
        }
        constexpr double kRidge = 1e-3;
        for (size_t u = 0; u < n; ++u) {
            prior[u] /= double(std::max(prior_count[u], 1));
            a[u * n + u] += kRidge;  // against barycentric products summed over the landed rays: dimensionless
            rhs[u] += kRidge * prior[u];
        }
        if (!solve_dense(a, rhs, n)) continue;
        // The side of each child's base plane its landed rays leave to: a fitted corner no ray reaches may point to
        // the other side (the field's extrapolation), and beam_prepare would then flip the whole beam's base plane to
        // the majority and clamp the true corners onto it. Such corners are clamped onto the landed rays' side here.
        std::vector<glm::vec3> leave_side(members.size(), glm::vec3(0.0f));
        for (const Sample& smp : samples)
            if (int(smp.exact.total_internal_reflection) == verdict[smp.member])
                leave_side[smp.member] += smp.exact.direction;
        for (size_t m = 0; m < members.size(); ++m) {
            Candidate& c = candidates[members[m]];
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 d = rhs[slot[m][size_t(k)]];
                if (!(glm::length(d) > 1e-9) || !std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z))
                    continue;
                c.dirs[size_t(k)].unit = glm::normalize(glm::vec3(d));
                c.dirs[size_t(k)].length = float(glm::length(d));
                c.dirs[size_t(k)].tir = verdict[m] != 0;
            }
            const WorldInterface& wi = interfaces[size_t(c.interface)];
            glm::vec3 nb = glm::cross(wi.corner(size_t(c.triangle), 1) - wi.corner(size_t(c.triangle), 0),
                                      wi.corner(size_t(c.triangle), 2) - wi.corner(size_t(c.triangle), 0));
            if (glm::dot(nb, nb) > 0.0f && glm::dot(leave_side[m], leave_side[m]) > 0.0f) {
                nb = glm::normalize(nb);
                if (glm::dot(nb, leave_side[m]) < 0.0f) nb = -nb;
                for (int k = 0; k < 3; ++k)
                    c.dirs[size_t(k)].unit =
                        glsl::beam_clamp_direction(c.dirs[size_t(k)].unit, nb, glsl::beam_clamp_sin(0));
            }
            c.medium =
                child_medium(interfaces[size_t(c.interface)], c.interface, c.parent_medium, c.dirs, c.reflection);
        }
    }
}

}  // namespace

bool degenerate_triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    // The criterion of beam_prepare's NLBT_BEAM_FLAG_DEGENERATE.
    const float area2 = glm::length(glm::cross(b - a, c - a));
    return !(area2 > 1e-12f * (glm::dot(b - a, b - a) + glm::dot(c - a, c - a)));
}

std::vector<Candidate> eye_children(const EyeBeam& eye, const std::vector<WorldInterface>& interfaces, bool fresnel,
                                    BeamTreeStats& stats) {
    std::vector<Candidate> out;
    for (size_t f = 0; f < interfaces.size(); ++f) {
        const WorldInterface& wi = interfaces[f];
        // One direction per vertex, so adjacent beams agree exactly (a single parent needs no blending).
        std::vector<VertexDirection> dirs(wi.positions.size());
        std::vector<glm::vec4> clip(wi.positions.size());
        for (size_t v = 0; v < wi.positions.size(); ++v) {
            clip[v] = eye.view_projection * glm::vec4(wi.positions[v], 1.0f);
            const glm::vec3 to = wi.positions[v] - eye.eye;
            const float len = eye.parallel ? glm::dot(to, eye.direction) : glm::length(to);
            const glm::vec3 unit = eye.parallel ? eye.direction : len > 0.0f ? to / len : -wi.normals[v];
            dirs[v] = scatter_vertex(wi, uint32_t(v), unit, len, false);  // the eye is outside every refractor
        }
        for (size_t t = 0; t < wi.triangle_count(); ++t) {
            stats.candidates += 1;
            if (degenerate_triangle(wi.corner(t, 0), wi.corner(t, 1), wi.corner(t, 2))) {
                stats.degenerate += 1;
                continue;
            }
            glm::vec3 u[3];
            glm::vec4 c[3];
            for (int k = 0; k < 3; ++k) {
                u[k] = eye.parallel ? eye.direction : glm::normalize(wi.corner(t, k) - eye.eye);
                c[k] = clip[wi.vertex(t, k)];
            }
            if (!faces(wi, t, u, false)) {
                stats.back_facing += 1;
                continue;
            }
            if (outside_frustum(c, eye.far_plane)) {
                stats.outside_parent += 1;
                continue;
            }
            Candidate cand;
            cand.interface = int(f);
            cand.triangle = int(t);
            for (int k = 0; k < 3; ++k) cand.dirs[size_t(k)] = dirs[wi.vertex(t, k)];
            cand.medium = child_medium(wi, int(f), -1, cand.dirs);
            out.push_back(cand);
            if (fresnel && wi.kind == SurfaceKind::Refractor)
                out.push_back(fresnel_sibling(cand, wi, {u[0], u[1], u[2]}, false));
        }
    }
    return out;
}

std::vector<Candidate> beam_children(const BeamTree& tree, const BeamLevel& parents,
                                     const std::vector<WorldInterface>& interfaces,
                                     const std::vector<int>& interface_of_draw, bool fresnel, BeamTreeStats& stats) {
    std::vector<Candidate> out;
    // Per interface vertex, what the current parent gives it (computed once per parent).
    std::vector<std::vector<int>> stamp(interfaces.size());
    std::vector<std::vector<ParentView>> views(interfaces.size());
    for (size_t f = 0; f < interfaces.size(); ++f) {
        stamp[f].assign(interfaces[f].positions.size(), -1);
        views[f].resize(interfaces[f].positions.size());
    }
    for (int j = parents.first; j < parents.first + parents.count; ++j) {
        const TreeBeam& parent = tree.beams[size_t(j)];
        const float path_scale =
            (glm::length(glsl::beam_xyz(parent.beam.dirs[0])) + glm::length(glsl::beam_xyz(parent.beam.dirs[1])) +
             glm::length(glsl::beam_xyz(parent.beam.dirs[2]))) /
            3.0f;
        // Only interfaces the parent renders can show its children's pictures: those its culling kept, and its
        // own reflector (a mirror beam draws it too, so that it sees its own concave parts: self-reflection).
        std::vector<int> seen;
        for (uint32_t d : tree.draws_of(size_t(j)))
            if (interface_of_draw[d] >= 0) seen.push_back(interface_of_draw[d]);
        if (parent.interface >= 0 && std::find(seen.begin(), seen.end(), parent.interface) == seen.end())
            seen.push_back(parent.interface);
        const SelfReach self = self_reach(parent);
        const glm::vec3 b0 = glsl::beam_xyz(parent.beam.base[0]), b1 = glsl::beam_xyz(parent.beam.base[1]),
                        b2 = glsl::beam_xyz(parent.beam.base[2]);
        const glm::vec4 parent_base((b0 + b1 + b2) / 3.0f,
                                    std::max({glm::distance(b0, b1), glm::distance(b1, b2), glm::distance(b2, b0)}));
        for (const int f : seen) {
            const WorldInterface& wi = interfaces[size_t(f)];
            const bool inside = parent.medium == f;
            for (size_t t = 0; t < wi.triangle_count(); ++t) {
                // On its own interface: not its base triangle (its rays start there), and only triangles reaching
                // into the half-space its rays leave into (a convex reflector never sees itself).
                if (f == parent.interface && int(t) == parent.bt_triangle) continue;
                stats.candidates += 1;
                if (f == parent.interface && !self.reaches(wi.corner(t, 0), wi.corner(t, 1), wi.corner(t, 2))) {
                    stats.self_hidden += 1;
                    continue;
                }
                const glm::vec4 s = wi.face_spheres[t];
                if (!glsl::beam_cone_meets_sphere(parent.info, glm::vec3(s), s.w)) {
                    stats.outside_parent += 1;
                    continue;
                }
                if (degenerate_triangle(wi.corner(t, 0), wi.corner(t, 1), wi.corner(t, 2))) {
                    stats.degenerate += 1;
                    continue;
                }
                glm::vec3 u[3], w[3];
                Candidate cand;
                for (int k = 0; k < 3; ++k) {
                    const uint32_t v = wi.vertex(t, k);
                    if (stamp[size_t(f)][v] != j) {
                        views[size_t(f)][v] = view_from_parent(parent, path_scale, wi, v, inside);
                        stamp[size_t(f)][v] = j;
                    }
                    const ParentView& pv = views[size_t(f)][v];
                    u[k] = pv.parent_unit;
                    w[k] = pv.omega;
                    cand.dirs[size_t(k)] = pv.dir;
                }
                if (!faces(wi, t, u, inside)) {
                    stats.back_facing += 1;
                    continue;
                }
                const glsl::BeamBound bound =
                    glsl::beam_bound(parent.info, wi.corner(t, 0), wi.corner(t, 1), wi.corner(t, 2), NLBT_BOUND_TIGHT);
                if (bound.poly.count < 3) {
                    stats.outside_parent += 1;
                    continue;
                }
                cand.parent = j;
                cand.parent_group = parent.group;
                cand.interface = f;
                cand.triangle = int(t);
                cand.tau = projected_area(parent.info, w);
                cand.medium = child_medium(wi, f, parent.medium, cand.dirs);
                cand.parent_medium = parent.medium;
                cand.parent_base = parent_base;
                out.push_back(cand);
                if (fresnel && wi.kind == SurfaceKind::Refractor) {
                    const std::array<glm::vec3, 3> incoming = {u[0], u[1], u[2]};
                    out.push_back(fresnel_sibling(cand, wi, incoming, inside));
                }
            }
        }
    }
    return out;
}

void blend_directions(std::vector<Candidate>& candidates, const BeamTree& tree,
                      const std::vector<WorldInterface>& interfaces, DirectionBlend blend) {
    // Covering: per (interface, vertex, parent group), the parents whose base holds the vertex's projection give
    // the rays that really pass through it. Where the field folds (rays from two parts of a refractor's near side
    // cross on its far side), several distant parents hold it: a child takes those nearest its own parent (within
    // that parent's size of the nearest), their τ-weighted mean and their verdict on total internal reflection.
    constexpr float kInside = 1e-3f;
    struct Cover {
        glm::vec3 centre{0.0f};
        float weight = 0.0f;
        glm::vec3 unit{0.0f};
        float length = 0.0f;
        bool tir = false;
    };
    std::map<std::array<int, 4>, std::vector<Cover>> covers;
    const auto vertex_key = [&](const Candidate& c, int k) {
        const int v = int(interfaces[size_t(c.interface)].vertex(size_t(c.triangle), k));
        return std::array<int, 4>{c.interface, v, c.parent_group, int(c.reflection)};
    };
    if (blend == DirectionBlend::Covering) {
        for (const Candidate& c : candidates)
            for (int k = 0; k < 3; ++k) {
                const VertexDirection& d = c.dirs[size_t(k)];
                if (!(d.outside <= kInside)) continue;
                // A sliver's zero τ still counts.
                covers[vertex_key(c, k)].push_back({glm::vec3(c.parent_base), c.tau + 1e-6f, d.unit, d.length, d.tir});
            }
        for (Candidate& c : candidates) {
            bool changed = false;
            for (int k = 0; k < 3; ++k) {
                const auto it = covers.find(vertex_key(c, k));
                if (it == covers.end()) continue;
                const glm::vec3 centre(c.parent_base);
                float nearest = INFINITY;
                for (const Cover& cv : it->second) nearest = std::min(nearest, glm::distance(cv.centre, centre));
                const float reach = nearest + c.parent_base.w;
                glm::vec3 dir[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
                float length[2] = {0.0f, 0.0f}, weight[2] = {0.0f, 0.0f};
                for (const Cover& cv : it->second) {
                    if (glm::distance(cv.centre, centre) > reach) continue;
                    dir[cv.tir] += cv.weight * cv.unit;
                    length[cv.tir] += cv.weight * cv.length;
                    weight[cv.tir] += cv.weight;
                }
                // The verdict of the larger weight; a refracted and a reflected ray are never averaged.
                const bool tir = weight[1] > weight[0];
                if (glm::length(dir[tir]) <= 1e-12f) continue;
                VertexDirection& d = c.dirs[size_t(k)];
                d.unit = glm::normalize(dir[tir]);
                d.length = length[tir] / weight[tir];
                changed = changed || d.tir != tir;
                d.tir = tir;
            }
            if (changed)
                c.medium =
                    child_medium(interfaces[size_t(c.interface)], c.interface, c.parent_medium, c.dirs, c.reflection);
        }
    }
    // Eq. 5: d_{Q,k} = Σ_i Σ_{j ∈ group k} τ_ij d_ij over the child beams (BT triangle i, parent j) at Q, for the
    // vertices no parent covers (Covering) or all of them (Eq5).
    struct Sum {
        glm::vec3 dir{0.0f}, dir_plain{0.0f};
        float length = 0.0f, length_plain = 0.0f, weight = 0.0f;
        int count = 0;
        int first_parent = -1;
        bool several_parents = false;
    };
    // Per (interface, vertex, parent group, total internal reflection): a reflected and a refracted
    // direction are different rays (the TIR boundary is a real discontinuity), never averaged.
    std::map<std::array<int, 5>, Sum> sums;
    const auto key = [&](const Candidate& c, int k) {
        const std::array<int, 4> v = vertex_key(c, k);
        return std::array<int, 5>{v[0], v[1], v[2], v[3], int(c.dirs[size_t(k)].tir)};
    };
    const auto covered = [&](const Candidate& c, int k) { return covers.count(vertex_key(c, k)) > 0; };
    for (const Candidate& c : candidates) {
        for (int k = 0; k < 3; ++k) {
            if (covered(c, k)) continue;
            Sum& s = sums[key(c, k)];
            const VertexDirection& d = c.dirs[size_t(k)];
            s.dir += c.tau * d.unit;
            s.length += c.tau * d.length;
            s.weight += c.tau;
            s.dir_plain += d.unit;
            s.length_plain += d.length;
            s.count += 1;
            if (s.first_parent < 0) s.first_parent = c.parent;
            if (c.parent != s.first_parent) s.several_parents = true;
        }
    }
    for (Candidate& c : candidates) {
        for (int k = 0; k < 3; ++k) {
            if (covered(c, k)) continue;
            const Sum& s = sums[key(c, k)];
            if (!s.several_parents) continue;  // one parent: its direction as computed, bit for bit
            VertexDirection& d = c.dirs[size_t(k)];
            // Zero total weight (every projection missed its parent's base): plain average instead.
            const bool weighted = s.weight > 0.0f && glm::length(s.dir) > 1e-12f;
            const glm::vec3 sum = weighted ? s.dir : s.dir_plain;
            if (glm::length(sum) <= 1e-12f) continue;  // opposite directions: nothing sensible to blend
            d.unit = glm::normalize(sum);
            d.length = weighted ? s.length / s.weight : s.length_plain / float(s.count);
        }
    }
    if (blend == DirectionBlend::Covering) fit_directions(candidates, tree, interfaces);
}

int assign_groups(BeamTree& tree, const BeamLevel& level, const std::vector<WorldInterface>& interfaces,
                  int first_group) {
    // Union-find over the level: beams on one interface, under parents of one group, across a BT edge.
    std::vector<int> root(size_t(level.count));
    std::iota(root.begin(), root.end(), 0);
    const auto find = [&](int a) {
        while (root[size_t(a)] != a) a = root[size_t(a)] = root[size_t(root[size_t(a)])];
        return a;
    };
    const auto parent_group = [&](const TreeBeam& b) { return b.parent < 0 ? -1 : tree.beams[size_t(b.parent)].group; };
    // (interface, triangle, parent group, Fresnel reflection) → index in level
    std::multimap<std::array<int, 4>, int> at;
    for (int i = 0; i < level.count; ++i) {
        const TreeBeam& b = tree.beams[size_t(level.first + i)];
        at.insert({{b.interface, b.bt_triangle, parent_group(b), int(b.fresnel_reflection)}, i});
    }
    for (int i = 0; i < level.count; ++i) {
        const TreeBeam& b = tree.beams[size_t(level.first + i)];
        const BtMesh& mesh = *interfaces[size_t(b.interface)].mesh;
        for (int e = 0; e < 3; ++e) {
            const int n = mesh.neighbors.empty() ? -1 : mesh.neighbors[3 * size_t(b.bt_triangle) + size_t(e)];
            if (n < 0) continue;
            const auto range = at.equal_range({b.interface, n, parent_group(b), int(b.fresnel_reflection)});
            for (auto it = range.first; it != range.second; ++it) root[size_t(find(it->second))] = find(i);
        }
    }
    std::vector<int> label(size_t(level.count), -1);
    int next = first_group;
    for (int i = 0; i < level.count; ++i) {
        const int r = find(i);
        if (label[size_t(r)] < 0) label[size_t(r)] = next++;
        tree.beams[size_t(level.first + i)].group = label[size_t(r)];
    }
    return next;
}

}  // namespace nlbt::beam_tree_detail
