// Per-beam precomputation (App. A): base normal and grazing clamp, S3 control points, extremal directions,
// maximum offsets µb/µd (Eq. 8), threshold parameter t_res, and the bounding cone with its sphere test (Eq. 6).
#ifndef NLBT_BEAM_PREPARE_GLSL
#define NLBT_BEAM_PREPARE_GLSL

#include "shared/beam_param.glsl"
#include "shared/beam_roots.glsl"

// Smallest sine of the angle a direction may make with a plane it is transferred onto (0.25°): below
// it float transfers lose all precision, so such planes are not used.
#define NLBT_BEAM_MIN_SIN 4.3633e-3f
#define NLBT_BEAM_CLAMP_STEPS 6

NLBT_GLSL_NAMESPACE_BEGIN

// Minimum elevation (sine) of the vertex directions above Πb at each clamp step: 1°, 3°, 8°, 20°, 45°, 90°.
// S3 beams step up until all ten control directions point above the base plane.
NLBT_FN float beam_clamp_sin(int level) {
    if (level <= 0) return 0.0174524f;
    if (level == 1) return 0.0523360f;
    if (level == 2) return 0.1391731f;
    if (level == 3) return 0.3420201f;
    if (level == 4) return 0.7071068f;
    return 1.0f;
}

// Turns unit d towards nb, keeping its azimuth, until d·nb ≥ min_sin (§4.1: all rays to one side of Πb).
NLBT_FN vec3 beam_clamp_direction(vec3 d, vec3 nb, float min_sin) {
    const float e = dot(d, nb);
    if (e >= min_sin) return d;
    const vec3 t = d - e * nb;
    const float tl = length(t);
    if (tl < 1e-12f || min_sin >= 1.0f) return nb;
    return normalize(t * (sqrt(1.0f - min_sin * min_sin) / tl) + nb * min_sin);
}

// Barycentric coordinates of x in triangle f1 f2 f3, all on one plane with normal nrm.
NLBT_FN vec3 beam_plane_bary(vec3 x, vec3 f1, vec3 f2, vec3 f3, vec3 nrm) {
    const float area = dot(cross(f2 - f1, f3 - f1), nrm);
    return vec3(dot(cross(f2 - x, f3 - x), nrm), dot(cross(f3 - x, f1 - x), nrm), dot(cross(f1 - x, f2 - x), nrm)) /
           area;
}

// Corner i of the triangle {λ ≥ m} (λ barycentric in frame f): λi = 1 − (sum of the other two m), λj = mj.
NLBT_FN vec3 beam_frame_corner(int i, vec3 m, vec3 f1, vec3 f2, vec3 f3) {
    vec3 l = m;
    l[i] = 1.0f - (m.x + m.y + m.z - m[i]);
    return l.x * f1 + l.y * f2 + l.z * f3;
}

