// A GPU image of a mirror scene against the Embree reference, as in the paper's Fig. 1: the reference traced with
// the GPU renderer's rules (depth, fallback), the mask of mirror pixels, error statistics and the side-by-side picture.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"
#include "core/image.hpp"
#include "render/beam_renderer.hpp"

#include <cstdint>
#include <vector>

namespace nlbt::cli {

struct MirrorReference {
    ImageF image;                      // linear RGBA, row 0 at the top
    std::vector<uint8_t> mirror_mask;  // per pixel: 1 where the camera ray's first hit is a mirror or a refractor
    double ms = 0.0;                   // tracing the image (BVH build and mask excluded)
};

// The reference of `frame` traced by the rules of a GPU renderer with `rules`: its depth, and what a path beyond it
// shows (the fallback, or the placeholder with `placeholders`). A Runtime error when nlbt was built without Embree.
Result<MirrorReference> render_mirror_reference(const Scene& scene, const SceneFrame& frame, int width, int height,
                                                const BeamOptions& rules);
// The reference image alone, by the same rules, and the wall time it took (BVH build included: a dynamic scene
// rebuilds it every frame).
Result<double> time_reference_frame(const Scene& scene, const SceneFrame& frame, int width, int height,
                                    const BeamOptions& rules);
// The error of the tool and samples where they need the reference and it was not built.
Error no_reference_error(const std::string& what);

// The tolerances of the image comparisons: mirror pixels within 16/255, every pixel within 8/255 (largest RGB channel).
constexpr int kMirrorTolerance = 16;
constexpr int kImageTolerance = 8;

struct MirrorErrorStats {
    int64_t pixels = 0;
    int64_t mirror_pixels = 0;
    double mirror_within = 0.0;  // fraction of mirror pixels within kMirrorTolerance (1 when there are none)
    double all_within = 0.0;     // fraction of all pixels within kImageTolerance
    int max_mirror_diff = 0;     // largest channel difference on a mirror pixel, in 1/255
    double psnr_db = 0.0;        // over the whole image
};

// Both images sRGB-encoded, of the same size as the mask (the caller's check).
MirrorErrorStats mirror_error_stats(const Image8& gpu, const Image8& reference,
                                    const std::vector<uint8_t>& mirror_mask);

// Per pixel the largest RGB difference ×8 in grey, red where it exceeds the pixel's tolerance (mirror: 16/255,
// elsewhere 8/255); mirror pixels within their tolerance are tinted blue, so the mask shows.
Image8 mirror_error_map(const Image8& gpu, const Image8& reference, const std::vector<uint8_t>& mirror_mask);

// GPU | reference | error map, left to right.
Image8 comparison_strip(const Image8& gpu, const Image8& reference, const std::vector<uint8_t>& mirror_mask);

}  // namespace nlbt::cli
