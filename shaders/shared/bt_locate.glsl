// Where a point of the fine mirror lands on its BT mesh (engine/bt/fine_mapping.hpp): the "shell" projection
// along interpolated vertex normals, evaluated per fragment by the composite and compiled as C++ by the tests,
// which hold it to the CPU's double-precision project_to_bt_triangle.
//
// A point X lands at barycentrics b of triangle (v_i, n_i) when X = Σ b_i (v_i + h n_i) for some height h: X lies
// in the plane of the triangle raised to h, a cubic in h. Its real roots within half the longest side are found by
// bisecting between the cubic's turning points; the best root (inside the triangle first, then the smallest |h|)
// wins, the same rule locate_on_bt applies across candidate triangles.
#ifndef NLBT_BT_LOCATE_GLSL
#define NLBT_BT_LOCATE_GLSL

#include "shared/glsl_cpp.h"

NLBT_GLSL_NAMESPACE_BEGIN

struct BtTriangle {
    vec3 v0, v1, v2;  // corners (object space of the mirror)
    vec3 n0, n1, n2;  // unit vertex normals
};

// Barycentrics (x, y, z: of v0, v1, v2) of p in the triangle raised to height h; w = h. A raised triangle whose
// squared doubled area is below min_det (a focal sheet of the normals, where it degenerates) holds nothing
// (barycentrics -1): in float, points near a collapsed triangle would otherwise seem to lie on it.
NLBT_FN vec4 bt_at_height(BtTriangle t, vec3 p, float h, float min_det) {
    const vec3 a = t.v0 + h * t.n0;
    const vec3 ea = t.v1 + h * t.n1 - a, fa = t.v2 + h * t.n2 - a, x = p - a;
    const float ee = dot(ea, ea), ef = dot(ea, fa), ff = dot(fa, fa);
    const float det = ee * ff - ef * ef;
    if (!(det > min_det)) return vec4(-1.0f, -1.0f, -1.0f, h);
    const float xe = dot(x, ea), xf = dot(x, fa);
    const float b1 = (xe * ff - xf * ef) / det, b2 = (xf * ee - xe * ef) / det;
    return vec4(1.0f - b1 - b2, b1, b2, h);
}

// How far outside its triangle a location lies (0 inside).
NLBT_FN float bt_outside(vec4 l) {
    return max(0.0f, -min(l.x, min(l.y, l.z)));
}

// Is location a a better pick than b? Inside (to 1e-6) beats outside; among inside ones the smallest |height|,
// among outside ones the least outside.
NLBT_FN bool bt_better(vec4 a, vec4 b) {
    const float oa = bt_outside(a), ob = bt_outside(b);
    if ((oa <= 1e-6f) != (ob <= 1e-6f)) return oa <= 1e-6f;
    if (oa > 1e-6f) return oa < ob;
    return abs(a.w) < abs(b.w);
}

NLBT_FN float bt_cubic(vec4 k, float h) {
    return ((k.w * h + k.z) * h + k.y) * h + k.x;
}

