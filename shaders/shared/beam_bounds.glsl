// Bounding polygons on the beam base for one scene triangle (§4.3): Table 2 as published (`paper`, with
// Eq. 4 for bump beams), its general case alone (`hou`), the whole base (`full`) and `tight`, the
// intersection of the transfer hulls on several valid affine planes. Polygons are in base barycentrics,
// clipped to the base triangle. The argument for each mode: docs/BEAM_MATH.md.
#ifndef NLBT_BEAM_BOUNDS_GLSL
#define NLBT_BEAM_BOUNDS_GLSL

#include "shared/beam_plane.glsl"

// BeamBound.flags
#define NLBT_BOUND_FLAG_UNIQUE_REJECTED 1  // paper: the centroid plane failed the d̂ side test, general case used
#define NLBT_BOUND_FLAG_EQ4_CUBIC 2        // paper, bump: θ2 ≤ τ, so θ1 needed the projections of the Qi

// Planes tried by `tight`: the base plane, then planes through the centroid and the three vertices of the
// scene triangle (8 adds the edge midpoints: about 1% less overdraw in the Fig. 5 sweeps, 60% more work).
#ifndef NLBT_BEAM_TIGHT_PLANES
#define NLBT_BEAM_TIGHT_PLANES 5
#endif
// 1: `tight` refines C0 bounds on the four midpoint sub-triangles along narrower cones (beam_tight_refine);
// 0 stops after the first round (about half the work, Fig. 5 overdraw 1.37 instead of about 1.1).
#ifndef NLBT_BEAM_TIGHT_REFINE
#define NLBT_BEAM_TIGHT_REFINE 1
#endif

NLBT_GLSL_NAMESPACE_BEGIN

// Float rounding allowance, in world units, for transfers onto `pl` of points at distance up to `reach`
// from it; `world` is the largest world coordinate involved (the subtraction of the centroid). A transfer moves a
// point by up to reach / sin θmin along a direction whose d·n (≈ sin θmin) carries a rounding of its own, which
// the move amplifies once more: the last term, which matters only where the cone grazes the plane (a far triangle
// 1° off its corner planes missed by 8e-5 without it; test "tight covers a far triangle ...").
NLBT_FN float beam_round_off(BeamPlane pl, float reach, float world) {
    return 6e-7f * world + 2e-6f * reach * (1.0f + 1.0f / pl.sin_min) + 2e-7f * reach / (pl.sin_min * pl.sin_min);
}

NLBT_FN float beam_points_min(BeamPoints pts, vec2 g) {
    float m = dot(g, pts.p[0]);
    for (int i = 1; i < pts.count; ++i) m = min(m, dot(g, pts.p[i]));
    return m;
}

NLBT_FN float beam_points_size(BeamPoints pts) {
    float m = 0.0f;
    for (int i = 0; i < pts.count; ++i) m = max(m, max(abs(pts.p[i].x), abs(pts.p[i].y)));
    return m;
}

// The half-plane g·ω ≥ c that holds every point, grown by eps (plane distance) and the rounding allowance.
// How far a support g·ω ≥ c moves out for eps (plane distance), the rounding allowance err, and points whose
// coordinates reach `size` in magnitude.
NLBT_FN float beam_support_slack(BeamPlane pl, vec2 g, float eps, float err, float size) {
    return (eps + err) * beam_plane_dual(pl, g) + (4e-6f + 4.0f * pl.frame_err) * (1.0f + size) * length(g);
}

NLBT_FN float beam_support(BeamPlane pl, BeamPoints pts, vec2 g, float eps, float err) {
    return beam_points_min(pts, g) - beam_support_slack(pl, g, eps, err, beam_points_size(pts));
}

// Coordinate directions in (ω1, ω2): ω1 ≥, ω2 ≥, ω3 ≥ (as −ω1 − ω2 ≥ ω3min − 1) and their opposites.
NLBT_FN vec2 beam_axis(int k) {
    if (k == 0) return vec2(1.0f, 0.0f);
    if (k == 1) return vec2(0.0f, 1.0f);
    if (k == 2) return vec2(-1.0f, -1.0f);
    if (k == 3) return vec2(-1.0f, 0.0f);
    if (k == 4) return vec2(0.0f, -1.0f);
    return vec2(1.0f, 1.0f);
}

// Table 2's ExpandedBoundingTriangle as per-coordinate minima (a triangle with edges parallel to the base's),
// pushed out by eps on the plane. Returned as ω1 ≥ m.x, ω2 ≥ m.y, ω3 ≥ m.z.
NLBT_FN vec3 beam_parallel_triangle(BeamPlane pl, BeamPoints pts, float eps, float err) {
    return vec3(beam_support(pl, pts, beam_axis(0), eps, err), beam_support(pl, pts, beam_axis(1), eps, err),
                beam_support(pl, pts, beam_axis(2), eps, err) + 1.0f);
}