// App. A extremal directions. The C0 cone's cross-section with {x·nb = 1} is the triangle D of the
// scaled di; S3 bounds its ten control directions (convex hull property) by a triangle with edges
// parallel to D; bump grows every edge so that all directions within δ of the C0 cone stay inside.
// Returns false when no such cone stays above Πb (bump beams with δ close to the rays' elevation).
NLBT_FN bool beam_extremal(NLBT_INOUT(BeamInfo) b, BeamControl dir_ctrl, float delta) {
    const vec3 nb = beam_xyz(b.normal);
    vec3 dd[3];
    for (int i = 0; i < 3; ++i) dd[i] = beam_xyz(b.dirs[i]) / b.dirs[i].w;
    if (b.info.x == NLBT_BEAM_C0) {
        for (int i = 0; i < 3; ++i) b.extremal[i] = vec4(dd[i], 0.0f);
        return true;
    }
    // Frame: D itself, or the base triangle's shape lifted onto the plane when D is (nearly) a point or a line.
    vec3 f1 = dd[0], f2 = dd[1], f3 = dd[2];
    const float d_area = length(cross(f2 - f1, f3 - f1));
    const float d_edge2 = max(max(dot(f2 - f1, f2 - f1), dot(f3 - f2, f3 - f2)), dot(f1 - f3, f1 - f3));
    if (!(d_area > 1e-2f * d_edge2 && d_area > 1e-6f)) {
        // Centred on D and of unit size, so that no large coordinates cancel in float.
        const vec3 pg = (beam_xyz(b.base[0]) + beam_xyz(b.base[1]) + beam_xyz(b.base[2])) / 3.0f;
        const vec3 dg = (dd[0] + dd[1] + dd[2]) / 3.0f;
        const float size = length(beam_xyz(b.base[1]) - beam_xyz(b.base[0]));
        f1 = dg + (beam_xyz(b.base[0]) - pg) / size;
        f2 = dg + (beam_xyz(b.base[1]) - pg) / size;
        f3 = dg + (beam_xyz(b.base[2]) - pg) / size;
    }
    // Support lines of the points in the frame's three edge directions: per-coordinate minima of λ.
    vec3 m = beam_plane_bary(dd[0], f1, f2, f3, nb);
    m = min(m, beam_plane_bary(dd[1], f1, f2, f3, nb));
    m = min(m, beam_plane_bary(dd[2], f1, f2, f3, nb));
    if (b.info.x == NLBT_BEAM_S3) {
        for (int i = 3; i < 10; ++i) {
            m = min(m, beam_plane_bary(dir_ctrl.c[i] / dot(dir_ctrl.c[i], nb), f1, f2, f3, nb));
        }
    } else {
        // Bump: a unit u within δ of a cone direction c has u·mk ≥ −sin δ for the inner normal mk of the
        // plane through the origin and support line k, and |u / (u·nb)| ≤ 1 / sin(θ2 − δ) with θ2 the
        // smallest elevation of the di. So u/(u·nb) satisfies x·mk ≥ −sin δ / sin(θ2 − δ): a line parallel to k.
        const float theta2 = asin(min(min(b.dirs[0].w, b.dirs[1].w), b.dirs[2].w));
        const float room = theta2 - delta;
        if (room < 2.0f * NLBT_BEAM_MIN_SIN) return false;
        const float reach = sin(delta) / sin(room);
        const float frame_area = length(cross(f2 - f1, f3 - f1));
        vec3 fr[3];
        fr[0] = f1;
        fr[1] = f2;
        fr[2] = f3;
        vec3 grown = m;
        for (int k = 0; k < 3; ++k) {
            const vec3 edge = fr[(k + 2) % 3] - fr[(k + 1) % 3];
            const vec3 e = normalize(edge);
            const vec3 s = beam_frame_corner((k + 1) % 3, m, f1, f2, f3);
            vec3 mk = normalize(cross(e, s));
            // The inner side of line k is where λk grows, towards frame vertex k.
            if (dot(mk, s + fr[k] - fr[(k + 1) % 3]) < 0.0f) mk = -mk;
            const float mt = length(mk - dot(mk, nb) * nb);
            const float height = frame_area / length(edge);
            grown[k] = m[k] - reach / (mt * height);
        }
        m = grown;
    }
    for (int i = 0; i < 3; ++i) b.extremal[i] = vec4(beam_frame_corner(i, m, f1, f2, f3), 0.0f);
    return true;
}

