// Texture lookups like the GPU's, tangent frames, normal maps and the baked procedural bump.
#include "scene/normal_map.hpp"

#include "shared/bump.glsl"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace nlbt {
namespace {

constexpr float kPi = 3.14159265358979f;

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

glm::vec4 texel(const SceneImage& image, int x, int y, bool srgb) {
    const uint8_t* p = &image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
    if (!srgb) return glm::vec4(p[0], p[1], p[2], p[3]) / 255.0f;
    const auto& t = srgb_table();
    return {t[p[0]], t[p[1]], t[p[2]], float(p[3]) / 255.0f};
}

}  // namespace

int wrap_texel(int i, int size, WrapMode mode) {
    return wrap(i, size, mode);
}

glm::vec4 sample_texture(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv, bool srgb) {
    if (image.width <= 0 || image.height <= 0 || !std::isfinite(uv.x) || !std::isfinite(uv.y)) return glm::vec4(0.0f);
    const int w = image.width, h = image.height;
    if (texture.mag == FilterMode::Nearest) {
        const double x = reduce(double(uv.x) * w, w, texture.wrap_s);
        const double y = reduce(double(uv.y) * h, h, texture.wrap_t);
        return texel(image, wrap(int(std::floor(x)), w, texture.wrap_s), wrap(int(std::floor(y)), h, texture.wrap_t),
                     srgb);
    }
    // Bilinear: the four texels whose centres surround the point, weighted by the distance to those centres.
    const double x = reduce(double(uv.x) * w - 0.5, w, texture.wrap_s);
    const double y = reduce(double(uv.y) * h - 0.5, h, texture.wrap_t);
    const double x0 = std::floor(x), y0 = std::floor(y);
    const float ax = float(x - x0), ay = float(y - y0);
    const int i0 = wrap(int(x0), w, texture.wrap_s), i1 = wrap(int(x0) + 1, w, texture.wrap_s);
    const int j0 = wrap(int(y0), h, texture.wrap_t), j1 = wrap(int(y0) + 1, h, texture.wrap_t);
    const glm::vec4 top = glm::mix(texel(image, i0, j0, srgb), texel(image, i1, j0, srgb), ax);
    const glm::vec4 bottom = glm::mix(texel(image, i0, j1, srgb), texel(image, i1, j1, srgb), ax);
    return glm::mix(top, bottom, ay);
}

glm::vec3 sample_normal_map(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv, float scale) {
    return glsl::bump_decode(glm::vec3(sample_texture(image, texture, uv, false)), scale);
}

float tangent_tilt(glm::vec3 v) {
    return std::atan2(std::sqrt(v.x * v.x + v.y * v.y),
                      v.z);  // a vector of no length counts as flat (decode's fallback)
}

float texel_tilt(const SceneImage& image, int x, int y, float scale) {
    const glm::vec3 v = glm::vec3(texel(image, x, y, false)) * 2.0f - 1.0f;
    return tangent_tilt(glm::vec3(v.x * scale, v.y * scale, v.z));
}

glm::vec3 perturb_normal(glm::vec3 n, glm::vec4 t, glm::vec3 ts) {
    return glsl::bump_perturb_normal(n, t, ts);
}

glm::vec4 world_tangent(const glm::mat4& world, bool mirrored, glm::vec4 object_tangent) {
    const glm::vec3 t = glm::mat3(world) * glm::vec3(object_tangent);
    return glm::vec4(t, (object_tangent.w < 0.0f) != mirrored ? -1.0f : 1.0f);
}