NLBT_FN BeamPoly beam_clip_triangle(BeamPoly poly, vec3 m) {
    poly = beam_poly_clip(poly, beam_axis(0), m.x);
    poly = beam_poly_clip(poly, beam_axis(1), m.y);
    return beam_poly_clip(poly, beam_axis(2), m.z - 1.0f);
}

// Centroid-relative scene vertices, their largest distance from `pl`, and the largest world coordinate.
struct BeamTri {
    vec3 q[3];
    float world;
};

NLBT_FN BeamTri beam_tri(NLBT_IN(BeamInfo) b, vec3 q1, vec3 q2, vec3 q3) {
    const vec3 pg = beam_centroid(b);
    BeamTri t;
    t.q[0] = q1 - pg;
    t.q[1] = q2 - pg;
    t.q[2] = q3 - pg;
    t.world = length(pg) + max(max(length(q1), length(q2)), length(q3));
    return t;
}

NLBT_FN float beam_reach(BeamPlane pl, BeamTri t) {
    return max(max(length(t.q[0] - pl.origin), length(t.q[1] - pl.origin)), length(t.q[2] - pl.origin));
}

NLBT_FN BeamBound beam_bound_of(BeamPoly poly, int table2_case, int planes, int flags) {
    BeamBound r;
    r.poly = poly;
    r.table2_case = poly.count >= 3 ? table2_case : NLBT_CASE_EMPTY;
    r.planes = planes;
    r.flags = flags;
    return r;
}

// ---- paper: Table 2 ------------------------------------------------------------------------------------

// Table 2 with cone directions e (d̂ for C0/S3; the di for the C0 stage of a bump beam). Returns the
// per-coordinate minima (a triangle) and sets the case; s3 selects the ε expansion (Table 2 and App. B.4).
NLBT_FN vec3 beam_table2(NLBT_IN(BeamInfo) b, BeamTri t, vec3 e1, vec3 e2, vec3 e3, bool s3, NLBT_OUT(int) table2_case,
                         NLBT_INOUT(int) flags) {
    const bool in1 = beam_c0_inside(b, t.q[0]), in2 = beam_c0_inside(b, t.q[1]), in3 = beam_c0_inside(b, t.q[2]);
    if (!((in1 && in2 && in3) || (!in1 && !in2 && !in3))) {
        table2_case = NLBT_CASE_BRUTE_FORCE;
        return vec3(0.0f);
    }
    // Above ΠT: all Qi on the side of Πa(t_res) that the rays go to (sign of Σ fi(t_res)).
    const float t_res = b.normal.w;
    const BeamPlane thr = beam_affine_plane(b, t_res, e1, e2, e3);
    const vec3 nt = cross(thr.m1, thr.m2);
    const float side = dot(nt, beam_xyz(b.dirs[0]) + beam_xyz(b.dirs[1]) + beam_xyz(b.dirs[2]));
    bool above = length(nt) > 1e-6f * length(cross(beam_xyz(b.base[0]) - beam_xyz(b.base[2]),
                                                   beam_xyz(b.base[1]) - beam_xyz(b.base[2])));
    for (int i = 0; i < 3; ++i) above = above && side * dot(nt, t.q[i] - thr.origin) > 0.0f;
    if (above) {
        // Unique-projection case: the affine plane through the centroid, largest t.
        const BeamRoots r = beam_roots_sorted_down(beam_planes_through(b, (t.q[0] + t.q[1] + t.q[2]) / 3.0f));
        if (r.count > 0) {
            const BeamPlane pl = beam_affine_plane(b, r.r[0], e1, e2, e3);
            // The proof (App. B.5) needs every cone direction on one side of Πa; the d̂ of an S3 beam
            // need not be even above ΠT, so this is checked rather than assumed.
            if (pl.valid) {
                const float eps = s3 ? (b.offsets.x + abs(pl.s) * b.offsets.y) / pl.sin_min : 0.0f;
                table2_case = NLBT_CASE_UNIQUE;
                return beam_parallel_triangle(pl, beam_transfers(pl, t.q[0], t.q[1], t.q[2], e1, e2, e3), eps,
                                              beam_round_off(pl, beam_reach(pl, t), t.world));
            }
        }
        flags |= NLBT_BOUND_FLAG_UNIQUE_REJECTED;
    }
    // General case on the base plane, ε = µb / sin θmin.
    const BeamPlane pl = beam_affine_plane(b, 0.0f, e1, e2, e3);
    if (!pl.valid) {
        table2_case = NLBT_CASE_FULL;
        return vec3(0.0f);
    }
    table2_case = NLBT_CASE_GENERAL;
    const float eps = s3 ? b.offsets.x / pl.sin_min : 0.0f;
    return beam_parallel_triangle(pl, beam_transfers(pl, t.q[0], t.q[1], t.q[2], e1, e2, e3), eps,
                                  beam_round_off(pl, beam_reach(pl, t), t.world));
}

