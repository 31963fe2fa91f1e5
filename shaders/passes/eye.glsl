// Eye pass shading: the shared model of shared/shading.glsl. Compiled in two variants (EyePass): with
// NLBT_LIGHT_MAPS for frames that have a shadow or caustic map, without for the rest (passes/diffuse_light.glsl).
#include "shared/bindings.h"
#include "shared/frame_data.h"
#include "shared/shading.glsl"

layout(std140, NLBT_SET_BINDING(NLBT_SLOT_FRAME)) uniform Frame { FrameData frame; };
layout(NLBT_SET_BINDING(NLBT_SLOT_EYE_SHADOW_MAP)) uniform sampler2D shadow_map;
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_EYE_CAUSTICS)) readonly buffer Caustics { uint caustic_map[]; };
#include "passes/caustic_lookup.glsl"
#include "passes/shadow_lookup.glsl"
#include "passes/diffuse_light.glsl"
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_DRAWS)) readonly buffer Draws { DrawData draws[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_MATERIALS)) readonly buffer Materials { MaterialData materials[]; };
layout(NLBT_SET_BINDING(NLBT_SLOT_BASE_COLOR)) uniform sampler2D base_color_texture;

NLBT_PUSH_CONSTANTS Push { uvec4 draw; } push;

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
    const MaterialData m = materials[draws[push.draw.x].info.x];
    vec4 base = m.base_color;
    if (m.flags.y != 0u) base *= texture(base_color_texture, v_uv);
    const uint kind = m.flags.x;
    vec3 color;
    if (kind == NLBT_KIND_UNLIT) {
        color = base.rgb;
    } else if (kind == NLBT_KIND_MIRROR || kind == NLBT_KIND_REFRACTOR) {
        color = placeholder_color(kind);
    } else {
        vec3 n = normalize(v_normal);
        // Only double-sided materials are seen from behind; a mirroring transform flips the winding.
        const bool front = gl_FrontFacing != (push.draw.y != 0u);
        if (!front) n = -n;
        color = diffuse_light(base.rgb, n, v_world);
    }
    out_color = vec4(color, 1.0);
}
