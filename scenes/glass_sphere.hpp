// The paper's Fig. 8b kind of scene: a glass ball refracting the Fig. 1 scene's walking creature, butterflies and
// checkered floor.
#pragma once

#include "scenes/dynamic_scene.hpp"

namespace nlbt::samples {

// A closed UV sphere with radial normals, counter-clockwise seen from outside; texcoords u around (0..1 from +x
// towards -z, the seam's vertices doubled), v from the north pole (0) to the south (1).
Primitive uv_sphere(glm::vec3 centre, float radius, int segments, int rings);

// The Fig. 1 scene with its mirror teapot replaced by a glass sphere (KHR_materials_transmission 1, ior 1.5) of
// radius 1.6 resting on the floor at the origin: a closed refractor, so rays enter and leave it (level 2 of the
// beam tree). The sphere has 48 x 24 segments at the small scale (about 3.6K triangles in all), 128 x 64 at the
// paper's. teapot_mesh names the sphere's mesh; update_mirror_teapot_scene poses the rest.
MirrorTeapotScene build_glass_sphere_scene(const TeapotSceneOptions& options = {});

}  // namespace nlbt::samples