// The shell projection of p onto one BT triangle: barycentrics (unbounded) and height.
NLBT_FN vec4 bt_project(BtTriangle t, vec3 p) {
    const vec3 q = p - t.v0, e1 = t.v1 - t.v0, e2 = t.v2 - t.v0, d1 = t.n1 - t.n0, d2 = t.n2 - t.n0;
    // (q - h n0) · ((e1 + h d1) × (e2 + h d2)) = k0 + k1 h + k2 h² + k3 h³.
    const vec3 c0 = cross(e1, e2), c1 = cross(e1, d2) + cross(d1, e2), c2 = cross(d1, d2);
    const vec4 k = vec4(dot(q, c0), dot(q, c1) - dot(t.n0, c0), dot(q, c2) - dot(t.n0, c1), -dot(t.n0, c2));
    const float area2 = length(c0);
    if (!(area2 > 0.0f)) return vec4(-1.0f, -1.0f, -1.0f, 0.0f);
    const float min_det = 1e-4f * area2 * area2;  // raised triangles of at least 1 % of the base's area
    const float window = 0.5f * max(length(e1), max(length(e2), length(t.v2 - t.v1)));
    float br0 = -window, br1 = window, br2 = window, br3 = window;
    int count = 2;
    // Turning points: f'(h) = 3 k3 h² + 2 k2 h + k1.
    const float a2 = 3.0f * k.w, a1 = 2.0f * k.z, a0 = k.y;
    const float scale = abs(a2) * window * window + abs(a1) * window + abs(a0);
    if (abs(a2) * window * window > 1e-6f * scale) {
        const float disc = a1 * a1 - 4.0f * a2 * a0;
        if (disc > 0.0f) {
            const float sq = sqrt(disc);
            const float qq = -0.5f * (a1 + (a1 >= 0.0f ? sq : -sq));
            float r1 = qq / a2, r2 = qq != 0.0f ? a0 / qq : r1;
            if (r1 > r2) {
                const float tmp = r1;
                r1 = r2;
                r2 = tmp;
            }
            if (r1 > -window && r1 < window) {
                br1 = r1;
                count = 3;
            }
            if (r2 > -window && r2 < window && r2 > (count == 3 ? br1 : -window)) {
                if (count == 3) {
                    br2 = r2;
                    count = 4;
                } else {
                    br1 = r2;
                    count = 3;
                }
            }
        }
    } else if (a1 != 0.0f) {
        const float r = -a0 / a1;
        if (r > -window && r < window) {
            br1 = r;
            count = 3;
        }
    }
    vec4 best = vec4(-1.0f, -1.0f, -1.0f, 0.0f);
    bool found = false;
    for (int i = 0; i + 1 < count; ++i) {
        float lo = i == 0 ? br0 : (i == 1 ? br1 : br2);
        float hi = i == 0 ? br1 : (i == 1 ? br2 : br3);
        const float flo = bt_cubic(k, lo), fhi = bt_cubic(k, hi);
        if (flo != 0.0f && fhi != 0.0f && (flo > 0.0f) == (fhi > 0.0f)) continue;
        const bool rising = flo < fhi;
        // The bracket narrowed by bisection until the cubic is about its tangent there, then safeguarded Newton
        // steps (kept inside the bracket, which each step also narrows): float precision in 8 + 8 evaluations where
        // bisection alone takes 24 (and took 40), the same root.
        for (int it = 0; it < 8; ++it) {
            const float mid = 0.5f * (lo + hi);
            if ((bt_cubic(k, mid) < 0.0f) == rising)
                lo = mid;
            else
                hi = mid;
        }
        float h = 0.5f * (lo + hi);
        for (int it = 0; it < 8; ++it) {
            const float f = bt_cubic(k, h);
            if ((f < 0.0f) == rising)
                lo = h;
            else
                hi = h;
            const float df = (3.0f * k.w * h + 2.0f * k.z) * h + k.y;
            const float next = df != 0.0f ? h - f / df : 0.5f * (lo + hi);
            h = next > lo && next < hi ? next : 0.5f * (lo + hi);
        }
        const vec4 l = bt_at_height(t, p, h, min_det);
        if (!found || bt_better(l, best)) best = l;
        found = true;
    }
    // No root nearby (far from the surface): the plain projection onto the triangle's plane.
    if (!found) best = bt_at_height(t, p, k.x / area2, min_det);
    return best;
}

// An outside location clamped into its triangle and renormalised.
NLBT_FN vec4 bt_clamped(vec4 l) {
    if (bt_outside(l) <= 0.0f) return l;
    vec3 b = max(vec3(l.x, l.y, l.z), vec3(0.0f));
    b = b / max(b.x + b.y + b.z, 1e-30f);
    return vec4(b.x, b.y, b.z, l.w);
}

NLBT_GLSL_NAMESPACE_END

#endif
