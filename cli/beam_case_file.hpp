// Beam-case files (`nlbt beam-case CASE.json`): parsing and validation into one beam and its scene triangles.
#pragma once

#include "core/error.hpp"

#include "shared/glsl_cpp.h"
#include "shared/beam_types.h"

#include <array>
#include <string>
#include <vector>

namespace nlbt::cli {

// Bounding modes in the order the JSON names them.
struct BoundMode {
    const char* name;
    uint32_t code;  // NLBT_BOUND_*
};
const std::vector<BoundMode>& bound_modes();
Result<uint32_t> parse_bound_mode(const std::string& name);
const char* bound_mode_name(uint32_t code);

struct BeamCaseSpec {
    int resolution = 256;                          // the base triangle's region is resolution × resolution pixels
    std::string param = "C0";                      // C0 | S3 | bump
    float delta_deg = 0.0f;                        // bump: largest perturbation angle
    std::vector<uint32_t> modes;                   // NLBT_BOUND_*, in the file's order
    glsl::Beam beam{};                             // base, dirs, normals, bump, kind
    std::vector<std::array<glm::vec3, 3>> triangles;
};

// Every problem is an InvalidInput error naming the file and the JSON path, e.g.
// "case.json: beam.dirs[1]: expected 3 finite numbers".
Result<BeamCaseSpec> parse_beam_case(const std::string& json_text, const std::string& source);
Result<BeamCaseSpec> load_beam_case(const std::string& path);

}  // namespace nlbt::cli
