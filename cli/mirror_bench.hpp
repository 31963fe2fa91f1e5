// `nlbt bench` on a scene with mirrors: every bounding mode (paper, hou, tight) timed in the same run on one
// device, against the Embree reference, over a scene that may change every frame.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"
#include "device/device.hpp"
#include "render/beam_renderer.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace nlbt::cli {

struct MirrorBenchRequest {
    gpu::BackendType backend = gpu::BackendType::Vulkan;
    bool validation = false;
    int width = 1280, height = 1024;
    int frames = 30;         // timed frames per mode, the scene advancing 1/30 s per frame
    int embree_frames = 3;   // of those, how many the reference traces too (it is slow at the paper's scale)
    int warmup = 1;          // untimed frames first (pipelines, first uploads)
    BeamOptions beam;        // parameterization, BT triangles, atlas; bounding is set per mode
    std::string scene_name;  // for the JSON
};

// Poses the scene at time t (seconds) and says which meshes' vertices changed (they are re-uploaded); a glTF
// scene whose animations only move nodes returns none.
using PoseScene = std::function<std::vector<int>(float t)>;

// The JSON object (docs/PERFORMANCE.md, "bench JSON"): backend, device, width, height, modes.{paper,hou,tight}.{fps,
// ms.{tree, cull, beams, shade, composite, total}, beams, scene_triangles, pairs_drawn, pairs_before_cull, fragments,
// overdraw}, embree.ms, ratio_paper_over_hou, ratio_tight_over_hou (ratios of fps). Progress goes to stderr. `scene`
// must outlive the call; pose() mutates it.
Result<nlohmann::json> run_mirror_bench(const Scene& scene, const PoseScene& pose, const MirrorBenchRequest& request);

}  // namespace nlbt::cli
