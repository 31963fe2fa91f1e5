// mirror_teapot: the paper's Fig. 1 — a mirror teapot reflecting a walking creature and butterflies, all deforming
// every frame — beam traced on Vulkan or OpenGL, optionally side by side with the Embree reference and an error map.
#include "common/sample_app.hpp"

int main(int argc, char** argv) {
    return nlbt::samples::sample_main(
        {"mirror_teapot",
         "Beam traces the mirror teapot of the paper's Fig. 1: the Newell teapot as a perfect mirror, a\n"
         "creature walking around it and butterflies flapping over a checkered floor, every deforming\n"
         "mesh re-posed and re-uploaded each frame.",
         [](const nlbt::samples::TeapotSceneOptions& o) { return nlbt::samples::build_mirror_teapot_scene(o); }},
        argc, argv);
}
