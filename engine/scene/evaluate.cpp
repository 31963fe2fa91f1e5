// evaluate_scene: animation sampling, world transforms, the camera and the lights of a scene at time t.
//
// All animations play at once (a later channel on the same node and path wins). Defaults when the scene
// lacks them: a camera on +z looking down -z whose 45-degree field of view (vertical, or horizontal when
// narrower) fits the bounding sphere of everything drawn, and one white directional light of intensity pi
// shining from behind the camera's upper-left shoulder, direction (1, -1, -1) in camera space.
#include <nlbt/scene.hpp>

#include "scene/frame_counts.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace nlbt {

namespace {

constexpr float kDefaultYfov = 0.785398163f;  // 45 degrees
constexpr float kDefaultLightIntensity = 3.14159f;

// Shortest-path spherical interpolation of unit quaternions stored x, y, z, w.
glm::vec4 slerp(const glm::vec4& a, glm::vec4 b, float s) {
    float d = glm::dot(a, b);
    if (d < 0.0f) {
        b = -b;
        d = -d;
    }
    if (d > 0.9995f) return glm::normalize(glm::mix(a, b, s));  // nearly parallel: sin(theta) ~ 0
    const float theta = std::acos(d);
    return (std::sin((1.0f - s) * theta) * a + std::sin(s * theta) * b) / std::sin(theta);
}

glm::mat4 local_matrix(const glm::vec3& t, const glm::quat& r, const glm::vec3& s) {
    glm::mat4 m = glm::mat4_cast(r);
    m[0] *= s.x;
    m[1] *= s.y;
    m[2] *= s.z;
    m[3] = glm::vec4(t, 1.0f);
    return m;
}

// Inverse transpose of the upper 3x3 from its cofactors, which stay meaningful when the matrix is singular
// (a zero scale): the columns of M^-T are (c1 x c2, c2 x c0, c0 x c1) / det M.
glm::mat3 normal_matrix(const glm::mat3& m, float det) {
    glm::mat3 cof(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
    if (det != 0.0f && std::isfinite(1.0f / det)) cof /= det;
    return cof;
}

Aabb transform_bounds(const Aabb& b, const glm::mat4& m) {
    Aabb out;
    if (b.empty()) return out;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p((corner & 1) ? b.max.x : b.min.x, (corner & 2) ? b.max.y : b.min.y,
                          (corner & 4) ? b.max.z : b.min.z);
        out.extend(glm::vec3(m * glm::vec4(p, 1.0f)));
    }
    return out;
}

// A camera's world transform without scale or shear, so that view() is a rigid inverse.
glm::mat4 rigid(const glm::mat4& world) {
    const glm::vec3 z0(world[2]), y0(world[1]);
    glm::mat4 out(1.0f);
    out[3] = world[3];
    if (glm::length(z0) < 1e-12f) return out;
    const glm::vec3 z = glm::normalize(z0);
    glm::vec3 y = y0 - glm::dot(y0, z) * z;
    if (glm::length(y) < 1e-12f) return out;
    y = glm::normalize(y);
    out[0] = glm::vec4(glm::cross(y, z), 0.0f);
    out[1] = glm::vec4(y, 0.0f);
    out[2] = glm::vec4(z, 0.0f);
    return out;
}

CameraView default_camera(const Aabb& bounds, float aspect) {
    glm::vec3 center(0.0f);
    float radius = 1.0f;
    if (!bounds.empty()) {
        center = 0.5f * (bounds.min + bounds.max);
        radius = 0.5f * glm::length(bounds.max - bounds.min);
        if (!(radius > 1e-6f)) radius = 1.0f;
    }
    const float a = aspect > 0.0f && std::isfinite(aspect) ? aspect : 1.0f;
    const float half = std::min(kDefaultYfov / 2, std::atan(std::tan(kDefaultYfov / 2) * a));
    const float distance = radius / std::sin(half);
    CameraView view;
    view.world = glm::translate(glm::mat4(1.0f), center + glm::vec3(0.0f, 0.0f, distance));
    view.yfov = kDefaultYfov;
    view.znear = std::max(0.5f * (distance - radius), 1e-3f * distance);
    view.zfar = distance + 2.0f * radius;
    view.is_default = true;
    return view;
}

}  // namespace

