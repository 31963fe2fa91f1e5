// Beam pass, fragment stage (§4.2): the pixel's ray (O(ω), d(ω)) against the pair's scene triangle; misses
// are discarded, hits write depth from t and the hit record. Included by beam.frag and beam_color.frag.
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#include "shared/beam_ray.glsl"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLE_IDS)) readonly buffer TriangleIds { uint triangle_ids[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_COUNTERS)) buffer Counters { uint counters[]; };
// Normal-mapped bump beams (NLBT_BEAM_FLAG_MAPPED): their perturbed direction at each atlas texel, which
// passes/bump_directions.frag wrote from the same pixel centre's ω.
layout(NLBT_SET_BINDING(NLBT_SLOT_BEAM_DIRECTIONS)) uniform sampler2D directions;

NLBT_PUSH_CONSTANTS Push { BeamPush p; } push;

#ifdef NLBT_BEAM_FLAT_TRIANGLE
layout(location = 0) flat in uint v_id;
layout(location = 1) flat in vec4 v_q[3];
layout(location = 4) flat in vec4 v_box;
#else
layout(location = 0) flat in uint v_triangle;
#endif
// x: triangle id + 1; y: t, negated where the ray meets the triangle's back (the side its counter-clockwise
// winding faces away from), so shading knows the side without the ray; z, w: hit barycentrics u, v (float bits).
layout(location = 0) out uvec4 out_hit;
#ifdef NLBT_BEAM_COLOR_TARGET
layout(location = 1) out vec4 out_color;
#endif

vec3 id_color(uint id) {
    uint h = id * 747796405u + 2891336453u;
    h = ((h >> ((h >> 28u) + 4u)) ^ h) * 277803737u;
    h = (h >> 22u) ^ h;
    return vec3(float(h & 255u), float((h >> 8u) & 255u), float((h >> 16u) & 255u)) / 255.0;
}

void main() {
#ifndef NLBT_BEAM_FLAT_TRIANGLE
    // Every rasterized fragment counts (bounding_px), before any discard. Helper invocations do not count.
    // (After beam_tri.vert the CPU counts them from the triangles it uploads: on llvmpipe a fragment shader
    // with an atomic ran at less than half the speed, even with the counters on separate cache lines.)
    atomicAdd(counters[NLBT_COUNTER_INDEX(push.p.select.x, gl_FragCoord.xy)], 1u);
#endif
#ifdef NLBT_BEAM_FLAT_TRIANGLE
    // The enclosing triangle reaches past its polygon's box at one corner: those pixels cost no ray.
    if (gl_FragCoord.x < v_box.x || gl_FragCoord.y < v_box.y || gl_FragCoord.x > v_box.z || gl_FragCoord.y > v_box.w)
        discard;
#endif
    const BeamRegion r = regions[push.p.draw.x];
    // ω from the pixel centre, not from interpolants: the same pixel gets the very same ray whatever
    // polygon rasterized it, so the images of all bounding modes can be compared bit for bit.
    const vec3 w = beam_omega_2d(gl_FragCoord.xy, r.p12.xy, r.p12.zw, r.p3.xy);
    const BeamInfo b = beams[push.p.draw.x];
#if defined(NLBT_BEAM_MAPPED_ONLY)
    const bool mapped = true;  // the variant for normal-mapped bump beams
#elif defined(NLBT_BEAM_PARAM)
    const bool mapped = NLBT_BEAM_PARAM == NLBT_BEAM_BUMP && (b.info.y & NLBT_BEAM_FLAG_MAPPED) != 0u;
#else
    const bool mapped = (b.info.y & NLBT_BEAM_FLAG_MAPPED) != 0u;
#endif
    vec4 given = vec4(0.0);
    if (mapped) {
        // A normal-mapped beam owns the texels the direction pass gave it (sub-beams share their beam's region,
        // and the owner of a texel on a shared edge must be the one whose ray it holds).
        given = texelFetch(directions, ivec2(gl_FragCoord.xy), 0);
        if (given.w != float(push.p.draw.x)) discard;
    } else if (w.x < 0.0 || w.y < 0.0 || w.z < 0.0) {
        // The beam owns the pixels whose centres lie in its base triangle, edges included; grown polygons
        // reach a little beyond.
        discard;
    }
#if defined(NLBT_BEAM_MAPPED_ONLY)
    // The origin alone: the synthetic field's perturbation would run for nothing (every branch runs on llvmpipe).
    BeamRay ray;
    ray.origin = beam_origin_as(b, w, NLBT_BEAM_PARAM);
    ray.dir = given.xyz;
#elif defined(NLBT_BEAM_PARAM)
    BeamRay ray = beam_ray_as(b, w, NLBT_BEAM_PARAM);  // one pipeline per parameterization
#else
    BeamRay ray = beam_ray(b, w);
#endif
    if (mapped) ray.dir = given.xyz;
#ifdef NLBT_BEAM_FLAT_TRIANGLE
    const vec3 q1 = v_q[0].xyz, q2 = v_q[1].xyz, q3 = v_q[2].xyz;
    const float sides = v_q[0].w;
    const uint id = v_id;
#else
    const uint tri = v_triangle;
    const vec3 q1 = corners[3u * tri].xyz, q2 = corners[3u * tri + 1u].xyz, q3 = corners[3u * tri + 2u].xyz;
    const float sides = corners[3u * tri].w;
    const uint id = triangle_ids[tri];
#endif
    const BeamHit h = beam_pass_hit(ray, q1, q2, q3, sides, (push.p.select.w & NLBT_BEAM_DRAW_CCW_ONLY) != 0u,
                                    (push.p.select.w & NLBT_BEAM_DRAW_CW_ONLY) != 0u);
    if (!h.hit) discard;
    gl_FragDepth = abs(h.t) * NLBT_BEAM_DEPTH_SCALE;
    out_hit = uvec4(id + 1u, floatBitsToUint(h.t), floatBitsToUint(h.uv.x), floatBitsToUint(h.uv.y));
#ifdef NLBT_BEAM_COLOR_TARGET
    // Until the shading lands: the triangle's id as a colour, modulated by the hit barycentrics.
    out_color = vec4(id_color(id) * (0.55 + 0.45 * vec3(1.0 - h.uv.x - h.uv.y, h.uv.x, h.uv.y)), 1.0);
#endif
}