// Eq. 4: how far bump perturbations can move a C0 projection on the base plane. Negative: unbounded.
NLBT_FN float beam_eq4_push(NLBT_IN(BeamInfo) b, BeamTri t, NLBT_INOUT(int) flags) {
    const vec3 nb = beam_xyz(b.normal);
    const vec3 p1 = beam_xyz(b.base[0]) - beam_centroid(b);
    const float tau = b.offsets.w + b.bump.w;
    const float min_elev = min(min(b.dirs[0].w, b.dirs[1].w), b.dirs[2].w);
    float far_q = 0.0f;  // max ‖Qi Pij‖ = |(Qi − P1)·nb| / (dj·nb) for unit dj
    for (int i = 0; i < 3; ++i) far_q = max(far_q, abs(dot(t.q[i] - p1, nb)) / min_elev);
    const float theta2 = asin(min_elev);
    float theta3 = tau;
    if (theta2 > tau) {
        theta3 = theta2;
    } else {
        // θ1 from the unperturbed (C0) projections of the Qi: every real root of their plane cubics.
        flags |= NLBT_BOUND_FLAG_EQ4_CUBIC;
        float sin1 = 1.0f;
        bool found = false;
        for (int i = 0; i < 3; ++i) {
            const BeamRoots r = beam_planes_through(b, t.q[i]);
            for (int k = 0; k < r.count; ++k) {
                const BeamPlane pl =
                    beam_affine_plane(b, r.r[k], beam_xyz(b.dirs[0]), beam_xyz(b.dirs[1]), beam_xyz(b.dirs[2]));
                const vec2 w = beam_plane_coords(pl, t.q[i]);
                const vec3 pq =
                    beam_linear(b.base[0], b.base[1], b.base[2], vec3(w.x, w.y, 1.0f - w.x - w.y)) - beam_centroid(b);
                const vec3 dq = t.q[i] - pq;
                if (length(dq) > 0.0f) {
                    sin1 = min(sin1, dot(nb, dq) / length(dq));
                    found = true;
                }
            }
        }
        const float theta1 = found ? asin(clamp(sin1, -1.0f, 1.0f)) : -1.0f;
        if (theta1 > tau) theta3 = theta1;
    }
    if (theta3 - tau < 1e-4f) return -1.0f;
    return far_q * sin(tau) / sin(theta3 - tau);
}

NLBT_FN BeamBound beam_bound_paper(NLBT_IN(BeamInfo) b, BeamTri t) {
    int table2_case = NLBT_CASE_GENERAL;
    int flags = 0;
    const bool bump = b.info.x == NLBT_BEAM_BUMP;
    vec3 m;
    if (bump) {
        // §4.3.2: the C0 bounding triangle, then pushed out by D.
        m = beam_table2(b, t, beam_xyz(b.dirs[0]), beam_xyz(b.dirs[1]), beam_xyz(b.dirs[2]), false, table2_case, flags);
    } else {
        m = beam_table2(b, t, beam_xyz(b.extremal[0]), beam_xyz(b.extremal[1]), beam_xyz(b.extremal[2]),
                        b.info.x == NLBT_BEAM_S3, table2_case, flags);
    }
    if (table2_case == NLBT_CASE_BRUTE_FORCE || table2_case == NLBT_CASE_FULL) {
        return beam_bound_of(beam_poly_base(), table2_case, 0, flags);
    }
    if (bump) {
        const float spread = beam_eq4_push(b, t, flags);
        if (spread < 0.0f) return beam_bound_of(beam_poly_base(), NLBT_CASE_FULL, 0, flags);
        m -= spread * vec3(1.0f / b.base[0].w, 1.0f / b.base[1].w, 1.0f / b.base[2].w);
    }
    return beam_bound_of(beam_clip_triangle(beam_poly_base(), m), table2_case, 1, flags);
}

// ---- hou: the general case alone ---------------------------------------------------------------------

NLBT_FN BeamBound beam_bound_hou(NLBT_IN(BeamInfo) b, BeamTri t) {
    if ((b.info.y & NLBT_BEAM_FLAG_NO_CONE) != 0u) return beam_bound_of(beam_poly_base(), NLBT_CASE_FULL, 0, 0);
    const vec3 e1 = beam_xyz(b.extremal[0]), e2 = beam_xyz(b.extremal[1]), e3 = beam_xyz(b.extremal[2]);
    const BeamPlane pl = beam_affine_plane(b, 0.0f, e1, e2, e3);
    if (!pl.valid) return beam_bound_of(beam_poly_base(), NLBT_CASE_FULL, 0, 0);
    // Bump beams need no ε here: on the base plane the perturbed origin is the C0 one.
    const float eps = b.info.x == NLBT_BEAM_S3 ? b.offsets.x / pl.sin_min : 0.0f;
    const vec3 m = beam_parallel_triangle(pl, beam_transfers(pl, t.q[0], t.q[1], t.q[2], e1, e2, e3), eps,
                                          beam_round_off(pl, beam_reach(pl, t), t.world));
    return beam_bound_of(beam_clip_triangle(beam_poly_base(), m), NLBT_CASE_GENERAL, 1, 0);
}

