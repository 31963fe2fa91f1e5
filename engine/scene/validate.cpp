// validate_scene: the invariants every renderer may rely on, for loaded scenes and scenes built in code.
#include <nlbt/gltf.hpp>
#include "core/error.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace nlbt {

namespace {

constexpr float kPi = 3.14159265358979f;

std::string ref(const char* array, size_t index) {
    return std::string(array) + "[" + std::to_string(index) + "]";
}

bool finite(const glm::vec2& v) {
    return std::isfinite(v.x) && std::isfinite(v.y);
}
bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec4& v) {
    return finite(glm::vec3(v)) && std::isfinite(v.w);
}
bool finite(const glm::mat4& m) {
    return finite(m[0]) && finite(m[1]) && finite(m[2]) && finite(m[3]);
}
bool in_unit_range(float v) {
    return std::isfinite(v) && v >= 0.0f && v <= 1.0f;
}
bool in_range(int index, size_t size) {
    return index >= 0 && size_t(index) < size;
}

class Validator {
public:
    explicit Validator(const Scene& scene) : s_(scene), prefix_(scene.source.empty() ? "scene" : scene.source) {}

    Status run() {
        NLBT_TRY(nodes());
        NLBT_TRY(roots());
        NLBT_TRY(meshes());
        NLBT_TRY(materials());
        NLBT_TRY(textures_and_images());
        NLBT_TRY(cameras());
        NLBT_TRY(lights());
        return animations();
    }

private:
    Error fail(const std::string& what) const { return Error::invalid(prefix_ + ": " + what); }

    Status nodes() {
        const size_t n = s_.nodes.size();
        for (size_t i = 0; i < n; ++i) {
            const Node& node = s_.nodes[i];
            const std::string name = ref("nodes", i);
            if (node.mesh != -1 && !in_range(node.mesh, s_.meshes.size()))
                return fail(name + ": mesh " + std::to_string(node.mesh) + " does not exist");
            if (node.camera != -1 && !in_range(node.camera, s_.cameras.size()))
                return fail(name + ": camera " + std::to_string(node.camera) + " does not exist");
            if (node.light != -1 && !in_range(node.light, s_.lights.size()))
                return fail(name + ": light " + std::to_string(node.light) + " does not exist");
            if (node.matrix
                    ? !finite(*node.matrix)
                    : !finite(node.translation) || !finite(node.scale) ||
                          !finite(glm::vec4(node.rotation.x, node.rotation.y, node.rotation.z, node.rotation.w)))
                return fail(name + ": transform has a value that is not finite");
            if (!node.matrix && std::abs(glm::length(node.rotation) - 1.0f) > 1e-3f)
                return fail(name + ": rotation is not a unit quaternion");
            if (node.parent != -1) {
                if (!in_range(node.parent, n))
                    return fail(name + ": parent " + std::to_string(node.parent) + " does not exist");
                const auto& siblings = s_.nodes[size_t(node.parent)].children;
                if (std::find(siblings.begin(), siblings.end(), int(i)) == siblings.end())
                    return fail(name + ": parent " + ref("nodes", size_t(node.parent)) +
                                " does not list it as a child");
            }
            for (int child : node.children) {
                if (!in_range(child, n)) return fail(name + ": child " + std::to_string(child) + " does not exist");
                if (s_.nodes[size_t(child)].parent != int(i))
                    return fail(ref("nodes", size_t(child)) + " is a child of " + name + " but its parent is " +
                                std::to_string(s_.nodes[size_t(child)].parent) + " (a node with two parents?)");
                if (std::count(node.children.begin(), node.children.end(), child) > 1)
                    return fail(name + ": lists " + ref("nodes", size_t(child)) + " twice as a child");
            }
        }
        // With one parent each, a node not reachable from any parentless node lies on or below a cycle.
        std::vector<bool> reached(n, false);
        std::vector<int> stack;
        for (size_t i = 0; i < n; ++i)
            if (s_.nodes[i].parent == -1) stack.push_back(int(i));
        while (!stack.empty()) {
            const int i = stack.back();
            stack.pop_back();
            reached[size_t(i)] = true;
            for (int c : s_.nodes[size_t(i)].children) stack.push_back(c);
        }
        for (size_t i = 0; i < n; ++i) {
            if (reached[i]) continue;
            // Walk up until a node repeats: that one is on the cycle; name the cycle from it.
            std::vector<bool> seen(n, false);
            size_t k = i;
            while (!seen[k]) {
                seen[k] = true;
                k = size_t(s_.nodes[k].parent);
            }
            std::string cycle = ref("nodes", k);
            for (size_t j = size_t(s_.nodes[k].parent); j != k; j = size_t(s_.nodes[j].parent))
                cycle = ref("nodes", j) + " -> " + cycle;
            return fail("the node graph has a cycle (parent -> child): " + ref("nodes", k) + " -> " + cycle);
        }
        return ok();
    }

