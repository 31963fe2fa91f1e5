// Affine planes Πa(s) of a beam (App. A, Claim B.1), transfers onto them (§4.2), and the planes through a
// point (the cubic of Table 2's unique-projection case). Everything works relative to the base centroid,
// so that float precision depends on the beam's size rather than its distance from the world origin.
#ifndef NLBT_BEAM_PLANE_GLSL
#define NLBT_BEAM_PLANE_GLSL

#include "shared/beam_poly.glsl"
#include "shared/beam_prepare.glsl"

NLBT_GLSL_NAMESPACE_BEGIN

// Πa(s), the plane of Hi = Pi + s di, with the frame that maps plane points to base barycentrics.
struct BeamPlane {
    vec3 origin;      // H3(s), relative to the base centroid
    vec3 m1;          // H1 − H3
    vec3 m2;          // H2 − H3
    vec3 n;           // unit normal, on the side the cone directions point to
    vec3 nf;          // unit (m1 × m2), the frame's own orientation
    float area2;      // |m1 × m2|, twice the affine triangle's area
    float frame_err;  // rounding of the frame, in barycentric units per unit of coordinate magnitude
    float s;
    float sin_min;  // smallest sine of the angle between a cone direction and the plane
    bool valid;     // cone directions all strictly on one side, and the affine triangle not collapsed
};

NLBT_FN vec3 beam_centroid(NLBT_IN(BeamInfo) b) {
    return (beam_xyz(b.base[0]) + beam_xyz(b.base[1]) + beam_xyz(b.base[2])) / 3.0f;
}

// e1..e3 span the direction cone that transfers are taken along (extremal directions, or the di).
NLBT_FN BeamPlane beam_affine_plane(NLBT_IN(BeamInfo) b, float s, vec3 e1, vec3 e2, vec3 e3) {
    const vec3 pg = beam_centroid(b);
    const vec3 p1 = beam_xyz(b.base[0]), p2 = beam_xyz(b.base[1]), p3 = beam_xyz(b.base[2]);
    const vec3 d1 = beam_xyz(b.dirs[0]), d2 = beam_xyz(b.dirs[1]), d3 = beam_xyz(b.dirs[2]);
    BeamPlane pl;
    // Edges from differences first: Hi − H3 = (Pi − P3) + s (di − d3) keeps its precision for large s.
    pl.origin = p3 - pg + s * d3;
    pl.m1 = (p1 - p3) + s * (d1 - d3);
    pl.m2 = (p2 - p3) + s * (d2 - d3);
    pl.s = s;
    const vec3 nn = cross(pl.m1, pl.m2);
    const float area2 = length(nn);
    const float base2 = length(cross(p1 - p3, p2 - p3));
    pl.n = area2 > 0.0f ? nn / area2 : vec3(0.0f, 0.0f, 1.0f);
    pl.nf = pl.n;
    vec3 sines = vec3(dot(e1, pl.n) / length(e1), dot(e2, pl.n) / length(e2), dot(e3, pl.n) / length(e3));
    if (sines.x < 0.0f) {
        sines = -sines;
        pl.n = -pl.n;
    }
    pl.sin_min = min(min(sines.x, sines.y), sines.z);
    pl.valid = area2 > 1e-4f * base2 && pl.sin_min >= NLBT_BEAM_MIN_SIN;
    pl.area2 = max(area2, 1e-30f);
    // Rounding of the frame's corners, relative to the affine triangle's smallest height: barycentrics
    // of a point at coordinate magnitude w carry about this times (1 + w) of error.
    const float longest = max(max(length(pl.m1), length(pl.m2)), length(pl.m1 - pl.m2));
    const float corner_err = 2.4e-7f * (abs(s) + length(p1 - pg) + length(p2 - pg) + length(p3 - pg));
    pl.frame_err = corner_err * longest / pl.area2;
    return pl;
}

// Barycentric (ω1, ω2) of a point x (relative to the base centroid) on the plane. Cross products rather
// than the Gram matrix: the latter's determinant cancels catastrophically for thin affine triangles.
NLBT_FN vec2 beam_plane_coords(BeamPlane pl, vec3 x) {
    const vec3 r = x - pl.origin;
    return vec2(dot(cross(r, pl.m2), pl.nf), dot(cross(pl.m1, r), pl.nf)) / pl.area2;
}

// How far the linear function g·ω moves per unit of distance on the plane, sqrt(gᵀ G⁻¹ g) for the Gram
// matrix G of (m1, m2), which equals |g1 m2 − g2 m1| / |m1 × m2|. An expansion by ε on the plane shifts
// the half-plane g·ω ≥ c to c − ε · this.
NLBT_FN float beam_plane_dual(BeamPlane pl, vec2 g) {
    return length(g.x * pl.m2 - g.y * pl.m1) / pl.area2;
}

// Transfer(q, e, Πa): q moved along e onto the plane, as base barycentrics; h = (q − origin)·n, its height.
NLBT_FN vec2 beam_transfer(BeamPlane pl, vec3 q, float h, vec3 e) {
    return beam_plane_coords(pl, q - (h / dot(e, pl.n)) * e);
}

