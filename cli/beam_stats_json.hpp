// A beam-rendered frame's statistics (BeamFrameStats) as JSON: the one key set of `nlbt render --stats` and the
// sample programs' BACKEND_stats.json.
#pragma once

#include "render/beam_renderer.hpp"

#include <nlohmann/json.hpp>

namespace nlbt::cli {

nlohmann::json beam_stats_json(const BeamFrameStats& s);
// BeamOptions::bt_triangles: the count, or "auto" (chosen by the error bound).
nlohmann::json bt_triangles_json(const BeamOptions& o);

}  // namespace nlbt::cli
