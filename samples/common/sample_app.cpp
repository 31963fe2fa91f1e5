// The shared frame loop of the sample programs (samples/common/sample_app.hpp).
#include "common/sample_app.hpp"

#include "args.hpp"
#include "beam_case_file.hpp"
#include "beam_options.hpp"
#include "beam_stats_json.hpp"
#include "mirror_compare.hpp"
#include "progress.hpp"

#include <nlbt/scene.hpp>
#include "backends.hpp"
#include "core/image.hpp"
#include "render/beam_renderer.hpp"
#include "scene/gltf_writer.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace nlbt::samples {
namespace {

// The program being run (one per process).
const char* g_name = "sample";
std::function<MirrorTeapotScene(const TeapotSceneOptions&)> g_build;
std::function<void(BeamOptions&)> g_beam_defaults;
bool g_bump_options = false;
bool g_view_option = false;

std::string usage(const SampleProgram& p) {
    return std::string("usage: ") + p.name +
           " [--backend vulkan|gl] [--scale small|paper] [--frames N] [--compare]\n"
           "       [--out DIR] [options]\n\n" +
           p.description + "\n" +
           std::string(
               "  --backend NAME     vulkan (default) or gl\n"
               "  --scale S          small (a few thousand triangles, 320x240; default) or paper (the Fig. 1 scene\n"
               "                     at about 78K triangles, 1280x1024, 2000 BT triangles, a 2048 atlas)\n"
               "  --width W, --height H  image size (default: the scale's)\n"
               "  --time T           seconds into the animation of the first frame (default 0)\n"
               "  --butterflies N    butterflies (780 triangles each at the paper scale, 120 at the small one;\n"
               "                     default: the scale's, 24 or 5), the scene size for scaling sweeps\n"
               "  --frames N         N frames at 30 frames a second, one PNG each (default 1); progress on stderr\n"
               "  --in-flight N      then N more frames as a render loop draws them: recorded back to back into\n"
               "                     an offscreen target, no picture read back, a frame's CPU work beside the\n"
               "                     GPU's end of the one before; the stats' \"in_flight\" holds their time per\n"
               "                     frame, from the first's start to the last's end on the GPU (default 0)\n"
               "  --compare          also trace the Embree reference (the renderer's --max-depth and the same "
               "fallback\n"
               "                     beyond it), write GPU | Embree | error map side by side and\n"
               "                     print the share of mirror pixels (mirrors and refractors seen directly)\n"
               "                     within 16/255 and of all pixels within 8/255 (error map: grey = difference\n"
               "                     x8, red = beyond the pixel's tolerance, blue tint = mirror pixels)\n"
               "  --out DIR          output folder (default out/NAME): BACKEND.png (BACKEND_0000.png,\n"
               "                     ... with --frames), BACKEND_embree.png and BACKEND_compare.png with\n"
               "                     --compare, BACKEND_stats.json\n"
               "  --write-gltf FILE  also write the scene, posed at --time, as .gltf or .glb (for nlbt render)\n"
               "  --environment black|sky|FILE\n"
               "                     what rays that leave the scene see: black, a procedural sky (the default),\n"
               "                     or an equirectangular image (.hdr linear; .png, .jpg sRGB)\n"
               "  --validation       Vulkan validation layer / GL debug output\n") +
           (p.bump_options ? "  --bump-angle DEG   the mirror's bumps: the largest tilt of its normals, 0..60 degrees "
                             "(default 8;\n"
                             "                     0: no normal map at all, a smooth mirror)\n"
                             "  --bump-frequency F bumps per unit of its texture coordinates (default 6)\n"
                           : "") +
           (p.view_option ? "  --view a|b|c|d     the paper's view: a (default) low over the water, its reflections of "
                            "the\n"
                            "                     sky, hills and gulls; b looking down through it at the fish and "
                            "the bed;\n"
                            "                     c the whale and the bed, d the bed under the gulls (c and d with "
                            "--shadows on\n"
                            "                     --caustics on: the caustics and the shadows cast through the "
                            "water)\n"
                          : "") +
           cli::kBeamOptionsHelp +
           "Exit codes: 0 success, 1 runtime failure (no driver, cannot write), 2 bad arguments.\n";
}

int fail(const Error& error) {
    const Error e = cli::with_flag_names(error);
    std::cerr << g_name << ": error: " << e.message << "\n";
    return e.kind == ErrorKind::InvalidInput ? 2 : 1;
}

struct SampleOptions {
    gpu::BackendType backend = gpu::BackendType::Vulkan;
    bool paper = false;
    int width = 0, height = 0, frames = 1, in_flight = 0;
    float time = 0.0f;
    int butterflies = -1;  // -1: the scale's
    cli::EnvironmentChoice environment;
    bool compare = false, validation = false;
    std::string out;  // default: out/NAME
    std::string gltf;
    BeamOptions beam;
    BumpField bump = TeapotSceneOptions{}.bump;
    char view = 'a';
};

// Every argument checked before anything is built, so a typo costs nothing.
Result<SampleOptions> parse_options(const std::vector<std::string>& argv, bool* help) {
    std::set<std::string> value_options = {"--backend",     "--scale",       "--width",    "--height",
                                           "--time",        "--frames",      "--out",      "--write-gltf",
                                           "--butterflies", "--environment", "--in-flight"};
    value_options.insert(cli::beam_option_names().begin(), cli::beam_option_names().end());
    if (g_bump_options) value_options.insert({"--bump-angle", "--bump-frequency"});
    if (g_view_option) value_options.insert("--view");
    auto parsed =
        cli::parse_args(argv, value_options, {"--help", "--compare", "--validation", "--placeholders", "--fresnel"});
    if (!parsed) return parsed.error();
    const cli::Args& args = *parsed;
    *help = args.has("--help");
    SampleOptions o;
    o.out = std::string("out/") + g_name;
    if (*help) return o;
    if (!args.positional.empty())
        return Error::invalid("unexpected argument '" + args.positional[0] + "' (see --help)");
    const std::string backend = args.get("--backend").value_or("vulkan");
    if (backend == "vulkan")
        o.backend = gpu::BackendType::Vulkan;
    else if (backend == "gl" || backend == "opengl")
        o.backend = gpu::BackendType::OpenGL;
    else
        return Error::invalid("--backend " + backend + ": unknown backend (expected vulkan or gl)");
    auto preset = cli::teapot_preset(args.get("--scale").value_or("small"));
    if (!preset) return preset.error();
    o.paper = preset->paper;
    auto width = args.get_int("--width", preset->width, 1, 16384);
    if (!width) return width.error();
    auto height = args.get_int("--height", preset->height, 1, 16384);
    if (!height) return height.error();
    auto frames = args.get_int("--frames", 1, 1, 100000);
    if (!frames) return frames.error();
    auto in_flight = args.get_int("--in-flight", 0, 0, 100000);
    if (!in_flight) return in_flight.error();
    o.in_flight = *in_flight;
    auto time = args.get_double("--time", 0.0, -1e6, 1e6);
    if (!time) return time.error();
    auto butterflies = args.get_int("--butterflies", -1, 0, 100000);
    if (!butterflies) return butterflies.error();
    o.butterflies = *butterflies;
    if (g_view_option) {
        const std::string view = args.get("--view").value_or("a");
        if (view != "a" && view != "b" && view != "c" && view != "d")
            return Error::invalid("--view " + view + ": unknown view (expected a, b, c or d)");
        o.view = view[0];
    }
    if (g_bump_options) {
        auto angle = args.get_double("--bump-angle", o.bump.angle_degrees, 0.0, 60.0);
        if (!angle) return angle.error();
        auto frequency = args.get_double("--bump-frequency", o.bump.frequency, 1e-3, 1e3);
        if (!frequency) return frequency.error();
        o.bump.angle_degrees = float(*angle);
        o.bump.frequency = float(*frequency);
    }
    auto environment = cli::parse_environment(args, Environment::Sky);
    if (!environment) return environment.error();
    o.environment = *environment;
    if (g_beam_defaults) g_beam_defaults(preset->beam);
    // The lake's views c and d show the light through the water (Fig. 9c/d): caustics on unless asked otherwise.
    if (g_view_option && (o.view == 'c' || o.view == 'd')) preset->beam.shadows = preset->beam.caustics = true;
    auto beam = cli::parse_beam_options(args, preset->beam);
    if (!beam) return beam.error();
    o.width = *width, o.height = *height, o.frames = *frames, o.time = float(*time), o.beam = *beam;
    o.compare = args.has("--compare");
    o.validation = args.has("--validation");
    if (auto out = args.get("--out")) {
        if (out->empty()) return Error::invalid("--out needs a folder name");
        o.out = *out;
    }
    if (auto gltf = args.get("--write-gltf")) {
        const std::string ext = std::filesystem::path(*gltf).extension().string();
        if (ext != ".gltf" && ext != ".glb")
            return Error::invalid("--write-gltf " + *gltf + ": expected a .gltf or .glb file name");
        o.gltf = *gltf;
    }
    return o;
}

std::string frame_name(const SampleOptions& o, int k, const char* suffix) {
    char index[16] = "";
    if (o.frames > 1) std::snprintf(index, sizeof(index), "_%04d", k);
    return o.out + "/" + gpu::backend_name(o.backend) + index + suffix;
}

// --in-flight: o.in_flight frames after the main loop's, each recorded by render_to into an offscreen target with
// no wait (the statistics' readbacks are taken at the end), timed from the first frame's start to the GPU's end of
// the last: the interval of a render loop, where a frame's CPU work (tree, culling, bounds) runs beside the GPU's
// end of the previous frame (its last beam part, shading, composite), not after it.
Result<nlohmann::json> render_in_flight(const SampleOptions& o, MirrorTeapotScene& teapot,
                                        const std::vector<int>& deforming, gpu::Device& device,
                                        BeamRenderer& renderer) {
    auto target = device.create_texture({uint32_t(o.width), uint32_t(o.height), gpu::Format::RGBA8Unorm,
                                         gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "in-flight colour"});
    if (!target) return target.error();
    BeamOutput output;
    output.color = target->get();
    EvaluateOptions eval;
    eval.aspect = float(o.width) / float(o.height);
    std::vector<BeamFrameStats> stats(size_t(o.in_flight));
    std::vector<FrameReadbacks> pending(size_t(o.in_flight));
    device.wait_idle();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < o.in_flight; ++k) {
        eval.time = o.time + float(o.frames + k) / 30.0f;
        update_mirror_teapot_scene(teapot, eval.time);
        NLBT_TRY(renderer.update_meshes(deforming));
        const SceneFrame frame = evaluate_scene(teapot.scene, eval);
        NLBT_TRY(renderer.render_to(frame, o.width, o.height, output, stats[size_t(k)], pending[size_t(k)]));
    }
    device.wait_idle();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json out;
    out["frames"] = o.in_flight;
    out["ms_per_frame"] = ms / double(o.in_flight);
    out["cpu_ms_per_frame"] = nlohmann::json::array();  // each render_to call: recording only, no wait
    for (int k = 0; k < o.in_flight; ++k) {
        pending[size_t(k)].finish(device, stats[size_t(k)], true);
        out["cpu_ms_per_frame"].push_back(stats[size_t(k)].ms.total);
    }
    std::printf("%s: %d frame(s) in flight: %.1f ms a frame\n", g_name, o.in_flight, ms / double(o.in_flight));
    return out;
}

