#version 450
#extension GL_GOOGLE_include_directive : require
// Beam pass, vertex stage fed by one enclosing triangle per pair, in atlas pixels (BoundSource::CpuTriangle):
// three vertices a pair instead of the fan's 21, and only for pairs that some ray may hit, for rasterizers whose
// vertex stage costs more than fragments.
#include "shared/bindings.h"
#include "shared/beam_pass.h"

// Per kept pair three vec4 (engine/beam/cpu_bounds.hpp, CpuBounds::kTriangleVec4s): corners 0 and 1, corner 2
// and the scene triangle, the polygon's pixel box.
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_POLYS)) readonly buffer Enclosing { vec4 enclosing[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLES)) readonly buffer Triangles { vec4 corners[]; };
layout(std430, NLBT_SET_BINDING(NLBT_SLOT_BEAM_TRIANGLE_IDS)) readonly buffer TriangleIds { uint triangle_ids[]; };

NLBT_PUSH_CONSTANTS Push { BeamPush p; } push;

// The scene triangle and its id as flat outputs (beam_fragment.glsl, NLBT_BEAM_FLAT_TRIANGLE): read once per
// vertex here rather than by every fragment lane, where a software rasterizer gathers them lane by lane.
layout(location = 0) flat out uint v_id;
layout(location = 1) flat out vec4 v_q[3];
layout(location = 4) flat out vec4 v_box;  // the polygon's pixel box (lo.xy, hi.xy), grown by the margin

void main() {
    const uint vid = uint(NLBT_VERTEX_INDEX);
    const uint pair = push.p.select.z + vid / 3u, corner = vid % 3u;
    const vec4 e0 = enclosing[3u * pair], e1 = enclosing[3u * pair + 1u];
    v_box = enclosing[3u * pair + 2u];
    const uint tri = floatBitsToUint(e1.z);
    v_id = triangle_ids[tri];
    for (uint k = 0u; k < 3u; ++k) v_q[k] = corners[3u * tri + k];
    const vec2 px = corner == 0u ? e0.xy : corner == 1u ? e0.zw : e1.xy;
    // Pixels → clip space over the whole atlas (NDC y = -1 is row 0, the top).
    gl_Position = vec4(px * push.p.raster.zw - 1.0, 0.5, 1.0);
    if ((push.p.select.w & NLBT_BEAM_DRAW_NO_RASTER) != 0u) gl_Position.x += 8.0;
}