// The nine transfers Transfer(Qi, ej, Πa) (Table 2), as base barycentrics. q are relative to the centroid.
NLBT_FN BeamPoints beam_transfers(BeamPlane pl, vec3 q1, vec3 q2, vec3 q3, vec3 e1, vec3 e2, vec3 e3) {
    BeamPoints pts;
    vec3 q[3];
    q[0] = q1;
    q[1] = q2;
    q[2] = q3;
    vec3 e[3];
    e[0] = e1;
    e[1] = e2;
    e[2] = e3;
    for (int i = 0; i < 3; ++i) {
        const float h = dot(q[i] - pl.origin, pl.n);
        for (int j = 0; j < 3; ++j) {
            pts.p[3 * i + j] = beam_transfer(pl, q[i], h, e[j]);
        }
    }
    pts.count = 9;
    return pts;
}

// The affine planes through x (relative to the centroid) have the parameters s where N(s)·(x − H1(s)) = 0, a cubic
// (leading coefficient −d1·(d2−d1)×(d3−d1), zero for symmetric or twisted beams; beam_solve_cubic then falls back
// to the quadratic). Its coefficients k (xyzw: s³ .. s⁰) are in s / len, len the base's size, so that they are
// commensurate.
struct BeamPlaneCubic {
    vec4 k;
    float len;
};

NLBT_FN BeamPlaneCubic beam_plane_cubic(NLBT_IN(BeamInfo) b, vec3 x) {
    const vec3 pg = beam_centroid(b);
    const vec3 p1 = beam_xyz(b.base[0]) - pg;
    const vec3 d1 = beam_xyz(b.dirs[0]);
    const vec3 a = beam_xyz(b.dirs[1]) - d1, c = beam_xyz(b.dirs[2]) - d1;
    const vec3 ea = beam_xyz(b.base[1]) - beam_xyz(b.base[0]), ec = beam_xyz(b.base[2]) - beam_xyz(b.base[0]);
    const vec3 n0 = cross(ea, ec);
    const vec3 n1 = cross(ea, c) + cross(a, ec);
    const vec3 n2 = cross(a, c);
    const vec3 g = x - p1;
    BeamPlaneCubic r;
    r.len = max(sqrt(length(n0)), 1e-30f);
    r.k = vec4(-dot(n2, d1) * r.len * r.len * r.len, (dot(n2, g) - dot(n1, d1)) * r.len * r.len,
               (dot(n1, g) - dot(n0, d1)) * r.len, dot(n0, g));
    return r;
}

// Every root s of that cubic: the parameters of the affine planes through x.
NLBT_FN BeamRoots beam_planes_through(NLBT_IN(BeamInfo) b, vec3 x) {
    const BeamPlaneCubic c = beam_plane_cubic(b, x);
    BeamRoots r = beam_solve_cubic(c.k.x, c.k.y, c.k.z, c.k.w);
    for (int i = 0; i < r.count; ++i) r.r[i] *= c.len;
    return r;
}

// One root of the planes-through cubic by Newton's method, started where the plane at x's height over the base
// would be (exact when every di·nb is the same); ok = false when it does not settle within 5 steps.
NLBT_FN float beam_plane_newton(NLBT_IN(BeamInfo) b, vec3 x, NLBT_OUT(bool) ok) {
    const BeamPlaneCubic c = beam_plane_cubic(b, x);
    const vec3 nb = beam_xyz(b.normal);
    const float dn =
        (dot(beam_xyz(b.dirs[0]), nb) + dot(beam_xyz(b.dirs[1]), nb) + dot(beam_xyz(b.dirs[2]), nb)) / 3.0f;
    float s = dn > 0.0f ? dot(x - (beam_xyz(b.base[0]) - beam_centroid(b)), nb) / (dn * c.len) : 0.0f;
    ok = false;
    for (int it = 0; it < 5; ++it) {
        const float f = ((c.k.x * s + c.k.y) * s + c.k.z) * s + c.k.w;
        const float slope = (3.0f * c.k.x * s + 2.0f * c.k.y) * s + c.k.z;
        const float size = ((abs(c.k.x) * abs(s) + abs(c.k.y)) * abs(s) + abs(c.k.z)) * abs(s) + abs(c.k.w);
        if (abs(f) <= 1e-5f * size) {
            ok = true;
            break;
        }
        if (!(abs(slope) > 0.0f)) break;
        s -= f / slope;
    }
    return s * c.len;
}

// Roots in decreasing order (the paper takes the largest t).
NLBT_FN BeamRoots beam_roots_sorted_down(BeamRoots r) {
    for (int i = 0; i < r.count; ++i) {
        for (int j = i + 1; j < r.count; ++j) {
            if (r.r[j] > r.r[i]) {
                const float t = r.r[i];
                r.r[i] = r.r[j];
                r.r[j] = t;
            }
        }
    }
    return r;
}

// Is x (relative to the centroid) inside the C0 beam frustum: a projection with ω ≥ 0 and t ≥ 0?
// (For S3 and bump beams the C0 frustum stands in; Table 2 only uses this to pick its case.)
NLBT_FN bool beam_c0_inside(NLBT_IN(BeamInfo) b, vec3 x) {
    const BeamRoots r = beam_planes_through(b, x);
    for (int i = 0; i < r.count; ++i) {
        if (r.r[i] < 0.0f) continue;
        const BeamPlane pl =
            beam_affine_plane(b, r.r[i], beam_xyz(b.dirs[0]), beam_xyz(b.dirs[1]), beam_xyz(b.dirs[2]));
        const vec2 w = beam_plane_coords(pl, x);
        if (w.x >= -1e-6f && w.y >= -1e-6f && w.x + w.y <= 1.0f + 1e-6f) return true;
    }
    return false;
}

NLBT_GLSL_NAMESPACE_END

#endif