// The beam's side planes (BeamInfo::sides), a three-sided prism around its rays that is tighter than the Eq. 6
// cone, whose circle around a triangular beam holds about 2.4 times its cross-section. Every ray's origin lies in
// the convex hull of the origin control points (C0: the base triangle; S3: the Bernstein patch's hull) and its
// direction in the cone of the extremal directions d̂m (scaled to d̂m·nb = 1). For base edge Pi → Pj with u the
// base plane's outward direction perpendicular to it, n ∝ u − τ nb with τ = max_m u·d̂m gives n·d̂m ≤ 0 for every m,
// so along any ray n·x never grows past its origin's, which is at most w = max_k n·Ck over the control points:
// the plane leans out as far as the widest direction, or in, for converging beams. Not for bump beams (mapped
// directions) nor beams without a cone.
NLBT_FN void beam_side_planes(NLBT_INOUT(BeamInfo) b) {
    for (int e = 0; e < 3; ++e) b.sides[e] = vec4(0.0f);
    if ((b.info.y & (NLBT_BEAM_FLAG_NO_CONE | NLBT_BEAM_FLAG_DEGENERATE)) != 0u || b.info.x == NLBT_BEAM_BUMP)
        return;
    const vec3 nb = beam_xyz(b.normal);
    for (int e = 0; e < 3; ++e) {
        const vec3 pi = beam_xyz(b.base[e]), pj = beam_xyz(b.base[(e + 1) % 3]), pk = beam_xyz(b.base[(e + 2) % 3]);
        vec3 u = cross(pj - pi, nb);
        if (dot(u, pk - pi) > 0.0f) u = -u;
        const float len = length(u);
        if (!(len > 0.0f)) return;
        u /= len;
        // A hair more than the widest direction, so that rounding leaves every n·d̂m ≤ 0.
        float tau = -3.0e38f;
        for (int m = 0; m < 3; ++m) tau = max(tau, dot(u, beam_xyz(b.extremal[m])));
        const vec3 n = normalize(u - (tau + 1e-5f) * nb);
        float w = -3.0e38f;
        for (int k = 0; k < 10; ++k) w = max(w, dot(n, beam_xyz(b.ctrl_pos[k])));
        b.sides[e] = vec4(n, w);
    }
}

// Do all three points lie beyond one of the beam's side planes (no ray can reach the triangle)? slack: the
// rounding allowance in world units.
NLBT_FN bool beam_sides_exclude(NLBT_IN(BeamInfo) b, vec3 q1, vec3 q2, vec3 q3, float slack) {
    for (int e = 0; e < 3; ++e) {
        const vec3 n = beam_xyz(b.sides[e]);
        const float w = b.sides[e].w + slack;
        if (dot(n, q1) > w && dot(n, q2) > w && dot(n, q3) > w) return true;
    }
    return false;
}

