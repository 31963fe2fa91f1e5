// multi_bounce: the paper's Fig. 8a — mirrors reflecting each other — as two mirror teapots facing each other, with a
// walking creature and butterflies between them, beam traced to --max-depth levels (default 2) on Vulkan or OpenGL,
// optionally side by side with the Embree reference traced to the same depth.
#include "common/sample_app.hpp"
#include "scenes/two_teapots.hpp"

#include <algorithm>

int main(int argc, char** argv) {
    return nlbt::samples::sample_main(
        {"multi_bounce",
         "Beam traces two mirror teapots that see each other (the paper's Fig. 8a): each shows the other,\n"
         "the other's picture of it at depth 3, and its own spout, handle and knob; a creature walks around\n"
         "them and butterflies flap over a checkered floor, every deforming mesh re-posed each frame.",
         [](const nlbt::samples::TeapotSceneOptions& o) { return nlbt::samples::build_two_teapots_scene(o); },
         // Two mirrors that see each other and themselves: the second level's beams grow with the square of the BT
         // count (about 5,300 at 256 BT triangles per teapot, 33,000 at the error bound's full 992), so the BT meshes
         // are capped below what the bound asks (the stats say by how much) and the atlas is larger than one mirror
         // needs.
         [](nlbt::BeamOptions& b) {
             b.bt_max_triangles = std::min(b.bt_max_triangles, 384);
             b.max_beams = std::max<size_t>(b.max_beams, 16384);
             b.atlas_size = std::max(b.atlas_size, 2048);
         }},
        argc, argv);
}
