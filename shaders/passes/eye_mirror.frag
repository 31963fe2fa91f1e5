#version 450
#extension GL_GOOGLE_include_directive : require
// The composite (§4.4): a mirror fragment finds its point on the BT mesh by the shell projection over its fine
// triangle's candidate BT triangles (the rule of engine/bt/fine_mapping.hpp, shared/bt_locate.glsl), then reads
// that BT triangle's beam picture in the shaded atlas. The lookup depends on the position alone, so fragments on
// both sides of a BT edge agree: no crack. Filtering is bilinear over the texels the beam owns (centres inside
// its base triangle, the beam pass's rule), so no texel of a neighbouring region or of the gap leaks in.
#include "shared/beam_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/bindings.h"
#include "shared/bt_locate.glsl"
#include "shared/composite_data.h"
#include "shared/frame_data.h"
#include "shared/shading.glsl"

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MIRROR_DRAWS)) readonly buffer Mirrors { MirrorDrawData mirrors[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_FINE_CANDIDATES)) readonly buffer Fine { uint fine[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BT_VERTICES)) readonly buffer BtVertices { vec4 bt_vertices[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BT_TRIANGLES)) readonly buffer BtTriangles { uvec4 bt_triangles[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BT_REGIONS)) readonly buffer BtRegions { BeamRegion bt_regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_COMPOSITE_COUNTERS)) buffer Counters { uint counters[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_ATLAS)) uniform sampler2D atlas;

NLBT_PUSH_CONSTANTS Push { uvec4 draw; } push;

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec3 v_object;
layout(location = 3) flat in uint v_triangle;
layout(location = 0) out vec4 out_color;

BtTriangle bt_triangle(uint t) {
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

bool owned(ivec2 texel, BeamRegion r) {
    const vec3 w = beam_omega_2d(vec2(texel) + 0.5, r.p12.xy, r.p12.zw, r.p3.xy);
    return !(w.x < 0.0 || w.y < 0.0 || w.z < 0.0);
}

// Bilinear over the owned texels around p (pixels); where none of the four is owned (a sharp corner), the
// owned texel nearest the region's centroid along the way there.
vec3 read_region(vec2 p, BeamRegion r) {
    const vec2 q = p - 0.5;
    const ivec2 base = ivec2(floor(q));
    const vec2 f = q - vec2(base);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const ivec2 texel = base + ivec2(i, j);
            if (!owned(texel, r)) continue;
            const float wt = (i == 0 ? 1.0 - f.x : f.x) * (j == 0 ? 1.0 - f.y : f.y);
            sum += wt * texelFetch(atlas, texel, 0).rgb;
            weight += wt;
        }
    if (weight > 1e-4) return sum / weight;
    const vec2 middle = (r.p12.xy + r.p12.zw + r.p3.xy) / 3.0;
    const vec2 step = normalize(middle - p) * 0.5;
    for (int k = 1; k <= 16; ++k) {
        const ivec2 texel = ivec2(floor(p + float(k) * step));
        if (owned(texel, r)) return texelFetch(atlas, texel, 0).rgb;
    }
    return texelFetch(atlas, ivec2(floor(middle)), 0).rgb;
}

void main() {
    const MirrorDrawData md = mirrors[push.draw.x];
    const uint table = md.info.x + v_triangle;
    const uint first = fine[table], last = fine[table + 1u];
    vec4 best = vec4(-1.0, -1.0, -1.0, 0.0);
    uint best_tri = 0u;
    bool found = false;
    // Candidates without a beam this frame (facing away from the eye at a silhouette) are passed over while
    // another candidate has one: a visible point then reads the nearest picture rather than none.
    for (uint c = first; c < last; ++c) {
        const uint t = fine[c];
        if (bt_regions[md.info.z + t].p3.w < 0.0) continue;
        const vec4 l = bt_project(bt_triangle(md.info.y + t), v_object);
        if (!found || bt_better(l, best)) {
            best = l;
            best_tri = t;
        }
        found = true;
    }
    best = bt_clamped(best);
    const BeamRegion r = bt_regions[md.info.z + best_tri];
    if (!found || r.p3.w < 0.0) {
        atomicAdd(counters[0], 1u);  // a visible mirror point whose BT triangle has no beam
        out_color = vec4(placeholder_color(NLBT_KIND_MIRROR), 1.0);
        return;
    }
    const vec2 p = best.x * r.p12.xy + best.y * r.p12.zw + best.z * r.p3.xy;
    out_color = vec4(read_region(p, r), 1.0);
}
