// Convex polygons in the base triangle's barycentric plane (ω1, ω2): half-plane clipping, a 2D convex hull
// for choosing clip directions, the hull of two polygons, and a corner-count reduction that only ever enlarges the
// polygon.
#ifndef NLBT_BEAM_POLY_GLSL
#define NLBT_BEAM_POLY_GLSL

#include "shared/beam_types.h"

NLBT_GLSL_NAMESPACE_BEGIN

// Up to nine 2D points (the transfer points of one affine plane).
struct BeamPoints {
    vec2 p[9];
    int count;
};

NLBT_FN float beam_cross2(vec2 a, vec2 b) {
    return a.x * b.y - a.y * b.x;
}

// Slack of the base triangle: corners clipped onto its edges are rounded to float and may land a few
// 1e-8 inside, which would drop pixels centred exactly on the base's edges.
#define NLBT_BEAM_BASE_SLACK 1e-6f

// The base triangle ω ≥ −slack, counter-clockwise: P1 = (1, 0), P2 = (0, 1), P3 = (0, 0).
NLBT_FN BeamPoly beam_poly_base() {
    BeamPoly poly;
    for (int i = 0; i < NLBT_BEAM_POLY_WORK; ++i) poly.v[i] = vec2(0.0f);
    poly.v[0] = vec2(1.0f + 2.0f * NLBT_BEAM_BASE_SLACK, -NLBT_BEAM_BASE_SLACK);
    poly.v[1] = vec2(-NLBT_BEAM_BASE_SLACK, 1.0f + 2.0f * NLBT_BEAM_BASE_SLACK);
    poly.v[2] = vec2(-NLBT_BEAM_BASE_SLACK, -NLBT_BEAM_BASE_SLACK);
    poly.count = 3;
    return poly;
}

NLBT_FN BeamPoly beam_poly_empty() {
    BeamPoly poly = beam_poly_base();
    poly.count = 0;
    return poly;
}

// Keeps {x : g·x ≥ c}. A clip that would overflow the buffer is skipped: dropping a half-plane only
// enlarges the polygon, so the result stays conservative.
NLBT_FN BeamPoly beam_poly_clip(BeamPoly poly, vec2 g, float c) {
    BeamPoly outp = poly;
    outp.count = 0;
    bool overflow = false;
    for (int i = 0; i < poly.count; ++i) {
        const vec2 a = poly.v[i];
        const vec2 b = poly.v[(i + 1) % poly.count];
        const float fa = dot(g, a) - c;
        const float fb = dot(g, b) - c;
        if (fa >= 0.0f) {
            if (outp.count < NLBT_BEAM_POLY_WORK) {
                outp.v[outp.count] = a;
                outp.count += 1;
            } else {
                overflow = true;
            }
        }
        if ((fa >= 0.0f) != (fb >= 0.0f)) {
            if (outp.count < NLBT_BEAM_POLY_WORK) {
                outp.v[outp.count] = a + (b - a) * (fa / (fa - fb));
                outp.count += 1;
            } else {
                overflow = true;
            }
        }
    }
    if (overflow) return poly;
    if (outp.count < 3) outp.count = 0;
    return outp;
}

NLBT_FN float beam_poly_area(BeamPoly poly) {
    float area = 0.0f;
    for (int i = 0; i < poly.count; ++i) area += beam_cross2(poly.v[i], poly.v[(i + 1) % poly.count]);
    return 0.5f * area;
}

// Largest corner-to-corner extent along the axes, a scale for relative tolerances.
NLBT_FN float beam_poly_extent(BeamPoly poly) {
    vec2 lo = poly.v[0], hi = poly.v[0];
    for (int i = 1; i < poly.count; ++i) {
        lo = min(lo, poly.v[i]);
        hi = max(hi, poly.v[i]);
    }
    return max(hi.x - lo.x, hi.y - lo.y);
}

// Drops corners within 1e-4 of the polygon's extent (at most 1e-6) of their predecessor: clipping through
// a corner leaves such pairs, whose zero-length edges have no direction. The polygon loses at most a sliver
// that thin, which the half-planes' margins (≥ 4e-6, beam_bounds.glsl) exceed.
NLBT_FN BeamPoly beam_poly_dedupe(BeamPoly poly) {
    if (poly.count < 3) return poly;
    const float tol = min(1e-4f * beam_poly_extent(poly), 1e-6f);
    BeamPoly outp = poly;
    outp.count = 0;
    for (int i = 0; i < poly.count; ++i) {
        const vec2 a = poly.v[i];
        const bool dup = outp.count > 0 && length(a - outp.v[outp.count - 1]) <= tol;
        if (!dup) {
            outp.v[outp.count] = a;
            outp.count += 1;
        }
    }
    while (outp.count > 1 && length(outp.v[0] - outp.v[outp.count - 1]) <= tol) outp.count -= 1;
    if (outp.count < 3) outp.count = 0;
    return outp;
}