glm::vec4 sample_channel(const AnimationChannel& channel, float t) {
    const size_t n = channel.times.size();
    assert(n > 0);
    const bool cubic = channel.interpolation == Interpolation::CubicSpline;
    const bool rotation = channel.path == AnimationPath::Rotation;
    auto key = [&](size_t k) { return cubic ? channel.values[3 * k + 1] : channel.values[k]; };
    if (n == 1 || !(t > channel.times[0])) return key(0);  // also for a NaN time
    if (t >= channel.times[n - 1]) return key(n - 1);
    const size_t i =
        size_t(std::upper_bound(channel.times.begin(), channel.times.end(), t) - channel.times.begin()) - 1;
    const float t0 = channel.times[i], dt = channel.times[i + 1] - t0;
    const float s = (t - t0) / dt;
    switch (channel.interpolation) {
        case Interpolation::Step: return key(i);
        case Interpolation::Linear: return rotation ? slerp(key(i), key(i + 1), s) : glm::mix(key(i), key(i + 1), s);
        case Interpolation::CubicSpline: {
            // glTF's cubic Hermite spline: per key (in-tangent, value, out-tangent), tangents scaled by dt.
            const glm::vec4& v0 = channel.values[3 * i + 1];
            const glm::vec4& out0 = channel.values[3 * i + 2];
            const glm::vec4& in1 = channel.values[3 * (i + 1)];
            const glm::vec4& v1 = channel.values[3 * (i + 1) + 1];
            const float s2 = s * s, s3 = s2 * s;
            glm::vec4 p = (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * dt * out0 + (-2 * s3 + 3 * s2) * v1 +
                          (s3 - s2) * dt * in1;
            if (rotation) {
                const float len = glm::length(p);
                p = len > 0.0f ? p / len : v0;
            }
            return p;
        }
    }
    return key(i);
}

SceneFrame evaluate_scene(const Scene& scene, const EvaluateOptions& options) {
    const size_t n = scene.nodes.size();
    std::vector<glm::vec3> translation(n), scale(n);
    std::vector<glm::quat> rotation(n);
    for (size_t i = 0; i < n; ++i) {
        translation[i] = scene.nodes[i].translation;
        rotation[i] = scene.nodes[i].rotation;
        scale[i] = scene.nodes[i].scale;
    }
    for (const Animation& animation : scene.animations) {
        for (const AnimationChannel& channel : animation.channels) {
            const glm::vec4 v = sample_channel(channel, options.time);
            const size_t node = size_t(channel.node);
            switch (channel.path) {
                case AnimationPath::Translation: translation[node] = glm::vec3(v); break;
                case AnimationPath::Rotation: rotation[node] = glm::normalize(glm::quat(v.w, v.x, v.y, v.z)); break;
                case AnimationPath::Scale: scale[node] = glm::vec3(v); break;
            }
        }
    }

    std::vector<const glm::mat4*> override_local(n, nullptr);
    for (const NodeTransform& t : options.node_transforms) override_local[size_t(t.node)] = &t.local;

    SceneFrame frame;
    frame.node_world.assign(n, glm::mat4(1.0f));
    // Parents before children: a depth-first walk from every parentless node (the graph is a forest).
    std::vector<int> stack;
    for (size_t i = 0; i < n; ++i)
        if (scene.nodes[i].parent == -1) stack.push_back(int(i));
    while (!stack.empty()) {
        const size_t i = size_t(stack.back());
        stack.pop_back();
        const Node& node = scene.nodes[i];
        const glm::mat4 local = override_local[i] ? *override_local[i]
                                : node.matrix     ? *node.matrix
                                                  : local_matrix(translation[i], rotation[i], scale[i]);
        frame.node_world[i] = node.parent == -1 ? local : frame.node_world[size_t(node.parent)] * local;
        for (int c : node.children) stack.push_back(c);
    }

    // What is drawn, the camera and the lights come from the roots, in depth-first pre-order.
    bool have_camera = false;
    for (auto root = scene.roots.rbegin(); root != scene.roots.rend(); ++root) stack.push_back(*root);
    while (!stack.empty()) {
        const int index = stack.back();
        stack.pop_back();
        const Node& node = scene.nodes[size_t(index)];
        const glm::mat4& world = frame.node_world[size_t(index)];
        for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.push_back(*c);
        if (node.mesh >= 0) {
            const glm::mat3 m3(world);
            const float det = glm::determinant(m3);
            const Mesh& mesh = scene.meshes[size_t(node.mesh)];
            for (size_t k = 0; k < mesh.primitives.size(); ++k) {
                const Primitive& p = mesh.primitives[k];
                DrawItem draw;
                draw.node = index;
                draw.mesh = node.mesh;
                draw.primitive = int(k);
                draw.world = world;
                draw.normal_matrix = normal_matrix(m3, det);
                draw.mirrored = det < 0.0f;
                Aabb local = p.bounds;
                if (local.empty())  // scenes built in code may leave bounds to us
                    for (const glm::vec3& v : p.positions) local.extend(v);
                draw.world_bounds = transform_bounds(local, world);
                frame.bounds.extend(draw.world_bounds);
                frame.draws.push_back(draw);
            }
        }
        if (node.camera >= 0 && !have_camera) {
            const Camera& c = scene.cameras[size_t(node.camera)];
            frame.camera.world = rigid(world);
            frame.camera.yfov = c.yfov;
            frame.camera.znear = c.znear;
            frame.camera.zfar = c.zfar;
            frame.camera.is_default = false;
            have_camera = true;
        }
        if (node.light >= 0) {
            const Light& l = scene.lights[size_t(node.light)];
            WorldLight w;
            w.type = l.type;
            w.position = glm::vec3(world[3]);
            const glm::vec3 d = -glm::vec3(world[2]);  // the node's -z axis
            w.direction = glm::length(d) > 1e-20f ? glm::normalize(d) : glm::vec3(0.0f, 0.0f, -1.0f);
            w.color = l.color;
            w.intensity = l.intensity;
            w.range = l.range.value_or(0.0f);
            w.inner_cone_cos = std::cos(l.inner_cone_angle);
            w.outer_cone_cos = std::cos(l.outer_cone_angle);
            frame.lights.push_back(w);
        }
    }
    if (!have_camera) frame.camera = default_camera(frame.bounds, options.aspect);
    if (frame.lights.empty()) {
        WorldLight key;
        key.type = LightType::Directional;
        key.position = glm::vec3(frame.camera.world[3]);
        key.direction = glm::normalize(glm::mat3(frame.camera.world) * glm::vec3(1.0f, -1.0f, -1.0f));
        key.color = glm::vec3(1.0f);
        key.intensity = kDefaultLightIntensity;
        frame.lights.push_back(key);
        frame.default_lights = true;
    }
    frame.environment = scene.environment;
    return frame;
}

glm::mat4 CameraView::view() const {
    // world is rigid (rotation + translation): its inverse is the transposed rotation and a moved origin.
    const glm::mat3 r_t = glm::transpose(glm::mat3(world));
    glm::mat4 v(r_t);
    v[3] = glm::vec4(-(r_t * glm::vec3(world[3])), 1.0f);
    return v;
}

glm::mat4 CameraView::projection(float aspect) const {
    glm::mat4 p = projection_matrix ? *projection_matrix : perspective(aspect);
    // A reverse-Z projection (depth 1 at the near plane: clip z's constant term positive) drawn into nlbt's own depth
    // targets as forward Z, z' = w - z: the same picture, and every pass keeps its depth tests.
    if (is_reverse_z(p))
        for (int column = 0; column < 4; ++column) p[column][2] = p[column][3] - p[column][2];
    // clip.xy += jitter * clip.w: the picture moves by jitter in NDC whatever the depth.
    for (int column = 0; column < 4; ++column) {
        p[column][0] += jitter_ndc.x * p[column][3];
        p[column][1] += jitter_ndc.y * p[column][3];
    }
    return p;
}

bool is_reverse_z(const glm::mat4& projection) {
    return projection[3][2] > 0.0f;
}

glm::mat4 clip_from_gl(const glm::mat4& gl_projection) {
    // y' = -y; z' = (z + w) / 2.
    glm::mat4 c(1.0f);
    c[1][1] = -1.0f;
    c[2][2] = 0.5f;
    c[3][2] = 0.5f;
    return c * gl_projection;
}

glm::mat4 CameraView::perspective(float aspect) const {
    const float f = 1.0f / std::tan(0.5f * yfov);
    glm::mat4 p(0.0f);
    p[0][0] = f / aspect;
    p[1][1] = -f;  // NDC y points down the picture: y = -1 is the top row
    p[2][3] = -1.0f;
    if (zfar) {
        // Right-handed, depth 0 at znear and 1 at zfar.
        p[2][2] = *zfar / (znear - *zfar);
        p[3][2] = znear * *zfar / (znear - *zfar);
    } else {
        p[2][2] = -1.0f;  // the limit of the above as zfar goes to infinity
        p[3][2] = -znear;
    }
    return p;
}

bool scene_has_mirrors(const Scene& scene) {
    for (const Mesh& mesh : scene.meshes)
        for (const Primitive& p : mesh.primitives)
            if (const SurfaceKind k = scene.material(p.material).kind();
                k == SurfaceKind::Mirror || k == SurfaceKind::Refractor)
                return true;
    return false;
}

FrameCounts count_frame(const Scene& scene, const SceneFrame& frame) {
    FrameCounts c;
    c.draws = frame.draws.size();
    bool any_lit = false;
    for (const DrawItem& d : frame.draws) {
        const Primitive& p = scene.meshes[size_t(d.mesh)].primitives[size_t(d.primitive)];
        c.triangles += p.triangle_count();
        any_lit = any_lit || scene.material(p.material).kind() == SurfaceKind::Diffuse;
    }
    // Only worth telling when some surface is lit by it.
    c.default_lights = frame.default_lights && any_lit;
    return c;
}

}  // namespace nlbt
