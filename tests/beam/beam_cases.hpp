// Random and swept (beam, scene triangle) cases for the beam-math tests, and the per-case coverage check.
#pragma once

#include "beam_oracle.hpp"

#include <array>
#include <cstdint>
#include <random>
#include <string>

namespace nlbt::test {

enum class BeamShape { Diverging, Converging, Parallel, Grazing, Twisted, Count };
enum class TriShape { Inside, Straddling, Outside, Threshold, Tiny, Huge, Degenerate, Behind, Count };

const char* shape_name(BeamShape s);
const char* shape_name(TriShape s);

using Tri = std::array<dvec3, 3>;  // float-representable coordinates (the bound sees the same values)

class CaseGenerator {
public:
    explicit CaseGenerator(uint64_t seed) : rng_(seed) {}

    // kind: NLBT_BEAM_*. S3 normals are tilted 2°–20° off the base normal; bump δ is up to 30°.
    glsl::Beam beam(unsigned kind, BeamShape shape);
    Tri triangle(const BeamOracle& oracle, TriShape shape);

    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
    dvec3 unit();
    // A triangle shape drawn with the random tests' weights: inside 30, straddling 15, outside 10,
    // threshold 10, tiny 10, huge 10, degenerate 8, behind 7 (of 100).
    TriShape shape();

private:
    std::mt19937_64 rng_;
};

// Rounds to float so that the shared code and the oracle see identical input.
dvec3 to_float(dvec3 v);
glm::vec3 fv(dvec3 v);

// Result of checking one set of bounds against the true projection of one scene triangle.
struct Coverage {
    int projections = 0;  // projected samples (scene side) and hitting base samples (ray casts) found
    int missed = 0;       // of those, outside the polygon
    double worst = 0.0;   // largest distance outside, in barycentric units
};

// Samples the scene triangle on a grid of `scene_n` subdivisions (projected onto the base) and the base on a
// grid of `base_n` (ray cast), and checks every projection inside the base against `poly`.
struct CoverageSamples {
    std::vector<dvec2> points;  // barycentric (ω1, ω2) of the projections found
    std::vector<dvec3> scene;   // the scene point each one sees
};
CoverageSamples true_projection(const BeamOracle& oracle, const Tri& q, int scene_n, int base_n);
Coverage check_coverage(const CoverageSamples& samples, const glsl::BeamPoly& poly);
// Indices of the samples outside poly.
std::vector<size_t> missed_samples(const CoverageSamples& samples, const glsl::BeamPoly& poly);

// Area of the true projection inside the base (barycentric units; the base is 0.5) by ray casting a
// grid of about `n` samples over the bounding box of `hint`, which must contain the projection.
double projection_area(const BeamOracle& oracle, const Tri& q, const glsl::BeamPoly& hint, int n);

glsl::BeamBound bound(const glsl::BeamInfo& info, const Tri& q, unsigned mode);

}  // namespace nlbt::test
