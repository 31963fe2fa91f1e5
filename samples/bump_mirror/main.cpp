// bump_mirror: the paper's Fig. 7 — bump-mapped reflection by perturbed beams — as a mirror sphere with a procedural
// bump map among the Fig. 1 scene's walking creature and butterflies, beam traced on Vulkan or OpenGL, optionally
// side by side with the Embree reference that reflects about the same perturbed normals.
#include "common/sample_app.hpp"
#include "scenes/bump_mirror.hpp"

int main(int argc, char** argv) {
    return nlbt::samples::sample_main(
        {"bump_mirror",
         "Beam traces a bump-mapped mirror sphere (the paper's Fig. 7): a sin · sin height field baked into a\n"
         "normal map perturbs each beam's rays per texel (C0 followed by the map's normals); beams are cut into\n"
         "sub-beams fitted to the map (--bump-split off: one bound per beam, grown by twice the map's largest tilt).\n"
         "The mirror reflects the checkered floor, the walking creature and the butterflies, re-posed each frame.",
         [](const nlbt::samples::TeapotSceneOptions& o) { return nlbt::samples::build_bump_mirror_scene(o); },
         // One bounce, as the paper's figure: a convex mirror sees itself only where a bump turns a ray back onto it.
         // BT meshes within 1° (1,022 triangles for the sphere instead of 362): smaller BT triangles need fewer
         // sub-beams each, so the frame is faster as well as closer to the reference (docs/PERFORMANCE.md).
         [](nlbt::BeamOptions& o) {
             o.max_depth = 1;
             o.bt_error_degrees = 1.0f;
         },
         true},
        argc, argv);
}
