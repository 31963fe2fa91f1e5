// `tight` refinement for S3 beams: the bound so far is re-bounded on the S3 sub-beam over a small sub-triangle
// of the base (blossomed control points), whose offsets from its own linear part shrink with the square of the
// sub-triangle's size. Included by beam_bounds.glsl after beam_tight_round; why it is conservative: BEAM_MATH §4.
#ifndef NLBT_BEAM_S3_REFINE_GLSL
#define NLBT_BEAM_S3_REFINE_GLSL

// Rounds of S3 refinement (0: off). On the curved-mirror test (beam_s3_refine_test, all five planes per round)
// overdraw goes 255 → 4.1 with two rounds, 1.9 with three (bounding triangles wider than 0.3 split in four).
#ifndef NLBT_BEAM_S3_REFINE_ROUNDS
#define NLBT_BEAM_S3_REFINE_ROUNDS 3
#endif
// Planes of each sub-beam round (beam_tight_round's numbering: 0 base, 1 centroid, 2–4 vertices). Base and
// centroid: curved-mirror test overdraw 2.30 at 68 µs a pair (CPU, random S3 pairs); all five: 1.90 at 118 µs;
// the centroid alone: 3.60 at 53 µs. Fewer planes also keep the shaders that inline this smaller.
#ifndef NLBT_BEAM_S3_REFINE_FIRST
#define NLBT_BEAM_S3_REFINE_FIRST 0
#endif
#ifndef NLBT_BEAM_S3_REFINE_LAST
#define NLBT_BEAM_S3_REFINE_LAST 1
#endif
// Sub-triangles narrower than this (in base barycentrics) are not refined further: the float sub-beam's
// corner differences would carry too little precision for its ε to mean anything.
#define NLBT_BEAM_S3_MIN_SPAN 1e-3f
// Bounding triangles wider than this (of the base's 1) are split into four sub-beams rather than one.
#ifndef NLBT_BEAM_S3_SPLIT
#define NLBT_BEAM_S3_SPLIT 0.3f
#endif

NLBT_GLSL_NAMESPACE_BEGIN

NLBT_FN BeamControl beam_control_of(vec4 c0, vec4 c1, vec4 c2, vec4 c3, vec4 c4, vec4 c5, vec4 c6, vec4 c7, vec4 c8,
                                    vec4 c9) {
    BeamControl k;
    k.c[0] = beam_xyz(c0);
    k.c[1] = beam_xyz(c1);
    k.c[2] = beam_xyz(c2);
    k.c[3] = beam_xyz(c3);
    k.c[4] = beam_xyz(c4);
    k.c[5] = beam_xyz(c5);
    k.c[6] = beam_xyz(c6);
    k.c[7] = beam_xyz(c7);
    k.c[8] = beam_xyz(c8);
    k.c[9] = beam_xyz(c9);
    return k;
}

// The blossom f(u, v, w) of a cubic Bézier triangle (order 300 030 003 210 120 021 012 102 201 111): three
// de Casteljau rounds with three different barycentric points. f(u, u, u) is the cubic at u.
NLBT_FN vec3 beam_blossom(BeamControl k, vec3 u, vec3 v, vec3 w) {
    // Cubic → quadratic at u: 200 020 002 110 011 101.
    const vec3 q200 = u.x * k.c[0] + u.y * k.c[3] + u.z * k.c[8];
    const vec3 q020 = u.x * k.c[4] + u.y * k.c[1] + u.z * k.c[5];
    const vec3 q002 = u.x * k.c[7] + u.y * k.c[6] + u.z * k.c[2];
    const vec3 q110 = u.x * k.c[3] + u.y * k.c[4] + u.z * k.c[9];
    const vec3 q011 = u.x * k.c[9] + u.y * k.c[5] + u.z * k.c[6];
    const vec3 q101 = u.x * k.c[8] + u.y * k.c[9] + u.z * k.c[7];
    // Quadratic → linear at v, then the point at w.
    const vec3 l100 = v.x * q200 + v.y * q110 + v.z * q101;
    const vec3 l010 = v.x * q110 + v.y * q020 + v.z * q011;
    const vec3 l001 = v.x * q101 + v.y * q011 + v.z * q002;
    return w.x * l100 + w.y * l010 + w.z * l001;
}

