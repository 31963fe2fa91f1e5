// The bounding modes of the beam renderer timed side by side, frame by frame, on one device.
#include "mirror_bench.hpp"

#include "beam_stats_json.hpp"
#include "core/clock.hpp"

#include "beam_case_file.hpp"
#include "beam_options.hpp"
#include "mirror_compare.hpp"
#include "progress.hpp"

#include <nlbt/scene.hpp>
#include "backends.hpp"

#include <chrono>
#include <memory>

namespace nlbt::cli {

namespace {

constexpr uint32_t kModes[] = {NLBT_BOUND_PAPER, NLBT_BOUND_HOU, NLBT_BOUND_TIGHT};

// Sums over the timed frames of one mode.
struct ModeTotals {
    std::unique_ptr<BeamRenderer> renderer;
    double wall_ms = 0, tree = 0, cull = 0, beams = 0, bounds = 0, bump = 0, shade = 0, composite = 0, total = 0;
    double gpu_beams = 0, gpu_shade = 0, gpu_composite = 0, gpu_bump = 0;
    bool gpu_timed = true;
    double beam_count = 0, scene_triangles = 0, pairs_drawn = 0, pairs_before_cull = 0, fragments = 0, covered = 0;
    std::vector<double> beams_per_level;  // summed per level
    int frames = 0;

