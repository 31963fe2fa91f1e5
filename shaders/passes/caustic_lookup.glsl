// The light a point received through refractors (BeamOptions::caustics): the caustic map's photons gathered at p by
// shared/caustics.glsl's kernel, for the passes that shade (eye.frag, atlas_shade.frag). The including shader
// declares `frame` (FrameData) and the map as `caustic_map[]`.
#ifndef NLBT_CAUSTIC_LOOKUP_GLSL
#define NLBT_CAUSTIC_LOOKUP_GLSL

float caustic_power(vec3 p) {
    const vec3 c = caustic_coord(frame.caustic, p);
    const int s = caustic_slab(c);
    const CausticCorners k = caustic_corners(c);
    float sum = 0.0;
    for (int ds = -1; ds <= 1; ++ds)
        for (int i = 0; i < 4; ++i) {
            const int index = caustic_index(frame.caustic, k.x[i], k.y[i], s + ds);
            if (index >= 0) sum += k.w[i] * float(caustic_map[index]);
        }
    return sum / NLBT_CAUSTIC_SCALE;
}

// The incident term of light `light` that reached p through refractors (zero for other lights, or without a map).
vec3 caustic_light(uint light, vec3 incident, vec3 p) {
    if (frame.caustic.light.w == 0.0 || uint(frame.caustic.light.w) != light + 1u) return vec3(0.0);
    return incident * caustic_power(p);
}

#endif