// ---- tight: intersection of expanded transfer hulls on valid affine planes ----------------------------

// ε on Πa(s) for the offset v(ω) = O(ω) − P + s (d(ω) − Σ ωi di) of S3 beams, transferred along a cone
// direction: |v_t| + |v·n| cot θmin, each bounded by the largest control-point value (convex hull property).
NLBT_FN float beam_s3_eps(NLBT_IN(BeamInfo) b, BeamPlane pl) {
    float tangential = 0.0f, normal = 0.0f;
    for (int i = 3; i < 10; ++i) {
        const vec3 v = beam_xyz(b.ctrl_pos[i]) - beam_linear_point(i, b.base[0], b.base[1], b.base[2]) +
                       pl.s * (beam_xyz(b.ctrl_dir[i]) - beam_linear_point(i, b.dirs[0], b.dirs[1], b.dirs[2]));
        const float vn = dot(v, pl.n);
        normal = max(normal, abs(vn));
        tangential = max(tangential, length(v - vn * pl.n));
    }
    const float sin_m = pl.sin_min;
    return tangential + normal * sqrt(max(1.0f - sin_m * sin_m, 0.0f)) / sin_m;
}

// How far on plane pl a ray's transfer may lie from the C0 field's (the points' expansion, every bound that clips
// on transfer hulls: tight's rounds, the quick bound, the cluster test): S3's offsets, or a bump beam's
// perturbation δ (offsets.w) turning the direction at height s (docs/BEAM_MATH.md, normal-mapped mirrors).
NLBT_FN float beam_plane_eps(NLBT_IN(BeamInfo) b, BeamPlane pl) {
    if (b.info.x == NLBT_BEAM_S3) return beam_s3_eps(b, pl);
    if (b.info.x == NLBT_BEAM_BUMP) return abs(pl.s) * sin(b.offsets.w) / pl.sin_min;
    return 0.0f;
}

// Clips poly by every half-plane that holds the plane's (expanded) transfer points: the six coordinate
// directions and the hull's edge normals. Each offset comes from the points themselves, so a poor hull
// only costs tightness.
NLBT_FN BeamPoly beam_clip_plane(BeamPoly poly, BeamPlane pl, BeamPoints pts, float eps, float err) {
    for (int k = 0; k < 6; ++k)
        poly = beam_poly_clip(poly, beam_axis(k), beam_support(pl, pts, beam_axis(k), eps, err));
    const BeamPoly hull = beam_hull(pts);
    for (int i = 0; i < hull.count; ++i) {
        const vec2 edge = hull.v[(i + 1) % hull.count] - hull.v[i];
        if (length(edge) <= 0.0f) continue;
        const vec2 g = vec2(-edge.y, edge.x) / length(edge);
        poly = beam_poly_clip(poly, g, beam_support(pl, pts, g, eps, err));
    }
    return poly;
}

// A valid affine plane through x (relative to the base centroid); invalid when none is. Any valid plane is
// conservative: first the one of Newton's root from x's height (beam_plane_newton), the natural root in all but
// twisted beams; where that plane is not valid, of every root's plane (up to three) the valid one at the steepest
// angle to the cone e1..e3, whose transfers spread least and lose least precision.
NLBT_FN BeamPlane beam_plane_through(NLBT_IN(BeamInfo) b, vec3 x, vec3 e1, vec3 e2, vec3 e3) {
    bool settled = false;
    const float near = beam_plane_newton(b, x, settled);
    if (settled && near != 0.0f) {
        const BeamPlane pl = beam_affine_plane(b, near, e1, e2, e3);
        if (pl.valid) return pl;
    }
    const BeamRoots r = beam_planes_through(b, x);
    BeamPlane best = beam_affine_plane(b, 0.0f, e1, e2, e3);
    best.valid = false;
    for (int k = 0; k < r.count; ++k) {
        if (r.r[k] == 0.0f) continue;
        const BeamPlane cand = beam_affine_plane(b, r.r[k], e1, e2, e3);
        if (cand.valid && (!best.valid || cand.sin_min > best.sin_min)) best = cand;
    }
    return best;
}

