// build_named_scene: the one table from a scene's name to its builder.
#include "scenes/built_in.hpp"

#include "scenes/bump_mirror.hpp"
#include "scenes/glass_sphere.hpp"
#include "scenes/lake.hpp"
#include "scenes/two_teapots.hpp"

namespace nlbt::samples {

Result<MirrorTeapotScene> build_named_scene(const std::string& name, const TeapotSceneOptions& options) {
    if (name == "teapot") return build_mirror_teapot_scene(options);
    if (name == "fig8a") return build_two_teapots_scene(options);
    if (name == "fig8b") return build_glass_sphere_scene(options);
    if (name == "fig7") return build_bump_mirror_scene(options);
    if (name == "fig9a" || name == "fig9b" || name == "fig9c" || name == "fig9d") {
        TeapotSceneOptions lake = options;
        lake.view = name.back();
        return build_lake_scene(lake);
    }
    return Error::invalid("--scene " + name + ": unknown scene (expected " + std::string(kBuiltInSceneNames) + ")");
}

}  // namespace nlbt::samples
