// Base colour texture lookups done the way Vulkan and GL sample level 0 of an sRGB texture.
#include "reference/reference_renderer.hpp"

#include "scene/normal_map.hpp"

namespace nlbt::reference {

glm::vec4 sample_base_color(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv) {
    return sample_texture(image, texture, uv, true);
}

}  // namespace nlbt::reference
