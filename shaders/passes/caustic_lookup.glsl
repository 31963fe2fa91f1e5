// The light a point received through refractors (BeamOptions::caustics): the caustic map's photons gathered at p by
// shared/caustics.glsl's kernel, for the passes that shade (eye.glsl, atlas_shade.glsl). The including shader
// declares `frame` (FrameData) and the map as `caustic_map[]`.
#ifndef NLBT_CAUSTIC_LOOKUP_GLSL
#define NLBT_CAUSTIC_LOOKUP_GLSL

float caustic_power(vec3 p) {
    float sum = 0.0;
    for (int ds = -1; ds <= 1; ++ds) {
        const CausticTaps t = caustic_taps(frame.caustic, p, ds);
        for (int i = 0; i < 4; ++i)
            if (t.index[i] >= 0) sum += t.weight[i] * float(caustic_map[t.index[i]]);
    }
    return sum / NLBT_CAUSTIC_SCALE;
}

// The incident term of light `light` that reached p through refractors (zero for other lights, or without a map).
vec3 caustic_light(uint light, vec3 incident, vec3 p) {
    if (frame.caustic.light.w == 0.0 || uint(frame.caustic.light.w) != light + 1u) return vec3(0.0);
    return incident * caustic_power(p);
}

#endif
