// The beam renderer's options on the command line (--param, --bounding, --bt-triangles, --atlas, --max-beams),
// shared by `nlbt render`, `nlbt bench` and the samples, and the mirror-teapot scene's presets per scale.
#pragma once

#include "args.hpp"

#include <nlbt/scene.hpp>
#include "core/error.hpp"
#include "render/beam_renderer.hpp"

#include <set>
#include <span>
#include <string>
#include <vector>

namespace nlbt::cli {

// The option names parse_beam_options reads (add them to parse_args' value options; --placeholders and --fresnel are
// flags).
const std::set<std::string>& beam_option_names();
// Help lines for those options, indented like the commands' other options.
extern const char* const kBeamOptionsHelp;

Result<Parameterization> parse_parameterization(const std::string& name);  // c0 | s3
const char* parameterization_name(Parameterization p);

// `defaults` overridden by the options given, then checked with validate(BeamOptions): every bad value
// is an InvalidInput error naming the option.
Result<BeamOptions> parse_beam_options(const Args& args, const BeamOptions& defaults = {});

// The library names BeamOptions' fields in its messages ("max_beams 10: ..."); this names the options that set them
// ("--max-beams 10: ..."), wherever a field opens the message or one of its clauses.
Error with_flag_names(Error error);

// --environment black|sky|FILE (shared/environment.glsl): what rays that leave the scene see; `fallback` when absent.
// FILE: an equirectangular image (scene/environment_map.hpp). Errors (InvalidInput, the option named): a name that is
// neither black, sky nor a readable image.
struct EnvironmentChoice {
    Environment kind = Environment::Black;
    ImageF map;  // kind == Environment::Map
    void apply(Scene& scene) const {
        scene.environment = kind;
        scene.environment_map = map;
    }
};
Result<EnvironmentChoice> parse_environment(const Args& args, Environment fallback);
extern const char* const kEnvironmentHelp;

// One line per BT mesh chosen by the error bound that could not meet it (capped by --bt-max), saying the error
// reached and the options to change; none when every bound was met or the counts were given.
std::vector<std::string> bt_mesh_notes(const Scene& scene, std::span<const BtMeshInfo> meshes,
                                       const BeamOptions& options);

// Whether some primitive of the scene has a perfect-mirror or refractor material (the scenes BeamRenderer is for).

// The mirror-teapot scene's sizes and renderer defaults per scale: "small" for tests, "paper" for the
// paper's Fig. 1 (about 78K triangles, about 940 beams, a 2048² atlas, 1280×1024).
struct TeapotPreset {
    bool paper = false;
    int width = 320, height = 240;
    BeamOptions beam;
};
Result<TeapotPreset> teapot_preset(const std::string& scale);  // small | paper

}  // namespace nlbt::cli
