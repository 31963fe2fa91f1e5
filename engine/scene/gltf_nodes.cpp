// glTF nodes, cameras, KHR_lights_punctual lights and animations into the engine scene graph.
#include "scene/gltf_internal.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstdio>

namespace nlbt::gltf {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Numbers in messages: as short as they can be, "0.5" rather than "0.500000".
std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

bool all_finite(const std::vector<double>& v) {
    for (double x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

Status check_ref(const Context& ctx, int index, size_t size, const char* array, const std::string& who) {
    if (index < -1 || index >= int(size))
        return ctx.fail(who + ": " + ref(array, index) + " does not exist (the file has " + std::to_string(size) + ")");
    return ok();
}

Status convert_camera(const Context& ctx, size_t index, Camera& out, bool& orthographic) {
    const tinygltf::Camera& c = ctx.model.cameras[index];
    const std::string name = ref("cameras", index);
    out.name = c.name;
    if (c.type == "orthographic") {
        // The beam tracer's cameras are pinholes; an orthographic camera is skipped rather than guessed at.
        ctx.warn(name + ": orthographic cameras are not supported; nodes using it are treated as having no camera");
        orthographic = true;
        return ok();
    }
    const tinygltf::PerspectiveCamera& p = c.perspective;
    if (!std::isfinite(p.yfov) || p.yfov <= 0.0 || p.yfov >= kPi)
        return ctx.fail(name + ".perspective.yfov " + number(p.yfov) + " is not within (0, pi)");
    if (!std::isfinite(p.znear) || p.znear <= 0.0)
        return ctx.fail(name + ".perspective.znear " + number(p.znear) + " is not positive");
    if (!std::isfinite(p.zfar) || p.zfar < 0.0 || (p.zfar > 0.0 && p.zfar <= p.znear))
        return ctx.fail(name + ".perspective.zfar " + number(p.zfar) + " is not greater than znear");
    if (!std::isfinite(p.aspectRatio) || p.aspectRatio < 0.0)
        return ctx.fail(name + ".perspective.aspectRatio " + number(p.aspectRatio) + " is not positive");
    out.yfov = float(p.yfov);
    out.znear = float(p.znear);
    if (p.zfar > 0.0) out.zfar = float(p.zfar);  // tinygltf's 0: absent, an infinite projection
    if (p.aspectRatio > 0.0) out.aspect_ratio = float(p.aspectRatio);
    return ok();
}

Status convert_light(const Context& ctx, size_t index, Light& out) {
    const tinygltf::Light& l = ctx.model.lights[index];
    const std::string name = "KHR_lights_punctual." + ref("lights", index);
    out.name = l.name;
    if (l.type == "directional")
        out.type = LightType::Directional;
    else if (l.type == "point")
        out.type = LightType::Point;
    else if (l.type == "spot")
        out.type = LightType::Spot;
    else
        return ctx.fail(name + ": type '" + l.type + "' is not directional, point or spot");
    if (!l.color.empty()) {
        if (l.color.size() != 3 || !all_finite(l.color) || l.color[0] < 0 || l.color[1] < 0 || l.color[2] < 0)
            return ctx.fail(name + ".color is not three non-negative numbers");
        out.color = glm::vec3(float(l.color[0]), float(l.color[1]), float(l.color[2]));
    }
    if (!std::isfinite(l.intensity) || l.intensity < 0.0) return ctx.fail(name + ".intensity is negative");
    out.intensity = float(l.intensity);
    if (!std::isfinite(l.range) || l.range < 0.0) return ctx.fail(name + ".range is negative");
    if (l.range > 0.0 && out.type != LightType::Directional) out.range = float(l.range);
    if (out.type == LightType::Spot) {
        const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
        if (!std::isfinite(inner) || !std::isfinite(outer) || inner < 0.0 || inner >= outer || outer > kPi / 2 + 1e-6)
            return ctx.fail(name + ".spot: cone angles " + number(inner) + ", " + number(outer) +
                            " are not 0 <= inner < outer <= pi/2");
        out.inner_cone_angle = float(inner);
        out.outer_cone_angle = float(outer);
    }
    return ok();
}

// The light a node refers to through its KHR_lights_punctual extension, or -1.
Result<int> node_light(const Context& ctx, const tinygltf::Node& n, const std::string& name) {
    auto it = n.extensions.find("KHR_lights_punctual");
    if (it == n.extensions.end()) return -1;
    const tinygltf::Value& ext = it->second;
    const std::string who = name + ".extensions.KHR_lights_punctual";
    if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsInt())
        return ctx.fail(who + ".light is missing or not an integer");
    const int light = ext.Get("light").GetNumberAsInt();
    if (light < 0 || size_t(light) >= ctx.model.lights.size())
        return ctx.fail(name + ": KHR_lights_punctual." + ref("lights", light) + " does not exist (the file has " +
                        std::to_string(ctx.model.lights.size()) + ")");
    return light;
}

Status convert_transform(const Context& ctx, const tinygltf::Node& n, const std::string& name, Node& out) {
    auto check_size = [&](const std::vector<double>& v, size_t size, const char* what) -> Status {
        if (!v.empty() && v.size() != size)
            return ctx.fail(name + "." + what + " has " + std::to_string(v.size()) + " values, expected " +
                            std::to_string(size));
        if (!all_finite(v)) return ctx.fail(name + "." + what + " has a value that is not finite");
        return ok();
    };
    NLBT_TRY(check_size(n.matrix, 16, "matrix"));
    NLBT_TRY(check_size(n.translation, 3, "translation"));
    NLBT_TRY(check_size(n.rotation, 4, "rotation"));
    NLBT_TRY(check_size(n.scale, 3, "scale"));
    if (!n.matrix.empty()) {
        glm::mat4 m;
        for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(n.matrix[size_t(i)]);  // both column-major
        out.matrix = m;
        return ok();
    }
    if (!n.translation.empty())
        out.translation = glm::vec3(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]));
    if (!n.scale.empty()) out.scale = glm::vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2]));
    if (!n.rotation.empty()) {
        // glTF stores x, y, z, w; glm's constructor takes w first.
        glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
        const float len = glm::length(q);
        if (!(len > 1e-6f)) return ctx.fail(name + ".rotation is not a unit quaternion (length 0)");
        out.rotation = q / len;
    }
    return ok();
}

