// Equirectangular environment images (Environment::Map): loading, and the bilinear lookup every CPU renderer uses.
#pragma once

#include "core/error.hpp"
#include "core/image.hpp"

#include <glm/glm.hpp>

#include <string>

namespace nlbt {

// Reads a latitude-longitude image (shared/environment.glsl's environment_map_uv: the top row is the zenith, the
// middle column looks down -z) into linear RGB, alpha 1: Radiance .hdr as it is (linear), PNG, JPEG and the other 8-bit
// formats stb_image reads decoded from sRGB. Errors (InvalidInput, the path named): a file that cannot be read or
// decoded, an image narrower than 2 or shorter than 1 pixel, a non-finite or negative radiance.
Result<ImageF> load_environment_map(const std::string& path);

// The map's radiance along `dir` (any length): bilinear between texel centres at environment_map_uv(dir), u
// repeating around the horizon and v clamped at the poles — what the GPU passes' sampler does (level 0 only).
glm::vec3 sample_environment_map(const ImageF& map, glm::vec3 dir);

}  // namespace nlbt
