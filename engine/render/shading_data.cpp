// Conversions shared by the GPU eye pass and the Embree reference, so both shade from the same numbers.
#include "render/shading_data.hpp"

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

uint32_t surface_kind_code(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Diffuse: return NLBT_KIND_DIFFUSE;
        case SurfaceKind::Unlit: return NLBT_KIND_UNLIT;
        case SurfaceKind::Mirror: return NLBT_KIND_MIRROR;
        case SurfaceKind::Refractor: return NLBT_KIND_REFRACTOR;
    }
    return NLBT_KIND_DIFFUSE;
}

}  // namespace nlbt