Result<Interpolation> interpolation(const Context& ctx, const std::string& text, const std::string& who) {
    if (text == "LINEAR") return Interpolation::Linear;
    if (text == "STEP") return Interpolation::Step;
    if (text == "CUBICSPLINE") return Interpolation::CubicSpline;
    return ctx.fail(who + ".interpolation '" + text + "' is not LINEAR, STEP or CUBICSPLINE");
}

// One channel's keys, after checking times increase and the output has a value (or three) per key.
Status convert_channel(const Context& ctx, const tinygltf::Animation& a, size_t ai, size_t ci, Scene& scene,
                       Animation& out) {
    const tinygltf::AnimationChannel& c = a.channels[ci];
    const std::string name = ref("animations", ai) + "." + ref("channels", ci);
    if (c.sampler < 0 || size_t(c.sampler) >= a.samplers.size())
        return ctx.fail(name + ": " + ref("samplers", c.sampler) + " does not exist (the animation has " +
                        std::to_string(a.samplers.size()) + ")");
    AnimationChannel channel;
    if (c.target_path == "translation")
        channel.path = AnimationPath::Translation;
    else if (c.target_path == "rotation")
        channel.path = AnimationPath::Rotation;
    else if (c.target_path == "scale")
        channel.path = AnimationPath::Scale;
    else {
        ctx.warn(name + ": '" + c.target_path + "' channels are not supported and are skipped");
        return ok();
    }
    if (c.target_node == -1) {
        ctx.warn(name + ": has no target node and is skipped");
        return ok();
    }
    NLBT_TRY(check_ref(ctx, c.target_node, scene.nodes.size(), "nodes", name + ".target"));
    if (scene.nodes[size_t(c.target_node)].matrix)
        return ctx.fail(name + ": targets " + ref("nodes", c.target_node) +
                        ", which has a matrix (glTF animates TRS nodes only)");
    channel.node = c.target_node;

    const tinygltf::AnimationSampler& s = a.samplers[size_t(c.sampler)];
    const std::string sampler = ref("animations", ai) + "." + ref("samplers", c.sampler);
    auto interp = interpolation(ctx, s.interpolation, sampler);
    if (!interp) return interp.error();
    channel.interpolation = *interp;
    auto times = read_floats(ctx, s.input, "input of " + sampler, TINYGLTF_TYPE_SCALAR, Components::FloatOnly);
    if (!times) return times.error();
    for (size_t k = 1; k < times->size(); ++k) {
        if (!((*times)[k] > (*times)[k - 1]))
            return ctx.fail(sampler + ": input times are not strictly increasing (key " + std::to_string(k) + ": " +
                            number((*times)[k]) + " after " + number((*times)[k - 1]) + ")");
    }
    const bool rotation = channel.path == AnimationPath::Rotation;
    const int width = rotation ? 4 : 3;
    auto values = read_floats(ctx, s.output, "output of " + sampler, rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                              Components::FloatOrIntegers);
    if (!values) return values.error();
    const size_t per_key = channel.interpolation == Interpolation::CubicSpline ? 3 : 1;
    const size_t count = values->size() / size_t(width);
    if (count != times->size() * per_key)
        return ctx.fail(sampler + ": output has " + std::to_string(count) + " values for " +
                        std::to_string(times->size()) + " keys (expected " + std::to_string(times->size() * per_key) +
                        ")");
    channel.times = std::move(times.value());
    channel.values.resize(count);
    for (size_t k = 0; k < count; ++k) {
        const float* v = &(*values)[k * size_t(width)];
        channel.values[k] = glm::vec4(v[0], v[1], v[2], rotation ? v[3] : 0.0f);
        // Key rotations must be unit quaternions; cubic-spline tangents (first and last of each triple) need not.
        const bool is_key_value = per_key == 1 || k % 3 == 1;
        if (rotation && is_key_value) {
            const float len = glm::length(channel.values[k]);
            if (!(len > 1e-6f)) return ctx.fail(sampler + ": output rotation " + std::to_string(k) + " has length 0");
            channel.values[k] /= len;
        }
    }
    out.channels.push_back(std::move(channel));
    return ok();
}

}  // namespace

