// Random (beam, scene triangle) cases and the coverage check of bounding polygons (see beam_cases.hpp).
#include "beam_cases.hpp"

#include <algorithm>
#include <cmath>

namespace nlbt::test {

namespace {

constexpr double kDeg = M_PI / 180.0;

glm::vec4 v4(dvec3 v) {
    return glm::vec4(float(v.x), float(v.y), float(v.z), 0.0f);
}

// A unit vector at `elevation` above the plane with normal n, random azimuth.
dvec3 at_elevation(CaseGenerator& g, dvec3 n, double elevation) {
    dvec3 t = glm::cross(n, g.unit());
    while (glm::length(t) < 1e-3) t = glm::cross(n, g.unit());
    t = glm::normalize(t);
    return std::cos(elevation) * t + std::sin(elevation) * n;
}

double min_angle(dvec2 a, dvec2 b, dvec2 c) {
    auto ang = [](dvec2 p, dvec2 q, dvec2 r) {
        const dvec2 u = glm::normalize(q - p), v = glm::normalize(r - p);
        return std::acos(std::clamp(glm::dot(u, v), -1.0, 1.0));
    };
    return std::min({ang(a, b, c), ang(b, c, a), ang(c, a, b)});
}

}  // namespace

const char* shape_name(BeamShape s) {
    static const char* names[] = {"diverging", "converging", "parallel", "grazing", "twisted"};
    return names[int(s)];
}

TriShape CaseGenerator::shape() {
    static const int weights[] = {30, 15, 10, 10, 10, 10, 8, 7};
    int r = pick(100);
    for (int i = 0; i < int(TriShape::Count); ++i) {
        if (r < weights[i]) return TriShape(i);
        r -= weights[i];
    }
    return TriShape::Inside;
}

const char* shape_name(TriShape s) {
    static const char* names[] = {"inside", "straddling", "outside",    "threshold",
                                  "tiny",   "huge",       "degenerate", "behind"};
    return names[int(s)];
}

dvec3 to_float(dvec3 v) {
    return dvec3(float(v.x), float(v.y), float(v.z));
}
glm::vec3 fv(dvec3 v) {
    return glm::vec3(float(v.x), float(v.y), float(v.z));
}

dvec3 CaseGenerator::unit() {
    for (;;) {
        const dvec3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
        const double l = glm::length(v);
        if (l > 1e-3 && l <= 1.0) return v / l;
    }
}

glsl::Beam CaseGenerator::beam(unsigned kind, BeamShape shape) {
    dvec3 center(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3));
    if (uniform(0, 1) < 0.1) center += 200.0 * unit();
    const double size = std::pow(10.0, uniform(-1.0, 1.0));
    dvec2 t2[3];
    do {
        for (auto& p : t2) p = dvec2(uniform(-1, 1), uniform(-1, 1)) * size;
    } while (min_angle(t2[0], t2[1], t2[2]) < 12.0 * kDeg);
    const dvec3 n = unit();
    const dvec3 u = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0)));
    const dvec3 v = glm::cross(n, u);
    dvec3 p[3], d[3];
    for (int i = 0; i < 3; ++i) p[i] = to_float(center + t2[i].x * u + t2[i].y * v);
    const dvec3 pg = (p[0] + p[1] + p[2]) / 3.0;
    const double up = glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), n) > 0 ? 1.0 : -1.0;
    const dvec3 nb = up * n;  // the side the rays go to
    switch (shape) {
        case BeamShape::Diverging: {
            const dvec3 eye = pg - nb * size * std::pow(10.0, uniform(-0.5, 1.5)) + size * 0.3 * unit();
            for (int i = 0; i < 3; ++i) d[i] = glm::normalize(p[i] - eye);
            break;
        }
        case BeamShape::Converging: {
            const dvec3 focus = pg + nb * size * std::pow(10.0, uniform(-0.5, 1.5)) + size * 0.5 * unit();
            for (int i = 0; i < 3; ++i) d[i] = glm::normalize(focus - p[i]);
            break;
        }
        case BeamShape::Parallel: {
            const dvec3 a = at_elevation(*this, nb, uniform(15, 90) * kDeg);
            for (int i = 0; i < 3; ++i) d[i] = glm::normalize(a + 0.01 * unit());
            break;
        }
        case BeamShape::Grazing: {
            const dvec3 a = at_elevation(*this, nb, uniform(0.5, 6) * kDeg);
            for (int i = 0; i < 3; ++i) d[i] = glm::normalize(a + 0.04 * unit());
            break;
        }
        default: {
            const dvec3 a = at_elevation(*this, nb, uniform(20, 90) * kDeg);
            for (int i = 0; i < 3; ++i) d[i] = glm::normalize(a + 0.5 * unit());
            break;
        }
    }
    glsl::Beam beam;
    for (int i = 0; i < 3; ++i) {
        beam.base[i] = v4(p[i]);
        beam.dirs[i] = v4(d[i]);
        // S3: the reflector normal tilted 2°–20° away from the base normal.
        const dvec3 axis = glm::normalize(glm::cross(nb, unit()));
        const double tilt = uniform(2, 20) * kDeg;
        const dvec3 ni = std::cos(tilt) * nb + std::sin(tilt) * glm::cross(axis, nb);
        beam.normals[i] = v4(ni);
    }
    // Bump: δ up to 60°, twice the paper's cap (issue 11: perturbed beams past 30°).
    const double delta = kind == NLBT_BEAM_BUMP ? uniform(0, 60) * kDeg : 0.0;
    beam.bump = glm::vec4(float(delta), float(uniform(0.5, 4)), float(uniform(0, 2 * M_PI)), 0.0f);
    beam.kind = glm::uvec4(kind, 0u, 0u, 0u);
    return beam;
}