// The same cubic restricted to the triangle with corners a, b, c (base barycentrics), as Bézier control points
// over that triangle's own barycentrics: control point ijk is the blossom with i a's, j b's and k c's.
NLBT_FN BeamControl beam_sub_control(BeamControl k, vec3 a, vec3 b, vec3 c) {
    BeamControl s;
    s.c[0] = beam_blossom(k, a, a, a);
    s.c[1] = beam_blossom(k, b, b, b);
    s.c[2] = beam_blossom(k, c, c, c);
    s.c[3] = beam_blossom(k, a, a, b);
    s.c[4] = beam_blossom(k, a, b, b);
    s.c[5] = beam_blossom(k, b, b, c);
    s.c[6] = beam_blossom(k, b, c, c);
    s.c[7] = beam_blossom(k, a, c, c);
    s.c[8] = beam_blossom(k, a, a, c);
    s.c[9] = beam_blossom(k, a, b, c);
    return s;
}

// The S3 sub-beam of b over the triangle with corners M + σ ei (σ = 1 − ΣM; σ < 0 is a triangle turned upside
// down, {ω ≤ M}): the rays of b from that triangle, with corners O(ck), directions d(ck) and the blossomed control
// points, so that its ray at sub-barycentrics λ is b's ray at ω = M + σ λ. Only what beam_tight_round reads is
// filled (base, dirs, extremal, normal, control points, kind); false when the sub-base is degenerate or a
// control direction does not point above it (then there is no cone for the convex hull argument).
NLBT_FN bool beam_s3_sub_beam(NLBT_IN(BeamInfo) b, vec3 corner_m, NLBT_OUT(BeamInfo) sub) {
    const float sigma = 1.0f - (corner_m.x + corner_m.y + corner_m.z);
    const vec3 a = corner_m + vec3(sigma, 0.0f, 0.0f);
    const vec3 bc = corner_m + vec3(0.0f, sigma, 0.0f);
    const vec3 c = corner_m + vec3(0.0f, 0.0f, sigma);
    // Blossomed relative to P1 and d1: rounding then scales with the beam's size and spread, not with its
    // distance from the world origin (a sub-beam far away would otherwise be distorted by more than its ε).
    const vec3 p0 = beam_xyz(b.ctrl_pos[0]), d0 = beam_xyz(b.ctrl_dir[0]);
    BeamControl pos = beam_sub_control(
        beam_control_of(vec4(0.0f), b.ctrl_pos[1] - vec4(p0, 0.0f), b.ctrl_pos[2] - vec4(p0, 0.0f),
                        b.ctrl_pos[3] - vec4(p0, 0.0f), b.ctrl_pos[4] - vec4(p0, 0.0f), b.ctrl_pos[5] - vec4(p0, 0.0f),
                        b.ctrl_pos[6] - vec4(p0, 0.0f), b.ctrl_pos[7] - vec4(p0, 0.0f), b.ctrl_pos[8] - vec4(p0, 0.0f),
                        b.ctrl_pos[9] - vec4(p0, 0.0f)),
        a, bc, c);
    BeamControl dir = beam_sub_control(
        beam_control_of(vec4(0.0f), b.ctrl_dir[1] - vec4(d0, 0.0f), b.ctrl_dir[2] - vec4(d0, 0.0f),
                        b.ctrl_dir[3] - vec4(d0, 0.0f), b.ctrl_dir[4] - vec4(d0, 0.0f), b.ctrl_dir[5] - vec4(d0, 0.0f),
                        b.ctrl_dir[6] - vec4(d0, 0.0f), b.ctrl_dir[7] - vec4(d0, 0.0f), b.ctrl_dir[8] - vec4(d0, 0.0f),
                        b.ctrl_dir[9] - vec4(d0, 0.0f)),
        a, bc, c);
    for (int i = 0; i < 10; ++i) {
        pos.c[i] += p0;
        dir.c[i] += d0;
    }
    sub = b;
    const vec3 p1 = pos.c[0], p2 = pos.c[1], p3 = pos.c[2];
    const vec3 n0 = cross(p2 - p1, p3 - p1);
    const float area2 = length(n0);
    if (!(area2 > 1e-10f * (dot(p2 - p1, p2 - p1) + dot(p3 - p1, p3 - p1)))) return false;
    vec3 nb = n0 / area2;
    if (dot(dir.c[0] + dir.c[1] + dir.c[2], nb) < 0.0f) nb = -nb;
    // The cone is cut by {x·na = 1} for the mean control direction na rather than the sub-base normal: on a
    // curved mirror a sub-base can tilt so far that some rays leave it grazing or below it. Every control
    // direction must be strictly on na's side (the convex hull argument); the round checks each plane itself.
    vec3 na = vec3(0.0f);
    for (int i = 0; i < 10; ++i) na += normalize(dir.c[i]);
    na = normalize(na);
    for (int i = 0; i < 10; ++i) {
        if (!(dot(dir.c[i], na) >= NLBT_BEAM_MIN_SIN * length(dir.c[i]))) return false;
    }
    sub.base[0] = vec4(p1, area2 / max(length(p3 - p2), 1e-30f));
    sub.base[1] = vec4(p2, area2 / max(length(p1 - p3), 1e-30f));
    sub.base[2] = vec4(p3, area2 / max(length(p2 - p1), 1e-30f));
    for (int i = 0; i < 3; ++i) sub.dirs[i] = vec4(dir.c[i], dot(dir.c[i], nb));
    for (int i = 0; i < 10; ++i) {
        sub.ctrl_pos[i] = vec4(pos.c[i], 0.0f);
        sub.ctrl_dir[i] = vec4(dir.c[i], 0.0f);
    }
    sub.normal = vec4(nb, 0.0f);
    sub.info = uvec4(NLBT_BEAM_S3, 0u, 0u, 0u);
    // Extremal directions (App. A's S3 rule): a triangle on {x·na = 1} through the support lines of the ten
    // control directions, with edges parallel to the frame D of the corner directions, or, when D is nearly a
    // point or a line, to a unit equilateral triangle on that plane about D's centre. (beam_extremal's fallback
    // frame, the base's shape, is not on that plane in float when the sub-base is tiny and far from the origin.)
    vec3 f[3];
    for (int i = 0; i < 3; ++i) f[i] = dir.c[i] / dot(dir.c[i], na);
    const float d_area = length(cross(f[1] - f[0], f[2] - f[0]));
    const float d_edge2 =
        max(max(dot(f[1] - f[0], f[1] - f[0]), dot(f[2] - f[1], f[2] - f[1])), dot(f[0] - f[2], f[0] - f[2]));
    if (!(d_area > 1e-2f * d_edge2 && d_area > 1e-6f)) {
        const vec3 u = normalize(cross(na, abs(na.x) < 0.9f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f)));
        const vec3 v = cross(na, u);
        const vec3 dg = (f[0] + f[1] + f[2]) / 3.0f;
        f[0] = dg + u;
        f[1] = dg - 0.5f * u + 0.8660254f * v;
        f[2] = dg - 0.5f * u - 0.8660254f * v;
    }
    vec3 lo = vec3(3.0e38f);
    for (int i = 0; i < 10; ++i) lo = min(lo, beam_plane_bary(dir.c[i] / dot(dir.c[i], na), f[0], f[1], f[2], na));
    for (int i = 0; i < 3; ++i) sub.extremal[i] = vec4(beam_frame_corner(i, lo, f[0], f[1], f[2]), 0.0f);
    sub.offsets = vec4(0.0f);  // µb, µd, sin θmin: read by paper and hou only, which never see a sub-beam
    return true;
}

