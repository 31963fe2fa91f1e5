// Double-precision ground truth for the beam tests: the beam's rays, the projections of scene points onto
// the base, ray casts, and polygon containment. Written independently of the shared float code it checks.
#pragma once

#include "shared/beam_bounds.glsl"
#include "shared/beam_ray.glsl"

#include <glm/glm.hpp>

#include <vector>

namespace nlbt::test {

using glm::dvec2;
using glm::dvec3;

// The parameterization a BeamInfo defines (clamped directions, control points), evaluated in double.
class BeamOracle {
public:
    explicit BeamOracle(const glsl::BeamInfo& info);

    dvec3 origin(dvec3 w) const;
    dvec3 direction(dvec3 w) const;  // perturbed for bump beams
    dvec3 smooth_direction(dvec3 w) const;
    const glsl::BeamInfo& info() const { return info_; }
    // Projections of q with ω in the base triangle and t > 0 (Q = O(ω) + t d(ω)); for C0 exact (the
    // cubic of affine planes through q), otherwise Newton from several seeds (may miss some, never invents).
    std::vector<dvec3> projections(dvec3 q) const;
    // The ray of base point ω hits triangle q? (two-sided, t > 0) The hit point goes to *hit.
    bool ray_hits(dvec3 w, const dvec3 q[3], dvec3* hit = nullptr) const;
    dvec3 base(int i) const { return p_[i]; }

private:
    void c0_projections(dvec3 q, std::vector<dvec3>& all) const;
    bool newton(dvec3 q, dvec3& w, double& t) const;

    glsl::BeamInfo info_;
    unsigned kind_;
    dvec3 p_[3], d_[3], cp_[10], cd_[10];
    double tan_delta_, frequency_, phase_;
};

// Real roots of a x³ + b x² + c x + d by bracketing between the critical points (robust, double).
std::vector<double> cubic_roots(double a, double b, double c, double d);

// Inside (or on) a counter-clockwise convex polygon of (ω1, ω2) corners? Also the distance outside.
bool polygon_contains(const glsl::BeamPoly& poly, dvec2 w, double* outside = nullptr);
double polygon_area(const glsl::BeamPoly& poly);

}  // namespace nlbt::test
