// `nlbt bench`: the eye pass or the Embree reference timed on a glTF scene, or — for scenes with mirrors on a GPU
// backend — the beam renderer's bounding modes against each other and against Embree in one run.
#include "bench_command.hpp"

#include "args.hpp"
#include "beam_options.hpp"
#include "mirror_bench.hpp"
#include "progress.hpp"
#include "render_job.hpp"

#include <nlbt/gltf.hpp>
#include "scenes/built_in.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>

namespace nlbt::cli {

namespace {

int fail(const Error& e) {
    std::cerr << "nlbt: error: " << e.message << "\n";
    return e.kind == ErrorKind::InvalidInput ? 2 : 1;
}

const std::string kBenchHelp =
    std::string(
        "usage: nlbt bench SCENE.gltf|SCENE.glb --backend vulkan|gl|embree [--frames N] [--width W]\n"
        "                  [--height H] [--json] [options]\n"
        "       nlbt bench --scene NAME [--scale small|paper] --backend vulkan|gl [--frames N] [--json]\n"
        "                  [options]\n"
        "\n"
        "Renders N frames (default 30) with one device and one upload of the scene, the scene advancing\n"
        "1/30 s per frame, and prints one JSON object; progress goes to stderr.\n"
        "Scenes without mirrors (or --backend embree): backend, device, size, scene triangles, setup\n"
        "time and per-frame times (mean, min, max, in ms) with the frames per second they amount to.\n"
        "Scenes with mirrors on vulkan or gl: one beam renderer per bounding mode (paper, hou, tight) on\n"
        "one device, every mode rendering every frame after --warmup untimed frames; per mode fps (of\n"
        "the wall time, readback included), per-stage ms (tree, cull, beams, shade, composite, total,\n"
        "wall), beams, scene_triangles, pairs_drawn, pairs_before_cull, fragments, overdraw; the Embree\n"
        "reference's ms per frame (BVH build included); ratio_paper_over_hou, ratio_tight_over_hou.\n"
        "  --scene NAME       instead of a file: teapot, the dynamic mirror teapot of the paper's Fig. 1, or\n"
        "                     fig8a, two mirror teapots that see each other (samples/multi_bounce), or\n"
        "                     fig8b, a glass sphere refracting the same scene (samples/refraction), or\n"
        "                     fig7, a bump-mapped mirror sphere in it (samples/bump_mirror; depth 1, --bt-error 1; "
        "also timed\n"
        "                     without its normal map in the same run: without_normal_map, ratio_bump_over_smooth),\n"
        "                     or fig9a / fig9b / fig9c / fig9d, the waving lake's four views (samples/lake --view;\n"
        "                     Fresnel, depth 1; c and d with --shadows on --caustics on; paper_table3: the paper's\n"
        "                     row for the view)\n"
        "  --scale S          small (about 2.4K triangles, 320x240) or paper (about 78K triangles,\n"
        "                     1280x1024, 2000 BT triangles, a 2048 atlas); default small\n"
        "  --width W, --height H  image size (default: the scale's, or 1280x1024 for a file)\n"
        "  --embree-frames N  frames the reference traces (default 3, at most --frames)\n"
        "  --warmup N         untimed frames before the timed ones, scenes with mirrors (default 1; 0\n"
        "                     times the first frame: at the paper's scale paper and hou modes take\n"
        "                     minutes a frame, and the first frame differs only by first-use costs)\n"
        "  --validation       Vulkan validation layer / GL debug output\n") +
    kEnvironmentHelp + kBeamOptionsHelp;

// Times the eye pass or the reference: the behaviour for scenes without mirrors.
int bench_plain(const Scene& scene, Renderer renderer, int width, int height, int frames) {
    RenderRequest request;
    request.renderer = renderer;
    request.width = width;
    request.height = height;
    auto session = RenderSession::create(scene, request);
    if (!session) return fail(session.error());
    std::vector<double> ms;
    size_t triangles = 0;
    {
        Progress progress("nlbt", "frame", frames);
        for (int k = 0; k < frames; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            auto r = (*session)->render(float(k) / 30.0f);
            if (!r) return fail(r.error());
            triangles = r->triangles;
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
            progress.step(k + 1);
        }
    }
    double sum = 0, lo = ms[0], hi = ms[0];
    for (double v : ms) sum += v, lo = std::min(lo, v), hi = std::max(hi, v);
    const double mean = sum / double(ms.size());
    nlohmann::json j;
    j["backend"] = renderer_name(renderer);
    j["device"] = (*session)->device();
    j["width"] = width;
    j["height"] = height;
    j["frames"] = frames;
    j["scene_triangles"] = triangles;
    j["setup_ms"] = (*session)->setup_ms();
    j["frame_ms"] = {{"mean", mean}, {"min", lo}, {"max", hi}};
    j["fps"] = 1000.0 / mean;
    std::cout << j.dump() << "\n";
    return 0;
}

}  // namespace

int cmd_bench(const std::vector<std::string>& argv) {
    std::set<std::string> value_options = {"--backend", "--width",         "--height", "--frames",     "--scene",
                                           "--scale",   "--embree-frames", "--warmup", "--environment"};
    value_options.insert(beam_option_names().begin(), beam_option_names().end());
    auto parsed = parse_args(argv, value_options, {"--help", "--json", "--validation", "--placeholders", "--fresnel"});
    if (!parsed) return fail(parsed.error());
    const Args& args = *parsed;
    if (args.has("--help")) {
        std::cout << kBenchHelp;
        return 0;
    }
    const auto scene_name = args.get("--scene");
    if (scene_name && !args.positional.empty())
        return fail(Error::invalid("bench takes a scene file or --scene, not both (see --help)"));
    if (!scene_name && args.positional.size() != 1)
        return fail(
            Error::invalid("bench needs exactly one scene file or --scene "
                           "teapot|fig7|fig8a|fig8b|fig9a|fig9b|fig9c|fig9d (see --help)"));
    const std::string known[] = {"teapot", "fig7", "fig8a", "fig8b", "fig9a", "fig9b", "fig9c", "fig9d"};
    if (scene_name && std::find(std::begin(known), std::end(known), *scene_name) == std::end(known))
        return fail(Error::invalid("--scene " + *scene_name + ": unknown scene (expected " +
                                   std::string(samples::kBuiltInSceneNames) + ")"));
    if (!scene_name && args.has("--scale")) return fail(Error::invalid("--scale applies to --scene only"));
    auto backend = args.get("--backend");
    if (!backend) return fail(Error::invalid("bench needs --backend vulkan|gl|embree"));
    auto renderer = parse_renderer(*backend);
    if (!renderer) return fail(renderer.error());
    if (scene_name && *renderer == Renderer::Embree)
        return fail(Error::invalid("bench --scene " + *scene_name +
                                   " needs --backend vulkan|gl (Embree is timed in the same run)"));
    auto preset = teapot_preset(args.get("--scale").value_or("small"));
    if (!preset) return fail(preset.error());
    const bool teapot = scene_name.has_value();
    auto width = args.get_int("--width", teapot ? preset->width : 1280, 1, 16384);
    if (!width) return fail(width.error());
    auto height = args.get_int("--height", teapot ? preset->height : 1024, 1, 16384);
    if (!height) return fail(height.error());
    auto frames = args.get_int("--frames", 30, 1, 100000);
    if (!frames) return fail(frames.error());
    auto embree_frames = args.get_int("--embree-frames", 3, 0, 100000);
    if (!embree_frames) return fail(embree_frames.error());
    auto warmup = args.get_int("--warmup", 1, 0, 100);
    if (!warmup) return fail(warmup.error());
    const bool fig8a = scene_name && *scene_name == "fig8a", fig8b = scene_name && *scene_name == "fig8b";
    const bool fig7 = scene_name && *scene_name == "fig7";
    const bool fig9 = scene_name && scene_name->rfind("fig9", 0) == 0;
    if (fig9) {  // the lake sample's defaults (samples/lake/main.cpp)
        preset->beam.fresnel = true;
        preset->beam.max_depth = 1;
        // Views c and d: the light through the water (caustics, shadows cast through it).
        if (*scene_name == "fig9c" || *scene_name == "fig9d") preset->beam.shadows = preset->beam.caustics = true;
        if (preset->paper) preset->beam.atlas_size = 1024;  // the paper's Table 3 for Fig. 9
    }
    if (fig7) {  // the bump_mirror sample's defaults (samples/bump_mirror/main.cpp)
        preset->beam.max_depth = 1;
        preset->beam.bt_error_degrees = 1.0f;
    }
    if (fig8a) {  // the multi_bounce sample's defaults (samples/multi_bounce/main.cpp)
        preset->beam.bt_max_triangles = std::min(preset->beam.bt_max_triangles, 384);
        preset->beam.max_beams = std::max<size_t>(preset->beam.max_beams, 16384);
        preset->beam.atlas_size = std::max(preset->beam.atlas_size, 2048);
    }
    auto beam = parse_beam_options(args, teapot ? preset->beam : BeamOptions{});
    if (!beam) return fail(beam.error());
    auto environment = parse_environment(args, Environment::Black);
    if (!environment) return fail(environment.error());

    MirrorBenchRequest request;
    request.validation = args.has("--validation");
    request.width = *width;
    request.height = *height;
    request.frames = *frames;
    request.embree_frames = *embree_frames;
    request.warmup = *warmup;
    request.beam = *beam;
    request.backend = *renderer == Renderer::Vulkan ? gpu::BackendType::Vulkan : gpu::BackendType::OpenGL;

    if (!teapot) {
        auto scene = load_gltf(args.positional[0]);
        if (!scene) return fail(scene.error());
        if (args.get("--environment")) environment->apply(*scene);
        if (*renderer == Renderer::Embree || !scene_has_mirrors(*scene))
            return bench_plain(*scene, *renderer, *width, *height, *frames);
        request.scene_name = args.positional[0];
        auto report = run_mirror_bench(
            *scene, [](float) { return std::vector<int>{}; }, request);
        if (!report) return fail(report.error());
        std::cout << report->dump() << "\n";
        return 0;
    }
    samples::TeapotSceneOptions scene_options;
    scene_options.scale = preset->paper ? samples::SceneScale::Paper : samples::SceneScale::Small;
    auto built = samples::build_named_scene(*scene_name, scene_options);
    if (!built) return fail(built.error());
    samples::MirrorTeapotScene s = std::move(built).value();
    if (args.get("--environment")) environment->apply(s.scene);  // else the scene's own (the lake's sky)
    const std::vector<int> deforming = s.deforming_meshes();
    request.scene_name = std::string(fig8a                    ? "fig8a: two teapots"
                                     : fig8b                  ? "fig8b: glass sphere"
                                     : fig7                   ? "fig7: bump-mapped mirror sphere"
                                     : *scene_name == "fig9a" ? "fig9a: the lake, reflections"
                                     : *scene_name == "fig9b" ? "fig9b: the lake, refraction"
                                     : *scene_name == "fig9c" ? "fig9c: the lake, caustics on the whale and the bed"
                                     : *scene_name == "fig9d" ? "fig9d: the lake, gulls' shadows through the water"
                                                              : "teapot") +
                         (preset->paper ? " (paper scale)" : " (small scale)");
    auto report = run_mirror_bench(
        s.scene,
        [&](float t) {
            samples::update_mirror_teapot_scene(s, t);
            return deforming;
        },
        request);
    if (!report) return fail(report.error());
    if (fig7) {
        // The same scene with the normal map removed, timed on the same machine in the same run (issue 11's 2x).
        scene_options.bump.angle_degrees = 0.0f;
        auto smooth_built = samples::build_named_scene(*scene_name, scene_options);
        if (!smooth_built) return fail(smooth_built.error());
        samples::MirrorTeapotScene smooth = std::move(smooth_built).value();
        if (args.get("--environment")) environment->apply(smooth.scene);
        MirrorBenchRequest smooth_request = request;
        smooth_request.scene_name = "fig7 without its normal map";
        auto plain = run_mirror_bench(
            smooth.scene,
            [&](float t) {
                samples::update_mirror_teapot_scene(smooth, t);
                return deforming;
            },
            smooth_request);
        if (!plain) return fail(plain.error());
        const double bump_fps = (*report)["modes"]["tight"]["fps"].get<double>();
        const double smooth_fps = (*plain)["modes"]["tight"]["fps"].get<double>();
        (*report)["without_normal_map"] = *plain;
        (*report)["ratio_bump_over_smooth"] = bump_fps > 0.0 ? smooth_fps / bump_fps : 0.0;  // tight's frame times
    }
    if (fig9) {
        // The paper's Table 3 row for the view (NVIDIA GeForce 8800 GTX, 1280 x 1024), beside the measured figures.
        // Table 3: Fig. 9 (a) 4.3K, 450 beams, 21 fps; (b) 14.3K, 450, 17; (c) 10.2K, 1922, 16; (d) 28K, 800, 29.
        const int k = (*scene_name)[4] - 'a';
        const int triangles[4] = {4300, 14300, 10200, 28000}, beams[4] = {450, 450, 1922, 800};
        const double fps[4] = {21.0, 17.0, 16.0, 29.0};
        (*report)["paper_table3"] = {
            {"scene_triangles", triangles[k]}, {"beams", beams[k]}, {"atlas", 1024}, {"fps", fps[k]}};
    }
    std::cout << report->dump() << "\n";
    return 0;
}

}  // namespace nlbt::cli
