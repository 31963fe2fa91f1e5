// The diffuse shading of the passes that shade (eye.glsl, atlas_shade.glsl): the ambient term and every light's
// Lambert term, each light's incident term through the shadow and caustic maps in the variants compiled with
// NLBT_LIGHT_MAPS (frames that have such a map). Without it the maps' code is left out, not skipped: llvmpipe runs
// a shader's every branch, taken or not. The including shader declares `frame` and includes shadow_lookup.glsl
// and caustic_lookup.glsl.
#ifndef NLBT_DIFFUSE_LIGHT_GLSL
#define NLBT_DIFFUSE_LIGHT_GLSL

vec3 diffuse_light(vec3 albedo, vec3 n, vec3 p) {
    vec3 color = albedo * frame.ambient.rgb;
    for (uint k = 0u; k < frame.counts.x; ++k) {
        vec3 l;
        const vec3 e = light_incident(frame.lights[k], p, l);
#ifdef NLBT_LIGHT_MAPS
        color += lambert(albedo, n, l, shadowed(shadow_map, k, e, p, n) + caustic_light(k, e, p));
#else
        color += lambert(albedo, n, l, e);
#endif
    }
    return color;
}

#endif
