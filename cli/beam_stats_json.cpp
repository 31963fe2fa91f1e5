// BeamFrameStats → JSON.
#include "beam_stats_json.hpp"

namespace nlbt::cli {

nlohmann::json bt_triangles_json(const BeamOptions& o) {
    return o.bt_triangles ? nlohmann::json(*o.bt_triangles) : nlohmann::json("auto");
}

nlohmann::json beam_stats_json(const BeamFrameStats& s) {
    nlohmann::json bt = nlohmann::json::array();
    for (const BtMeshInfo& m : s.bt_meshes)
        bt.push_back({{"mesh", m.mesh},
                      {"primitive", m.primitive},
                      {"fine_triangles", m.fine_triangles},
                      {"bt_triangles", m.bt_triangles},
                      {"chosen", m.chosen},
                      {"given", m.given},
                      {"reposes", m.reposes},
                      {"bound_met", m.bound_met},
                      {"error_deg_q95", m.error_degrees},
                      {"error_deg_mean", m.mean_error_degrees},
                      {"bump", m.bump},
                      {"bump_max_delta_deg", m.bump_max_delta_degrees},
                      {"bump_flat_triangles", m.bump_flat_triangles}});
    return {{"bt_meshes", bt},
            {"beams", s.beams},
            {"bump_beams", s.bump_beams},
            {"bump_sub_beams", s.bump_sub_beams},
            {"light_beams", s.light_beams},
            {"beams_per_level", s.beams_per_level},
            {"fragments_per_level", s.fragments_per_level},
            {"pairs_per_level", s.pairs_per_level},
            {"atlas_bytes", s.atlas_bytes},
            {"scene_triangles", s.scene_triangles},
            {"raster", s.pair_pipeline ? "pair" : "hardware"},
            {"pairs_drawn", s.pairs_drawn},
            {"pairs_before_cull", s.pairs_before_cull},
            {"pairs_after_object_cull", s.pairs_after_object_cull},
            {"pairs_cluster_empty", s.pairs_cluster_empty},
            {"pairs_quick", s.pairs_quick},
            {"pairs_quick_empty", s.pairs_quick_empty},
            {"pairs_compute", s.pairs_compute},
            {"compute_boxes", s.compute_boxes},
            {"pairs_large", s.pairs_large},
            {"pair_resubmits", s.pair_resubmits},
            {"lod", s.lod},
            {"lod_object_pairs", s.lod_object_pairs},
            {"lod_pairs_saved", s.lod_pairs_saved},
            {"fragments", s.fragments},
            {"covered_px", s.covered_px},
            {"overdraw", s.overdraw},
            {"unmapped_mirror_px", s.unmapped_mirror_px},
            {"ms",
             {{"tree", s.ms.tree},
              {"cull", s.ms.cull},
              {"beams", s.ms.beams},
              {"bounds", s.ms.bounds},
              {"bump", s.ms.bump},
              {"shade", s.ms.shade},
              {"composite", s.ms.composite},
              {"total", s.ms.total}}},
            // GPU execution of the stages' submissions (timestamps); null where the device has none.
            {"gpu_ms", s.gpu_timed ? nlohmann::json{{"beams", s.gpu_ms.beams},
                                                    {"shade", s.gpu_ms.shade},
                                                    {"composite", s.gpu_ms.composite},
                                                    {"bump", s.gpu_ms.bump}}
                                   : nlohmann::json(nullptr)}};
}

}  // namespace nlbt::cli
