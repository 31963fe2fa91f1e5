// nlbt: the command-line tool — render a glTF scene with a GPU backend or the Embree reference, compare images.
#include "args.hpp"
#include "beam_case_file.hpp"
#include "beam_commands.hpp"
#include "beam_options.hpp"
#include "beam_stats_json.hpp"
#include "bench_command.hpp"
#ifdef NLBT_HAVE_VIEWER
#include "viewer.hpp"
#endif
#include "render_job.hpp"

#include <nlbt/gltf.hpp>
#include "core/image.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

using namespace nlbt;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitInput = 2;

int fail(const Error& error) {
    const Error e = cli::with_flag_names(error);
    std::cerr << "nlbt: error: " << e.message << "\n";
    return e.kind == ErrorKind::InvalidInput ? kExitInput : kExitRuntime;
}

const char* kMainHelp =
    "nlbt — nonlinear beam tracing on a GPU (Liu, Wei, Yang, Ma, Xu, Guo, Wu 2011): render glTF 2.0 scenes on OpenGL, "
    "Vulkan or Embree.\n"
    "\n"
    "usage: nlbt COMMAND [ARGS]\n"
    "\n"
    "commands:\n"
    "  render   render a glTF scene to a PNG\n"
    "  view     look at a glTF or built-in scene in a window, beam traced every frame\n"
    "  compare  compare two PNG images (PSNR, largest difference, fraction of differing pixels)\n"
    "  bench    time frames of a glTF scene or of the mirror teapot (every bounding mode); prints JSON\n"
    "  beam-case   render one beam case per bounding mode: coverage, overdraw, missed pixels (JSON)\n"
    "  overdraw    the paper's Fig. 5 overdraw sweeps (size, distance), as JSON and a plot\n"
    "\n"
    "Run `nlbt COMMAND --help` for a command's options. Exit codes: 0 success, 1 runtime failure\n"
    "(no driver, out of memory, cannot write), 2 bad input (file, scene or arguments).\n";

const std::string kRenderHelp =
    std::string(
        "usage: nlbt render SCENE.gltf|SCENE.glb --backend vulkan|gl|embree --out OUT.png [options]\n"
        "\n"
        "Renders the scene from its first camera (or a default camera framing the scene, said on stderr).\n"
        "On vulkan and gl a scene with mirrors (metallic 1, roughness 0) is beam traced to --max-depth levels; the\n"
        "options below tune it (and are checked on every backend). --max-depth is Embree's depth too, and a path\n"
        "beyond it shows the surface's base colour in every renderer (--placeholders: magenta instead).\n"
        "  --backend NAME     vulkan or gl (GPU rasterization), embree (the CPU ray-traced reference)\n"
        "  --width W          image width in pixels (default 512, 1..16384)\n"
        "  --height H         image height in pixels (default 512, 1..16384)\n"
        "  --out OUT.png      the image, sRGB-encoded, top row first; written only when the render succeeds\n"
        "  --time SECONDS     when to sample the scene's animations (default 0)\n"

        "  --stats STATS.json timings and counts of the render\n"
        "  --environment black|sky|FILE\n"
        "                     what rays that leave the scene see, in every renderer: black (the default), a\n"
        "                     procedural sky, or an equirectangular image (.hdr linear; .png, .jpg sRGB)\n"
        "  --validation       Vulkan validation layer / GL debug output; messages go to stderr\n") +
    cli::kBeamOptionsHelp;

const char* kCompareHelp =
    "usage: nlbt compare A.png B.png [--diff DIFF.png] [--threshold T]\n"
    "\n"
    "Prints the PSNR over RGB, the largest per-channel difference (in 1/255) and the fraction of pixels whose\n"
    "largest channel difference exceeds T/255 (default T = 2). --diff writes a difference image (brightness ×8,\n"
    "red where above T). --json prints one JSON object instead of text.\n";