// poly clipped by the `tight` bound of the scene triangle on the sub-beam over the triangle of corner_m (see
// beam_s3_sub_beam), mapped back to base barycentrics: λ-space half-plane g·λ ≥ c through a bound edge is
// g'·ω ≥ |σ| c + g'·M with g' = sign(σ) g, less a margin for this map's rounding (ω coordinates are O(1)).
// ok = false (poly returned unchanged) when the sub-beam or every one of its planes is unusable.
NLBT_FN BeamPoly beam_s3_piece(NLBT_IN(BeamInfo) b, BeamTri t, BeamPoly poly, vec3 corner_m, NLBT_INOUT(int) planes,
                               NLBT_OUT(bool) ok) {
    ok = false;
    BeamInfo sub;
    if (!beam_s3_sub_beam(b, corner_m, sub)) return poly;
    // The scene triangle relative to the sub-beam's centroid; `world` also covers the rounding of the blossoms,
    // which is relative to the control points' coordinates.
    const vec3 pg = beam_centroid(b);
    const vec3 shift = beam_centroid(sub) - pg;
    BeamTri st = t;
    for (int i = 0; i < 3; ++i) st.q[i] = t.q[i] - shift;
    float radius = 0.0f;
    for (int i = 0; i < 10; ++i) radius = max(radius, length(beam_xyz(b.ctrl_pos[i]) - pg));
    st.world = t.world + length(pg) + radius;
    int used = 0;
    BeamPoly sp =
        beam_tight_round(sub, st, beam_poly_base(), beam_xyz(sub.extremal[0]), beam_xyz(sub.extremal[1]),
                         beam_xyz(sub.extremal[2]), NLBT_BEAM_S3_REFINE_FIRST, NLBT_BEAM_S3_REFINE_LAST, used);
    if (used == 0) return poly;
    ok = true;
    planes += used;
    sp = beam_poly_convex(beam_poly_dedupe(sp));
    if (sp.count < 3) return beam_poly_empty();
    const float sigma = 1.0f - (corner_m.x + corner_m.y + corner_m.z);
    const vec2 mm = vec2(corner_m.x, corner_m.y);
    for (int i = 0; i < sp.count; ++i) {
        const vec2 e = sp.v[(i + 1) % sp.count] - sp.v[i];
        const float len = length(e);
        if (len <= 0.0f) continue;
        const vec2 g = (sigma > 0.0f ? 1.0f : -1.0f) * vec2(-e.y, e.x) / len;
        const float c =
            abs(sigma) * min(dot(vec2(-e.y, e.x) / len, sp.v[i]), dot(vec2(-e.y, e.x) / len, sp.v[(i + 1) % sp.count]));
        const float gm = dot(g, mm);
        poly = beam_poly_clip(poly, g, c + gm - 1e-6f * (1.0f + abs(c) + abs(gm)));
        if (poly.count < 3) return beam_poly_empty();
    }
    return poly;
}

