// The Fig. 1 comparison: reference with the mirror mask, error statistics, error map and side-by-side strip.
#include "mirror_compare.hpp"

#include "core/clock.hpp"

#ifdef NLBT_HAVE_EMBREE
#include "reference/reference_renderer.hpp"
#endif

#include <algorithm>
#include <cstdlib>

namespace nlbt::cli {

namespace {

int largest_channel_diff(const uint8_t* a, const uint8_t* b) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
    return d;
}

}  // namespace

Error no_reference_error(const std::string& what) {
    return Error::runtime(what +
                          " needs the Embree reference, and this nlbt was built without it (NLBT_WITH_EMBREE=OFF)");
}

#ifdef NLBT_HAVE_EMBREE
namespace {

reference::ReferenceOptions reference_options_for(const BeamOptions& rules, int width, int height) {
    reference::ReferenceOptions options;
    options.width = width;
    options.height = height;
    options.max_depth = rules.max_depth;
    options.exceeded =
        rules.placeholders ? reference::ExceededShading::Placeholder : reference::ExceededShading::BaseColor;
    options.fresnel = rules.fresnel;
    options.shadows = rules.shadows;
    options.shadows_first_directional_only = true;  // the GPU's shadow map
    options.caustics = rules.caustics;
    options.caustic_map_side = rules.caustic_map_size;
    return options;
}

}  // namespace

Result<double> time_reference_frame(const Scene& scene, const SceneFrame& frame, int width, int height,
                                    const BeamOptions& rules) {
    const auto t0 = Clock::now();
    auto ref = reference::render_reference(scene, frame, reference_options_for(rules, width, height));
    if (!ref) return ref.error();
    return ms_since(t0);
}

Result<MirrorReference> render_mirror_reference(const Scene& scene, const SceneFrame& frame, int width, int height,
                                                const BeamOptions& rules) {
    const reference::ReferenceOptions options = reference_options_for(rules, width, height);
    auto tracer = reference::ReferenceTracer::create(scene, frame, options);
    if (!tracer) return tracer.error();
    MirrorReference out;
    reference::RenderStats stats;
    out.image = (*tracer)->render(&stats);
    out.ms = stats.seconds * 1000.0;
    // The primary hit's surface decides, exactly as the traced image does (same rays, same culling rules).
    out.mirror_mask.assign(size_t(width) * size_t(height), 0);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const auto hit = (*tracer)->intersect((*tracer)->camera_ray(x, y));
            if (hit && (hit->kind == SurfaceKind::Mirror || hit->kind == SurfaceKind::Refractor))
                out.mirror_mask[size_t(y) * size_t(width) + size_t(x)] = 1;
        }
    return out;
}
#else
Result<MirrorReference> render_mirror_reference(const Scene&, const SceneFrame&, int, int, const BeamOptions&) {
    return no_reference_error("the comparison with the reference");
}

Result<double> time_reference_frame(const Scene&, const SceneFrame&, int, int, const BeamOptions&) {
    return no_reference_error("the reference's timing");
}
#endif

MirrorErrorStats mirror_error_stats(const Image8& gpu, const Image8& reference,
                                    const std::vector<uint8_t>& mirror_mask) {
    MirrorErrorStats s;
    s.pixels = int64_t(gpu.width) * gpu.height;
    int64_t mirror_ok = 0, all_ok = 0;
    for (int y = 0; y < gpu.height; ++y)
        for (int x = 0; x < gpu.width; ++x) {
            const int d = largest_channel_diff(gpu.pixel(x, y), reference.pixel(x, y));
            if (d <= kImageTolerance) ++all_ok;
            if (mirror_mask[size_t(y) * size_t(gpu.width) + size_t(x)]) {
                ++s.mirror_pixels;
                if (d <= kMirrorTolerance) ++mirror_ok;
                s.max_mirror_diff = std::max(s.max_mirror_diff, d);
            }
        }
    s.mirror_within = s.mirror_pixels ? double(mirror_ok) / double(s.mirror_pixels) : 1.0;
    s.all_within = s.pixels ? double(all_ok) / double(s.pixels) : 1.0;
    s.psnr_db = compare_images(gpu, reference).psnr_db;
    return s;
}

Image8 mirror_error_map(const Image8& gpu, const Image8& reference, const std::vector<uint8_t>& mirror_mask) {
    Image8 map(gpu.width, gpu.height);
    for (int y = 0; y < gpu.height; ++y)
        for (int x = 0; x < gpu.width; ++x) {
            const int d = largest_channel_diff(gpu.pixel(x, y), reference.pixel(x, y));
            const bool mirror = mirror_mask[size_t(y) * size_t(gpu.width) + size_t(x)] != 0;
            const uint8_t grey = uint8_t(std::min(255, d * 8));
            uint8_t* p = map.pixel(x, y);
            if (d > (mirror ? kMirrorTolerance : kImageTolerance)) {
                p[0] = 255, p[1] = 0, p[2] = 0;
            } else {
                p[0] = grey, p[1] = grey, p[2] = mirror ? uint8_t(std::max<int>(grey, 72)) : grey;
            }
            p[3] = 255;
        }
    return map;
}

Image8 comparison_strip(const Image8& gpu, const Image8& reference, const std::vector<uint8_t>& mirror_mask) {
    return side_by_side(side_by_side(gpu, reference), mirror_error_map(gpu, reference, mirror_mask));
}

}  // namespace nlbt::cli