// Beam → BeamInfo. Directions are clamped (§4.1); the clamped ones are what the fragment stage must use.
// They are unit unless the beam asks for NLBT_BEAM_KEEP_LENGTHS (C0 and S3 only).
NLBT_FN BeamInfo beam_prepare(Beam beam) {
    BeamInfo b;
    const vec3 p1 = beam_xyz(beam.base[0]), p2 = beam_xyz(beam.base[1]), p3 = beam_xyz(beam.base[2]);
    const vec3 n0 = cross(p2 - p1, p3 - p1);
    const float area2 = length(n0);
    uint flags = 0u;
    if (!(area2 > 1e-12f * (dot(p2 - p1, p2 - p1) + dot(p3 - p1, p3 - p1)))) flags |= NLBT_BEAM_FLAG_DEGENERATE;
    vec3 nb = area2 > 0.0f ? n0 / area2 : vec3(0.0f, 0.0f, 1.0f);
    vec3 d[3];
    vec3 nrm[3];
    for (int i = 0; i < 3; ++i) {
        const vec3 di = beam_xyz(beam.dirs[i]);
        d[i] = length(di) > 0.0f ? normalize(di) : nb;
        const vec3 ni = beam_xyz(beam.normals[i]);
        nrm[i] = length(ni) > 0.0f ? normalize(ni) : nb;
    }
    // Relative lengths (NLBT_BEAM_KEEP_LENGTHS), scaled to a mean of 1 so that the affine-plane
    // parameter s keeps the magnitude it has for unit directions. The clamp below turns the unit part.
    float rel_len[3];
    rel_len[0] = 1.0f;
    rel_len[1] = 1.0f;
    rel_len[2] = 1.0f;
    if ((beam.kind.y & NLBT_BEAM_KEEP_LENGTHS) != 0u && beam.kind.x != NLBT_BEAM_BUMP) {
        const float l1 = length(beam_xyz(beam.dirs[0])), l2 = length(beam_xyz(beam.dirs[1])),
                    l3 = length(beam_xyz(beam.dirs[2]));
        const float mean_len = (l1 + l2 + l3) / 3.0f;
        if (l1 > 0.0f && l2 > 0.0f && l3 > 0.0f && mean_len < 3.0e38f) {
            rel_len[0] = l1 / mean_len;
            rel_len[1] = l2 / mean_len;
            rel_len[2] = l3 / mean_len;
        }
    }
    if (dot(d[0] + d[1] + d[2], nb) < 0.0f) nb = -nb;
    b.base[0] = vec4(p1, area2 / max(length(p3 - p2), 1e-30f));
    b.base[1] = vec4(p2, area2 / max(length(p1 - p3), 1e-30f));
    b.base[2] = vec4(p3, area2 / max(length(p2 - p1), 1e-30f));
    b.info = uvec4(beam.kind.x, 0u, 0u, 0u);

    // Grazing clamp; S3 beams step it up until every control direction is above Πb as well.
    BeamControl dir_ctrl;
    int level = 0;
    for (; level < NLBT_BEAM_CLAMP_STEPS; ++level) {
        const float min_sin = beam_clamp_sin(level);
        vec3 c[3];
        for (int i = 0; i < 3; ++i) c[i] = beam_clamp_direction(d[i], nb, min_sin) * rel_len[i];
        if (beam.kind.x == NLBT_BEAM_S3) {
            dir_ctrl = beam_s3_control(c[0], c[1], c[2], nrm[0], nrm[1], nrm[2]);
        } else {
            dir_ctrl = beam_linear_control(c[0], c[1], c[2]);
        }
        bool above = true;
        for (int i = 3; i < 10; ++i) above = above && dot(dir_ctrl.c[i], nb) >= min_sin * length(dir_ctrl.c[i]);
        if (above || level == NLBT_BEAM_CLAMP_STEPS - 1) {
            for (int i = 0; i < 3; ++i) {
                if (dot(c[i], d[i]) < 0.9999999f * rel_len[i]) flags |= NLBT_BEAM_FLAG_CLAMPED;
                d[i] = c[i];
            }
            break;
        }
    }
    b.info.z = uint(level);
    for (int i = 0; i < 3; ++i) b.dirs[i] = vec4(d[i], dot(d[i], nb));

    BeamControl pos_ctrl = beam.kind.x == NLBT_BEAM_S3 ? beam_s3_control(p1, p2, p3, nrm[0], nrm[1], nrm[2])
                                                       : beam_linear_control(p1, p2, p3);
    const BeamControl pos_lin = beam_linear_control(p1, p2, p3);
    const BeamControl dir_lin = beam_linear_control(d[0], d[1], d[2]);
    float mu_b = 0.0f, mu_d = 0.0f;
    for (int i = 0; i < 10; ++i) {
        b.ctrl_pos[i] = vec4(pos_ctrl.c[i], 0.0f);
        b.ctrl_dir[i] = vec4(dir_ctrl.c[i], 0.0f);
        // Eq. 8 bounded through the convex hull property of the control-point differences.
        mu_b = max(mu_b, length(pos_ctrl.c[i] - pos_lin.c[i]));
        mu_d = max(mu_d, length(dir_ctrl.c[i] - dir_lin.c[i]));
    }
    b.normal = vec4(nb, 0.0f);

    const float delta = beam.kind.x == NLBT_BEAM_BUMP ? clamp(beam.bump.x, 0.0f, 1.4f) : 0.0f;
    if (beam.kind.x == NLBT_BEAM_BUMP && (beam.kind.y & NLBT_BEAM_MAPPED) != 0u) flags |= NLBT_BEAM_FLAG_MAPPED;
    // A δ past the clamp (80°: a normal map's texels tilted beyond 40°) leaves no cone known to hold the rays.
    if (!beam_extremal(b, dir_ctrl, delta) || (beam.kind.x == NLBT_BEAM_BUMP && !(beam.bump.x <= 1.4f)))
        flags |= NLBT_BEAM_FLAG_NO_CONE;
    float sin_min = 1.0f;
    for (int i = 0; i < 3; ++i) {
        if ((flags & NLBT_BEAM_FLAG_NO_CONE) != 0u) b.extremal[i] = vec4(d[i] / b.dirs[i].w, 0.0f);
        sin_min = min(sin_min, 1.0f / length(beam_xyz(b.extremal[i])));
    }
    b.offsets = vec4(mu_b, mu_d, sin_min, delta);
    const vec3 u1 = normalize(d[0]), u2 = normalize(d[1]), u3 = normalize(d[2]);
    const float phi = acos(clamp(min(min(dot(u1, u2), dot(u2, u3)), dot(u3, u1)), -1.0f, 1.0f));
    b.bump = vec4(tan(delta), beam.bump.y, beam.bump.z, phi);

    // App. A threshold plane: fi(t) = N(t)·di with N(t) = N0 + t N1 + t² N2 the affine triangle's normal.
    // t is scaled by the base size so that the quadratic's coefficients are of one magnitude.
    const vec3 a = d[1] - d[0], c = d[2] - d[0];
    const vec3 n1 = cross(p2 - p1, c) + cross(a, p3 - p1);
    const vec3 n2 = cross(a, c);
    const float len = max(sqrt(area2), 1e-30f);
    float t_res = 0.0f;
    for (int i = 0; i < 3; ++i) {
        const BeamRoots r = beam_solve_quadratic(dot(n2, d[i]) * len * len, dot(n1, d[i]) * len, dot(n0, d[i]));
        for (int j = 0; j < r.count; ++j) t_res = max(t_res, r.r[j] * len);
    }
    b.normal.w = t_res;

    // Eq. 6 bounding cone. Widening θC to at least 1e-3 keeps PC finite for parallel beams, and a wider
    // cone (PC moved back accordingly) still contains the beam (App. B.7 holds for any larger θC).
    vec3 dc = vec3(0.0f);
    for (int i = 0; i < 3; ++i) dc += normalize(beam_xyz(b.extremal[i]));
    dc = normalize(dc);
    float cos_c = 1.0f;
    for (int i = 0; i < 3; ++i) cos_c = min(cos_c, dot(normalize(beam_xyz(b.extremal[i])), dc));
    const vec3 pg = (p1 + p2 + p3) / 3.0f;
    float radius = 0.0f;
    for (int i = 0; i < 10; ++i) radius = max(radius, length(pos_ctrl.c[i] - pg));
    // Without a valid extremal cone (bump) the perturbed rays are not inside the cone of the d̂ used here.
    if (cos_c <= 1e-3f || (flags & NLBT_BEAM_FLAG_NO_CONE) != 0u) flags |= NLBT_BEAM_FLAG_WIDE_CONE;
    const float theta_c = max(acos(clamp(cos_c, -1.0f, 1.0f)), 1e-3f);
    b.cone_axis = vec4(dc, cos(theta_c));
    b.cone_apex = vec4(pg - dc * (radius / sin(theta_c)), theta_c);
    b.info.y = flags;
    beam_side_planes(b);
    return b;
}

