// A directional light's shadow at a surface point (BeamOptions::shadows), for the passes that shade (eye.glsl,
// atlas_shade.glsl): the share of a 3 x 3 texel neighbourhood of the shadow map (EyePass::draw_shadow_map, depth
// along the light, 0 on its side) that sees the point lit. The point is first moved 1.5 texels along its normal and
// compared with a bias of 1.5 texels of depth, so a lit surface does not shadow itself. The including shader
// declares `frame` (FrameData).
#ifndef NLBT_SHADOW_LOOKUP_GLSL
#define NLBT_SHADOW_LOOKUP_GLSL

float shadow_visibility(sampler2D map, vec3 p, vec3 n) {
    const float texel = frame.shadow.y;
    const vec4 c = frame.shadow_matrix * vec4(p + n * (1.5 * texel), 1.0);
    const int size = int(frame.shadow.z);
    const ivec2 at = ivec2(floor((c.xy * 0.5 + 0.5) * float(size)));
    const float bias = 1.5 * texel / frame.shadow.w;
    float lit = 0.0;
    for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
            const ivec2 q = clamp(at + ivec2(i, j), ivec2(0), ivec2(size - 1));
            lit += c.z - bias <= texelFetch(map, q, 0).r ? 1.0 : 0.0;
        }
    return lit / 9.0;
}

// The light's incident term at p scaled by its shadow (lights other than the shadowed one: unchanged).
vec3 shadowed(sampler2D map, uint light, vec3 incident, vec3 p, vec3 n) {
    if (frame.shadow.x == 0.0 || uint(frame.shadow.x) != light + 1u) return incident;
    return incident * shadow_visibility(map, p, n);
}

#endif
