// The built-in scenes by the names the tool and the viewer take: teapot (Fig. 1), fig7 (a bump-mapped mirror sphere),
// fig8a (two mirror teapots), fig8b (a glass sphere), fig9a-d (the lake's four views).
#pragma once

#include "scenes/dynamic_scene.hpp"

#include "core/error.hpp"

#include <string>

namespace nlbt::samples {

// The names, for messages.
inline constexpr const char* kBuiltInSceneNames = "teapot, fig7, fig8a, fig8b, fig9a, fig9b, fig9c or fig9d";

// An unknown name is an InvalidInput error listing the known ones.
Result<MirrorTeapotScene> build_named_scene(const std::string& name, const TeapotSceneOptions& options = {});

}  // namespace nlbt::samples
