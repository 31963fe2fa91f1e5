// A point of a fine mirror → its picture in a shaded atlas (§4.4): the one lookup of the eye composite
// (eye_mirror.frag, level 1) and of the atlas shading (atlas_shade.frag: a mirror seen inside a beam, read from the
// child level). The point finds its place on the BT mesh by the shell projection over its fine triangle's candidate
// BT triangles (engine/bt/fine_mapping.hpp, shared/bt_locate.glsl), which depends on the position alone, so points
// on both sides of a BT edge agree: no crack. The region is then read bilinearly over the texels the beam owns
// (centres inside its base triangle, the beam pass's rule), so no texel of a neighbouring region or of the gap leaks
// in.
//
// The picture is then read where the beam's ray sees what the exact secondary ray sees (shared/ray_match.glsl;
// BeamOptions::ray_matched), or, as the paper reads it, at the point's own barycentrics.
//
// The including shader declares the buffers `fine` (NLBT_SLOT_FINE_CANDIDATES), `bt_vertices`, `bt_triangles` and
// `tree_beams` (ShadeBeam per beam of the frame's tree), and defines where a BT triangle's picture is:
//     BeamRegion mirror_region_of(uvec4 where, uint bt);  // p3.w < 0: no beam carries BT triangle bt; p3.z: its
//                                                          // tree_beams index + 1 (0: none given)
// `where` is the caller's context (the composite: the draw's MirrorDrawData info; the shading: the parent's
// children).
#ifndef NLBT_MIRROR_LOOKUP_GLSL
#define NLBT_MIRROR_LOOKUP_GLSL

#include "shared/beam_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/bt_locate.glsl"
#include "shared/composite_data.h"
#include "shared/ray_match.glsl"

BeamRegion mirror_region_of(uvec4 where, uint bt);

BtTriangle mirror_bt_triangle(uint t) {
    const uvec4 i = bt_triangles[t];
    BtTriangle r;
    r.v0 = bt_vertices[2u * i.x].xyz;
    r.v1 = bt_vertices[2u * i.y].xyz;
    r.v2 = bt_vertices[2u * i.z].xyz;
    r.n0 = bt_vertices[2u * i.x + 1u].xyz;
    r.n1 = bt_vertices[2u * i.y + 1u].xyz;
    r.n2 = bt_vertices[2u * i.z + 1u].xyz;
    return r;
}

// The point `object` (the mirror's object space) of fine triangle `fine_triangle` of the mirror draw `md`: the
// pixel position of its picture in the atlas (`at`) and the region holding it. False when no candidate BT triangle
// has a beam (candidates without one — facing away at a silhouette — are passed over while another has one: a
// visible point then reads the nearest picture rather than none).
bool mirror_locate(MirrorDrawData md, uvec4 where, uint fine_triangle, vec3 object, out vec2 at, out BeamRegion r);
// The same for two sets of regions at once (a Fresnel refractor's refractions in `a`, its reflections in `b`): one
// projection per candidate serves both; x and y of the result say which was found.
bvec2 mirror_locate_both(MirrorDrawData md, uvec4 where_a, uvec4 where_b, uint fine_triangle, vec3 object,
                         out vec2 at_a, out BeamRegion r_a, out vec2 at_b, out BeamRegion r_b);

bvec2 mirror_locate_both(MirrorDrawData md, uvec4 where_a, uvec4 where_b, uint fine_triangle, vec3 object,
                         out vec2 at_a, out BeamRegion r_a, out vec2 at_b, out BeamRegion r_b) {
    const uint table = md.info.x + fine_triangle;
    const uint first = fine[table], last = fine[table + 1u];
    vec4 best_a = vec4(-1.0, -1.0, -1.0, 0.0), best_b = best_a;
    bvec2 found = bvec2(false);
    const bool two = any(notEqual(where_a, where_b));  // mirror_locate asks for one set: read it once
    for (uint c = first; c < last; ++c) {
        const uint t = fine[c];
        const BeamRegion candidate_a = mirror_region_of(where_a, t);
        const BeamRegion candidate_b = two ? mirror_region_of(where_b, t) : candidate_a;
        if (candidate_a.p3.w < 0.0 && candidate_b.p3.w < 0.0) continue;
        const vec4 l = bt_project(mirror_bt_triangle(md.info.y + t), object);
        if (candidate_a.p3.w >= 0.0 && (!found.x || bt_better(l, best_a))) {
            best_a = l;
            r_a = candidate_a;
            found.x = true;
        }
        if (candidate_b.p3.w >= 0.0 && (!found.y || bt_better(l, best_b))) {
            best_b = l;
            r_b = candidate_b;
            found.y = true;
        }
    }
    best_a = bt_clamped(best_a);
    best_b = bt_clamped(best_b);
    at_a = found.x ? best_a.x * r_a.p12.xy + best_a.y * r_a.p12.zw + best_a.z * r_a.p3.xy : vec2(0.0);
    at_b = found.y ? best_b.x * r_b.p12.xy + best_b.y * r_b.p12.zw + best_b.z * r_b.p3.xy : vec2(0.0);
    return found;
}