    void add(const BeamFrameStats& s, double wall) {
        wall_ms += wall;
        tree += s.ms.tree, cull += s.ms.cull, beams += s.ms.beams, bounds += s.ms.bounds, bump += s.ms.bump,
            shade += s.ms.shade;
        composite += s.ms.composite, total += s.ms.total;
        gpu_beams += s.gpu_ms.beams, gpu_shade += s.gpu_ms.shade, gpu_composite += s.gpu_ms.composite;
        gpu_bump += s.gpu_ms.bump;
        gpu_timed = gpu_timed && s.gpu_timed;
        beam_count += double(s.beams), scene_triangles += double(s.scene_triangles);
        pairs_drawn += double(s.pairs_drawn), pairs_before_cull += double(s.pairs_before_cull);
        fragments += double(s.fragments), covered += double(s.covered_px);
        if (beams_per_level.size() < s.beams_per_level.size()) beams_per_level.resize(s.beams_per_level.size(), 0.0);
        for (size_t k = 0; k < s.beams_per_level.size(); ++k) beams_per_level[k] += double(s.beams_per_level[k]);
        ++frames;
    }
    double fps() const { return wall_ms > 0 ? 1000.0 * frames / wall_ms : 0.0; }
    nlohmann::json json() const {
        const double n = frames;
        std::vector<double> per_level;
        for (double b : beams_per_level) per_level.push_back(b / n);
        return {{"fps", fps()},
                {"ms",
                 {{"tree", tree / n},
                  {"cull", cull / n},
                  {"beams", beams / n},
                  {"bounds", bounds / n},
                  {"bump", bump / n},
                  {"shade", shade / n},
                  {"composite", composite / n},
                  {"total", total / n},
                  {"wall", wall_ms / n}}},
                // GPU execution of the stages' submissions (timestamps); null where the device has none.
                {"gpu_ms", gpu_timed ? nlohmann::json{{"beams", gpu_beams / n},
                                                      {"shade", gpu_shade / n},
                                                      {"composite", gpu_composite / n},
                                                      {"bump", gpu_bump / n}}
                                     : nlohmann::json(nullptr)},
                {"beams", beam_count / n},
                {"beams_per_level", per_level},
                {"scene_triangles", scene_triangles / n},
                {"pairs_drawn", pairs_drawn / n},
                {"pairs_before_cull", pairs_before_cull / n},
                {"fragments", fragments / n},
                // Over all frames, as the paper's figure: fragments per covered texel.
                {"overdraw", covered > 0 ? fragments / covered : 0.0}};
    }
};

}  // namespace

Result<nlohmann::json> run_mirror_bench(const Scene& scene, const PoseScene& pose, const MirrorBenchRequest& request) {
    gpu::DeviceOptions device_options;
    device_options.validation = request.validation;
    device_options.on_message = [](gpu::MessageSeverity, const std::string& m) {
        std::fprintf(stderr, "nlbt: driver: %s\n", m.c_str());
    };
    auto device = gpu::create_device(request.backend, device_options);
    if (!device) return device.error();

    ModeTotals modes[std::size(kModes)];
    for (size_t m = 0; m < std::size(kModes); ++m) {
        BeamOptions options = request.beam;
        options.bounding = Bounds(kModes[m]);
        // Bump-mapped mirrors: paper mode is the paper's method, one δ per BT triangle (no sub-beams).
        if (kModes[m] == NLBT_BOUND_PAPER) options.bump_split = false;
        auto renderer = BeamRenderer::create(**device, scene, options);
        if (!renderer) return renderer.error();
        modes[m].renderer = std::move(renderer).value();
    }

    EvaluateOptions eval;
    eval.aspect = float(request.width) / float(request.height);
    const int embree_frames = std::min(request.embree_frames, request.frames);
    const int warmup = std::max(request.warmup, 0);
    Progress progress("nlbt", "frame", request.frames + warmup);
    double embree_ms = 0.0;
    // The first `warmup` frames (pipelines, first uploads) are not timed; every mode renders each pose in turn.
    for (int k = 0; k < request.frames + warmup; ++k) {
        const bool timed = k >= warmup;
        eval.time = float(k) / 30.0f;
        const std::vector<int> changed = pose(eval.time);
        const SceneFrame frame = evaluate_scene(scene, eval);
        for (ModeTotals& mode : modes) {
            if (!changed.empty()) {
                if (auto st = mode.renderer->update_meshes(changed); !st) return st.error();
            }
            BeamFrameStats stats;
            const auto t0 = Clock::now();
            auto image = mode.renderer->render(frame, request.width, request.height, &stats);
            if (!image) return image.error();
            if (timed) mode.add(stats, ms_since(t0));
        }
        if (timed && k - warmup < embree_frames) {
            // The reference rebuilds its BVH every frame, as a dynamic scene needs: that is part of its time.
            // The GPU renderer's depth and fallback (the modes differ in bounding only).
            auto ms = time_reference_frame(scene, frame, request.width, request.height, modes[0].renderer->options());
            if (!ms) return ms.error();
            embree_ms += *ms;
        }
        progress.step(k + 1);
    }

    nlohmann::json j;
    j["backend"] = gpu::backend_name(request.backend);
    j["device"] = (*device)->info().device_name + " (" + (*device)->info().api_version + ")";
    j["scene"] = request.scene_name;
    j["width"] = request.width;
    j["height"] = request.height;
    j["frames"] = request.frames;
    j["warmup"] = warmup;
    j["param"] = parameterization_name(request.beam.parameterization);
    j["raster"] = request.beam.raster == BeamOptions::Raster::PairPipeline ? "pair" : "hardware";
    j["lod"] = request.beam.lod;
    j["lookup"] = request.beam.ray_matched ? "matched" : "paper";
    j["bt_triangles"] = bt_triangles_json(request.beam);
    j["atlas"] = request.beam.atlas_size;
    for (size_t m = 0; m < std::size(kModes); ++m) j["modes"][bound_mode_name(kModes[m])] = modes[m].json();
    j["embree"] = {{"ms", embree_frames > 0 ? embree_ms / embree_frames : 0.0}, {"frames", embree_frames}};
    const double hou = modes[1].fps();
    j["ratio_paper_over_hou"] = hou > 0 ? modes[0].fps() / hou : 0.0;
    j["ratio_tight_over_hou"] = hou > 0 ? modes[2].fps() / hou : 0.0;
    return j;
}

}  // namespace nlbt::cli
