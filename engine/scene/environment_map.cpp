// Equirectangular environment images.
#include "scene/environment_map.hpp"

#include "shared/environment.glsl"
#include "shared/glsl_cpp.h"

#include <stb/stb_image.h>

#include <algorithm>
#include <cmath>

namespace nlbt {

Result<ImageF> load_environment_map(const std::string& path) {
    int w = 0, h = 0, comp = 0;
    ImageF out;
    const auto unreadable = [&] {
        const char* why = stbi_failure_reason();
        return Error::invalid("environment map " + path + ": cannot read the image (" + (why ? why : "unknown") + ")");
    };
    if (stbi_is_hdr(path.c_str())) {
        float* data = stbi_loadf(path.c_str(), &w, &h, &comp, 4);
        if (!data) return unreadable();
        out = ImageF(w, h);
        std::copy(data, data + size_t(w) * size_t(h) * 4, out.rgba.begin());
        stbi_image_free(data);
    } else {
        stbi_uc* data = stbi_load(path.c_str(), &w, &h, &comp, 4);
        if (!data) return unreadable();
        out = ImageF(w, h);
        for (size_t i = 0; i < size_t(w) * size_t(h) * 4; ++i)
            out.rgba[i] = (i % 4 == 3) ? float(data[i]) / 255.0f : srgb_to_linear(float(data[i]) / 255.0f);
        stbi_image_free(data);
    }
    if (w < 2 || h < 1)
        return Error::invalid("environment map " + path + ": a " + std::to_string(w) + "x" + std::to_string(h) +
                              " image cannot be a latitude-longitude map (at least 2x1 pixels)");
    for (size_t i = 0; i < out.rgba.size(); ++i) {
        if (i % 4 == 3) {
            out.rgba[i] = 1.0f;
            continue;
        }
        if (!std::isfinite(out.rgba[i]) || out.rgba[i] < 0.0f)
            return Error::invalid("environment map " + path + ": pixel " + std::to_string(i / 4 % size_t(w)) + "," +
                                  std::to_string(i / 4 / size_t(w)) + " is not a finite, non-negative radiance");
    }
    return out;
}

glm::vec3 sample_environment_map(const ImageF& map, glm::vec3 dir) {
    if (map.width <= 0 || map.height <= 0) return glm::vec3(0.0f);
    const glm::vec2 uv = glsl::environment_map_uv(dir);
    // Texel centres at (i + 0.5) / size, as the GPU's linear filter.
    const float x = uv.x * float(map.width) - 0.5f, y = uv.y * float(map.height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float ax = x - fx, ay = y - fy;
    const auto texel = [&](int i, int j) {
        i = ((i % map.width) + map.width) % map.width;  // repeat
        j = std::clamp(j, 0, map.height - 1);           // clamp to edge
        const float* p = map.pixel(i, j);
        return glm::vec3(p[0], p[1], p[2]);
    };
    const int i = int(fx), j = int(fy);
    return glm::mix(glm::mix(texel(i, j), texel(i + 1, j), ax), glm::mix(texel(i, j + 1), texel(i + 1, j + 1), ax), ay);
}

}  // namespace nlbt
