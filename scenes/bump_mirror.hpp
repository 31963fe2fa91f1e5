// The paper's Fig. 7 kind of scene: a bump-mapped curved mirror reflecting the Fig. 1 scene's walking creature,
// butterflies and checkered floor.
#pragma once

#include "scenes/dynamic_scene.hpp"

namespace nlbt::samples {

// The Fig. 1 scene with its mirror teapot replaced by a mirror sphere of radius 1.6 resting on the floor at the
// origin, bumped by options.bump (add_procedural_bump: a sin · sin height field over its texture coordinates, baked
// into a normal map), 48 x 24 segments at the small scale (about 4.6K triangles in all), 128 x 64 at the paper's.
// The camera stands closer than Fig. 1's, at (0, 2.6, 6.5) looking at the sphere. teapot_mesh names the sphere's
// mesh; update_mirror_teapot_scene poses the rest.
MirrorTeapotScene build_bump_mirror_scene(const TeapotSceneOptions& options = {});

}  // namespace nlbt::samples