    Status roots() {
        for (size_t r = 0; r < s_.roots.size(); ++r) {
            const int root = s_.roots[r];
            if (!in_range(root, s_.nodes.size()))
                return fail("roots: node " + std::to_string(root) + " does not exist");
            if (s_.nodes[size_t(root)].parent != -1)
                return fail("roots: " + ref("nodes", size_t(root)) + " is a child of " +
                            ref("nodes", size_t(s_.nodes[size_t(root)].parent)) + ", not a root");
            if (std::count(s_.roots.begin(), s_.roots.end(), root) > 1)
                return fail("roots: " + ref("nodes", size_t(root)) + " is listed twice");
        }
        return ok();
    }

    Status meshes() {
        for (size_t m = 0; m < s_.meshes.size(); ++m) {
            for (size_t k = 0; k < s_.meshes[m].primitives.size(); ++k) {
                const Primitive& p = s_.meshes[m].primitives[k];
                const std::string name = ref("meshes", m) + "." + ref("primitives", k);
                const size_t n = p.positions.size();
                if (p.normals.size() != n)
                    return fail(name + ": " + std::to_string(p.normals.size()) + " normals for " + std::to_string(n) +
                                " positions");
                if (!p.texcoords.empty() && p.texcoords.size() != n)
                    return fail(name + ": " + std::to_string(p.texcoords.size()) + " texcoords for " +
                                std::to_string(n) + " positions");
                if (!p.tangents.empty() && p.tangents.size() != n)
                    return fail(name + ": " + std::to_string(p.tangents.size()) + " tangents for " + std::to_string(n) +
                                " positions");
                for (size_t i = 0; i < p.tangents.size(); ++i)
                    if (!finite(p.tangents[i]) || !(glm::length(glm::vec3(p.tangents[i])) > 0.0f))
                        return fail(name + ": tangent " + std::to_string(i) + " is not a finite direction");
                if (p.texcoords.empty() && p.material >= 0 && in_range(p.material, s_.materials.size()) &&
                    s_.materials[size_t(p.material)].normal_texture >= 0 &&
                    s_.materials[size_t(p.material)].kind() == SurfaceKind::Mirror)
                    return fail(name + ": its mirror material " + std::to_string(p.material) +
                                " has a normal texture, but the primitive has no TEXCOORD_0 to place it");
                for (size_t i = 0; i < n; ++i) {
                    if (!finite(p.positions[i]))
                        return fail(name + ": position " + std::to_string(i) + " is not finite");
                    if (!finite(p.normals[i])) return fail(name + ": normal " + std::to_string(i) + " is not finite");
                    if (!p.texcoords.empty() && !finite(p.texcoords[i]))
                        return fail(name + ": texcoord " + std::to_string(i) + " is not finite");
                }
                if (p.indices.size() % 3 != 0)
                    return fail(name + ": " + std::to_string(p.indices.size()) + " indices, not a multiple of 3");
                for (size_t i = 0; i < p.indices.size(); ++i)
                    if (p.indices[i] >= n)
                        return fail(name + ": index " + std::to_string(p.indices[i]) + " at " + std::to_string(i) +
                                    " is out of range (" + std::to_string(n) + " vertices)");
                if (p.material != -1 && !in_range(p.material, s_.materials.size()))
                    return fail(name + ": material " + std::to_string(p.material) + " does not exist");
                if (!p.bt_indices.empty()) {
                    if (p.bt_indices.size() % 3 != 0)
                        return fail(name + ": " + std::to_string(p.bt_indices.size()) +
                                    " BT indices (bt_indices), not a multiple of 3");
                    for (size_t i = 0; i < p.bt_indices.size(); ++i)
                        if (p.bt_indices[i] >= n)
                            return fail(name + ": BT index " + std::to_string(p.bt_indices[i]) + " at " +
                                        std::to_string(i) + " is out of range (" + std::to_string(n) + " vertices)");
                }
            }
        }
        return ok();
    }