std::vector<glm::vec4> primitive_tangents(const Primitive& p) {
    if (!p.tangents.empty() && p.tangents.size() == p.positions.size()) return p.tangents;
    if (p.texcoords.size() != p.positions.size() || p.normals.size() != p.positions.size()) return {};
    const size_t n = p.positions.size();
    std::vector<glm::vec3> tan(n, glm::vec3(0.0f)), bit(n, glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        const uint32_t i0 = p.indices[t], i1 = p.indices[t + 1], i2 = p.indices[t + 2];
        const glm::vec3 e1 = p.positions[i1] - p.positions[i0], e2 = p.positions[i2] - p.positions[i0];
        const glm::vec2 d1 = p.texcoords[i1] - p.texcoords[i0], d2 = p.texcoords[i2] - p.texcoords[i0];
        const float det = d1.x * d2.y - d2.x * d1.y;
        if (!(std::abs(det) > 1e-20f) || !std::isfinite(det)) continue;
        // dP/du and dP/dv of the triangle, weighted by its area in 3D (the cross product's length) so that slivers
        // count for little.
        const float area = glm::length(glm::cross(e1, e2));
        const glm::vec3 du = (e1 * d2.y - e2 * d1.y) / det, dv = (e2 * d1.x - e1 * d2.x) / det;
        const float lu = glm::length(du), lv = glm::length(dv);
        if (!(lu > 0.0f) || !(lv > 0.0f) || !std::isfinite(lu) || !std::isfinite(lv)) continue;
        for (uint32_t i : {i0, i1, i2}) {
            tan[i] += du / lu * area;
            bit[i] += dv / lv * area;
        }
    }
    std::vector<glm::vec4> out(n);
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3 nn = p.normals[i];
        glm::vec3 t = tan[i] - glm::dot(tan[i], nn) * nn;
        float len = glm::length(t);
        if (!(len > 1e-12f)) {
            // No usable UV derivative here: any tangent orthogonal to the normal.
            t = std::abs(nn.x) < 0.9f ? glm::cross(nn, glm::vec3(1, 0, 0)) : glm::cross(nn, glm::vec3(0, 1, 0));
            len = glm::length(t);
        }
        t /= len;
        // glTF's bitangent, w · cross(n, t), runs against v (its +y is "up" in the image).
        const float w = glm::dot(glm::cross(nn, t), -bit[i]) < 0.0f ? -1.0f : 1.0f;
        out[i] = glm::vec4(t, w);
    }
    return out;
}

int bump_resolution(const BumpField& field) {
    if (field.resolution > 0) return field.resolution;
    const float r = std::ceil(32.0f * field.frequency);
    return int(std::clamp(r, 256.0f, 2048.0f));
}

Result<int> add_procedural_bump(Scene& scene, int material, const BumpField& field) {
    const std::string who = "add_procedural_bump: material " + std::to_string(material);
    if (material < 0 || size_t(material) >= scene.materials.size())
        return Error::invalid(who + " does not exist (the scene has " + std::to_string(scene.materials.size()) +
                              " materials)");
    if (!(field.frequency > 0.0f) || !std::isfinite(field.frequency))
        return Error::invalid(who + ": frequency must be positive and finite, got " + std::to_string(field.frequency));
    if (!(field.angle_degrees >= 0.0f && field.angle_degrees <= 60.0f))
        return Error::invalid(who + ": angle_degrees must be within 0..60, got " + std::to_string(field.angle_degrees));
    if (field.resolution < 0 || field.resolution > 8192)
        return Error::invalid(who + ": resolution must be within 0..8192 (0: automatic), got " +
                              std::to_string(field.resolution));
    const int res = bump_resolution(field);
    SceneImage image;
    image.name = "bump " + std::to_string(field.frequency) + " x " + std::to_string(field.angle_degrees) + " deg";
    image.width = image.height = res;
    image.rgba.resize(size_t(res) * size_t(res) * 4);
    const float s = std::tan(field.angle_degrees * kPi / 180.0f);
    const float k = 2.0f * kPi * field.frequency;
    for (int y = 0; y < res; ++y) {
        const float v = (float(y) + 0.5f) / float(res);
        for (int x = 0; x < res; ++x) {
            const float u = (float(x) + 0.5f) / float(res);
            // n ∝ (-∂h/∂u, ∂h/∂v, 1) / k with h = sin(k u) sin(k v) / k · s: +y runs against v. Its tilt is
            // atan(s |(cos ku sin kv, sin ku cos kv)|) ≤ atan(s).
            const glm::vec3 n = glm::normalize(
                glm::vec3(-s * std::cos(k * u) * std::sin(k * v), s * std::sin(k * u) * std::cos(k * v), 1.0f));
            uint8_t* p = &image.rgba[(size_t(y) * size_t(res) + size_t(x)) * 4];
            for (int c = 0; c < 3; ++c)
                p[c] = uint8_t(std::lround(std::clamp(n[c] * 0.5f + 0.5f, 0.0f, 1.0f) * 255.0f));
            p[3] = 255;
        }
    }
    scene.images.push_back(std::move(image));
    SceneTexture texture;
    texture.image = int(scene.images.size() - 1);
    scene.textures.push_back(texture);
    const int index = int(scene.textures.size() - 1);
    scene.materials[size_t(material)].normal_texture = index;
    scene.materials[size_t(material)].normal_scale = 1.0f;
    return index;
}

}  // namespace nlbt
