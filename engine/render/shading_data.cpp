// Conversions shared by the GPU eye pass and the Embree reference, so both shade from the same numbers.
#include "render/shading_data.hpp"

#include "shared/environment.glsl"
#include "shared/shading.glsl"

#include <algorithm>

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
