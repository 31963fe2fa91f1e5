// A bump-mapped mirror sphere in the Fig. 1 scene.
#include "scenes/bump_mirror.hpp"

#include "scenes/glass_sphere.hpp"

#include <cstdio>

namespace nlbt::samples {

MirrorTeapotScene build_bump_mirror_scene(const TeapotSceneOptions& options) {
    MirrorTeapotScene out = build_mirror_teapot_scene(options);
    Scene& s = out.scene;
    const bool paper = options.scale == SceneScale::Paper;
    s.source = paper ? "bump_mirror(paper)" : "bump_mirror(small)";
    Primitive& mirror = s.meshes[size_t(out.teapot_mesh)].primitives[0];
    const int material = mirror.material;
    mirror = uv_sphere({0.0f, 1.6f, 0.0f}, 1.6f, paper ? 128 : 48, paper ? 64 : 24);
    mirror.material = material;
    s.meshes[size_t(out.teapot_mesh)].name = "bump-mapped mirror sphere";
    s.materials[size_t(material)].name = "bumpy mirror";
    // Closer than Fig. 1's camera: the bumped mirror is the picture's subject (about two thirds of its height).
    for (Node& n : s.nodes)
        if (n.camera >= 0) {
            n.translation = {0.0f, 2.6f, 6.5f};
            n.rotation = glm::angleAxis(-0.152f, glm::vec3(1.0f, 0.0f, 0.0f));
        }
    if (options.bump.angle_degrees > 0.0f) {
        // The options come from the command line, which checks them; a failure here is a programming error.
        auto added = add_procedural_bump(s, material, options.bump);
        if (!added) std::fprintf(stderr, "build_bump_mirror_scene: %s\n", added.error().message.c_str());
    }
    return out;
}

}  // namespace nlbt::samples