// Refines an S3 `tight` polygon. Per round, T = the polygon's per-coordinate bounding triangle {ω ≥ m}; every
// ray that hits the scene triangle starts in poly ⊂ T and is the sub-beam's ray at λ(ω), so it starts in the
// sub-bound as well. A wide T (span > NLBT_BEAM_S3_SPLIT) gains little from its own sub-beam, so it is split
// at its edge midpoints into four (three corner triangles and the middle one, upside down) and the result is
// the hull of the four pieces; each piece's triangle is grown by a rounding margin, so they overlap.
NLBT_FN BeamPoly beam_s3_refine(NLBT_IN(BeamInfo) b, BeamTri t, BeamPoly poly, NLBT_INOUT(int) planes) {
    for (int r = 0; r < NLBT_BEAM_S3_REFINE_ROUNDS; ++r) {
        if (poly.count < 3) break;
        vec3 m = vec3(3.0e38f);
        for (int i = 0; i < poly.count; ++i) {
            m = min(m, vec3(poly.v[i].x, poly.v[i].y, 1.0f - poly.v[i].x - poly.v[i].y));
        }
        const float span = 1.0f - m.x - m.y - m.z;
        if (span < NLBT_BEAM_S3_MIN_SPAN) break;
        // The margin keeps poly's corners inside T after rounding of the corners and of the λ ↔ ω maps.
        const float margin = 2e-6f;
        const int pieces = span > NLBT_BEAM_S3_SPLIT ? 4 : 1;
        BeamPoly acc = beam_poly_empty();
        bool any = false;
        // One call site of beam_s3_piece for both cases: shader compilers inline it, and it is large.
        for (int k = 0; k < pieces; ++k) {
            vec3 corner_m = m - vec3(margin);
            if (pieces == 4 && k < 3) corner_m[k] += 0.5f * span;
            if (k == 3) corner_m = m + vec3(0.5f * span + margin);  // the middle triangle, {ω ≤ M}
            bool ok = false;
            BeamPoly pk = beam_s3_piece(b, t, poly, corner_m, planes, ok);
            any = any || ok;
            if (pieces == 1) {
                acc = pk;
                continue;
            }
            // No merging of near corners here: a piece ends on the base's edges, where the base slack (1e-6)
            // is the only margin, and merging moved such an edge inwards by up to that much. A piece without a
            // usable sub-beam (ok false) came back as the whole polygon.
            pk = beam_poly_convex(pk);
            if (acc.count + pk.count > NLBT_BEAM_POLY_WORK) {
                acc = beam_poly_reduce(acc, NLBT_BEAM_POLY_WORK / 2);
                pk = beam_poly_reduce(pk, NLBT_BEAM_POLY_WORK / 2);
            }
            acc = beam_poly_union_hull(acc, pk);
        }
        poly = acc;
        if (!any) break;
    }
    return poly;
}

NLBT_GLSL_NAMESPACE_END

#endif
