// Beam pass, vertex stage (§4.3): per (beam, scene triangle) pair, the bounding polygon on the base as a
// fan of ≤ 7 triangles placed in the beam's atlas region; vertex pulling, 21 vertices per pair.
// Included by beam.vert (polygons read from the BeamPairPoly buffer) and beam_inline.vert
// (NLBT_BEAM_INLINE_BOUND: every vertex also can call beam_bound itself, a much larger shader).
#include "shared/bindings.h"
#include "shared/beam_pass.h"
#ifdef NLBT_BEAM_INLINE_BOUND
#include "shared/beam_bounds.glsl"
#else
#include "shared/beam_types.h"
#endif

layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAMS)) readonly buffer Beams { BeamInfo beams[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_REGIONS)) readonly buffer Regions { BeamRegion regions[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_POLYS)) readonly buffer Polys { BeamPairPoly polys[]; };

NLBT_PUSH_CONSTANTS Push { BeamPush p; } push;

layout(location = 0) flat out uint v_triangle;

// Longest a grown corner may move (pixels): a corner sharper than about 2·margin/64 radians is not grown by
// the full margin at its tip; such spikes hold no pixel centre in practice and cost little.
const float kMaxMiter = 64.0;

vec2 pixel_of(BeamRegion r, vec2 w) {
    return w.x * r.p12.xy + w.y * r.p12.zw + (1.0 - w.x - w.y) * r.p3.xy;
}

vec2 outward(vec2 e, float orient) {
    const float l = length(e);
    return l > 0.0 ? orient * vec2(e.y, -e.x) / l : vec2(0.0);
}

// Corner c of the polygon in pixels, moved out so that every edge moves `margin` pixels outwards (the
// miter point of the offset edges). The rasterizer snaps vertices to its sub-pixel grid and tests pixel
// centres against the snapped edges; without the margin a hit whose pixel centre lies within a snap step
// of a tight edge could be lost. The fragment stage decides which pixels the beam owns.
vec2 grown_corner(BeamPoly poly, int c, BeamRegion r, float margin) {
    const int n = poly.count;
    const vec2 p = pixel_of(r, poly.v[c]);
    if (margin <= 0.0) return p;
    const vec2 prev = pixel_of(r, poly.v[(c + n - 1) % n]);
    const vec2 next = pixel_of(r, poly.v[(c + 1) % n]);
    // The polygon is counter-clockwise in (ω1, ω2); the region's map keeps or flips that.
    const vec2 a = r.p12.xy - r.p3.xy, b = r.p12.zw - r.p3.xy;
    const float orient = a.x * b.y - a.y * b.x > 0.0 ? 1.0 : -1.0;
    vec2 n1 = outward(p - prev, orient), n2 = outward(next - p, orient);
    if (n1 == vec2(0.0)) n1 = n2;
    if (n2 == vec2(0.0)) n2 = n1;
    const vec2 s = n1 + n2;
    const float c2 = 0.5 * (1.0 + dot(n1, n2));  // cos² of half the angle between the normals
    if (c2 * kMaxMiter * kMaxMiter >= margin * margin) return p + margin * s / (2.0 * c2);
    // A spike: push the tip along its bisector (or along its edge when the two edges fold back).
    const vec2 dir = dot(s, s) > 1e-12 ? normalize(s) : normalize(p - prev);
    return p + kMaxMiter * dir;
}

void main() {
    const uint vid = uint(NLBT_VERTEX_INDEX);
    const uint pair = vid / NLBT_BEAM_FAN_VERTICES;
    const int fan = int(vid % NLBT_BEAM_FAN_VERTICES) / 3;
    const int j = int(vid % 3u);
    const uint tri = push.p.draw.y + pair;
    v_triangle = tri;

#ifdef NLBT_BEAM_INLINE_BOUND
    BeamPoly poly;
    if (push.p.select.y == NLBT_BEAM_SOURCE_INLINE) {
        const BeamInfo b = beams[push.p.draw.x];
        poly = beam_bound(b, corners[3u * tri].xyz, corners[3u * tri + 1u].xyz, corners[3u * tri + 2u].xyz,
                          push.p.draw.w).poly;
    } else {
        poly = beam_pair_poly_read(polys[push.p.select.z + pair]);
    }
#else
    BeamPoly poly = beam_pair_poly_read(polys[push.p.select.z + pair]);
#endif
    const bool no_raster = (push.p.select.w & NLBT_BEAM_DRAW_NO_RASTER) != 0u;
    if (fan + 2 >= poly.count) {
        // An unused fan triangle: all three vertices at one point, so nothing is rasterized. With
        // NO_RASTER the point still depends on the polygon, so the bound cannot be optimised away.
        gl_Position = vec4(no_raster ? 3.0 + float(poly.count) : 0.0, 0.0, 0.5, 1.0);
        return;
    }
    if (push.p.raster.y != 1.0) {
        // Test hook: a deliberately broken bound, shrunk about the mean of its corners.
        vec2 mean = vec2(0.0);
        for (int k = 0; k < poly.count; ++k) mean += poly.v[k];
        mean /= float(poly.count);
        for (int k = 0; k < poly.count; ++k) poly.v[k] = mean + push.p.raster.y * (poly.v[k] - mean);
    }
    const int c = j == 0 ? 0 : fan + j;
    const vec2 px = grown_corner(poly, c, regions[push.p.draw.x], push.p.raster.x);
    // Pixels → clip space over the whole atlas (NDC y = -1 is row 0, the top).
    gl_Position = vec4(px * push.p.raster.zw - 1.0, 0.5, 1.0);
    if (no_raster) gl_Position.x += 4.0 + float(poly.count);
}
