// The paper's Fig. 9 scene: a waving lake that reflects the sky and birds flying over it and refracts fish and the
// lake bottom under it.
#pragma once

#include "scenes/dynamic_scene.hpp"

namespace nlbt::samples {

// A square lake of water (KHR_materials_transmission 1, ior 1.33; a refractor, which with Fresnel also reflects)
// 20 across in a sandy, checkered basin 2.5 deep whose banks rise into low hills, under the procedural sky; gulls
// (the butterflies' rig, 1.8 across) circle over it and fish swim under it. The water is make_water's grid with
// travelling sine waves: 48 cells a side at the small scale (4.6K triangles) over a 16 x 16 base grid (512 BT
// triangles, Primitive::bt_indices), 96 over 32 (18.4K over 2,048) at the paper's; a whale (3.5 long) circles near
// the bed. options.view picks the camera of the paper's four views: 'a' low over the water (reflections), 'b' looking
// down into it (refraction of the fish), 'c' down at the whale and the bed (their caustics, with
// BeamOptions::caustics), 'd' down at the bed under the gulls (their shadows cast through the water). teapot_mesh and
// water_mesh name the water; update_mirror_teapot_scene poses it, the fish, the whale and the birds.
MirrorTeapotScene build_lake_scene(const TeapotSceneOptions& options = {});

}  // namespace nlbt::samples
