// Shared by the pair pipeline's stages (pair_*.comp, pair_resolve.frag): the 2D group layout, dispatch
// arguments grown on the GPU, and the per-pixel hit test. Expects Beams, Regions and Triangles declared.
#include "shared/beam_pass.h"
#include "shared/pair_pass.h"
#include "shared/beam_ray.glsl"

// A linear index over 2D-laid-out groups (NLBT_PAIR_GROUPS_X wide).
uint pair_group() {
    return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
}

// The dispatch arguments at counts[at..at+2] cover at least `groups` groups after this call (atomicMax is
// monotone, so concurrent growers agree on the largest).
#define PAIR_GROW_ARGS(counts, at, groups)                                                      \
    {                                                                                           \
        const uint g_ = (groups);                                                               \
        atomicMax(counts[(at)], min(g_, NLBT_PAIR_GROUPS_X));                                   \
        atomicMax(counts[(at) + 1u], (g_ + NLBT_PAIR_GROUPS_X - 1u) / NLBT_PAIR_GROUPS_X);      \
    }

// The pixel's ray (§4.2: ω from the pixel centre, so every stage and every mode casts the very same ray)
// against scene triangle tri, with ownership (the centre inside the beam's base) and the side rules of
// beam_pass_hit (the triangle's, and the pair's draw's: `pair_triangle` is the pair list's triangle with its
// NLBT_PAIR_TRIANGLE_* bits). h.t is negated on the back side.
bool pair_hit(BeamInfo b, BeamRegion r, uint pair_triangle, uvec2 px, out BeamHit h) {
    const uint tri = pair_triangle & NLBT_PAIR_TRIANGLE_MASK;
    h.hit = false;
    const vec3 w = beam_omega_2d(vec2(px) + vec2(0.5), r.p12.xy, r.p12.zw, r.p3.xy);
    if (w.x < 0.0 || w.y < 0.0 || w.z < 0.0) return false;
    const BeamRay ray = beam_ray(b, w);
    const vec3 q1 = corners[3u * tri].xyz, q2 = corners[3u * tri + 1u].xyz, q3 = corners[3u * tri + 2u].xyz;
    h = beam_pass_hit(ray, q1, q2, q3, corners[3u * tri].w, (pair_triangle & NLBT_PAIR_TRIANGLE_CCW_ONLY) != 0u,
                      (pair_triangle & NLBT_PAIR_TRIANGLE_CW_ONLY) != 0u);
    return h.hit;
}

// The pixels of the region's triangle (centres inside it may belong to the beam): an inclusive box.
ivec4 pair_region_box(BeamRegion r) {
    const vec2 lo = min(min(r.p12.xy, r.p12.zw), r.p3.xy), hi = max(max(r.p12.xy, r.p12.zw), r.p3.xy);
    return ivec4(max(ivec2(floor(lo - 0.5)), ivec2(0)), ivec2(ceil(hi - 0.5)));
}

vec2 pair_pixel(BeamRegion r, vec2 w12) {
    const vec3 w = beam_omega(w12);
    return w.x * r.p12.xy + w.y * r.p12.zw + w.z * r.p3.xy;
}

// The inclusive pixel box (x0, y0, x1, y1) of the pixels whose centres the polygon, grown by `margin` pixels,
// may hold, inside the region's box; empty when x1 < x0 or y1 < y0.
ivec4 pair_poly_box(BeamPoly poly, BeamRegion r, float margin) {
    vec2 pmin = vec2(3.0e38), pmax = vec2(-3.0e38);
    for (int k = 0; k < poly.count; ++k) {
        const vec2 q = pair_pixel(r, poly.v[k]);
        pmin = min(pmin, q);
        pmax = max(pmax, q);
    }
    const ivec4 rb = pair_region_box(r);
    return ivec4(max(ivec2(floor(pmin - margin - 0.5)), rb.xy), min(ivec2(ceil(pmax + margin - 0.5)), rb.zw));
}

// The polygon's edges in pixels as inward half-planes moved out by `margin`: a pixel centre c is inside the
// grown polygon when dot(e.xy, c) ≥ e.z for every edge (the fan path's miter-grown polygon, without snapping).
int pair_poly_edges(BeamPoly poly, BeamRegion r, float margin, out vec3 edges[NLBT_BEAM_POLY_MAX]) {
    const int n = min(poly.count, NLBT_BEAM_POLY_MAX);
    if (n < 3) return -1;  // nothing inside
    // Corners are counter-clockwise in (ω1, ω2); the atlas map may mirror them.
    const float area = (r.p12.z - r.p12.x) * (r.p3.y - r.p12.y) - (r.p12.w - r.p12.y) * (r.p3.x - r.p12.x);
    const float side = area >= 0.0 ? 1.0 : -1.0;
    int m = 0;
    for (int k = 0; k < n; ++k) {
        const vec2 a = pair_pixel(r, poly.v[k]), d = pair_pixel(r, poly.v[(k + 1) % n]) - a;
        const float len = length(d);
        if (len <= 0.0) continue;
        const vec2 inward = side * vec2(-d.y, d.x) / len;
        edges[m] = vec3(inward, dot(inward, a) - margin);
        m += 1;
    }
    return m;
}