Tri CaseGenerator::triangle(const BeamOracle& o, TriShape shape) {
    const glsl::BeamInfo& info = o.info();
    const double base_size = glm::length(o.base(1) - o.base(0)) + glm::length(o.base(2) - o.base(1));
    dvec3 w;
    switch (shape) {
        case TriShape::Straddling: {
            const int e = pick(3);
            const double a = uniform(0, 1), off = uniform(-0.15, 0.15);
            w = dvec3(0.0);
            w[(e + 1) % 3] = a;
            w[(e + 2) % 3] = 1.0 - a;
            w[e] = off;
            w[(e + 1) % 3] -= off * 0.5;
            w[(e + 2) % 3] -= off * 0.5;
            break;
        }
        case TriShape::Outside: {
            const int e = pick(3);
            w = dvec3(uniform(0, 1), uniform(0, 1), 0.0);
            w[e] = -uniform(0.2, 1.2);
            w.z = 1.0 - w.x - w.y;
            break;
        }
        default: {
            const double a = uniform(0, 1), b = uniform(0, 1);
            w = a + b > 1.0 ? dvec3(1 - a, 1 - b, a + b - 1) : dvec3(a, b, 1 - a - b);
        }
    }
    double t = base_size * std::pow(10.0, uniform(-1.5, 2.0));
    if (shape == TriShape::Behind) t = -base_size * std::pow(10.0, uniform(-1.0, 1.0));
    if (shape == TriShape::Threshold) {
        const double t_res = info.normal.w;
        t = t_res > 0.0 ? t_res * uniform(0.7, 1.3) : base_size * uniform(0.05, 1.0);
    }
    const dvec3 d = o.direction(w);
    const dvec3 center = o.origin(w) + t * d / glm::length(d);
    // Width of the beam's cross-section at that distance sets the triangle's scale.
    double width = 0.0;
    for (int i = 0; i < 3; ++i) {
        const dvec3 a = o.base(i) + std::abs(t) * dvec3(info.dirs[i].x, info.dirs[i].y, info.dirs[i].z);
        const int j = (i + 1) % 3;
        const dvec3 b = o.base(j) + std::abs(t) * dvec3(info.dirs[j].x, info.dirs[j].y, info.dirs[j].z);
        width = std::max(width, glm::length(a - b));
    }
    double size = width * std::pow(10.0, uniform(-1.5, 0.0));
    if (shape == TriShape::Straddling) size = width * std::pow(10.0, uniform(-1.0, 0.3));
    if (shape == TriShape::Tiny) size = width * std::pow(10.0, uniform(-4.0, -2.5));
    if (shape == TriShape::Huge) size = width * std::pow(10.0, uniform(0.3, 1.3));
    Tri q;
    for (auto& v : q) v = center + size * unit() * uniform(0.2, 1.0);
    if (shape == TriShape::Degenerate) {
        if (pick(2) == 0) {
            q[2] = q[0] + uniform(-0.5, 1.5) * (q[1] - q[0]);
        } else {
            q[2] = q[0];
        }
    }
    for (auto& v : q) v = to_float(v);
    return q;
}