// One round of `tight`: clips poly by the transfer hulls along the cone e1..e3 on the candidate planes
// c = first .. NLBT_BEAM_TIGHT_PLANES − 1 (0: the base plane, 1: through the centroid, 2–4: through the
// vertices, 5–7: through the edge midpoints), each point's plane by beam_plane_through. Any valid plane is
// conservative (docs/BEAM_MATH.md). `planes` counts the planes used.
NLBT_FN BeamPoly beam_tight_round(NLBT_IN(BeamInfo) b, BeamTri t, BeamPoly poly, vec3 e1, vec3 e2, vec3 e3, int first,
                                  int last, NLBT_INOUT(int) planes) {
    for (int c = first; c <= last; ++c) {
        BeamPlane pl = beam_affine_plane(b, 0.0f, e1, e2, e3);
        if (c > 0) {
            vec3 x = (t.q[0] + t.q[1] + t.q[2]) / 3.0f;
            if (c >= 2 && c <= 4) x = t.q[c - 2];
            if (c >= 5) x = 0.5f * (t.q[c - 5] + t.q[(c - 4) % 3]);
            pl = beam_plane_through(b, x, e1, e2, e3);
        }
        if (!pl.valid) continue;
        const BeamPoints pts = beam_transfers(pl, t.q[0], t.q[1], t.q[2], e1, e2, e3);
        // Transfers thousands of base sizes away resolve nothing in float: such a plane is skipped.
        if (c > 0 && beam_points_size(pts) > 1e4f) continue;
        poly = beam_clip_plane(poly, pl, pts, beam_plane_eps(b, pl), beam_round_off(pl, beam_reach(pl, t), t.world));
        planes += 1;
        if (poly.count < 3) break;
    }
    return poly;
}

// The cone of the C0 directions over the per-coordinate bounding triangle {ω ≥ m} of poly: d is linear in
// ω, so every d(ω) with ω in poly is a positive combination of the directions at that triangle's corners.
struct BeamCone {
    vec3 e[3];
};

NLBT_FN BeamCone beam_sub_cone(NLBT_IN(BeamInfo) b, BeamPoly poly) {
    vec3 m = vec3(3.0e38f);
    for (int i = 0; i < poly.count; ++i) m = min(m, vec3(poly.v[i].x, poly.v[i].y, 1.0f - poly.v[i].x - poly.v[i].y));
    BeamCone cone;
    for (int i = 0; i < 3; ++i) {
        vec3 w = m;
        w[i] = 1.0f - (m.x + m.y + m.z - m[i]);
        cone.e[i] = beam_linear(b.dirs[0], b.dirs[1], b.dirs[2], w);
    }
    return cone;
}

// C0 refinement of the first polygon. The transfer hulls along the whole beam's cone spread by (depth range
// of the triangle) × (width of the cone), a fixed fraction of a tilted triangle's size at any distance
// (Fig. 5: 1.37 flat). Every ray that hits the triangle starts inside poly, so its direction is in the
// sub-cone of poly, and a point of the triangle is in one of its four midpoint sub-triangles, whose
// projections lie in their own bounds. Per sub-triangle: the plane through its centroid along poly's
// sub-cone, then along the sub-cone of the polygon that gave; the result is the hull of the four.
// Both the depth range and the cone width halve or better, so the spread drops to a quarter or less.
NLBT_FN BeamPoly beam_tight_refine(NLBT_IN(BeamInfo) b, BeamTri t, BeamPoly poly, NLBT_INOUT(int) planes) {
    const BeamCone cone = beam_sub_cone(b, poly);
    const vec3 mab = 0.5f * (t.q[0] + t.q[1]), mbc = 0.5f * (t.q[1] + t.q[2]), mca = 0.5f * (t.q[2] + t.q[0]);
    BeamPoly acc = beam_poly_empty();
    int used = 0;
    for (int k = 0; k < 4; ++k) {
        BeamTri st = t;
        if (k == 0) {
            st.q[1] = mab;
            st.q[2] = mca;
        } else if (k == 1) {
            st.q[0] = mab;
            st.q[2] = mbc;
        } else if (k == 2) {
            st.q[0] = mca;
            st.q[1] = mbc;
        } else {
            st.q[0] = mbc;
            st.q[1] = mca;
            st.q[2] = mab;
        }
        int sub = 0;
        BeamPoly pk = beam_tight_round(b, st, poly, cone.e[0], cone.e[1], cone.e[2], 1, 1, sub);
        if (sub == 0) {
            pk = poly;  // no valid plane: the sub-triangle keeps the whole first polygon
        } else if (pk.count >= 3) {
            const BeamCone own = beam_sub_cone(b, pk);
            pk = beam_tight_round(b, st, pk, own.e[0], own.e[1], own.e[2], 1, 1, sub);
        }
        used += sub;
        pk = beam_poly_convex(beam_poly_dedupe(pk));
        // The hull of at most NLBT_BEAM_POLY_WORK corners never takes the union's (much larger) overflow
        // fallback, which made the bound jump with the last bit of the input; reducing only enlarges.
        if (acc.count + pk.count > NLBT_BEAM_POLY_WORK) {
            acc = beam_poly_reduce(acc, NLBT_BEAM_POLY_WORK / 2);
            pk = beam_poly_reduce(pk, NLBT_BEAM_POLY_WORK / 2);
        }
        acc = beam_poly_union_hull(acc, pk);
    }
    planes += used;
    return acc;
}