Status convert_cameras_and_lights(const Context& ctx, Scene& scene, std::vector<bool>& orthographic) {
    scene.cameras.resize(ctx.model.cameras.size());
    orthographic.assign(ctx.model.cameras.size(), false);
    for (size_t i = 0; i < ctx.model.cameras.size(); ++i) {
        bool ortho = false;
        NLBT_TRY(convert_camera(ctx, i, scene.cameras[i], ortho));
        orthographic[i] = ortho;
    }
    scene.lights.resize(ctx.model.lights.size());
    for (size_t i = 0; i < ctx.model.lights.size(); ++i) NLBT_TRY(convert_light(ctx, i, scene.lights[i]));
    return ok();
}

Status convert_nodes(const Context& ctx, Scene& scene, const std::vector<bool>& orthographic) {
    const auto& m = ctx.model;
    scene.nodes.resize(m.nodes.size());
    for (size_t i = 0; i < m.nodes.size(); ++i) {
        const tinygltf::Node& n = m.nodes[i];
        const std::string name = ref("nodes", i);
        Node& out = scene.nodes[i];
        out.name = n.name;
        NLBT_TRY(check_ref(ctx, n.mesh, m.meshes.size(), "meshes", name));
        NLBT_TRY(check_ref(ctx, n.camera, m.cameras.size(), "cameras", name));
        NLBT_TRY(check_ref(ctx, n.skin, m.skins.size(), "skins", name));
        out.mesh = n.mesh;
        out.camera = n.camera >= 0 && orthographic[size_t(n.camera)] ? -1 : n.camera;
        if (n.skin >= 0) ctx.warn(name + ": skinning is not supported; the mesh is drawn in its bind pose");
        auto light = node_light(ctx, n, name);
        if (!light) return light.error();
        out.light = *light;
        NLBT_TRY(convert_transform(ctx, n, name, out));
    }
    // Parents from children lists; a second parent or a self-reference is refused here, longer cycles by
    // validate_scene (they leave nodes unreachable from any root).
    for (size_t i = 0; i < m.nodes.size(); ++i) {
        const std::string name = ref("nodes", i);
        for (int child : m.nodes[i].children) {
            if (child < 0 || size_t(child) >= m.nodes.size())
                return ctx.fail(name + ".children: " + ref("nodes", child) + " does not exist (the file has " +
                                std::to_string(m.nodes.size()) + ")");
            if (size_t(child) == i) return ctx.fail(name + " lists itself as a child (a cycle in the node graph)");
            Node& c = scene.nodes[size_t(child)];
            if (c.parent == int(i)) return ctx.fail(name + " lists " + ref("nodes", child) + " twice as a child");
            if (c.parent != -1)
                return ctx.fail(ref("nodes", child) + " has two parents (" + ref("nodes", c.parent) + " and " + name +
                                "); the node graph must be a forest");
            c.parent = int(i);
            scene.nodes[i].children.push_back(child);
        }
    }

    // The default scene, else the first; a file without scenes draws every root node.
    int chosen = m.defaultScene;
    if (chosen >= int(m.scenes.size()) || chosen < -1)
        return ctx.fail("scene " + std::to_string(chosen) + " does not exist (the file has " +
                        std::to_string(m.scenes.size()) + " scenes)");
    if (chosen == -1 && !m.scenes.empty()) chosen = 0;
    if (chosen == -1) {
        if (!m.nodes.empty()) ctx.warn("the file has no scene; every root node is drawn");
        for (size_t i = 0; i < scene.nodes.size(); ++i)
            if (scene.nodes[i].parent == -1) scene.roots.push_back(int(i));
        return ok();
    }
    const std::string scene_name = ref("scenes", chosen);
    for (int root : m.scenes[size_t(chosen)].nodes) {
        NLBT_TRY(check_ref(ctx, root, m.nodes.size(), "nodes", scene_name + ".nodes"));
        if (root < 0) return ctx.fail(scene_name + ".nodes: nodes[-1] does not exist");
        scene.roots.push_back(root);
    }
    return ok();
}

Status convert_animations(const Context& ctx, Scene& scene) {
    scene.animations.resize(ctx.model.animations.size());
    for (size_t a = 0; a < ctx.model.animations.size(); ++a) {
        const tinygltf::Animation& src = ctx.model.animations[a];
        scene.animations[a].name = src.name;
        for (size_t c = 0; c < src.channels.size(); ++c)
            NLBT_TRY(convert_channel(ctx, src, a, c, scene, scene.animations[a]));
    }
    return ok();
}

}  // namespace nlbt::gltf