// Removes corners where the boundary does not turn left. Rounding in clipping can leave such corners
// next to very short edges; dropping them takes the convex hull, which only enlarges the polygon, and
// leaves every edge a supporting line (which the reduction below relies on).
NLBT_FN BeamPoly beam_poly_convex(BeamPoly poly) {
    for (int iter = 0; iter < NLBT_BEAM_POLY_WORK && poly.count >= 3; ++iter) {
        const int n = poly.count;
        int drop = -1;
        for (int i = 0; i < n && drop < 0; ++i) {
            const vec2 a = poly.v[(i + n - 1) % n], b = poly.v[i], c = poly.v[(i + 1) % n];
            if (!(beam_cross2(b - a, c - b) > 0.0f)) drop = i;
        }
        if (drop < 0) break;
        BeamPoly outp = poly;
        outp.count = 0;
        for (int i = 0; i < n; ++i) {
            if (i == drop) continue;
            outp.v[outp.count] = poly.v[i];
            outp.count += 1;
        }
        poly = outp;
    }
    if (poly.count < 3) poly.count = 0;
    return poly;
}

NLBT_FN bool beam_in_base(vec2 x, float tol) {
    return x.x >= -tol && x.y >= -tol && x.x + x.y <= 1.0f + tol;
}

// The base clipped to lo ≤ ω ≤ hi per coordinate (ω3 = 1 − ω1 − ω2): a hexagon at most.
NLBT_FN BeamPoly beam_poly_box(vec3 lo, vec3 hi) {
    BeamPoly outp = beam_poly_base();
    outp = beam_poly_clip(outp, vec2(1.0f, 0.0f), lo.x);
    outp = beam_poly_clip(outp, vec2(0.0f, 1.0f), lo.y);
    outp = beam_poly_clip(outp, vec2(-1.0f, -1.0f), lo.z);
    outp = beam_poly_clip(outp, vec2(-1.0f, 0.0f), -hi.x);
    outp = beam_poly_clip(outp, vec2(0.0f, -1.0f), -hi.y);
    return beam_poly_clip(outp, vec2(1.0f, 1.0f), -hi.z);
}

// The polygon's per-coordinate bounds (min and max of ω1, ω2, ω3 over its corners): a hexagon with at most
// six corners that contains it, inside the base when the corners are.
NLBT_FN BeamPoly beam_poly_hexagon(BeamPoly poly) {
    vec3 lo = vec3(3.0e38f), hi = vec3(-3.0e38f);
    for (int i = 0; i < poly.count; ++i) {
        const vec3 w = vec3(poly.v[i].x, poly.v[i].y, -poly.v[i].x - poly.v[i].y);
        lo = min(lo, w);
        hi = max(hi, w);
    }
    return beam_poly_box(lo, hi);
}

// Brings the corner count down to max_count by removing runs of consecutive edges: the edges before and
// after a run are extended until they meet, and the run's corners are replaced by that point. By convexity
// the run lies inside the wedge of the two extended edges, so no coverage is lost; each removed corner is
// checked to be inside anyway, in case rounding disagrees. The cheapest removal whose new corner stays inside
// the base triangle goes first, which keeps the polygon inside the beam's atlas region; if none is left,
// the per-coordinate hexagon (≤ 6 corners) is returned.
NLBT_FN BeamPoly beam_poly_reduce(BeamPoly poly, int max_count) {
    for (int iter = 0; iter < NLBT_BEAM_POLY_WORK; ++iter) {
        const int n = poly.count;
        if (n <= max_count) return poly;
        int best = -1, best_run = 0;
        float best_cost = 3.0e38f;
        vec2 best_x = vec2(0.0f);
        for (int i = 0; i < n; ++i) {
            for (int run = 1; run <= 8 && run <= n - 3; ++run) {
                // Edges i .. i+run−1 go; edge i−1 (p0→p1) and edge i+run (p2→p3) are extended.
                const vec2 p0 = poly.v[(i + n - 1) % n];
                const vec2 p1 = poly.v[i];
                const vec2 p2 = poly.v[(i + run) % n];
                const vec2 p3 = poly.v[(i + run + 1) % n];
                const vec2 a = p1 - p0;
                const vec2 b = p3 - p2;
                const float turn = beam_cross2(a, b);
                if (!(turn > 0.0f)) continue;
                const float u = beam_cross2(p2 - p1, b) / turn;
                const float v = beam_cross2(p2 - p1, a) / turn;  // x = p2 + v b; x must come before p2
                if (u < 0.0f || v > 0.0f) continue;
                const vec2 x = p1 + a * u;
                if (!beam_in_base(x, 2.0f * NLBT_BEAM_BASE_SLACK)) continue;
                float cost = 0.0f;
                bool inside = true;
                for (int k = 0; k <= run; ++k) {
                    const vec2 c = poly.v[(i + k) % n];
                    inside = inside && beam_cross2(x - p0, c - p0) >= -1e-7f * length(x - p0) &&
                             beam_cross2(p3 - x, c - x) >= -1e-7f * length(p3 - x);
                    if (k < run) cost += abs(beam_cross2(poly.v[(i + k + 1) % n] - x, c - x));
                }
                if (inside && cost < best_cost) {
                    best_cost = cost;
                    best = i;
                    best_run = run;
                    best_x = x;
                }
            }
        }
        if (best < 0) break;
        // Corner `best` becomes the meeting point; corners best+1 .. best+run go.
        BeamPoly outp = poly;
        outp.count = 0;
        for (int j = 0; j < n; ++j) {
            const int k = (j - best + n) % n;
            if (k >= 1 && k <= best_run) continue;
            outp.v[outp.count] = k == 0 ? best_x : poly.v[j];
            outp.count += 1;
        }
        poly = outp;
    }
    return poly.count <= max_count ? poly : beam_poly_hexagon(poly);
}