// §4.7.1: does the sphere (center o, radius r) meet the beam's bounding cone? Conservative: true when unsure.
NLBT_FN bool beam_cone_meets_sphere(NLBT_IN(BeamInfo) b, vec3 o, float r) {
    if ((b.info.y & NLBT_BEAM_FLAG_WIDE_CONE) != 0u) return true;
    const vec3 v = o - beam_xyz(b.cone_apex);
    const float dist = length(v);
    if (dist <= r) return true;
    const float theta_s = asin(min(r / dist, 1.0f));
    const float angle = min(b.cone_apex.w + theta_s, 3.14159265f);
    return dot(v / dist, beam_xyz(b.cone_axis)) > cos(angle) - 1e-6f;
}

// §4.7.1 per object or triangle: can a ray of the beam hit something inside the sphere? The Eq. 6 cone
// reaches back from the base to its apex, behind the reflector (for a planar mirror, to near the virtual
// eye), so it keeps things behind the mirror. Every ray, though, starts within µb of the base plane (the
// origins' offset bound, 0 for C0 and bump) and goes to the side nb points to (the clamp keeps every
// direction, S3 control directions included, above Πb; bump beams with a valid extremal cone stay inside
// it). So a sphere wholly more than µb behind the base plane cannot be hit.
// The sphere that per-triangle culling tests: centred on the triangle's centroid, through its farthest corner.
NLBT_FN vec4 beam_triangle_sphere(vec3 a, vec3 b, vec3 c) {
    const vec3 m = (a + b + c) / 3.0f;
    return vec4(m, max(max(distance(m, a), distance(m, b)), distance(m, c)));
}