    Status materials() {
        for (size_t i = 0; i < s_.materials.size(); ++i) {
            const Material& m = s_.materials[i];
            const std::string name = ref("materials", i);
            for (int c = 0; c < 4; ++c)
                if (!in_unit_range(m.base_color[c])) return fail(name + ": base colour is not within 0..1");
            if (!in_unit_range(m.metallic) || !in_unit_range(m.roughness) || !in_unit_range(m.transmission))
                return fail(name + ": metallic, roughness and transmission must be within 0..1");
            if (!std::isfinite(m.ior) || m.ior < 1.0f) return fail(name + ": ior is less than 1");
            if (!std::isfinite(m.normal_scale)) return fail(name + ": normal scale is not finite");
            if (m.base_color_texture != -1 && !in_range(m.base_color_texture, s_.textures.size()))
                return fail(name + ": base colour texture " + std::to_string(m.base_color_texture) + " does not exist");
            if (m.normal_texture != -1 && !in_range(m.normal_texture, s_.textures.size()))
                return fail(name + ": normal texture " + std::to_string(m.normal_texture) + " does not exist");
            if (m.base_color_texcoord < 0) return fail(name + ": texcoord set is negative");
        }
        return ok();
    }

    Status textures_and_images() {
        for (size_t i = 0; i < s_.textures.size(); ++i)
            if (!in_range(s_.textures[i].image, s_.images.size()))
                return fail(ref("textures", i) + ": image " + std::to_string(s_.textures[i].image) + " does not exist");
        for (size_t i = 0; i < s_.images.size(); ++i) {
            const SceneImage& im = s_.images[i];
            if (im.width <= 0 || im.height <= 0 || im.rgba.size() != size_t(im.width) * size_t(im.height) * 4)
                return fail(ref("images", i) + ": " + std::to_string(im.rgba.size()) + " bytes for " +
                            std::to_string(im.width) + "x" + std::to_string(im.height) + " RGBA pixels");
        }
        return ok();
    }

    Status cameras() {
        for (size_t i = 0; i < s_.cameras.size(); ++i) {
            const Camera& c = s_.cameras[i];
            const std::string name = ref("cameras", i);
            if (!(c.yfov > 0.0f && c.yfov < kPi)) return fail(name + ": yfov is not within (0, pi)");
            if (!(c.znear > 0.0f) || !std::isfinite(c.znear)) return fail(name + ": znear is not positive");
            if (c.zfar && !(*c.zfar > c.znear && std::isfinite(*c.zfar)))
                return fail(name + ": zfar is not greater than znear");
            if (c.aspect_ratio && !(*c.aspect_ratio > 0.0f && std::isfinite(*c.aspect_ratio)))
                return fail(name + ": aspect ratio is not positive");
        }
        return ok();
    }

    Status lights() {
        for (size_t i = 0; i < s_.lights.size(); ++i) {
            const Light& l = s_.lights[i];
            const std::string name = ref("lights", i);
            if (!finite(l.color) || l.color.x < 0 || l.color.y < 0 || l.color.z < 0)
                return fail(name + ": colour is not non-negative");
            if (!std::isfinite(l.intensity) || l.intensity < 0) return fail(name + ": intensity is negative");
            if (l.range && !(*l.range > 0.0f && std::isfinite(*l.range))) return fail(name + ": range is not positive");
            if (l.type == LightType::Spot && !(l.inner_cone_angle >= 0.0f && l.inner_cone_angle < l.outer_cone_angle &&
                                               l.outer_cone_angle <= kPi / 2 + 1e-5f))
                return fail(name + ": spot cone angles are not 0 <= inner < outer <= pi/2");
        }
        return ok();
    }

