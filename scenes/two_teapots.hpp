// The paper's Fig. 8a kind of scene: two mirror teapots that see each other (and themselves), with the Fig. 1 scene's
// walking creature and butterflies between them.
#pragma once

#include "scenes/dynamic_scene.hpp"

namespace nlbt::samples {

// The Fig. 1 scene with its teapot moved to x = -2.6 and a second draw of the same mirror mesh at x = +2.6, turned
// so that the spouts point at each other; update_mirror_teapot_scene poses it (the teapots stand still).
// About 3.4K triangles at the small scale.
MirrorTeapotScene build_two_teapots_scene(const TeapotSceneOptions& options = {});

}  // namespace nlbt::samples