// S3 refinement on sub-beams over sub-triangles of the base (shared/beam_s3_refine.glsl, included below).
// Compiled into the C++ (the CPU bound source) always, into shaders only with NLBT_BEAM_S3_REFINE_GPU: it makes
// the bound shaders take ~10 minutes and ~3 GB to compile on LLVM-based drivers (lavapipe, llvmpipe). Without
// it, GPU-computed S3 bounds are the unrefined tight ones: conservative too, only looser.
#if defined(__cplusplus) || defined(NLBT_BEAM_S3_REFINE_GPU)
#define NLBT_BEAM_S3_REFINE 1
#else
#define NLBT_BEAM_S3_REFINE 0
#endif
#if NLBT_BEAM_S3_REFINE
NLBT_FN BeamPoly beam_s3_refine(NLBT_IN(BeamInfo) b, BeamTri t, BeamPoly poly, NLBT_INOUT(int) planes);
#endif

// refine_min_area: the refinement (C0 and S3) runs only for first-round polygons of at least this area (base
// barycentric units; the base is 0.5). 0: always. Skipping it is conservative (the first round is), only looser.
NLBT_FN BeamBound beam_bound_tight(NLBT_IN(BeamInfo) b, BeamTri t, float refine_min_area) {
    if ((b.info.y & NLBT_BEAM_FLAG_NO_CONE) != 0u) return beam_bound_of(beam_poly_base(), NLBT_CASE_FULL, 0, 0);
    const vec3 nb = beam_xyz(b.normal);
    const vec3 e1 = beam_xyz(b.extremal[0]), e2 = beam_xyz(b.extremal[1]), e3 = beam_xyz(b.extremal[2]);
    // Behind the base: rays leave their origins upwards (all cone directions have d·nb > 0), and S3
    // origins sit at most `below` under Πb.
    float below = 0.0f;
    if (b.info.x == NLBT_BEAM_S3) {
        for (int i = 3; i < 10; ++i) {
            below =
                max(below, -dot(beam_xyz(b.ctrl_pos[i]) - beam_linear_point(i, b.base[0], b.base[1], b.base[2]), nb));
        }
    }
    const float h0 = dot(beam_xyz(b.base[0]) - beam_centroid(b), nb);
    const float tol = 1e-6f * t.world;
    if (dot(t.q[0], nb) - h0 < -below - tol && dot(t.q[1], nb) - h0 < -below - tol &&
        dot(t.q[2], nb) - h0 < -below - tol) {
        return beam_bound_of(beam_poly_empty(), NLBT_CASE_EMPTY, 0, 0);
    }
    int planes = 0;
    BeamPoly poly = beam_tight_round(b, t, beam_poly_base(), e1, e2, e3, 0, NLBT_BEAM_TIGHT_PLANES - 1, planes);
    if (planes == 0) return beam_bound_of(beam_poly_base(), NLBT_CASE_FULL, 0, 0);
    const bool refine = poly.count >= 3 && (refine_min_area <= 0.0f || beam_poly_area(poly) >= refine_min_area);
#if NLBT_BEAM_TIGHT_REFINE
    if (b.info.x == NLBT_BEAM_C0 && refine) poly = beam_tight_refine(b, t, poly, planes);
#endif
#if NLBT_BEAM_S3_REFINE
    if (b.info.x == NLBT_BEAM_S3 && refine) poly = beam_s3_refine(b, t, poly, planes);
#endif
    poly = beam_poly_reduce(beam_poly_convex(beam_poly_dedupe(poly)), NLBT_BEAM_POLY_MAX);
    return beam_bound_of(poly, planes > 1 ? NLBT_CASE_AFFINE : NLBT_CASE_GENERAL, planes, 0);
}

// ---- quick: tight's per-coordinate half-planes on one plane (small projections, GPU pair pipeline) -------

// Result of beam_bound_quick: ω in [lo, hi] per coordinate (ω3 = 1 − ω1 − ω2).
#define NLBT_QUICK_EMPTY 0    // no ray of the beam can hit the triangle
#define NLBT_QUICK_BOUNDED 1  // every ray that hits it has lo ≤ ω ≤ hi
#define NLBT_QUICK_UNKNOWN 2  // no usable plane (or a bump beam): ask beam_bound
struct BeamQuick {
    vec3 lo;
    vec3 hi;
    int state;
};