    Status animations() {
        for (size_t a = 0; a < s_.animations.size(); ++a) {
            for (size_t c = 0; c < s_.animations[a].channels.size(); ++c) {
                const AnimationChannel& ch = s_.animations[a].channels[c];
                const std::string name = ref("animations", a) + "." + ref("channels", c);
                if (!in_range(ch.node, s_.nodes.size()))
                    return fail(name + ": node " + std::to_string(ch.node) + " does not exist");
                if (s_.nodes[size_t(ch.node)].matrix)
                    return fail(name + ": animates " + ref("nodes", size_t(ch.node)) + ", which has a matrix");
                if (ch.times.empty()) return fail(name + ": has no keys");
                for (size_t k = 0; k < ch.times.size(); ++k) {
                    if (!std::isfinite(ch.times[k]))
                        return fail(name + ": key time " + std::to_string(k) + " is not finite");
                    if (k > 0 && !(ch.times[k] > ch.times[k - 1]))
                        return fail(name + ": key times are not strictly increasing at key " + std::to_string(k));
                }
                const size_t per_key = ch.interpolation == Interpolation::CubicSpline ? 3 : 1;
                if (ch.values.size() != ch.times.size() * per_key)
                    return fail(name + ": " + std::to_string(ch.values.size()) + " values for " +
                                std::to_string(ch.times.size()) + " keys");
                for (const glm::vec4& v : ch.values)
                    if (!finite(v)) return fail(name + ": a value is not finite");
            }
        }
        return ok();
    }

    const Scene& s_;
    std::string prefix_;
};

}  // namespace

Status validate_transforms(const Scene& scene, std::span<const NodeTransform> transforms) {
    std::vector<uint8_t> seen(scene.nodes.size(), 0);
    for (size_t i = 0; i < transforms.size(); ++i) {
        const NodeTransform& t = transforms[i];
        const std::string where = "node_transforms[" + std::to_string(i) + "]";
        if (t.node < 0 || size_t(t.node) >= scene.nodes.size())
            return Error::invalid(where + ": node " + std::to_string(t.node) + " is not within 0.." +
                                  std::to_string(int(scene.nodes.size()) - 1));
        if (seen[size_t(t.node)]++)
            return Error::invalid(where + ": node " + std::to_string(t.node) + " is given twice");
        if (!finite(t.local)) return Error::invalid(where + ": the matrix is not finite");
    }
    return ok();
}

Status validate_camera(const CameraView& c) {
    if (!finite(c.world)) return Error::invalid("camera: world is not finite");
    const glm::mat3 r(c.world);
    const glm::mat3 rtr = glm::transpose(r) * r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (std::abs(rtr[i][j] - (i == j ? 1.0f : 0.0f)) > 1e-3f)
                return Error::invalid("camera: world is not rigid (a rotation and a translation: scale or shear)");
    if (!finite(c.jitter_ndc) || std::abs(c.jitter_ndc.x) > 2.0f || std::abs(c.jitter_ndc.y) > 2.0f)
        return Error::invalid("camera: jitter_ndc is not finite and within [-2, 2]");
    if (c.projection_matrix) {
        const glm::mat4& p = *c.projection_matrix;
        if (!finite(p)) return Error::invalid("camera: projection_matrix is not finite");
        // Perspective with the eye at the origin: clip w depends on camera z alone, growing away from the eye.
        if (p[0][3] != 0.0f || p[1][3] != 0.0f || p[3][3] != 0.0f || !(p[2][3] < 0.0f))
            return Error::invalid(
                "camera: projection_matrix is not a perspective projection (its last row must be "
                "(0, 0, -s, 0) with s > 0)");
        // Depth changes with the distance (clip z's constant term is not 0): forward or reverse Z.
        if (p[3][2] == 0.0f)
            return Error::invalid("camera: projection_matrix has no depth range (clip z must not be a multiple of w)");
        const float det = glm::determinant(p);
        if (!std::isfinite(det) || std::abs(det) < 1e-30f)
            return Error::invalid("camera: projection_matrix is not invertible");
        return ok();
    }
    if (!(c.yfov > 0.0f && c.yfov < 3.14159f))
        return Error::invalid("camera: yfov " + std::to_string(c.yfov) + " is not within (0, pi)");
    if (!(c.znear > 0.0f && std::isfinite(c.znear)))
        return Error::invalid("camera: znear " + std::to_string(c.znear) + " is not positive");
    if (c.zfar && !(*c.zfar > c.znear && std::isfinite(*c.zfar)))
        return Error::invalid("camera: zfar " + std::to_string(*c.zfar) + " is not beyond znear " +
                              std::to_string(c.znear));
    return ok();
}

Status validate_scene(const Scene& scene) {
    return Validator(scene).run();
}

const Material& Scene::material(int index) const {
    static const Material kDefault{};  // glTF's default: white, metallic 1, roughness 1
    if (index == -1) return kDefault;
    assert(index >= 0 && size_t(index) < materials.size());
    return materials[size_t(index)];
}

}  // namespace nlbt