int cmd_render(const std::vector<std::string>& argv) {
    std::set<std::string> value_options = {"--backend", "--width", "--height",     "--out",
                                           "--time",    "--stats", "--environment"};
    value_options.insert(cli::beam_option_names().begin(), cli::beam_option_names().end());
    auto parsed = cli::parse_args(argv, value_options, {"--help", "--validation", "--placeholders", "--fresnel"});
    if (!parsed) return fail(parsed.error());
    const cli::Args& args = *parsed;
    if (args.has("--help")) {
        std::cout << kRenderHelp;
        return kExitOk;
    }
    if (args.positional.size() != 1) return fail(Error::invalid("render needs exactly one scene file (see --help)"));
    auto backend = args.get("--backend");
    if (!backend) return fail(Error::invalid("render needs --backend vulkan|gl|embree"));
    auto renderer = cli::parse_renderer(*backend);
    if (!renderer) return fail(renderer.error());
    auto out = args.get("--out");
    if (!out) return fail(Error::invalid("render needs --out OUT.png"));
    auto width = args.get_int("--width", 512, 1, 16384);
    if (!width) return fail(width.error());
    auto height = args.get_int("--height", 512, 1, 16384);
    if (!height) return fail(height.error());
    auto time = args.get_double("--time", 0.0, -1e6, 1e6);
    if (!time) return fail(time.error());
    auto beam = cli::parse_beam_options(args);
    if (!beam) return fail(beam.error());
    auto environment = cli::parse_environment(args, Environment::Black);  // checked before the file is read
    if (!environment) return fail(environment.error());

    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> warnings;
    LoadOptions load_options;
    load_options.warnings = &warnings;
    auto scene = load_gltf(args.positional[0], load_options);
    for (const auto& w : warnings) std::cerr << "nlbt: warning: " << w << "\n";
    if (!scene) return fail(scene.error());
    if (args.get("--environment")) environment->apply(*scene);
    const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    cli::RenderRequest request;
    request.renderer = *renderer;
    request.width = *width;
    request.height = *height;
    request.time = float(*time);
    request.max_depth = beam->max_depth;
    request.beam = *beam;
    request.validation = args.has("--validation");
    request.on_message = [](gpu::MessageSeverity, const std::string& m) { std::cerr << "nlbt: driver: " << m << "\n"; };
    auto result = cli::render_scene(*scene, request);
    if (!result) return fail(result.error());
    if (result->default_camera)
        std::cerr << "nlbt: note: " << args.positional[0]
                  << " has no camera; using a default camera framing the scene\n";
    if (result->default_lights)
        std::cerr << "nlbt: note: " << args.positional[0] << " has no lights; using a default directional light\n";
    if (result->beam_rendered)
        for (const std::string& note : cli::bt_mesh_notes(*scene, result->beam_stats.bt_meshes, *beam))
            std::cerr << "nlbt: note: " << note << "\n";

    if (auto st = write_png(*out, encode_srgb(result->image)); !st) return fail(st.error());
    if (auto stats_path = args.get("--stats")) {
        nlohmann::json j;
        j["backend"] = cli::renderer_name(*renderer);
        j["device"] = result->device;
        j["width"] = *width;
        j["height"] = *height;
        j["time"] = *time;
        j["draws"] = result->draws;
        j["triangles"] = result->triangles;
        j["default_camera"] = result->default_camera;
        j["ms"] = {{"load", load_ms},
                   {"setup", result->setup_ms},
                   {"render", result->render_ms},
                   {"readback", result->readback_ms}};
        if (result->beam_rendered) {
            const BeamFrameStats& b = result->beam_stats;
            j["beam"] = cli::beam_stats_json(b);
            j["beam"]["param"] = cli::parameterization_name(beam->parameterization);
            j["beam"]["bounding"] = cli::bound_mode_name(unsigned(beam->bounding));
            j["beam"]["bt_triangles"] = cli::bt_triangles_json(*beam);
            j["beam"]["atlas"] = beam->atlas_size;
            j["beam"]["max_depth"] = beam->max_depth;
        }
        if (auto st = write_text_file(*stats_path, j.dump(2) + "\n"); !st) return fail(st.error());
    }
    return kExitOk;
}

int cmd_compare(const std::vector<std::string>& argv) {
    auto parsed = cli::parse_args(argv, {"--diff", "--threshold"}, {"--help", "--json"});
    if (!parsed) return fail(parsed.error());
    const cli::Args& args = *parsed;
    if (args.has("--help")) {
        std::cout << kCompareHelp;
        return kExitOk;
    }
    if (args.positional.size() != 2) return fail(Error::invalid("compare needs two PNG files (see --help)"));
    auto threshold = args.get_int("--threshold", 2, 0, 255);
    if (!threshold) return fail(threshold.error());
    auto a = read_png(args.positional[0]);
    if (!a) return fail(a.error());
    auto b = read_png(args.positional[1]);
    if (!b) return fail(b.error());
    auto d = compare_checked(*a, *b, *threshold);
    if (!d) return fail(Error::invalid(args.positional[0] + " and " + args.positional[1] + ": " + d.error().message));
    if (auto diff = args.get("--diff")) {
        if (auto st = write_png(*diff, difference_image(*a, *b, *threshold)); !st) return fail(st.error());
    }
    if (args.has("--json")) {
        nlohmann::json j;
        j["psnr_db"] = std::isinf(d->psnr_db) ? nlohmann::json("inf") : nlohmann::json(d->psnr_db);
        j["max_channel_diff"] = d->max_channel_diff;
        j["fraction_over_threshold"] = d->fraction_over;
        j["threshold"] = d->threshold;
        j["pixels"] = d->pixels;
        std::cout << j.dump() << "\n";
    } else {
        std::printf("PSNR: %s dB\nmax channel difference: %d/255\npixels differing by more than %d/255: %.4f %%\n",
                    std::isinf(d->psnr_db) ? "inf" : std::to_string(d->psnr_db).c_str(), d->max_channel_diff,
                    d->threshold, d->fraction_over * 100.0);
    }
    return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
        std::cout << kMainHelp;
        return args.empty() ? kExitInput : kExitOk;
    }
    const std::string command = args[0];
    args.erase(args.begin());
    try {
        if (command == "render") return cmd_render(args);
        if (command == "compare") return cmd_compare(args);
        if (command == "bench") return cli::cmd_bench(args);
        if (command == "beam-case") return cli::cmd_beam_case(args);
        if (command == "overdraw") return cli::cmd_overdraw(args);
#ifdef NLBT_HAVE_VIEWER
        if (command == "view") return viewer::cmd_view(args);
#else
        if (command == "view")
            return fail(Error::runtime("view: this nlbt was built without the viewer (NLBT_WITH_VIEWER=OFF)"));
#endif
    } catch (const std::bad_alloc&) {
        return fail(Error::runtime("out of memory"));
    }
    return fail(Error::invalid("unknown command '" + command +
                               "' (expected render, view, compare, bench, beam-case or overdraw; see --help)"));
}
