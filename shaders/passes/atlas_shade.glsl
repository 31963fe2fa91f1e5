// Atlas shading (deferred, §4.2's "shade from the hit"): each texel's hit record → the shared shading model at
// the hit point. One draw per shading group (push.group.x: the texture group, 0 = untextured materials, k + 1 =
// texture k, times two, plus one for the mirror and refractor hits that read a picture), after
// atlas_classify.frag wrote each texel's group as depth: the depth test EQUAL runs before this shader, so it sees
// only texels with a hit of its own group (no counter: the occlusion query counts the texels).
//
// Compiled in variants (AtlasShadePass): llvmpipe runs every branch of a fragment shader, taken or not, so code a
// group never needs costs its texels all the same — the picture lookup of mirrors cost diffuse texels 4x their
// shading. NLBT_SHADE_SPECULAR: the mirror and refractor group's variant (the picture lookup); without it a hit is
// shaded as a diffuse surface (a mirror's too: the fallback). NLBT_LIGHT_MAPS: the frame has a shadow map or a
// caustic map.
//
// A hit on a mirror is what that mirror shows there: the picture of the child beam that the hit's parent beam (the
// region this texel lies in) spawned on the mirror's BT triangle, read from the child level's shaded atlas by the
// composite's own lookup (passes/mirror_lookup.glsl). Beyond the last level, or where no child beam carries the
// point, the mirror is shaded as a diffuse surface of its base colour (the fallback the reference follows), or
// with placeholder_color for debugging (NLBT_SHADE_PLACEHOLDER).
#include "shared/beam_pass.h"
#include "shared/beam_ray.glsl"
#include "shared/bindings.h"
#include "shared/composite_data.h"
#include "shared/frame_data.h"
#include "shared/shading.glsl"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MATERIALS)) readonly buffer Materials { MaterialData materials[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SHADE_TRIANGLES)) readonly buffer Triangles { ShadeTriangle tris[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_BASE_COLOR)) uniform sampler2D base_color_texture;
layout(NLBT_SET_BINDING(NLBT_SLOT_ATLAS_HITS)) uniform usampler2D hits;
// The child level (NLBT_SHADE_CHILDREN).
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MIRROR_DRAWS)) readonly buffer Mirrors { MirrorDrawData mirrors[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_FINE_CANDIDATES)) readonly buffer Fine { uint fine[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BT_VERTICES)) readonly buffer BtVertices { vec4 bt_vertices[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BT_TRIANGLES)) readonly buffer BtTriangles { uvec4 bt_triangles[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_CHILD_RANGES)) readonly buffer ChildRanges { ChildRange child_ranges[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_CHILD_BEAMS)) readonly buffer ChildBeams { ChildBeam children[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_CHILD_ATLAS)) uniform sampler2D child_atlas;
// Every beam of the frame's tree (NLBT_SHADE_CHILDREN): this level's rays that reach a mirror or refractor (their
// incidence for the Fresnel weight and the exact secondary ray) and the children's rays (the ray-matched lookup).
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SHADE_BEAMS)) readonly buffer TreeBeams { ShadeBeam tree_beams[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_SHADE_SHADOW_MAP)) uniform sampler2D shadow_map;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_SHADE_CAUSTICS)) readonly buffer Caustics { uint caustic_map[]; };
#include "passes/caustic_lookup.glsl"
#include "passes/shadow_lookup.glsl"
#include "passes/diffuse_light.glsl"
#include "shared/atlas_region.glsl"
// x: the shading group (atlas_shade.vert's depth); y: the atlas layout's cell side, z: its columns (texel →
// region); w: NLBT_SHADE_* flags
NLBT_PUSH_CONSTANTS Push { uvec4 group; } push;

#ifdef NLBT_SHADE_SPECULAR
#include "passes/mirror_lookup.glsl"

// where: x the mirror's draw, y the parent's first ChildBeam, z their count, w the kind (ChildBeam::key.z). Binary
// search by (draw, BT triangle, kind).
BeamRegion mirror_region_of(uvec4 where, uint bt) {
    uint lo = where.y, hi = where.y + where.z;
    const uvec3 want = uvec3(where.x, bt, where.w);
    while (lo < hi) {
        const uint mid = (lo + hi) / 2u;
        const uvec3 k = children[mid].key.xyz;
        if (k.x < want.x || (k.x == want.x && (k.y < want.y || (k.y == want.y && k.z < want.z))))
            lo = mid + 1u;
        else
            hi = mid;
    }
    BeamRegion r;
    r.p12 = vec4(0.0);
    r.p3 = vec4(0.0, 0.0, 0.0, -1.0);
    if (lo < where.y + where.z && children[lo].key.xyz == want) {
        r.p12 = children[lo].p12;
        r.p3 = vec4(children[lo].p3.xyz, 0.0);
    }
    return r;
}


