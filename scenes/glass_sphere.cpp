// A glass sphere in the Fig. 1 scene.
#include "scenes/glass_sphere.hpp"

#include <cmath>

namespace nlbt::samples {

Primitive uv_sphere(glm::vec3 centre, float radius, int segments, int rings) {
    Primitive p;
    for (int r = 0; r <= rings; ++r) {
        const float theta = 3.14159265f * float(r) / float(rings);
        for (int s = 0; s <= segments; ++s) {
            const float phi = 6.2831853f * float(s) / float(segments);
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            p.positions.push_back(centre + radius * n);
            p.normals.push_back(n);
            p.texcoords.emplace_back(float(s) / float(segments), float(r) / float(rings));
        }
    }
    const auto at = [&](int r, int s) { return uint32_t(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            if (r > 0) p.indices.insert(p.indices.end(), {at(r, s), at(r + 1, s), at(r, s + 1)});
            if (r + 1 < rings) p.indices.insert(p.indices.end(), {at(r, s + 1), at(r + 1, s), at(r + 1, s + 1)});
        }
    p.bounds = {centre - glm::vec3(radius), centre + glm::vec3(radius)};
    return p;
}

MirrorTeapotScene build_glass_sphere_scene(const TeapotSceneOptions& options) {
    MirrorTeapotScene out = build_mirror_teapot_scene(options);
    Scene& s = out.scene;
    s.source = options.scale == SceneScale::Paper ? "glass_sphere(paper)" : "glass_sphere(small)";
    Primitive& teapot = s.meshes[size_t(out.teapot_mesh)].primitives[0];
    const int material = teapot.material;
    const bool paper = options.scale == SceneScale::Paper;
    teapot = uv_sphere({0.0f, 1.6f, 0.0f}, 1.6f, paper ? 128 : 48, paper ? 64 : 24);
    teapot.material = material;
    s.meshes[size_t(out.teapot_mesh)].name = "glass sphere";
    Material& glass = s.materials[size_t(material)];
    glass.name = "glass";
    glass.metallic = 0.0f;
    glass.roughness = 0.0f;
    glass.transmission = 1.0f;
    glass.ior = 1.5f;
    return out;
}

}  // namespace nlbt::samples
