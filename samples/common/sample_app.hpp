// The frame loop every sample program of the paper's effects shares: options, the scene posed frame by frame, the
// beam renderer on Vulkan or OpenGL, optionally the Embree reference with the same rules, error figures, files.
#pragma once

#include "scenes/dynamic_scene.hpp"

#include "render/beam_renderer.hpp"

#include <functional>

namespace nlbt::samples {

struct SampleProgram {
    const char* name;         // program name: messages, the default output folder out/NAME
    const char* description;  // the usage text's paragraph about the scene
    // Builds the scene posed at t = 0; update_mirror_teapot_scene poses it later.
    std::function<MirrorTeapotScene(const TeapotSceneOptions&)> build;
    // Adjusts the scale's beam-renderer defaults (before the command line's options apply); may be empty.
    std::function<void(BeamOptions&)> beam_defaults;
    // The scene has a bump-mapped mirror: --bump-angle and --bump-frequency set TeapotSceneOptions::bump.
    bool bump_options = false;
    // The scene has several of the paper's views: --view a|b sets TeapotSceneOptions::view.
    bool view_option = false;
};

// Parses argv (the usage text with --help), runs the frames, returns the exit code: 0 success, 1 runtime failure,
// 2 bad arguments.
int sample_main(const SampleProgram& program, int argc, char** argv);

}  // namespace nlbt::samples
