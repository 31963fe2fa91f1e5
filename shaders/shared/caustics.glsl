// Caustic maps (the paper's §5, "a two pass algorithm similar to [Wyman and Davis 2006]"): photons that a directional
// light sends through refracting interfaces are splatted where they land into a layered map in the light's view, and
// gathered where the shading needs the light that reached a point through an interface. One source for the GPU passes
// and the Embree photon reference (compiled as C++ through shared/glsl_cpp.h), so both use the same map and kernel.
//
// The map: side × side texels over the light-plane window of the interfaces (an orthographic view along the light)
// and `slabs` layers along the light, each slab_depth world units deep, from the interfaces' top down. A photon of
// power e — its flux over (E × one texel's light-plane area), E the light's irradiance across its direction — adds e to
// the four texels around its landing point, bilinearly (cloud in cell), in the slab it falls in. A receiver point
// gathers bilinearly from its slab and the two beside it: photons landing on the same surface count whichever slab
// they fell in, surfaces two slabs apart stay apart (a fish over the lake bed does not light the bed under it). The
// kernel conserves energy on a surface; the irradiance at a receiver with normal n is E × gathered × |n · l| (a
// light-plane area A covers A / |n · l| of the receiver). Values are stored as fixed point, NLBT_CAUSTIC_SCALE units
// per unit of e, in uints (32-bit atomic adds on the GPU).
#ifndef NLBT_CAUSTICS_GLSL
#define NLBT_CAUSTICS_GLSL

#include "shared/glsl_cpp.h"

#define NLBT_CAUSTIC_SCALE 65536.0f

NLBT_GLSL_NAMESPACE_BEGIN

struct CausticView {
    mat4 matrix;  // world → (x, y in [-1, 1] over the window, z = slabs below the top)
    vec4 params;  // x = side (texels), y = slabs, z = slab depth (world units), w = a texel's light-plane area
    vec4 light;   // xyz = the direction the light travels (unit), w = the light's index + 1 (0: no caustic map)
};

// Where p lies in the map: texel coordinates with texel centres at integers (x, y) and the slab (z, unrounded).
NLBT_FN vec3 caustic_coord(CausticView v, vec3 p) {
    const vec4 c = v.matrix * vec4(p.x, p.y, p.z, 1.0f);
    return vec3((c.x * 0.5f + 0.5f) * v.params.x - 0.5f, (c.y * 0.5f + 0.5f) * v.params.x - 0.5f, c.z);
}

// The element of texel (x, y) in slab s, or -1 outside the map.
NLBT_FN int caustic_index(CausticView v, int x, int y, int s) {
    const int side = int(v.params.x), slabs = int(v.params.y);
    if (x < 0 || y < 0 || x >= side || y >= side || s < 0 || s >= slabs) return -1;
    return (s * side + y) * side + x;
}

// The four texels a point splats into or gathers from, and their bilinear weights (x + y * 2 → corner).
struct CausticCorners {
    ivec4 x, y;
    vec4 w;
};

NLBT_FN CausticCorners caustic_corners(vec3 c) {
    const float fx = floor(c.x), fy = floor(c.y);
    const float ax = c.x - fx, ay = c.y - fy;
    CausticCorners k;
    const int x0 = int(fx), y0 = int(fy);
    k.x = ivec4(x0, x0 + 1, x0, x0 + 1);
    k.y = ivec4(y0, y0, y0 + 1, y0 + 1);
    k.w = vec4((1.0f - ax) * (1.0f - ay), ax * (1.0f - ay), (1.0f - ax) * ay, ax * ay);
    return k;
}

NLBT_FN int caustic_slab(vec3 c) {
    return int(floor(c.z));
}

// What a point splats into (slab `s` of its corners, ds = 0) or gathers from (ds = -1, 0, 1): the four elements of
// slab caustic_slab + ds (-1 outside the map) and their weights.
struct CausticTaps {
    ivec4 index;
    vec4 weight;
};

NLBT_FN CausticTaps caustic_taps(CausticView v, vec3 p, int ds) {
    const vec3 c = caustic_coord(v, p);
    const CausticCorners k = caustic_corners(c);
    const int s = caustic_slab(c) + ds;
    CausticTaps t;
    t.weight = k.w;
    t.index = ivec4(caustic_index(v, k.x.x, k.y.x, s), caustic_index(v, k.x.y, k.y.y, s),
                    caustic_index(v, k.x.z, k.y.z, s), caustic_index(v, k.x.w, k.y.w, s));
    return t;
}

NLBT_GLSL_NAMESPACE_END

#endif