bool mirror_locate(MirrorDrawData md, uvec4 where, uint fine_triangle, vec3 object, out vec2 at, out BeamRegion r) {
    vec2 unused_at;
    BeamRegion unused_r;
    return mirror_locate_both(md, where, where, fine_triangle, object, at, r, unused_at, unused_r).x;
}

bool mirror_owned(ivec2 texel, BeamRegion r) {
    const vec3 w = beam_omega_2d(vec2(texel) + 0.5, r.p12.xy, r.p12.zw, r.p3.xy);
    return !(w.x < 0.0 || w.y < 0.0 || w.z < 0.0);
}

// Bilinear over the owned texels of `atlas` around p (pixels); where none of the four is owned (a sharp corner),
// the owned texel nearest the region's centroid along the way there.
vec3 mirror_read_region(sampler2D atlas, vec2 p, BeamRegion r) {
    const vec2 q = p - 0.5;
    const ivec2 base = ivec2(floor(q));
    const vec2 f = q - vec2(base);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const ivec2 texel = base + ivec2(i, j);
            if (!mirror_owned(texel, r)) continue;
            const float wt = (i == 0 ? 1.0 - f.x : f.x) * (j == 0 ? 1.0 - f.y : f.y);
            sum += wt * texelFetch(atlas, texel, 0).rgb;
            weight += wt;
        }
    if (weight > 1e-4) return sum / weight;
    const vec2 middle = (r.p12.xy + r.p12.zw + r.p3.xy) / 3.0;
    const vec2 step = normalize(middle - p) * 0.5;
    for (int k = 1; k <= 16; ++k) {
        const ivec2 texel = ivec2(floor(p + float(k) * step));
        if (mirror_owned(texel, r)) return texelFetch(atlas, texel, 0).rgb;
    }
    return texelFetch(atlas, ivec2(floor(middle)), 0).rgb;
}

vec2 mirror_at(BeamRegion r, vec3 w) {
    return w.x * r.p12.xy + w.y * r.p12.zw + w.z * r.p3.xy;
}

// The owned texel of region r at pixel position `at` (or the nearest owned one towards the region's centroid): its
// ω (centre) and the hit parameter the shading kept in its alpha (0: no hit, the environment; negative: a mirror or
// refractor, whose picture continues the ray).
float mirror_read_depth(sampler2D atlas, vec2 at, BeamRegion r, out vec3 w) {
    ivec2 texel = ivec2(floor(at));
    if (!mirror_owned(texel, r)) {
        const vec2 middle = (r.p12.xy + r.p12.zw + r.p3.xy) / 3.0;
        const vec2 step = normalize(middle - at) * 0.5;
        texel = ivec2(floor(middle));
        for (int k = 1; k <= 16; ++k) {
            const ivec2 next = ivec2(floor(at + float(k) * step));
            if (mirror_owned(next, r)) {
                texel = next;
                break;
            }
        }
    }
    w = beam_omega_2d(vec2(texel) + 0.5, r.p12.xy, r.p12.zw, r.p3.xy);
    return texelFetch(atlas, texel, 0).a;
}

// The ray-matched lookup (shared/ray_match.glsl): the pixel position in region r whose beam ray sees what the exact
// ray (p, unit t; world space) sees, starting from the point's own position `at`. Two rounds: the depth the picture
// shows at the current estimate gives the target point, Gauss–Newton steps move towards the ray through it. The
// result stays inside the region's triangle, and is never farther from the target than `at` itself (by the residual
// the steps minimise). `at` is kept for bump beams (per-texel directions), regions without their beam, and a
// refracted ray whose picture continues through another specular surface (a lens's far side, negative depth):
// there the way out depends on where the ray entered as much as on its direction, and the beam's ray through the
// point's own place does better than one moved towards the exact ray (docs/PERFORMANCE.md, the ray-matched lookup).
vec2 mirror_match(sampler2D atlas, BeamRegion r, vec2 at, vec3 p, vec3 t, bool refracted) {
    const uint index = uint(r.p3.z + 0.5);
    if (index == 0u) return at;
    const BeamInfo b = tree_beams[index - 1u].info;
    const uint kind = b.info.x;
    if (kind == NLBT_BEAM_BUMP) return at;
    const vec3 w0 = bt_clamped(vec4(beam_omega_2d(at, r.p12.xy, r.p12.zw, r.p3.xy), 0.0)).xyz;
    vec3 w = w0;
    float s = -1.0;
    for (int k = 0; k < 2; ++k) {
        vec3 wc;
        const float depth = mirror_read_depth(atlas, mirror_at(r, bt_clamped(vec4(w, 0.0)).xyz), r, wc);
        if (refracted && depth < 0.0) return at;
        s = -1.0;
        if (depth != 0.0) {
            const vec3 x = beam_origin_as(b, wc, kind) + abs(depth) * beam_smooth_direction_as(b, wc, kind);
            s = dot(x - p, t);
            if (!(s > 0.0)) s = -1.0;
        }
        w = ray_match(b, kind, w, p, t, s);
    }
    const vec3 wm = bt_clamped(vec4(w, 0.0)).xyz;
    const vec3 rm = ray_match_residual(b, kind, wm, p, t, s), r0 = ray_match_residual(b, kind, w0, p, t, s);
    return dot(rm, rm) <= dot(r0, r0) ? mirror_at(r, wm) : at;
}

#endif
