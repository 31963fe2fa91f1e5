#version 450
#extension GL_GOOGLE_include_directive : require
// Atlas shading of the texels without a hit (depth EQUAL at the cleared 1.0, NLBT_SHADE_NO_HIT_GROUP): the frame's
// environment along the beam's ray through the texel — the region the texel lies in gives the beam, the texel's
// centre its ω (extrapolated in the guard band, as the beam pass renders it).
#include "shared/beam_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/bindings.h"
#include "shared/environment.glsl"
#include "shared/frame_data.h"
#include "shared/atlas_region.glsl"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(NLBT_SET_BINDING(NLBT_SLOT_ENVIRONMENT)) uniform sampler2D environment_map;

vec3 environment(vec3 dir) {
    if (frame.counts.y == NLBT_ENV_MAP) return textureLod(environment_map, environment_map_uv(dir), 0.0).rgb;
    return environment_radiance(frame.counts.y, dir);
}
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
// Normal-mapped beams' rays per texel (passes/bump_directions.frag; w < 0 where no beam owns the texel).
layout(NLBT_SET_BINDING(NLBT_SLOT_BEAM_DIRECTIONS)) uniform sampler2D directions;

// x: NLBT_SHADE_NO_HIT_GROUP; y: the layout's cell side, z: its columns; w: the level's beam count
NLBT_PUSH_CONSTANTS Push { uvec4 group; } push;

layout(early_fragment_tests) in;
layout(location = 0) out vec4 out_color;

void main() {
    const ivec2 texel = ivec2(gl_FragCoord.xy);
    const uint r = atlas_region_of_texel(texel, push.group.y, push.group.z);
    if (r >= push.group.w) discard;  // cells beyond the last beam: never read
    const BeamRegion reg = regions[r];
    const vec3 w = beam_omega_2d(vec2(texel) + 0.5, reg.p12.xy, reg.p12.zw, reg.p3.xy);
    const BeamInfo b = beams[r];
    vec3 dir = beam_direction(b, w);
    if ((b.info.y & NLBT_BEAM_FLAG_MAPPED) != 0u) {
        const vec4 given = texelFetch(directions, texel, 0);
        if (given.w >= 0.0 && dot(given.xyz, given.xyz) > 0.0) dir = given.xyz;
    }
    out_color = vec4(environment(dir), 0.0);  // alpha: no hit (the depth the ray-matched lookup reads)
}
