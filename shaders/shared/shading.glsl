// The shading model every renderer shares (GPU eye pass and Embree reference), compiled as GLSL and C++.
// Unlit materials emit their base colour; others are Lambert under the punctual lights plus ambient.
// Light units follow KHR_lights_punctual: point/spot intensity in candela, directional in lux.
#ifndef NLBT_SHADING_GLSL
#define NLBT_SHADING_GLSL

#include "shared/scene_data.h"

// Ambient radiance factor of Diffuse surfaces (colour = albedo × NLBT_AMBIENT + Σ Lambert): one constant
// for the GPU eye pass (FrameData::ambient) and the Embree reference, so their images agree.
#define NLBT_AMBIENT 0.05f

NLBT_GLSL_NAMESPACE_BEGIN

// Incident irradiance-like term (colour × intensity × attenuation) from one light at p; l gets the
// unit direction from p towards the light.
NLBT_FN vec3 light_incident(ShadingLight light, vec3 p, NLBT_OUT(vec3) l) {
    const uint type = uint(light.position_type.w);
    vec3 e = vec3(light.color_intensity.x, light.color_intensity.y, light.color_intensity.z) * light.color_intensity.w;
    const vec3 dir = vec3(light.direction_range.x, light.direction_range.y, light.direction_range.z);
    if (type == NLBT_LIGHT_DIRECTIONAL) {
        l = -dir;
        return e;
    }
    const vec3 to_light = vec3(light.position_type.x, light.position_type.y, light.position_type.z) - p;
    const float d2 = max(dot(to_light, to_light), 1e-8f);
    const float d = sqrt(d2);
    l = to_light / d;
    float attenuation = 1.0f / d2;
    const float range = light.direction_range.w;
    if (range > 0.0f) {
        // KHR_lights_punctual's recommended smooth window.
        const float r = d / range;
        const float r4 = r * r * r * r;
        attenuation *= clamp(1.0f - r4, 0.0f, 1.0f);
    }
    if (type == NLBT_LIGHT_SPOT) {
        const float cd = dot(dir, -l);
        const float inner = light.cone.x;
        const float outer = light.cone.y;
        const float t = clamp((cd - outer) / max(inner - outer, 1e-4f), 0.0f, 1.0f);
        attenuation *= t * t;
    }
    return e * attenuation;
}

// Lambert term of one light. n must face the viewer's side of the surface.
NLBT_FN vec3 lambert(vec3 albedo, vec3 n, vec3 l, vec3 incident) {
    return albedo * (1.0f / 3.14159265f) * incident * max(dot(n, l), 0.0f);
}

// Schlick's approximation of a dielectric interface's reflectance (unpolarised): cos_in = cos of the angle between
// the reversed incoming ray and the normal on its side, n_in / n_out the indices on the incoming / far side. The
// cosine on the denser side is used (exact at normal and grazing incidence either way); 1 under total internal
// reflection. A refractor with Fresnel on (--fresnel) shows F × its reflection + (1 − F) × its refraction.
NLBT_FN float fresnel_schlick(float cos_in, float n_in, float n_out) {
    float r0 = (n_in - n_out) / (n_in + n_out);
    r0 = r0 * r0;
    float c = clamp(cos_in, 0.0f, 1.0f);
    if (n_in > n_out) {
        const float ratio = n_in / n_out;
        const float sin2 = ratio * ratio * (1.0f - c * c);
        if (sin2 >= 1.0f) return 1.0f;
        c = sqrt(1.0f - sin2);
    }
    const float m = 1.0f - c;
    return r0 + (1.0f - r0) * (m * m) * (m * m) * m;
}

// Until the beam passes fill them, mirrors and refractors in the eye pass get these colours.
NLBT_FN vec3 placeholder_color(uint kind) {
    if (kind == NLBT_KIND_MIRROR) return vec3(0.85f, 0.25f, 0.85f);
    return vec3(0.25f, 0.85f, 0.85f);
}

NLBT_GLSL_NAMESPACE_END

#endif
