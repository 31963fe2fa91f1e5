// Real roots of quadratics and cubics in float, robust to vanishing leading terms and near-double roots.
// The beam code uses them to pick affine planes (App. A); a slightly wrong root only picks a slightly
// different plane, which costs tightness, never conservativeness (docs/BEAM_MATH.md §4).
#ifndef NLBT_BEAM_ROOTS_GLSL
#define NLBT_BEAM_ROOTS_GLSL

#include "shared/glsl_cpp.h"

NLBT_GLSL_NAMESPACE_BEGIN

struct BeamRoots {
    vec3 r;     // the first `count` entries are roots, any order
    int count;  // 0..3
};

NLBT_FN void beam_roots_add(NLBT_INOUT(BeamRoots) roots, float x) {
    if (roots.count < 3 && !isnan(x) && !isinf(x)) {
        roots.r[roots.count] = x;
        roots.count += 1;
    }
}

// a x² + b x + c. Terms below 1e-6 of the largest coefficient are dropped: their roots lie beyond 1e6,
// far outside the range the callers scale their variable to. Near-double roots (discriminant slightly
// negative from rounding) are accepted as one root.
NLBT_FN BeamRoots beam_solve_quadratic(float a, float b, float c) {
    BeamRoots roots;
    roots.r = vec3(0.0f);
    roots.count = 0;
    const float scale = max(max(abs(a), abs(b)), abs(c));
    if (scale == 0.0f) return roots;
    a /= scale;
    b /= scale;
    c /= scale;
    if (abs(a) < 1e-6f) {
        if (abs(b) >= 1e-6f) beam_roots_add(roots, -c / b);
        return roots;
    }
    float disc = b * b - 4.0f * a * c;
    if (disc < 0.0f) {
        if (disc < -1e-6f * (b * b + abs(4.0f * a * c))) return roots;
        disc = 0.0f;
    }
    const float q = -0.5f * (b + (b >= 0.0f ? sqrt(disc) : -sqrt(disc)));
    beam_roots_add(roots, q / a);
    if (q != 0.0f) beam_roots_add(roots, c / q);
    return roots;
}

NLBT_FN float beam_cubic_value(vec4 k, float x) {
    return ((k.x * x + k.y) * x + k.z) * x + k.w;
}

// One Newton step on k.x x³ + k.y x² + k.z x + k.w, kept only if it lowers |f|: near a double root the
// slope vanishes and a full step would throw the root away.
NLBT_FN float beam_cubic_polish(vec4 k, float x) {
    const float slope = (3.0f * k.x * x + 2.0f * k.y) * x + k.z;
    const float f = beam_cubic_value(k, x);
    if (!(abs(slope) > 0.0f)) return x;
    const float y = x - f / slope;
    return abs(beam_cubic_value(k, y)) < abs(f) ? y : x;
}

// a x³ + b x² + c x + d; callers scale x so that the interesting roots are O(1)..O(1e4).
NLBT_FN BeamRoots beam_solve_cubic(float a, float b, float c, float d) {
    const float scale = max(max(abs(a), abs(b)), max(abs(c), abs(d)));
    if (scale == 0.0f || abs(a) < 1e-6f * scale) return beam_solve_quadratic(b, c, d);
    const vec4 k = vec4(a, b, c, d) / scale;
    // Depressed form y³ + p y + q with x = y − b/(3a).
    const float bn = k.y / k.x;
    const float cn = k.z / k.x;
    const float dn = k.w / k.x;
    const float shift = -bn / 3.0f;
    const float p = cn - bn * bn / 3.0f;
    const float q = 2.0f * bn * bn * bn / 27.0f - bn * cn / 3.0f + dn;
    BeamRoots roots;
    roots.r = vec3(0.0f);
    roots.count = 0;
    const float half_q = 0.5f * q;
    const float third_p = p / 3.0f;
    const float disc = half_q * half_q + third_p * third_p * third_p;
    if (disc <= 0.0f && p < 0.0f) {
        // Three real roots (trigonometric form).
        const float m = 2.0f * sqrt(-third_p);
        const float arg = clamp(3.0f * q / (p * m), -1.0f, 1.0f);
        const float theta = acos(arg) / 3.0f;
        for (int i = 0; i < 3; ++i) {
            beam_roots_add(roots, m * cos(theta - 2.0943951f * float(i)) + shift);
        }
    } else {
        const float sq = sqrt(max(disc, 0.0f));
        const float u = -half_q + (half_q <= 0.0f ? sq : -sq);
        const float cu = sign(u) * pow(abs(u), 1.0f / 3.0f);
        const float y = cu != 0.0f ? cu - third_p / cu : 0.0f;
        beam_roots_add(roots, y + shift);
        // A double root that rounding turned complex: the depressed cubic's critical point touches zero.
        if (p < 0.0f) {
            const float yc = half_q > 0.0f ? sqrt(-third_p) : -sqrt(-third_p);
            const float fc = (yc * yc + p) * yc + q;
            if (abs(fc) <= 5e-2f * (abs(p * yc) + abs(q))) beam_roots_add(roots, yc + shift);
        }
    }
    for (int i = 0; i < roots.count; ++i) {
        roots.r[i] = beam_cubic_polish(k, beam_cubic_polish(k, roots.r[i]));
    }
    return roots;
}

NLBT_GLSL_NAMESPACE_END

#endif
