// Conversions shared by the GPU eye pass and the Embree reference, so both shade from the same numbers.
#include "render/shading_data.hpp"

#include "shared/environment.glsl"
#include "shared/shading.glsl"

#include <algorithm>
#include <cmath>
#include <vector>

namespace nlbt {

glsl::ShadingLight to_shading_light(const WorldLight& light) {
    glsl::ShadingLight s{};
    float type = float(NLBT_LIGHT_POINT);
    if (light.type == LightType::Directional) type = float(NLBT_LIGHT_DIRECTIONAL);
    if (light.type == LightType::Spot) type = float(NLBT_LIGHT_SPOT);
    s.position_type = glm::vec4(light.position, type);
    s.direction_range = glm::vec4(light.direction, light.range);
    s.color_intensity = glm::vec4(light.color, light.intensity);
    s.cone = glm::vec4(light.inner_cone_cos, light.outer_cone_cos, 0.0f, 0.0f);
    return s;
}

glsl::FrameData make_frame_data(const SceneFrame& frame, float aspect) {
    glsl::FrameData fd{};
    fd.view_projection = frame.camera.projection(aspect) * frame.camera.view();
    fd.inverse_view_projection = glm::inverse(fd.view_projection);
    fd.camera_position = frame.camera.world[3];
    fd.ambient = glm::vec4(glm::vec3(NLBT_AMBIENT), 0.0f);
    const size_t nl = std::min<size_t>(frame.lights.size(), NLBT_MAX_LIGHTS);
    fd.counts = glm::uvec4(uint32_t(nl),
                           frame.environment == Environment::Sky   ? NLBT_ENV_SKY
                           : frame.environment == Environment::Map ? NLBT_ENV_MAP
                                                                   : NLBT_ENV_BLACK,
                           0, 0);
    for (size_t i = 0; i < nl; ++i) fd.lights[i] = to_shading_light(frame.lights[i]);
    return fd;
}

int first_directional_light(const SceneFrame& frame) {
    for (size_t i = 0; i < frame.lights.size() && i < NLBT_MAX_LIGHTS; ++i)
        if (frame.lights[i].type == LightType::Directional) return int(i);
    return -1;
}

namespace {
// A unit light direction's frame: u and v across it, w = the direction itself.
void light_frame(glm::vec3 w, glm::vec3& u, glm::vec3& v) {
    const glm::vec3 helper = std::abs(w.y) < 0.9f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
    u = glm::normalize(glm::cross(helper, w));
    v = glm::cross(w, u);
}

// The boxes' corners in the light's frame (u, v, w): their bounds in lo, hi (lo.x > hi.x: no box).
void bounds_in_light_frame(glm::vec3 u, glm::vec3 v, glm::vec3 w, std::span<const Aabb> boxes, glm::vec3& lo,
                           glm::vec3& hi) {
    lo = glm::vec3(INFINITY);
    hi = glm::vec3(-INFINITY);
    for (const Aabb& b : boxes) {
        if (b.empty()) continue;
        for (int c = 0; c < 8; ++c) {
            const glm::vec3 p = b.corner(c);
            const glm::vec3 q(glm::dot(p, u), glm::dot(p, v), glm::dot(p, w));
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
    }
}
}  // namespace

ShadowView fit_shadow_view(const SceneFrame& frame, int size) {
    ShadowView v;
    v.light = first_directional_light(frame);
    if (v.light < 0 || size <= 0) return ShadowView{};
    // The light's frame: w along its travel, u and v across.
    const glm::vec3 w = glm::normalize(frame.lights[size_t(v.light)].direction);
    glm::vec3 u, vv;
    light_frame(w, u, vv);
    std::vector<Aabb> boxes;
    boxes.reserve(frame.draws.size());
    for (const DrawItem& d : frame.draws) boxes.push_back(d.world_bounds);
    glm::vec3 lo, hi;
    bounds_in_light_frame(u, vv, w, boxes, lo, hi);
    if (!(lo.x <= hi.x)) return ShadowView{};
    // Square texels, a margin of two texels, depth 0 on the light's side.
    const float side = std::max({hi.x - lo.x, hi.y - lo.y, 1e-3f});
    const glm::vec2 centre(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y));
    v.size = size;
    v.texel = side / float(size - 4);
    const float half = 0.5f * side + 2.0f * v.texel;
    const float z0 = lo.z - 2.0f * v.texel, z1 = hi.z + 2.0f * v.texel;
    v.depth_range = z1 - z0;
    glm::mat4 m(0.0f);  // rows: clip x, y, z, w
    const glm::vec4 rx(u / half, -centre.x / half), ry(vv / half, -centre.y / half),
        rz(w / v.depth_range, -z0 / v.depth_range), rw(0.0f, 0.0f, 0.0f, 1.0f);
    m = glm::transpose(glm::mat4(rx, ry, rz, rw));
    v.matrix = m;
    return v;
}

glsl::CausticView fit_caustic_view(const SceneFrame& frame, int light, std::span<const Aabb> interfaces, int side,
                                   int slabs) {
    glsl::CausticView view{};
    view.matrix = glm::mat4(1.0f);
    if (light < 0 || size_t(light) >= frame.lights.size() ||
        frame.lights[size_t(light)].type != LightType::Directional || side < 2 || slabs < 1)
        return view;
    const glm::vec3 w = glm::normalize(frame.lights[size_t(light)].direction);
    glm::vec3 u, v;
    light_frame(w, u, v);
    glm::vec3 lo, hi;
    bounds_in_light_frame(u, v, w, interfaces, lo, hi);
    if (!(lo.x <= hi.x)) return view;
    const float extent = std::max({hi.x - lo.x, hi.y - lo.y, 1e-3f});
    // Widened by an eighth on every side: refraction moves light sideways on its way down.
    const float texel = 1.25f * extent / float(side);
    const float half = 0.5f * float(side) * texel;
    const glm::vec2 centre(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y));
    // Slabs 1/64 of the window deep, as many as reach from the interfaces' top past their bottom by a quarter of the
    // window (what lies further below is out of the map), at most `slabs`.
    const float slab = 2.0f * half / 64.0f;
    slabs = std::min(slabs, int(std::ceil((hi.z - lo.z + 0.5f * half) / slab)) + 1);
    const glm::vec4 rx(u / half, -centre.x / half), ry(v / half, -centre.y / half), rz(w / slab, -lo.z / slab),
        rw(0.0f, 0.0f, 0.0f, 1.0f);
    view.matrix = glm::transpose(glm::mat4(rx, ry, rz, rw));
    view.params = glm::vec4(float(side), float(slabs), slab, texel * texel);
    view.light = glm::vec4(w, float(light + 1));
    return view;
}