// The six supports m[k] (g_k·ω ≥ m[k] for g_k = beam_axis(k)) as a BeamQuick.
NLBT_FN BeamQuick beam_quick_of(float m[6]) {
    BeamQuick r;
    r.lo = vec3(m[0], m[1], m[2] + 1.0f);
    r.hi = vec3(-m[3], -m[4], 1.0f - m[5]);
    // Not clamped to the base: clipping the base at exactly its own edges would move them by a rounding.
    const vec3 lo = max(r.lo, vec3(0.0f)), hi = min(r.hi, vec3(1.0f));
    const bool empty =
        lo.x > hi.x || lo.y > hi.y || lo.z > hi.z || lo.x + lo.y + lo.z > 1.0f || hi.x + hi.y + hi.z < 1.0f;
    r.state = empty ? NLBT_QUICK_EMPTY : NLBT_QUICK_BOUNDED;
    return r;
}

// A cheap bound for pairs whose projection is small, where a pixel costs less than tight's five planes, hulls
// and refinement: the six coordinate half-planes of tight's first round on one plane, the valid plane through
// the triangle's centroid (or the base plane). Conservative by tight's argument (docs/BEAM_MATH.md §4: any
// valid plane, any half-plane that holds the expanded transfers). A plane that only approximately passes
// through the centroid (its depth along the mean direction, without the cubic) was tried: on diverging beams
// it lies a fraction of the depth away from far triangles, whose transfers then spread over much of the base
// (paper-scale teapot: 126 tested pixels a pair). C0 and S3 only: on bump sub-beams (Fig. 7) the quick test and
// the cluster test below cost more than they saved (cull 28 -> 45 ms, bounds 64 -> 69 ms a frame with hexagons
// never drawn, and hexagons drawn up to 32 px raised the overdraw sweep's 20° point from 2.5× to 3.3×).
NLBT_FN BeamQuick beam_bound_quick(NLBT_IN(BeamInfo) b, vec3 q1, vec3 q2, vec3 q3) {
    BeamQuick r;
    r.lo = vec3(0.0f);
    r.hi = vec3(1.0f);
    r.state = NLBT_QUICK_UNKNOWN;
    if ((b.info.y & NLBT_BEAM_FLAG_DEGENERATE) != 0u) {
        r.state = NLBT_QUICK_EMPTY;
        return r;
    }
    if ((b.info.y & NLBT_BEAM_FLAG_NO_CONE) != 0u || b.info.x == NLBT_BEAM_BUMP) return r;
    const BeamTri t = beam_tri(b, q1, q2, q3);
    const vec3 nb = beam_xyz(b.normal);
    // Behind the base (tight's step 2, with µb bounding how far S3 origins sit below Πb).
    const float below = b.info.x == NLBT_BEAM_S3 ? b.offsets.x : 0.0f;
    const float h0 = dot(beam_xyz(b.base[0]) - beam_centroid(b), nb);
    const float tol = 1e-6f * t.world;
    if (dot(t.q[0], nb) - h0 < -below - tol && dot(t.q[1], nb) - h0 < -below - tol &&
        dot(t.q[2], nb) - h0 < -below - tol) {
        r.state = NLBT_QUICK_EMPTY;
        return r;
    }
    const vec3 e1 = beam_xyz(b.extremal[0]), e2 = beam_xyz(b.extremal[1]), e3 = beam_xyz(b.extremal[2]);
    BeamPlane pl = beam_plane_through(b, (t.q[0] + t.q[1] + t.q[2]) / 3.0f, e1, e2, e3);
    if (!pl.valid) pl = beam_affine_plane(b, 0.0f, e1, e2, e3);
    if (!pl.valid) return r;
    const BeamPoints pts = beam_transfers(pl, t.q[0], t.q[1], t.q[2], e1, e2, e3);
    if (beam_points_size(pts) > 1e4f) return r;
    const float eps = beam_plane_eps(b, pl);
    const float err = beam_round_off(pl, beam_reach(pl, t), t.world);
    float m[6];
    for (int k = 0; k < 6; ++k) m[k] = beam_support(pl, pts, beam_axis(k), eps, err);
    return beam_quick_of(m);
}