int run(const SampleOptions& o) {
    TeapotSceneOptions scene_options;
    scene_options.scale = o.paper ? SceneScale::Paper : SceneScale::Small;
    scene_options.butterflies = o.butterflies;
    scene_options.bump = o.bump;
    scene_options.view = o.view;
    MirrorTeapotScene teapot = g_build(scene_options);
    o.environment.apply(teapot.scene);
    update_mirror_teapot_scene(teapot, o.time);
    const std::vector<int> deforming = teapot.deforming_meshes();

    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) return fail(Error::runtime(o.out + ": cannot create the output folder (" + ec.message() + ")"));
    if (!o.gltf.empty()) {
        if (auto st = write_gltf(teapot.scene, o.gltf); !st) return fail(st.error());
        std::cerr << g_name << ": wrote " << o.gltf << "\n";
    }

    gpu::DeviceOptions device_options;
    device_options.validation = o.validation;
    device_options.on_message = [](gpu::MessageSeverity, const std::string& m) {
        std::cerr << g_name << ": driver: " << m << "\n";
    };
    auto device = gpu::create_device(o.backend, device_options);
    if (!device) return fail(device.error());
    auto renderer = BeamRenderer::create(**device, teapot.scene, o.beam);
    if (!renderer) return fail(renderer.error());
    for (const std::string& note : cli::bt_mesh_notes(teapot.scene, (*renderer)->bt_meshes(), o.beam))
        std::cerr << g_name << ": note: " << note << "\n";

    nlohmann::json report;
    report["backend"] = gpu::backend_name(o.backend);
    report["device"] = (*device)->info().device_name + " (" + (*device)->info().api_version + ")";
    report["scale"] = o.paper ? "paper" : "small";
    report["width"] = o.width;
    report["height"] = o.height;
    report["param"] = cli::parameterization_name(o.beam.parameterization);
    report["bounding"] = cli::bound_mode_name(unsigned(o.beam.bounding));
    report["lookup"] = o.beam.ray_matched ? "matched" : "paper";
    report["bt_triangles"] = cli::bt_triangles_json(o.beam);
    report["atlas"] = o.beam.atlas_size;
    report["frames"] = nlohmann::json::array();

    EvaluateOptions eval;
    eval.aspect = float(o.width) / float(o.height);
    cli::Progress progress(g_name, "frame", o.frames);
    for (int k = 0; k < o.frames; ++k) {
        eval.time = o.time + float(k) / 30.0f;
        if (k > 0) update_mirror_teapot_scene(teapot, eval.time);
        const auto t_update = std::chrono::steady_clock::now();
        if (auto st = (*renderer)->update_meshes(deforming); !st) return fail(st.error());
        const double update_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_update).count();
        const SceneFrame frame = evaluate_scene(teapot.scene, eval);
        BeamFrameStats stats;
        const auto t0 = std::chrono::steady_clock::now();
        auto image = (*renderer)->render(frame, o.width, o.height, &stats);
        if (!image) return fail(image.error());
        const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const Image8 gpu_image = encode_srgb(*image);
        nlohmann::json entry = cli::beam_stats_json(stats);
        entry["time"] = eval.time;
        entry["ms"]["wall"] = wall_ms;
        entry["ms"]["update_meshes"] = update_ms;  // re-uploads, and deforming mirrors' BT meshes and maps
        entry["file"] = frame_name(o, k, ".png");
        // Everything of a frame is computed before any of its files is written.
        Image8 reference_image, strip;
        if (o.compare) {
            auto reference = cli::render_mirror_reference(teapot.scene, frame, o.width, o.height, o.beam);
            if (!reference) return fail(reference.error());
            reference_image = encode_srgb(reference->image);
            const cli::MirrorErrorStats e = cli::mirror_error_stats(gpu_image, reference_image, reference->mirror_mask);
            strip = cli::comparison_strip(gpu_image, reference_image, reference->mirror_mask);
            entry["compare"] = {{"mirror_pixels", e.mirror_pixels},
                                {"mirror_within_16", e.mirror_within},
                                {"all_within_8", e.all_within},
                                {"max_mirror_diff", e.max_mirror_diff},
                                {"psnr_db", std::isinf(e.psnr_db) ? nlohmann::json("inf") : nlohmann::json(e.psnr_db)},
                                {"embree_ms", reference->ms},
                                {"file", frame_name(o, k, "_compare.png")}};
            std::printf(
                "frame %d (t = %.3f s): mirror pixels within 16/255: %.2f %% of %lld; all pixels within "
                "8/255: %.2f %%; largest mirror difference %d/255; PSNR %.1f dB\n",
                k, double(eval.time), 100.0 * e.mirror_within, (long long)e.mirror_pixels, 100.0 * e.all_within,
                e.max_mirror_diff, e.psnr_db);
        }
        if (auto st = write_png(frame_name(o, k, ".png"), gpu_image); !st) return fail(st.error());
        if (o.compare) {
            if (auto st = write_png(frame_name(o, k, "_embree.png"), reference_image); !st) return fail(st.error());
            if (auto st = write_png(frame_name(o, k, "_compare.png"), strip); !st) return fail(st.error());
        }
        report["frames"].push_back(entry);
        if (o.frames > 1) progress.step(k + 1);
    }
    if (o.in_flight > 0) {
        auto timed = render_in_flight(o, teapot, deforming, **device, **renderer);
        if (!timed) return fail(timed.error());
        report["in_flight"] = *timed;
    }
    const std::string stats_path = o.out + "/" + gpu::backend_name(o.backend) + "_stats.json";
    if (auto st = write_text_file(stats_path, report.dump(2) + "\n"); !st) return fail(st.error());
    std::printf("%s: %d frame(s) on %s in %s (stats: %s)\n", g_name, o.frames,
                report["device"].get<std::string>().c_str(), o.out.c_str(), stats_path.c_str());
    return 0;
}

}  // namespace

int sample_main(const SampleProgram& program, int argc, char** argv) {
    g_name = program.name;
    g_build = program.build;
    g_beam_defaults = program.beam_defaults;
    g_bump_options = program.bump_options;
    g_view_option = program.view_option;
    try {
        bool help = false;
        auto options = parse_options(std::vector<std::string>(argv + 1, argv + argc), &help);
        if (!options) return fail(options.error());
        if (help) {
            std::cout << usage(program);
            return 0;
        }
        return run(*options);
    } catch (const std::bad_alloc&) {
        return fail(Error::runtime("out of memory"));
    }
}

}  // namespace nlbt::samples
