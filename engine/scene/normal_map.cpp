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

}  // namespace

namespace detail {
const std::array<float, 256>& srgb_table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[size_t(i)] = srgb_to_linear(float(i) / 255.0f);
        return t;
    }();
    return table;
}
}  // namespace detail

float tangent_tilt(glm::vec3 v) {
    return std::atan2(std::sqrt(v.x * v.x + v.y * v.y),
                      v.z);  // a vector of no length counts as flat (decode's fallback)
}

float texel_tilt(const SceneImage& image, int x, int y, float scale) {
    const glm::vec3 v = glm::vec3(detail::texel(image, x, y, false)) * 2.0f - 1.0f;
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