// Can no ray of the beam hit anything inside the box [lo, hi] (world space)? A whole cluster of triangles
// rejected at once, before their own quick bounds. The quick bound's argument holds for any convex set: the
// transfer along a direction is affine in the point, so the transfers of a point in the box lie in the
// convex hull of its eight corners' transfers, and a ray direction in the cone e1..e3 transfers into the hull
// of the three (docs/BEAM_MATH.md §4). Conservative: false when unsure (no usable plane, bump beams).
NLBT_FN bool beam_box_empty(NLBT_IN(BeamInfo) b, vec3 lo, vec3 hi) {
    if ((b.info.y & NLBT_BEAM_FLAG_DEGENERATE) != 0u) return true;
    if ((b.info.y & NLBT_BEAM_FLAG_NO_CONE) != 0u || b.info.x == NLBT_BEAM_BUMP) return false;
    const vec3 pg = beam_centroid(b);
    const vec3 nb = beam_xyz(b.normal);
    const vec3 centre = 0.5f * (lo + hi) - pg, half_size = 0.5f * (hi - lo);
    const float world = length(pg) + length(max(abs(lo), abs(hi)));
    // Every corner behind the base (as beam_bound_quick).
    const float below = b.info.x == NLBT_BEAM_S3 ? b.offsets.x : 0.0f;
    const float h0 = dot(beam_xyz(b.base[0]) - pg, nb);
    if (dot(centre, nb) + dot(half_size, abs(nb)) - h0 < -below - 1e-6f * world) return true;
    // Wholly beyond a side plane (beam_side_planes; the planes are in world space, centre relative to pg).
    for (int e = 0; e < 3; ++e) {
        const vec3 n = beam_xyz(b.sides[e]);
        if (dot(n, centre + pg) - dot(abs(n), half_size) > b.sides[e].w + 1e-5f * world) return true;
    }
    const vec3 e1 = beam_xyz(b.extremal[0]), e2 = beam_xyz(b.extremal[1]), e3 = beam_xyz(b.extremal[2]);
    BeamPlane pl = beam_plane_through(b, centre, e1, e2, e3);
    if (!pl.valid) pl = beam_affine_plane(b, 0.0f, e1, e2, e3);
    if (!pl.valid) return false;
    vec3 e[3];
    e[0] = e1;
    e[1] = e2;
    e[2] = e3;
    // Per corner and cone direction the transfer's coordinates; m[k] the smallest g_k·ω.
    float m[6];
    for (int k = 0; k < 6; ++k) m[k] = 1e30f;
    float size = 0.0f, reach = 0.0f;
    for (int c = 0; c < 8; ++c) {
        const vec3 q = centre + vec3((c & 1) != 0 ? half_size.x : -half_size.x,
                                     (c & 2) != 0 ? half_size.y : -half_size.y,
                                     (c & 4) != 0 ? half_size.z : -half_size.z);
        reach = max(reach, length(q - pl.origin));
        const float h = dot(q - pl.origin, pl.n);
        for (int j = 0; j < 3; ++j) {
            const vec2 w = beam_transfer(pl, q, h, e[j]);
            size = max(size, max(abs(w.x), abs(w.y)));
            for (int k = 0; k < 6; ++k) m[k] = min(m[k], dot(beam_axis(k), w));
        }
    }
    if (size > 1e4f) return false;
    const float eps = beam_plane_eps(b, pl);
    const float err = beam_round_off(pl, reach, world);
    for (int k = 0; k < 6; ++k) m[k] -= beam_support_slack(pl, beam_axis(k), eps, err, size);
    return beam_quick_of(m).state == NLBT_QUICK_EMPTY;
}

// ---- entry point ---------------------------------------------------------------------------------------

// Bounding polygon of scene triangle q1 q2 q3 (world space) on beam b, for mode NLBT_BOUND_*; `tight` refines
// polygons of at least refine_min_area (beam_bound_tight).
NLBT_FN BeamBound beam_bound_refined(NLBT_IN(BeamInfo) b, vec3 q1, vec3 q2, vec3 q3, uint mode, float refine_min_area) {
    if ((b.info.y & NLBT_BEAM_FLAG_DEGENERATE) != 0u) return beam_bound_of(beam_poly_empty(), NLBT_CASE_EMPTY, 0, 0);
    if (mode == NLBT_BOUND_FULL) return beam_bound_of(beam_poly_base(), NLBT_CASE_FULL, 0, 0);
    const BeamTri t = beam_tri(b, q1, q2, q3);
    BeamBound r = beam_bound_of(beam_poly_empty(), NLBT_CASE_EMPTY, 0, 0);
    if (mode == NLBT_BOUND_PAPER) {
        r = beam_bound_paper(b, t);
    } else if (mode == NLBT_BOUND_HOU) {
        r = beam_bound_hou(b, t);
    } else {
        r = beam_bound_tight(b, t, refine_min_area);
    }
    r.poly = beam_poly_convex(beam_poly_reduce(beam_poly_convex(beam_poly_dedupe(r.poly)), NLBT_BEAM_POLY_MAX));
    if (r.poly.count < 3) r.table2_case = NLBT_CASE_EMPTY;
    return r;
}

// Bounding polygon of scene triangle q1 q2 q3 (world space) on beam b, for mode NLBT_BOUND_*.
NLBT_FN BeamBound beam_bound(NLBT_IN(BeamInfo) b, vec3 q1, vec3 q2, vec3 q3, uint mode) {
    return beam_bound_refined(b, q1, q2, q3, mode, 0.0f);
}

NLBT_GLSL_NAMESPACE_END

#if NLBT_BEAM_S3_REFINE
#include "shared/beam_s3_refine.glsl"
#endif

#endif
