// lake: the paper's Fig. 9 — a dynamic interface — as a waving lake whose water both reflects (the sky, the hills,
// gulls flying over it) and refracts (fish swimming under it, the checkered bed), blended by Fresnel, its BT mesh
// the water grid's base moving with the waves every frame; on Vulkan or OpenGL, optionally side by side with the
// Embree reference.
#include "common/sample_app.hpp"
#include "scenes/lake.hpp"

int main(int argc, char** argv) {
    nlbt::samples::SampleProgram program{
        "lake",
        "Beam traces a waving lake (the paper's Fig. 9a/b): water (ior 1.33) whose grid moves with travelling\n"
        "sine waves every frame, its BT mesh the grid's coarse base moving along (no rebuild); eye rays both\n"
        "reflect (sky, hills, gulls) and refract (fish, the checkered bed), blended by Fresnel (always on\n"
        "here), one level deep by default. --shadows on --caustics on adds the sun's light through the water:\n"
        "beams from the sun through the same BT mesh, whose photons draw the caustics on the bed and the fish\n"
        "and the shadows that fish and gulls cast through the water (the paper's Fig. 9c/d).",
        [](const nlbt::samples::TeapotSceneOptions& o) { return nlbt::samples::build_lake_scene(o); },
        // The water's rays reflect or refract once and meet no further interface: one level holds them all.
        [](nlbt::BeamOptions& b) {
            b.fresnel = true;
            b.max_depth = 1;
        }};
    program.view_option = true;
    return nlbt::samples::sample_main(program, argc, argv);
}