// Counter-clockwise convex hull of the points (Andrew's monotone chain). Collinear input gives two
// corners, coincident input one; the callers only take directions from it.
NLBT_FN BeamPoly beam_hull(BeamPoints pts) {
    BeamPoints s = pts;
    for (int i = 1; i < s.count; ++i) {
        const vec2 key = s.p[i];
        int j = i - 1;
        while (j >= 0 && (s.p[j].x > key.x || (s.p[j].x == key.x && s.p[j].y > key.y))) {
            s.p[j + 1] = s.p[j];
            j -= 1;
        }
        s.p[j + 1] = key;
    }
    vec2 h[18];
    int k = 0;
    for (int i = 0; i < s.count; ++i) {
        while (k >= 2 && beam_cross2(h[k - 1] - h[k - 2], s.p[i] - h[k - 2]) <= 0.0f) k -= 1;
        h[k] = s.p[i];
        k += 1;
    }
    const int lower = k + 1;
    for (int i = s.count - 2; i >= 0; --i) {
        while (k >= lower && beam_cross2(h[k - 1] - h[k - 2], s.p[i] - h[k - 2]) <= 0.0f) k -= 1;
        h[k] = s.p[i];
        k += 1;
    }
    BeamPoly hull = beam_poly_empty();
    const int count = min(max(k - 1, min(s.count, 1)), NLBT_BEAM_POLY_WORK);
    for (int i = 0; i < count; ++i) hull.v[i] = h[i];
    hull.count = count;
    return hull;
}

// Convex hull of the corners of two polygons (either may be empty). A hull of more than
// NLBT_BEAM_POLY_WORK corners, which the callers' inputs practically never give, becomes the
// per-coordinate hexagon of all the corners: larger, never smaller.
NLBT_FN BeamPoly beam_poly_union_hull(BeamPoly a, BeamPoly b) {
    vec2 s[2 * NLBT_BEAM_POLY_WORK];
    int n = 0;
    for (int i = 0; i < a.count; ++i) {
        s[n] = a.v[i];
        n += 1;
    }
    for (int i = 0; i < b.count; ++i) {
        s[n] = b.v[i];
        n += 1;
    }
    for (int i = 1; i < n; ++i) {
        const vec2 key = s[i];
        int j = i - 1;
        while (j >= 0 && (s[j].x > key.x || (s[j].x == key.x && s[j].y > key.y))) {
            s[j + 1] = s[j];
            j -= 1;
        }
        s[j + 1] = key;
    }
    vec2 h[4 * NLBT_BEAM_POLY_WORK + 2];
    int k = 0;
    for (int i = 0; i < n; ++i) {
        while (k >= 2 && beam_cross2(h[k - 1] - h[k - 2], s[i] - h[k - 2]) <= 0.0f) k -= 1;
        h[k] = s[i];
        k += 1;
    }
    const int lower = k + 1;
    for (int i = n - 2; i >= 0; --i) {
        while (k >= lower && beam_cross2(h[k - 1] - h[k - 2], s[i] - h[k - 2]) <= 0.0f) k -= 1;
        h[k] = s[i];
        k += 1;
    }
    BeamPoly outp = beam_poly_empty();
    const int count = k - 1;
    if (count > NLBT_BEAM_POLY_WORK) {
        vec3 lo = vec3(3.0e38f), hi = vec3(-3.0e38f);
        for (int i = 0; i < n; ++i) {
            const vec3 w = vec3(s[i].x, s[i].y, -s[i].x - s[i].y);
            lo = min(lo, w);
            hi = max(hi, w);
        }
        return beam_poly_box(lo, hi);
    }
    for (int i = 0; i < count; ++i) outp.v[i] = h[i];
    outp.count = count >= 3 ? count : 0;
    return outp;
}

NLBT_GLSL_NAMESPACE_END

#endif
