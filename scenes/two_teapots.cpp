// Two mirror teapots facing each other in the Fig. 1 scene.
#include "scenes/two_teapots.hpp"

#include <glm/gtc/quaternion.hpp>

namespace nlbt::samples {

MirrorTeapotScene build_two_teapots_scene(const TeapotSceneOptions& options) {
    MirrorTeapotScene out = build_mirror_teapot_scene(options);
    Scene& s = out.scene;
    for (Node& n : s.nodes)
        if (n.mesh == out.teapot_mesh) n.translation = {-2.6f, 0.0f, 0.0f};
    Node second;
    second.name = "teapot 2";
    second.mesh = out.teapot_mesh;
    second.translation = {2.6f, 0.0f, 0.0f};
    second.rotation = glm::angleAxis(3.14159265f, glm::vec3(0.0f, 1.0f, 0.0f));  // spout to -x, towards the first
    s.nodes.push_back(second);
    s.roots.push_back(int(s.nodes.size()) - 1);
    return out;
}

}  // namespace nlbt::samples
