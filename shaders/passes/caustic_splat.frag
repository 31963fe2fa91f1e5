#version 450
#extension GL_GOOGLE_include_directive : require
// Caustics, the light beams' second pass (BeamOptions::caustics; the paper's §5, after Wyman and Davis 2006): one
// photon per texel of the light beams' atlas that a beam owns and whose ray met a diffuse surface behind the
// refractor, splatted into the caustic map (shared/caustics.glsl) where it landed. Its power is the beam's share of
// the light through its base: the base's light-plane area over the region's owned texels, times the transmitted
// share at the texel (Fresnel, interpolated from the base corners), times what the shadow map says reaches the base
// point (an occluder above the water: the nonlinear shadow).
#include "shared/beam_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/bindings.h"
#include "shared/composite_data.h"
#include "shared/frame_data.h"
#include "shared/atlas_region.glsl"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MATERIALS)) readonly buffer Materials { MaterialData materials[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SHADE_TRIANGLES)) readonly buffer Triangles { ShadeTriangle tris[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_ATLAS_HITS)) uniform usampler2D hits;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_CAUSTIC_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_CAUSTIC_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_CAUSTIC_MAP)) buffer Map { uint caustic_map[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_CAUSTIC_SHADOW)) uniform sampler2D shadow_map;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_CAUSTIC_SHARES)) readonly buffer Shares { vec4 shares[]; };
#include "passes/shadow_lookup.glsl"

// group: x = the layout's cell side, y = its columns, z = the light beams' count; power: x, y = 1 / (owned texels
// of a region above / below its cell's diagonal × a caustic texel's light-plane area)
NLBT_PUSH_CONSTANTS Push {
    uvec4 group;
    vec4 power;
} push;

layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(0.0);
    const ivec2 texel = ivec2(gl_FragCoord.xy);
    const uvec4 h = texelFetch(hits, texel, 0);
    if (h.x == 0u) return;
    const uint cell = push.group.x;
    const uint r = atlas_region_of_texel(texel, cell, push.group.y);
    if (r >= push.group.z) return;
    const BeamRegion reg = regions[r];
    const vec3 w = beam_omega_2d(vec2(texel) + 0.5, reg.p12.xy, reg.p12.zw, reg.p3.xy);
    if (w.x < 0.0 || w.y < 0.0 || w.z < 0.0) return;  // not the beam's own texel (the beam pass's rule)
    const ShadeTriangle tri = tris[h.x - 1u];
    const uint kind = materials[tri.info.x].flags.x;
    if (kind == NLBT_KIND_MIRROR || kind == NLBT_KIND_REFRACTOR) return;  // one interface deep
    const float u = uintBitsToFloat(h.z), v = uintBitsToFloat(h.w);
    const vec3 b = vec3(1.0 - u - v, u, v);
    const vec3 p = b.x * tri.p[0].xyz + b.y * tri.p[1].xyz + b.z * tri.p[2].xyz;
    const BeamInfo beam = beams[r];
    const vec3 base = w.x * beam.base[0].xyz + w.y * beam.base[1].xyz + w.z * beam.base[2].xyz;
    const vec4 share = shares[r];
    const uint lx = uint(texel.x) % cell, ly = uint(texel.y) % cell;
    const float power = (lx + ly >= cell ? push.power.y : push.power.x) * share.w * dot(w, share.xyz) *
                        shadow_visibility(shadow_map, base, -frame.caustic.light.xyz);
    if (!(power > 0.0)) return;
    const CausticTaps t = caustic_taps(frame.caustic, p, 0);
    for (int i = 0; i < 4; ++i)
        if (t.index[i] >= 0) atomicAdd(caustic_map[t.index[i]], uint(power * t.weight[i] * NLBT_CAUSTIC_SCALE + 0.5));
}
