// Normal maps as every CPU renderer reads them (the Embree reference, the BT meshes' bump bounds): texel lookups the
// way the GPU samples level 0, tangent-space decoding and the perturbed normal. shaders/passes/bump_directions.frag is
// the GPU's side of the same formulas.
#pragma once

#include <nlbt/scene.hpp>

#include "shared/bump.glsl"

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <cstdint>

namespace nlbt {

namespace detail {

// The sRGB decode of every 8-bit value, computed once with the engine's own formula.
const std::array<float, 256>& srgb_table();

// Integer texel coordinate after the wrap mode (the APIs wrap integer coordinates, for nearest and linear alike).
inline int wrap(int i, int size, WrapMode mode) {
    if (unsigned(i) < unsigned(size)) return i;  // inside the image: every mode leaves it (and no division)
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
inline double reduce(double x, int size, WrapMode mode) {
    if (std::abs(x) < 1.0e6) return x;
    if (mode == WrapMode::ClampToEdge) return x < 0 ? -1.0 : double(size) + 1.0;
    const double period = 2.0 * size;
    return std::fmod(x, period);
}

inline glm::vec4 texel(const SceneImage& image, int x, int y, bool srgb) {
    const uint8_t* p = &image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
    if (!srgb) return glm::vec4(p[0], p[1], p[2], p[3]) / 255.0f;
    const auto& t = srgb_table();
    return {t[p[0]], t[p[1]], t[p[2]], float(p[3]) / 255.0f};
}

}  // namespace detail

// Level 0 of a texture sampled like the GPU: texel centres at (i + 0.5) / size, the sampler's wrap modes, nearest or
// bilinear by its mag filter; sRGB texels decoded to linear before filtering when `srgb`, else unorm (x / 255).
// Bilinear weights in the float arithmetic of passes/bump_directions.frag's filter (the product uv · size rounded to
// float once, as a GPU's multiply rounds it), so that the CPU's normals are the direction pass's to rounding. Inline:
// the bump sub-beams call it once per atlas texel.
inline glm::vec4 sample_texture(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv, bool srgb) {
    if (image.width <= 0 || image.height <= 0 || !std::isfinite(uv.x) || !std::isfinite(uv.y)) return glm::vec4(0.0f);
    const int w = image.width, h = image.height;
    if (texture.mag == FilterMode::Nearest) {
        const double x = detail::reduce(double(uv.x) * w, w, texture.wrap_s);
        const double y = detail::reduce(double(uv.y) * h, h, texture.wrap_t);
        return detail::texel(image, detail::wrap(int(std::floor(x)), w, texture.wrap_s),
                             detail::wrap(int(std::floor(y)), h, texture.wrap_t), srgb);
    }
    // Bilinear: the four texels whose centres surround the point, weighted by the distance to those centres.
    const float x = float(detail::reduce(double(uv.x) * w, w, texture.wrap_s)) - 0.5f;
    const float y = float(detail::reduce(double(uv.y) * h, h, texture.wrap_t)) - 0.5f;
    const float x0 = std::floor(x), y0 = std::floor(y);
    const float ax = x - x0, ay = y - y0;
    const int i0 = detail::wrap(int(x0), w, texture.wrap_s), i1 = detail::wrap(int(x0) + 1, w, texture.wrap_s);
    const int j0 = detail::wrap(int(y0), h, texture.wrap_t), j1 = detail::wrap(int(y0) + 1, h, texture.wrap_t);
    const glm::vec4 top = glm::mix(detail::texel(image, i0, j0, srgb), detail::texel(image, i1, j0, srgb), ax);
    const glm::vec4 bottom = glm::mix(detail::texel(image, i0, j1, srgb), detail::texel(image, i1, j1, srgb), ax);
    return glm::mix(top, bottom, ay);
}

// An integer texel coordinate after a wrap mode, as the APIs wrap them.
inline int wrap_texel(int i, int size, WrapMode mode) {
    return detail::wrap(i, size, mode);
}

// A normal map's tangent-space vector at uv: the filtered texel (2 x - 1), x and y times `scale`, normalised
// ((0, 0, 1) where that vector has no length).
inline glm::vec3 sample_normal_map(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv, float scale) {
    return glsl::bump_decode(glm::vec3(sample_texture(image, texture, uv, false)), scale);
}

// The tilt from (0, 0, 1) of a tangent-space vector of any length, radians (0 .. π; no length: flat).
float tangent_tilt(glm::vec3 v);

// The tilt of one texel's tangent-space normal from (0, 0, 1), radians, after `scale`: the largest a bilinear
// lookup among texels can produce is the largest of theirs (a convex combination of vectors within a cone stays in
// it). π/2 and beyond for texels that point sideways or back.
float texel_tilt(const SceneImage& image, int x, int y, float scale);

// The normal a tangent-space vector `ts` gives on a surface with unit normal n and tangent t (xyz, w = handedness):
// t made orthogonal to n, bitangent w · cross(n, t), then ts in that frame. The tilt of the result from n is ts's
// tilt from (0, 0, 1) exactly. Falls back to n where t has no part orthogonal to n.
glm::vec3 perturb_normal(glm::vec3 n, glm::vec4 t, glm::vec3 ts);

// The tangent of a world-space draw: the object tangent through the world matrix's upper 3x3 (tangents follow the
// surface, normals its inverse transpose), its handedness flipped under a mirroring transform.
glm::vec4 world_tangent(const glm::mat4& world, bool mirrored, glm::vec4 object_tangent);

// Texels per side of a baked BumpField (resolution 0 picks 32 per bump within 256..2048).
int bump_resolution(const BumpField& field);

}  // namespace nlbt