glsl::BeamBound bound(const glsl::BeamInfo& info, const Tri& q, unsigned mode) {
    return glsl::beam_bound(info, fv(q[0]), fv(q[1]), fv(q[2]), mode);
}

CoverageSamples true_projection(const BeamOracle& oracle, const Tri& q, int scene_n, int base_n) {
    CoverageSamples s;
    for (int i = 0; i <= scene_n; ++i) {
        for (int j = 0; i + j <= scene_n; ++j) {
            const double a = double(i) / scene_n, b = double(j) / scene_n;
            const dvec3 x = (1.0 - a - b) * q[0] + a * q[1] + b * q[2];
            for (const dvec3& w : oracle.projections(x)) {
                s.points.push_back(dvec2(w.x, w.y));
                s.scene.push_back(x);
            }
        }
    }
    const dvec3 qq[3] = {q[0], q[1], q[2]};
    for (int i = 0; i <= base_n; ++i) {
        for (int j = 0; i + j <= base_n; ++j) {
            const dvec3 w(double(i) / base_n, double(j) / base_n, 1.0 - double(i + j) / base_n);
            dvec3 hit;
            if (oracle.ray_hits(w, qq, &hit)) {
                s.points.push_back(dvec2(w.x, w.y));
                s.scene.push_back(hit);
            }
        }
    }
    return s;
}

Coverage check_coverage(const CoverageSamples& samples, const glsl::BeamPoly& poly) {
    Coverage c;
    for (const dvec2& w : samples.points) {
        ++c.projections;
        double out = 0.0;
        if (!polygon_contains(poly, w, &out)) {
            ++c.missed;
            c.worst = std::max(c.worst, out);
        }
    }
    return c;
}

std::vector<size_t> missed_samples(const CoverageSamples& samples, const glsl::BeamPoly& poly) {
    std::vector<size_t> out;
    for (size_t i = 0; i < samples.points.size(); ++i) {
        if (!polygon_contains(poly, samples.points[i])) out.push_back(i);
    }
    return out;
}

double projection_area(const BeamOracle& oracle, const Tri& q, const glsl::BeamPoly& hint, int n) {
    if (hint.count < 3) return 0.0;
    dvec2 lo(1e30), hi(-1e30);
    for (int i = 0; i < hint.count; ++i) {
        lo = glm::min(lo, dvec2(hint.v[i]));
        hi = glm::max(hi, dvec2(hint.v[i]));
    }
    const int side = std::max(8, int(std::sqrt(double(n))));
    const dvec2 cell = (hi - lo) / double(side);
    const dvec3 qq[3] = {q[0], q[1], q[2]};
    int hits = 0;
    for (int i = 0; i < side; ++i) {
        for (int j = 0; j < side; ++j) {
            const dvec2 w = lo + dvec2(i + 0.5, j + 0.5) * cell;
            if (w.x < 0.0 || w.y < 0.0 || w.x + w.y > 1.0) continue;
            if (oracle.ray_hits(dvec3(w.x, w.y, 1.0 - w.x - w.y), qq)) ++hits;
        }
    }
    return hits * cell.x * cell.y;
}

}  // namespace nlbt::test
