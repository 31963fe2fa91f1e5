// World-space triangles of a frame's draws, per LOD level, for the beam passes and the atlas shading.
#include "render/frame_geometry.hpp"

#include <algorithm>

namespace nlbt {

FrameGeometry::FrameGeometry(const Scene& scene, const SceneFrame& frame, std::vector<const LodChain*> chains,
                             BeamBatch& batch, std::vector<glsl::ShadeTriangle>& shade)
    : scene_(scene), frame_(frame), chains_(std::move(chains)), batch_(batch), shade_(shade) {
    ranges_.resize(frame.draws.size());
    size_t total = 0;
    for (const DrawItem& d : frame.draws)
        total += scene.meshes[size_t(d.mesh)].primitives[size_t(d.primitive)].triangle_count();
    batch_.triangles.reserve(batch_.triangles.size() + 3 * total);
    shade_.reserve(shade_.size() + total);
    for (size_t i = 0; i < frame.draws.size(); ++i) range(i, 0);
}

FrameGeometry::Range FrameGeometry::range(size_t d, int level) {
    const LodChain* c = chain(d);
    const int levels = c ? int(c->levels.size()) : 1;
    level = std::clamp(level, 0, levels - 1);
    std::vector<Range>& r = ranges_[d];
    if (r.size() < size_t(levels)) r.resize(size_t(levels));
    if (r[size_t(level)].end == 0) {
        const Primitive& p = scene_.meshes[size_t(frame_.draws[d].mesh)].primitives[size_t(frame_.draws[d].primitive)];
        r[size_t(level)] = emit(d, level == 0 ? p.indices : c->levels[size_t(level)].indices);
    }
    return r[size_t(level)];
}

FrameGeometry::Range FrameGeometry::emit(size_t i, const std::vector<uint32_t>& indices) {
    const DrawItem& d = frame_.draws[i];
    const Primitive& p = scene_.meshes[size_t(d.mesh)].primitives[size_t(d.primitive)];
    const uint32_t material = p.material < 0 ? uint32_t(scene_.materials.size()) : uint32_t(p.material);
    // Single-sided surfaces are seen from their front only, in reflections too (the reference culls alike);
    // refractors from both sides (rays inside meet their far side from within).
    const Material& mat = scene_.material(p.material);
    const bool both = mat.double_sided || mat.kind() == SurfaceKind::Refractor;
    const float sides = both ? 1.0f : (d.mirrored ? -2.0f : -1.0f);
    Range out;
    out.first = uint32_t(shade_.size());
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        glsl::ShadeTriangle tri{};
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = indices[t + size_t(k)];
            const glm::vec4 w = d.world * glm::vec4(p.positions[v], 1.0f);
            batch_.triangles.push_back(glm::vec4(glm::vec3(w), k == 0 ? sides : 1.0f));
            tri.p[k] = glm::vec4(glm::vec3(w), 1.0f);
            const glm::vec3 n = v < p.normals.size() ? d.normal_matrix * p.normals[v] : glm::vec3(0.0f);
            tri.n[k] = glm::vec4(n, 0.0f);
        }
        auto uv = [&](size_t k) {
            const uint32_t v = indices[t + k];
            return v < p.texcoords.size() ? p.texcoords[v] : glm::vec2(0.0f);
        };
        tri.uv01 = glm::vec4(uv(0), uv(1));
        tri.uv2 = glm::vec4(uv(2), 0.0f, 0.0f);
        tri.info = glm::uvec4(material, uint32_t(i), d.mirrored ? 1u : 0u, uint32_t(t / 3));
        // Without vertex normals: the flat normal (the winding's side).
        if (p.normals.empty()) {
            const glm::vec3 fn = glm::cross(glm::vec3(tri.p[1] - tri.p[0]), glm::vec3(tri.p[2] - tri.p[0]));
            for (int k = 0; k < 3; ++k) tri.n[k] = glm::vec4(fn, 0.0f);
        }
        batch_.triangle_ids.push_back(uint32_t(shade_.size()));
        shade_.push_back(tri);
    }
    out.end = uint32_t(shade_.size());  // end 0 (nothing emitted before, nothing now): asked again, emits nothing
    return out;
}

}  // namespace nlbt
