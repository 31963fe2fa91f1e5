// What rays that leave the scene see, shared by the eye pass, the atlas shading and the Embree reference:
// NLBT_ENV_BLACK (opaque black, a glTF scene's default), NLBT_ENV_SKY, a procedural sky over world +y (glTF's up):
// a zenith-to-horizon gradient above, a dim ground colour below, blended across the horizon so that a curved mirror
// shows no seam, or NLBT_ENV_MAP, an equirectangular (latitude-longitude) image: environment_map_uv gives where a
// direction reads it, and the caller samples it bilinearly (u repeats, v clamps; the GPU passes with their
// sampler, the reference with sample_environment_map). Linear radiance.
#ifndef NLBT_ENVIRONMENT_GLSL
#define NLBT_ENVIRONMENT_GLSL

#include "shared/glsl_cpp.h"

#define NLBT_ENV_BLACK 0u
#define NLBT_ENV_SKY 1u
#define NLBT_ENV_MAP 2u

NLBT_GLSL_NAMESPACE_BEGIN

// `dir` need not be unit length.
NLBT_FN vec3 environment_radiance(uint kind, vec3 dir) {
    if (kind != NLBT_ENV_SKY) return vec3(0.0f);
    const float len = length(dir);
    const float up = len > 0.0f ? dir.y / len : 0.0f;
    const vec3 zenith = vec3(0.18f, 0.34f, 0.78f), horizon = vec3(0.72f, 0.80f, 0.92f), ground = vec3(0.26f, 0.24f, 0.21f);
    const float a = clamp(up, 0.0f, 1.0f);
    const vec3 sky = mix(horizon, zenith, sqrt(a));
    // Across the horizon, within ±2° (sin ≈ 0.035), sky and ground blend.
    const float g = clamp(0.5f - up / 0.07f, 0.0f, 1.0f);
    return mix(sky, ground, g);
}

// The equirectangular image's coordinates of `dir` (any length): u = 0.5 looks down world -z (glTF's forward) and
// grows towards +x, once around; v = 0 is the zenith (+y, the image's top row), 1 the nadir.
NLBT_FN vec2 environment_map_uv(vec3 dir) {
    const float len = length(dir);
    if (!(len > 0.0f)) return vec2(0.5f, 0.5f);
    const vec3 d = dir / len;
    return vec2(0.5f + atan(d.x, -d.z) * 0.15915494f, acos(clamp(d.y, -1.0f, 1.0f)) * 0.31830989f);
}

NLBT_GLSL_NAMESPACE_END

#endif
