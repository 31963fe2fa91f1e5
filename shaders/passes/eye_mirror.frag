#version 450
#extension GL_GOOGLE_include_directive : require
// The composite (§4.4): a mirror fragment reads its BT triangle's level-1 beam picture in the shaded atlas, by
// the lookup the atlas shading uses for deeper levels (passes/mirror_lookup.glsl).
#include "shared/beam_pass.h"
#include "shared/bindings.h"
#include "shared/composite_data.h"
#include "shared/frame_data.h"
#include "shared/shading.glsl"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MIRROR_DRAWS)) readonly buffer Mirrors { MirrorDrawData mirrors[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_FINE_CANDIDATES)) readonly buffer Fine { uint fine[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BT_VERTICES)) readonly buffer BtVertices { vec4 bt_vertices[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BT_TRIANGLES)) readonly buffer BtTriangles { uvec4 bt_triangles[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BT_REGIONS)) readonly buffer BtRegions { BeamRegion bt_regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_COMPOSITE_COUNTERS)) buffer Counters { uint counters[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_ATLAS)) uniform sampler2D atlas;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_COMPOSITE_BEAMS)) readonly buffer TreeBeams { ShadeBeam tree_beams[]; };
#include "passes/mirror_lookup.glsl"

NLBT_PUSH_CONSTANTS Push { uvec4 draw; } push;

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec3 v_object;
layout(location = 3) flat in uint v_triangle;
layout(location = 0) out vec4 out_color;

BeamRegion mirror_region_of(uvec4 info, uint bt) {
    return bt_regions[info.z + bt];
}

void main() {
    const MirrorDrawData md = mirrors[push.draw.x];
    // A refractor with Fresnel also reads its reflection's picture (regions after the refractions').
    const uvec4 reflections = uvec4(md.info.x, md.info.y, md.info.z + md.optics.x, md.info.w);
    vec2 at, at_r;
    BeamRegion r, rr;
    const bvec2 found = md.optics.x != 0u ? mirror_locate_both(md, md.info, reflections, v_triangle, v_object, at, r, at_r, rr)
                                           : bvec2(mirror_locate(md, md.info, v_triangle, v_object, at, r), false);
    if (!found.x) {
        atomicAdd(counters[0], 1u);  // a visible mirror point whose BT triangle has no beam
        out_color = vec4(placeholder_color(NLBT_KIND_MIRROR), NLBT_EYE_ALPHA_MIRROR);
        return;
    }
    // The eye ray and the fine surface's normal facing it (the eye is outside every refractor).
    const vec3 d = normalize(v_world - frame.camera_position.xyz);
    vec3 n = normalize(v_normal);
    if (dot(n, d) > 0.0) n = -n;
    const float ior = uintBitsToFloat(md.optics.y);
    if ((md.optics.z & NLBT_OPTICS_MATCHED) != 0u) {
        const bool refracts = (md.optics.z & NLBT_OPTICS_REFRACTOR) != 0u;
        at = mirror_match(atlas, r, at, v_world, specular_direction(d, n, refracts ? 1.0 / ior : 0.0), refracts);
        if (found.y) at_r = mirror_match(atlas, rr, at_r, v_world, specular_direction(d, n, 0.0), false);
    }
    vec3 color = mirror_read_region(atlas, at, r);
    if (found.y) {
        // Weighted by Schlick's term at the eye ray's incidence.
        const float f = fresnel_schlick(-dot(d, n), 1.0, ior);
        color = mix(color, mirror_read_region(atlas, at_r, rr), f);
    }
    // Alpha marks a mirror or refractor pixel in the eye pass's own target (eye_output.frag's reflection mask).
    out_color = vec4(color, NLBT_EYE_ALPHA_MIRROR);
}
