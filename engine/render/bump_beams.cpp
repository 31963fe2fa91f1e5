// Whole and split beams of normal-mapped mirrors.
#include "render/bump_beams.hpp"

#include "scene/normal_map.hpp"
#include "shared/beam_prepare.glsl"

#include <algorithm>
#include <cmath>

namespace nlbt {
namespace {

// Everything the direction pass interpolates, at barycentric ω of tree beam tb's base.
struct SurfacePoint {
    glm::vec3 position{0.0f}, dir{0.0f}, normal{0.0f};
    glm::vec4 tangent{0.0f};
    glm::vec2 uv{0.0f};
};

struct Corners {
    glm::vec3 normal[3];
    glm::vec4 tangent[3];
    glm::vec2 uv[3];
};

Corners corners_of(const TreeBeam& tb, const BumpSurface& s) {
    Corners c;
    const size_t t = size_t(tb.bt_triangle);
    for (int k = 0; k < 3; ++k) {
        const uint32_t v = s.bt->indices[3 * t + size_t(k)];
        c.normal[k] = glm::normalize(s.draw->normal_matrix * s.bt->normals[v]);
        c.tangent[k] = world_tangent(s.draw->world, s.draw->mirrored, s.bump->corner_tangent[3 * t + size_t(k)]);
        c.uv[k] = s.bump->corner_uv[3 * t + size_t(k)];
    }
    return c;
}

SurfacePoint point_at(const TreeBeam& tb, const Corners& c, glm::vec3 w) {
    SurfacePoint p;
    for (int k = 0; k < 3; ++k) {
        p.position += w[k] * glm::vec3(tb.info.base[k]);
        p.dir += w[k] * glm::vec3(tb.info.dirs[k]);
        p.normal += w[k] * c.normal[k];
        p.tangent += w[k] * c.tangent[k];
        p.uv += w[k] * c.uv[k];
    }
    p.normal = glm::normalize(p.normal);
    p.tangent.w = c.tangent[0].w;  // one handedness per triangle: its first corner's (the direction pass's rule)
    return p;
}

glsl::BumpBeam record(const glsl::BeamRegion& region, const glsl::BeamInfo& info, const SurfacePoint (&p)[3],
                      float scale, glm::vec3 axis, uint32_t index) {
    glsl::BumpBeam b{};
    b.p12 = region.p12;
    b.p3 = glm::vec4(region.p3.x, region.p3.y, scale, 0.0f);
    for (int k = 0; k < 3; ++k) {
        b.dirs[k] = glm::vec4(glm::vec3(info.dirs[k]), 0.0f);
        b.normals[k] = glm::vec4(p[k].normal, 0.0f);
        b.tangents[k] = p[k].tangent;
    }
    b.uv01 = glm::vec4(p[0].uv, p[1].uv);
    b.uv2 = glm::vec4(p[2].uv, 0.0f, 0.0f);
    b.axis = glm::vec4(axis, float(index));
    return b;
}

}  // namespace

glsl::BumpBeam whole_bump_record(const TreeBeam& tb, const glsl::BeamRegion& region, const BumpSurface& surface,
                                 uint32_t index) {
    const Corners c = corners_of(tb, surface);
    const SurfacePoint p[3] = {point_at(tb, c, {1, 0, 0}), point_at(tb, c, {0, 1, 0}), point_at(tb, c, {0, 0, 1})};
    return record(region, tb.info, p, surface.scale, glm::vec3(0.0f, 0.0f, 1.0f), index);
}

int bump_split_level(const BtBump& bump, size_t triangle, float target_radians, int leg_texels) {
    int level = 0;
    while (level + 1 < BtBump::kSplitLevels && leg_texels / BtBump::split_k(level + 1) >= 4 &&
           2.0f * bump.level_beta[triangle * BtBump::kSplitLevels + size_t(level)] > target_radians)
        ++level;
    return level;
}

void append_sub_beams(const TreeBeam& tb, const glsl::BeamRegion& region, const BumpSurface& surface, int level,
                      uint32_t first_index, SubBeams& out) {
    const Corners c = corners_of(tb, surface);
    const int k = BtBump::split_k(level);
    const glm::vec2 r[3] = {{region.p12.x, region.p12.y}, {region.p12.z, region.p12.w}, {region.p3.x, region.p3.y}};
    for (int sub = 0; sub < k * k; ++sub) {
        glm::vec3 w[3];
        split_corners(k, sub, w);
        const glm::vec4 cone = surface.bump->cone(size_t(tb.bt_triangle), level, sub);
        const glm::vec3 axis(cone);
        SurfacePoint p[3];
        glsl::Beam beam{};
        glsl::BeamRegion sr{};
        for (int q = 0; q < 3; ++q) {
            p[q] = point_at(tb, c, w[q]);
            // The C0 ray reflected about the cone axis's normal instead of the smooth one: the field the sub-beam's
            // rays stay within 2β of (shared/bump.glsl, bump_reflect).
            const glm::vec3 na = glsl::bump_perturb_normal(p[q].normal, p[q].tangent, axis);
            beam.base[q] = glm::vec4(p[q].position, 1.0f);
            beam.dirs[q] = glm::vec4(glsl::bump_reflect(p[q].dir, p[q].normal, na), 0.0f);
            beam.normals[q] = glm::vec4(p[q].normal, 0.0f);
        }
        const glm::vec2 a = w[0].x * r[0] + w[0].y * r[1] + w[0].z * r[2];
        const glm::vec2 b = w[1].x * r[0] + w[1].y * r[1] + w[1].z * r[2];
        const glm::vec2 d = w[2].x * r[0] + w[2].y * r[1] + w[2].z * r[2];
        sr.p12 = glm::vec4(a, b);
        sr.p3 = glm::vec4(d, 0.0f, 0.0f);
        // δ: twice the cone's half-angle, and a margin for the float arithmetic of the two frames.
        beam.bump = glm::vec4(std::min(2.0f * cone.w + 2e-4f, 3.14159265f), 0.0f, 0.0f, 0.0f);
        beam.kind = glm::uvec4(NLBT_BEAM_BUMP, NLBT_BEAM_MAPPED, 0u, 0u);
        const glsl::BeamInfo info = glsl::beam_prepare(beam);
        const uint32_t index = first_index + uint32_t(sub);
        out.beams.push_back(info);
        out.regions.push_back(sr);
        out.records.push_back(record(sr, info, p, surface.scale, axis, index));
    }
}

}  // namespace nlbt
