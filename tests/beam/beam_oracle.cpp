// Double-precision ground truth for the beam tests (see beam_oracle.hpp).
#include "beam_oracle.hpp"

#include <algorithm>
#include <cmath>

namespace nlbt::test {

namespace {

dvec3 d3(glm::vec4 v) {
    return dvec3(v.x, v.y, v.z);
}

double poly_value(double a, double b, double c, double d, double x) {
    return ((a * x + b) * x + c) * x + d;
}

// Bisection on a bracketing interval [lo, hi] of the monic cubic.
double bisect(double b, double c, double d, double lo, double hi) {
    double flo = poly_value(1.0, b, c, d, lo);
    for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(lo) + std::abs(hi)); ++i) {
        const double mid = 0.5 * (lo + hi);
        const double fm = poly_value(1.0, b, c, d, mid);
        if ((fm <= 0.0) == (flo <= 0.0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

dvec3 bernstein(const dvec3 c[10], dvec3 w) {
    const double a = w.x, b = w.y, e = w.z;
    return a * a * a * c[0] + b * b * b * c[1] + e * e * e * c[2] + 3.0 * a * a * b * c[3] + 3.0 * a * b * b * c[4] +
           3.0 * b * b * e * c[5] + 3.0 * b * e * e * c[6] + 3.0 * a * e * e * c[7] + 3.0 * a * a * e * c[8] +
           6.0 * a * b * e * c[9];
}

}  // namespace

std::vector<double> cubic_roots(double a, double b, double c, double d) {
    std::vector<double> roots;
    const double s = std::max({std::abs(a), std::abs(b), std::abs(c), std::abs(d)});
    if (s == 0.0) return roots;
    a /= s, b /= s, c /= s, d /= s;
    if (std::abs(a) < 1e-13) {
        if (std::abs(b) < 1e-13) {
            if (std::abs(c) > 1e-13) roots.push_back(-d / c);
            return roots;
        }
        double disc = c * c - 4.0 * b * d;
        if (disc < 0.0 && disc > -1e-12 * (c * c + std::abs(4.0 * b * d))) disc = 0.0;
        if (disc < 0.0) return roots;
        const double q = -0.5 * (c + std::copysign(std::sqrt(disc), c));
        roots.push_back(q / b);
        if (q != 0.0) roots.push_back(d / q);
        return roots;
    }
    const double B = b / a, C = c / a, D = d / a;
    const double R = 1.0 + std::max({std::abs(B), std::abs(C), std::abs(D)});
    std::vector<double> cuts = {-R};
    const double disc = 4.0 * B * B - 12.0 * C;
    if (disc >= 0.0) {
        const double sq = std::sqrt(disc);
        cuts.push_back((-2.0 * B - sq) / 6.0);
        cuts.push_back((-2.0 * B + sq) / 6.0);
    }
    cuts.push_back(R);
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        const double lo = cuts[i], hi = cuts[i + 1];
        const double flo = poly_value(1.0, B, C, D, lo), fhi = poly_value(1.0, B, C, D, hi);
        if (flo == 0.0) roots.push_back(lo);
        if ((flo < 0.0) != (fhi < 0.0) && flo != 0.0 && fhi != 0.0) roots.push_back(bisect(B, C, D, lo, hi));
    }
    // Double roots touch zero at a critical point without a sign change.
    for (size_t i = 1; i + 1 < cuts.size(); ++i) {
        const double x = cuts[i];
        if (std::abs(poly_value(1.0, B, C, D, x)) < 1e-12 * (1.0 + std::abs(D) + std::abs(x * x * x)))
            roots.push_back(x);
    }
    return roots;
}

BeamOracle::BeamOracle(const glsl::BeamInfo& info) : info_(info), kind_(info.info.x) {
    for (int i = 0; i < 3; ++i) {
        p_[i] = d3(info.base[i]);
        d_[i] = d3(info.dirs[i]);
    }
    for (int i = 0; i < 10; ++i) {
        cp_[i] = d3(info.ctrl_pos[i]);
        cd_[i] = d3(info.ctrl_dir[i]);
    }
    tan_delta_ = info.bump.x;
    frequency_ = info.bump.y;
    phase_ = info.bump.z;
}

dvec3 BeamOracle::origin(dvec3 w) const {
    if (kind_ == NLBT_BEAM_S3) return bernstein(cp_, w);
    return w.x * p_[0] + w.y * p_[1] + w.z * p_[2];
}

dvec3 BeamOracle::smooth_direction(dvec3 w) const {
    if (kind_ == NLBT_BEAM_S3) return bernstein(cd_, w);
    return w.x * d_[0] + w.y * d_[1] + w.z * d_[2];
}

dvec3 BeamOracle::direction(dvec3 w) const {
    const dvec3 d = smooth_direction(w);
    if (kind_ != NLBT_BEAM_BUMP || tan_delta_ == 0.0) return d;
    const double k = 2.0 * M_PI * frequency_;
    const dvec3 p =
        dvec3(std::sin(k * (w.x - 0.5 * w.y) + phase_), std::sin(k * (w.y - 0.5 * w.z) + 1.7 * phase_ + 2.1),
              std::sin(k * (w.z - 0.5 * w.x) + 2.3 * phase_ + 4.2)) /
        std::sqrt(3.0);
    const double len = glm::length(d);
    const dvec3 u = d / len;
    return d + tan_delta_ * len * (p - glm::dot(p, u) * u);
}

void BeamOracle::c0_projections(dvec3 q, std::vector<dvec3>& all) const {
    const dvec3 a = d_[1] - d_[0], c = d_[2] - d_[0];
    const dvec3 ea = p_[1] - p_[0], ec = p_[2] - p_[0];
    const dvec3 n0 = glm::cross(ea, ec), n1 = glm::cross(ea, c) + glm::cross(a, ec), n2 = glm::cross(a, c);
    const dvec3 g = q - p_[0];
    const double len = std::sqrt(glm::length(n0));
    const std::vector<double> roots =
        cubic_roots(-glm::dot(n2, d_[0]) * len * len * len, (glm::dot(n2, g) - glm::dot(n1, d_[0])) * len * len,
                    (glm::dot(n1, g) - glm::dot(n0, d_[0])) * len, glm::dot(n0, g));
    for (double u : roots) {
        const double s = u * len;
        const dvec3 h1 = p_[0] + s * d_[0], h2 = p_[1] + s * d_[1], h3 = p_[2] + s * d_[2];
        const dvec3 n = glm::cross(h2 - h1, h3 - h1);
        const double nn = glm::dot(n, n);
        if (nn < 1e-18 * glm::dot(n0, n0)) continue;  // collapsed affine triangle: ω undefined
        const double w1 = glm::dot(glm::cross(h2 - q, h3 - q), n) / nn;
        const double w2 = glm::dot(glm::cross(h3 - q, h1 - q), n) / nn;
        all.push_back(dvec3(w1, w2, s));
    }
}

bool BeamOracle::newton(dvec3 q, dvec3& x, double& t) const {
    const double scale = glm::length(p_[1] - p_[0]) + glm::length(q - p_[0]);
    auto residual = [&](double w1, double w2, double tt) {
        const dvec3 w(w1, w2, 1.0 - w1 - w2);
        return origin(w) + tt * direction(w) - q;
    };
    double w1 = x.x, w2 = x.y;
    for (int it = 0; it < 24; ++it) {
        const dvec3 f = residual(w1, w2, t);
        const double r = glm::length(f);
        if (r <= 1e-11 * scale) {
            x = dvec3(w1, w2, 1.0 - w1 - w2);
            return true;
        }
        if (it == 14 && r > 1e-3 * scale) return false;  // wandering seed; others cover its solution
        const double h = 1e-7;
        const dvec3 j1 = (residual(w1 + h, w2, t) - f) / h;
        const dvec3 j2 = (residual(w1, w2 + h, t) - f) / h;
        const dvec3 j3 = direction(dvec3(w1, w2, 1.0 - w1 - w2));
        const glm::dmat3 jac(j1, j2, j3);
        if (std::abs(glm::determinant(jac)) < 1e-300) return false;
        dvec3 step = glm::inverse(jac) * f;
        const double wmove = std::max(std::abs(step.x), std::abs(step.y));
        if (wmove > 0.5) step *= 0.5 / wmove;  // damped: keeps the iteration near the base
        w1 -= step.x;
        w2 -= step.y;
        t -= step.z;
        if (std::abs(w1) > 20.0 || std::abs(w2) > 20.0) return false;
    }
    return false;
}

std::vector<dvec3> BeamOracle::projections(dvec3 q) const {
    std::vector<dvec3> all, found;
    c0_projections(q, all);
    auto keep = [&](dvec3 w, double t) {
        if (w.x >= 0.0 && w.y >= 0.0 && w.z >= 0.0 && t > 0.0) found.push_back(w);
    };
    if (kind_ == NLBT_BEAM_C0) {
        for (const dvec3& a : all) keep(dvec3(a.x, a.y, 1.0 - a.x - a.y), a.z);
        return found;
    }
    // Seeds: the C0 solutions, then the centroid and points near the corners.
    std::vector<dvec3> seeds;
    for (const dvec3& a : all) {
        if (std::abs(a.x) < 3.0 && std::abs(a.y) < 3.0) seeds.push_back(a);
    }
    // The C0 solutions are close to the S3 / bump ones; the fixed seeds catch what they do not lead to.
    const dvec2 fixed[4] = {{1.0 / 3.0, 1.0 / 3.0}, {0.7, 0.15}, {0.15, 0.7}, {0.15, 0.15}};
    const int fixed_count = seeds.empty() || kind_ == NLBT_BEAM_BUMP ? 4 : 1;
    for (int k = 0; k < fixed_count; ++k) {
        const dvec2 f = fixed[k];
        const dvec3 w(f.x, f.y, 1.0 - f.x - f.y);
        const dvec3 d = direction(w);
        seeds.push_back(dvec3(f.x, f.y, glm::dot(q - origin(w), d) / glm::dot(d, d)));
    }
    for (const dvec3& s : seeds) {
        dvec3 w(s.x, s.y, 0.0);
        double t = s.z;
        if (newton(q, w, t)) keep(w, t);
    }
    return found;
}

bool BeamOracle::ray_hits(dvec3 w, const dvec3 q[3], dvec3* hit) const {
    const dvec3 o = origin(w), d = direction(w);
    const dvec3 e1 = q[1] - q[0], e2 = q[2] - q[0];
    const dvec3 pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (det == 0.0) return false;
    const dvec3 tv = o - q[0];
    const double u = glm::dot(tv, pv) / det;
    if (u < 0.0 || u > 1.0) return false;
    const dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(d, qv) / det;
    if (v < 0.0 || u + v > 1.0) return false;
    const double t = glm::dot(e2, qv) / det;
    if (hit) *hit = o + t * d;
    return t > 0.0;
}

bool polygon_contains(const glsl::BeamPoly& poly, dvec2 w, double* outside) {
    if (poly.count < 3) {
        if (outside) *outside = 1.0;
        return false;
    }
    double worst = -1e300;
    for (int i = 0; i < poly.count; ++i) {
        const dvec2 a(poly.v[i].x, poly.v[i].y);
        const dvec2 b(poly.v[(i + 1) % poly.count].x, poly.v[(i + 1) % poly.count].y);
        const dvec2 e = b - a;
        const double len = glm::length(e);
        if (len == 0.0) continue;
        worst = std::max(worst, -(e.x * (w.y - a.y) - e.y * (w.x - a.x)) / len);
    }
    if (outside) *outside = worst;
    return worst <= 0.0;
}

double polygon_area(const glsl::BeamPoly& poly) {
    double area = 0.0;
    for (int i = 0; i < poly.count; ++i) {
        const glm::vec2 a = poly.v[i], b = poly.v[(i + 1) % poly.count];
        area += double(a.x) * double(b.y) - double(a.y) * double(b.x);
    }
    return 0.5 * area;
}

}  // namespace nlbt::test
