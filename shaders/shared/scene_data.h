// GPU-side scene records, laid out identically in C++ (GLM) and GLSL (std140 / std430: vec4s only).
#ifndef NLBT_SCENE_DATA_H
#define NLBT_SCENE_DATA_H

#include "shared/glsl_cpp.h"

#define NLBT_MAX_LIGHTS 8

// Surface kinds (SurfaceKind in include/nlbt/scene.hpp).
#define NLBT_KIND_DIFFUSE 0u
#define NLBT_KIND_UNLIT 1u
#define NLBT_KIND_MIRROR 2u
#define NLBT_KIND_REFRACTOR 3u

#define NLBT_LIGHT_DIRECTIONAL 0u
#define NLBT_LIGHT_POINT 1u
#define NLBT_LIGHT_SPOT 2u

NLBT_GLSL_NAMESPACE_BEGIN

struct ShadingLight {
    vec4 position_type;     // xyz world position, w = NLBT_LIGHT_* as float
    vec4 direction_range;   // xyz unit direction the light points to, w = range (0: unlimited)
    vec4 color_intensity;   // rgb linear colour, a = intensity (cd or lux)
    vec4 cone;              // x = cos(inner cone), y = cos(outer cone)
};

struct MaterialData {
    vec4 base_color;        // linear rgba
    uvec4 flags;            // x = kind, y = base colour texture + 1 (0: none), z = double sided, w = texcoord set
    vec4 params;            // metallic, roughness, transmission, ior
};

struct DrawData {
    mat4 world;
    mat4 normal_matrix;     // inverse transpose of world (upper 3x3 used)
    uvec4 info;             // x = material index
};

NLBT_GLSL_NAMESPACE_END

#endif
