// Base colour texture lookups done the way Vulkan and GL sample level 0 of an sRGB texture.
#include "reference/reference_renderer.hpp"

#include <array>
#include <cmath>

namespace nlbt::reference {
namespace {

// The sRGB decode of every 8-bit value, computed once with the engine's own formula.
const std::array<float, 256>& srgb_table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[size_t(i)] = srgb_to_linear(float(i) / 255.0f);
        return t;
    }();
    return table;
}

// Integer texel coordinate after the wrap mode (the APIs wrap integer coordinates, for nearest and linear alike).
int wrap(int i, int size, WrapMode mode) {
    switch (mode) {
        case WrapMode::ClampToEdge: return i < 0 ? 0 : (i >= size ? size - 1 : i);
        case WrapMode::Repeat: {
            const int m = i % size;
            return m < 0 ? m + size : m;
        }
        case WrapMode::MirroredRepeat: {
            int m = i % (2 * size);
            if (m < 0) m += 2 * size;
            return m < size ? m : 2 * size - 1 - m;
        }
    }
    return 0;
}

// Coordinates far outside [0, 1] would overflow int before wrapping; every wrap mode is periodic (or constant)
// beyond a few periods, so reduce them first. Keeps the fraction exact for moderate values.
double reduce(double x, int size, WrapMode mode) {
    if (std::abs(x) < 1.0e6) return x;
    if (mode == WrapMode::ClampToEdge) return x < 0 ? -1.0 : double(size) + 1.0;
    const double period = 2.0 * size;
    return std::fmod(x, period);
}

glm::vec4 texel(const SceneImage& image, int x, int y) {
    const uint8_t* p = &image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
    const auto& t = srgb_table();
    return {t[p[0]], t[p[1]], t[p[2]], float(p[3]) / 255.0f};
}

}  // namespace

glm::vec4 sample_base_color(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv) {
    if (image.width <= 0 || image.height <= 0 || !std::isfinite(uv.x) || !std::isfinite(uv.y)) return glm::vec4(0.0f);
    const int w = image.width, h = image.height;
    if (texture.mag == FilterMode::Nearest) {
        const double x = reduce(double(uv.x) * w, w, texture.wrap_s);
        const double y = reduce(double(uv.y) * h, h, texture.wrap_t);
        return texel(image, wrap(int(std::floor(x)), w, texture.wrap_s), wrap(int(std::floor(y)), h, texture.wrap_t));
    }
    // Bilinear: the four texels whose centres surround the point, weighted by the distance to those centres.
    const double x = reduce(double(uv.x) * w - 0.5, w, texture.wrap_s);
    const double y = reduce(double(uv.y) * h - 0.5, h, texture.wrap_t);
    const double x0 = std::floor(x), y0 = std::floor(y);
    const float ax = float(x - x0), ay = float(y - y0);
    const int i0 = wrap(int(x0), w, texture.wrap_s), i1 = wrap(int(x0) + 1, w, texture.wrap_s);
    const int j0 = wrap(int(y0), h, texture.wrap_t), j1 = wrap(int(y0) + 1, h, texture.wrap_t);
    const glm::vec4 top = glm::mix(texel(image, i0, j0), texel(image, i1, j0), ax);
    const glm::vec4 bottom = glm::mix(texel(image, i0, j1), texel(image, i1, j1), ax);
    return glm::mix(top, bottom, ay);
}

}  // namespace nlbt::reference
