// Records of the atlas shading and the mirror composite (passes/atlas_shade.*, passes/eye_mirror.*), shared by
// C++ and GLSL (std430, vec4 members only).
#ifndef NLBT_COMPOSITE_DATA_H
#define NLBT_COMPOSITE_DATA_H

#include "shared/beam_pass.h"
#include "shared/glsl_cpp.h"

NLBT_GLSL_NAMESPACE_BEGIN

// A beam of the level being shaded with its region (the atlas shading's Fresnel weights need both).
struct ShadeBeam {
    BeamInfo info;
    BeamRegion region;
};

// A scene triangle of the frame as the atlas shading reads it: world corners and normals, texture coordinates.
struct ShadeTriangle {
    vec4 p[3];   // xyz world positions
    vec4 n[3];   // xyz world normals (not normalised)
    vec4 uv01;   // texture coordinates of corners 0 (xy) and 1 (zw)
    vec4 uv2;    // xy: of corner 2
    uvec4 info;  // x: material index, y: draw, z: 1 when the draw's transform mirrors, w: the triangle's index in
                 // the index list it came from (of a mirror or refractor: its fine triangle, level 0 always)
};

// Atlas shading classifies every texel with a hit by its shading group as this depth, then draws each group with
// the depth test EQUAL, so each texel is shaded once, by its group's draw, and texels of other groups never reach
// the fragment shader. A group is the texture group of the hit's material (0: untextured, k + 1: scene texture k)
// and whether the hit reads a mirror's or refractor's picture (the shader variant with the lookup). Exact in D32
// for any group below 2^24.
#define NLBT_SHADE_GROUP(texture_group, specular) ((texture_group) * 2u + ((specular) ? 1u : 0u))
#define NLBT_SHADE_GROUP_DEPTH(group) (float((group) + 1u) * (1.0f / 16777216.0f))
// The group whose depth is the cleared 1.0: the texels without a hit (the environment's draw).
#define NLBT_SHADE_NO_HIT_GROUP 16777215u

// Per draw of the frame: how a mirror draw finds its BT triangles (unused for other draws).
struct MirrorDrawData {
    uvec4 info;  // x: first entry of the draw's fine-triangle offset table in the candidate buffer,
                 // y: first BT triangle (NLBT_SLOT_BT_TRIANGLES), z: first region (NLBT_SLOT_BT_REGIONS), w: 1 = mirror
    vec4 to_object[3];  // rows of the world → object affine map (the BT mesh lives in object space)
    // x: a refractor with Fresnel on (x != 0): its level-1 Fresnel reflections' regions follow its refractions' in
    // NLBT_SLOT_BT_REGIONS, x entries on (x: its BT triangle count), else 0; y: a refractor's ior's bits (0 for a
    // mirror); z: NLBT_OPTICS_* flags.
    uvec4 optics;
};
#define NLBT_OPTICS_REFRACTOR 1u  // the draw refracts (its level-1 beams enter it)
#define NLBT_OPTICS_MATCHED 2u    // the composite reads pictures by the ray-matched lookup (BeamOptions::ray_matched)

// The child beams of one tree level as the atlas shading of the level above finds them (§4.6): per parent beam
// (the region index of the level being shaded) the range of its children in the ChildBeam list, sorted by
// (draw, BT triangle) so that a hit on a mirror finds the child beam that carries the picture by binary search.
struct ChildRange {
    uvec4 range;  // x: first ChildBeam, y: count, z: the parent's own index in the frame's ShadeBeams + 1
};
struct ChildBeam {
    uvec4 key;  // x: the draw of the child's reflector, y: its BT triangle (within the draw's primitive), z: 1 for a
                // refractor's Fresnel reflection (TreeBeam::fresnel_reflection), 0 for its refraction or a mirror
    vec4 p12;   // the child's region in the child level's atlas (BeamRegion's fields; p3.z: the child's index in the
    vec4 p3;    // frame's ShadeBeams + 1)
};

// AtlasShadePush.group.w flags.
#define NLBT_SHADE_FRESNEL 4u      // a hit on a refractor with Fresnel blends its two children by the ray's incidence
#define NLBT_SHADE_MATCHED 8u      // children's pictures are read by the ray-matched lookup (passes/mirror_lookup.glsl)
#define NLBT_SHADE_CHILDREN 1u     // a child level exists: mirror hits read its shaded atlas
#define NLBT_SHADE_PLACEHOLDER 2u  // mirror hits without a child show placeholder_color (debug) instead of the fallback

NLBT_GLSL_NAMESPACE_END

#endif