// What the mirror draw shows at world point p of its fine triangle, seen from this texel's beam; n faces the ray,
// `inside`: the ray travels inside the refractor (it met the back of the surface).
bool mirror_picture(uint draw, uint fine_triangle, vec3 p, vec3 n, bool inside, out vec3 color) {
    color = vec3(0.0);
    if ((push.group.w & NLBT_SHADE_CHILDREN) == 0u) return false;
    const MirrorDrawData md = mirrors[draw];
    if (md.info.w == 0u) return false;
    const uint region = atlas_region_of_texel(ivec2(gl_FragCoord.xy), push.group.y, push.group.z);
    const uvec4 range = child_ranges[region].range;
    if (range.y == 0u) return false;
    const vec3 object = vec3(dot(md.to_object[0], vec4(p, 1.0)), dot(md.to_object[1], vec4(p, 1.0)),
                             dot(md.to_object[2], vec4(p, 1.0)));
    vec2 at, at_r;
    BeamRegion r, rr;
    const uvec4 refracted = uvec4(draw, range.x, range.y, 0u), reflected = uvec4(draw, range.x, range.y, 1u);
    const bool both = md.optics.x != 0u && (push.group.w & NLBT_SHADE_FRESNEL) != 0u;
    const bvec2 found = both ? mirror_locate_both(md, refracted, reflected, fine_triangle, object, at, r, at_r, rr)
                             : bvec2(mirror_locate(md, refracted, fine_triangle, object, at, r), false);
    if (!found.x) return false;
    const bool matched = (push.group.w & NLBT_SHADE_MATCHED) != 0u;
    if (!found.y && !matched) {
        color = mirror_read_region(child_atlas, at, r);
        return true;
    }
    // This texel's ray (the beam pass's, at the texel's centre) and the exact ray it continues as.
    const ShadeBeam own = tree_beams[range.z - 1u];
    const vec3 w = beam_omega_2d(vec2(gl_FragCoord.xy), own.region.p12.xy, own.region.p12.zw, own.region.p3.xy);
    const vec3 d = normalize(beam_direction(own.info, w));
    const float ior = uintBitsToFloat(md.optics.y);
    const float n1 = inside ? ior : 1.0, n2 = inside ? 1.0 : ior;
    const bool refracts = (md.optics.z & NLBT_OPTICS_REFRACTOR) != 0u;
    // A bump beam's rays are per texel (the direction atlas, not bound here): its pictures are read as the paper reads
    // them.
    if (matched && own.info.info.x != NLBT_BEAM_BUMP) {
        at = mirror_match(child_atlas, r, at, p, specular_direction(d, n, refracts ? n1 / n2 : 0.0), refracts);
        if (found.y) at_r = mirror_match(child_atlas, rr, at_r, p, specular_direction(d, n, 0.0), false);
    }
    color = mirror_read_region(child_atlas, at, r);
    if (found.y) {
        // The Fresnel reflection beside the refraction, by Schlick's term at this texel's ray.
        const float f = fresnel_schlick(-dot(d, n), n1, n2);
        color = mix(color, mirror_read_region(child_atlas, at_r, rr), f);
    }
    return true;
}

#endif  // NLBT_SHADE_SPECULAR

layout(early_fragment_tests) in;
layout(location = 0) out vec4 out_color;

void main() {
    const uvec4 h = texelFetch(hits, ivec2(gl_FragCoord.xy), 0);
    const ShadeTriangle tri = tris[h.x - 1u];
    const MaterialData m = materials[tri.info.x];
    const float t = uintBitsToFloat(h.y);
    const float u = uintBitsToFloat(h.z), v = uintBitsToFloat(h.w);
    const vec3 b = vec3(1.0 - u - v, u, v);
    const vec3 p = b.x * tri.p[0].xyz + b.y * tri.p[1].xyz + b.z * tri.p[2].xyz;
    vec3 n = normalize(b.x * tri.n[0].xyz + b.y * tri.n[1].xyz + b.z * tri.n[2].xyz);
    // The ray met the side the winding faces away from: the side the normals point to unless the draw's
    // transform mirrors (the eye pass's rule).
    if ((t < 0.0) != (tri.info.z != 0u)) n = -n;
    const vec2 uv = b.x * tri.uv01.xy + b.y * tri.uv01.zw + b.z * tri.uv2.xy;
    vec4 base = m.base_color;
    if (m.flags.y != 0u) base *= textureLod(base_color_texture, uv, 0.0);  // neighbours are other triangles: no derivatives
    const uint kind = m.flags.x;
    const bool specular = kind == NLBT_KIND_MIRROR || kind == NLBT_KIND_REFRACTOR;
    vec3 color;
    // Alpha keeps the hit's ray parameter, for the ray-matched lookup of the level above: negative where the picture
    // shows what a mirror or refractor continues the ray into.
    float depth = abs(t);
    if (kind == NLBT_KIND_UNLIT) {
        color = base.rgb;
#ifdef NLBT_SHADE_SPECULAR
    } else if (specular && mirror_picture(tri.info.y, tri.info.w, p, n, (t < 0.0) != (tri.info.z != 0u), color)) {
        depth = -depth;  // the child beam's picture
    } else if (specular && (push.group.w & NLBT_SHADE_PLACEHOLDER) != 0u) {
        color = placeholder_color(kind);
#endif
    } else {  // diffuse, and the fallback of mirrors and refractors
        color = diffuse_light(base.rgb, n, p);
    }
    out_color = vec4(color, depth);
}
