// refraction: the paper's Fig. 8b — a refractor seen through — as a glass sphere among the Fig. 1 scene's walking
// creature and butterflies, beam traced to --max-depth levels (default 2: into the glass and out again) on Vulkan
// or OpenGL, optionally side by side with the Embree reference traced to the same depth.
#include "common/sample_app.hpp"
#include "scenes/glass_sphere.hpp"

int main(int argc, char** argv) {
    return nlbt::samples::sample_main(
        {"refraction",
         "Beam traces a glass sphere (ior 1.5; the paper's Fig. 8b): eye rays refract into it (level 1) and out\n"
         "of it (level 2, total internal reflection where Snell allows no exit) and see the checkered floor, the\n"
         "walking creature and the butterflies upside down; every deforming mesh re-posed each frame.",
         [](const nlbt::samples::TeapotSceneOptions& o) { return nlbt::samples::build_glass_sphere_scene(o); },
         nullptr},
        argc, argv);
}