void set_shadow(glsl::FrameData& fd, const ShadowView& view) {
    fd.shadow_matrix = view.matrix;
    fd.shadow = glm::vec4(float(view.light + 1), view.texel, float(view.size), view.depth_range);
}

uint32_t surface_kind_code(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Diffuse: return NLBT_KIND_DIFFUSE;
        case SurfaceKind::Unlit: return NLBT_KIND_UNLIT;
        case SurfaceKind::Mirror: return NLBT_KIND_MIRROR;
        case SurfaceKind::Refractor: return NLBT_KIND_REFRACTOR;
    }
    return NLBT_KIND_DIFFUSE;
}

gpu::SamplerDesc sampler_desc_of(const SceneTexture& texture) {
    const auto address = [](WrapMode mode) {
        switch (mode) {
            case WrapMode::Repeat: return gpu::AddressMode::Repeat;
            case WrapMode::ClampToEdge: return gpu::AddressMode::ClampToEdge;
            case WrapMode::MirroredRepeat: return gpu::AddressMode::MirroredRepeat;
        }
        return gpu::AddressMode::Repeat;
    };
    const gpu::Filter filter = texture.mag == FilterMode::Nearest ? gpu::Filter::Nearest : gpu::Filter::Linear;
    return {filter, filter, address(texture.wrap_s), address(texture.wrap_t)};
}

}  // namespace nlbt