NLBT_FN bool beam_may_reach(NLBT_IN(BeamInfo) b, vec3 centre, float radius) {
    if (!beam_cone_meets_sphere(b, centre, radius)) return false;
    const vec3 p1 = beam_xyz(b.base[0]);
    const float slack = 1e-5f * (length(p1) + length(centre) + radius);
    // Without an extremal cone rays may leave below the base plane; side planes (a bump sub-beam's, fitted to its
    // rays) still hold.
    if ((b.info.y & NLBT_BEAM_FLAG_NO_CONE) == 0u) {
        const float h = dot(centre - p1, beam_xyz(b.normal));
        if (h < -(radius + b.offsets.x + slack)) return false;
    }
    // Wholly beyond a side plane (zero planes never are).
    for (int e = 0; e < 3; ++e)
        if (dot(beam_xyz(b.sides[e]), centre) - b.sides[e].w > radius + slack) return false;
    return true;
}

// The same for a triangle: its sphere, then its corners against the side planes (a sphere around a long triangle
// reaches much further than its corners do).
NLBT_FN bool beam_may_reach_triangle(NLBT_IN(BeamInfo) b, vec4 sphere, vec3 q1, vec3 q2, vec3 q3) {
    if (!beam_may_reach(b, beam_xyz(sphere), sphere.w)) return false;
    const float slack = 1e-5f * (length(beam_xyz(b.base[0])) + length(beam_xyz(sphere)) + sphere.w);
    return !beam_sides_exclude(b, q1, q2, q3, slack);
}

// Back-face culling against the beam, for single-sided surfaces (the beam pass's side rule: `sides` ≥ 0 both
// sides, -1 only rays with d·n ≤ 0, -2 only rays with d·n > 0, for n the counter-clockwise winding's normal,
// any length). Can some ray of the beam meet the triangle from an allowed side? Every ray direction is a
// positive combination of the extremal directions, so when all three lie strictly on the refused side, every
// ray does. A reflector's own triangles around a beam's base face the way the base does, and a closed mesh turns
// half its triangles away from any beam. Conservative: true when unsure (no cone).
NLBT_FN bool beam_may_face(NLBT_IN(BeamInfo) b, vec3 n, float sides) {
    if (sides >= 0.0f || (b.info.y & NLBT_BEAM_FLAG_NO_CONE) != 0u) return true;
    const float refused = sides == -1.0f ? 1.0f : -1.0f;  // rays with refused · (d·n) > 0 cannot hit
    for (int i = 0; i < 3; ++i) {
        const vec3 e = beam_xyz(b.extremal[i]);
        if (refused * dot(e, n) <= 1e-4f * length(e) * length(n)) return true;
    }
    return false;
}

NLBT_GLSL_NAMESPACE_END

#endif
