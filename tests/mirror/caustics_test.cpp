// Caustics and shadows cast through refractors on the backend under test (BeamOptions::caustics): light beams from
// the sun through the water's BT mesh, their photons splatted into the caustic map, against the Embree reference's
// photons in the same map (ReferenceOptions::caustics).
#include "test_scenes.hpp"
#include "test_support.hpp"

#include <nlbt/scene.hpp>
#include "reference/reference_renderer.hpp"
#include "render/beam_renderer.hpp"
#include "scenes/lake.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace nlbt;

namespace {

gpu::Device& device() {
    static std::unique_ptr<gpu::Device> d = test::create_test_device();
    return *d;
}

BeamOptions caustic_options(bool fresnel) {
    BeamOptions o;
    o.max_depth = 1;
    o.fresnel = fresnel;
    o.shadows = true;
    o.caustics = true;
    o.caustic_map_size = 256;
    return o;
}

struct Picture {
    Image8 image;
    std::vector<uint32_t> map;
    glsl::CausticView view{};
    std::vector<uint8_t> refractor;  // the camera ray's first hit is a refractor (reference only)
    size_t light_beams = 0;
};

Picture gpu_picture(const Scene& scene, const SceneFrame& frame, int w, int h, bool fresnel) {
    auto r = BeamRenderer::create(device(), scene, caustic_options(fresnel));
    REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
    BeamFrameStats st;
    auto image = (*r)->render(frame, w, h, &st);
    REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
    Picture p;
    p.image = encode_srgb(*image);
    auto map = (*r)->read_caustic_map(p.view);
    REQUIRE(map.has_value());
    p.map = std::move(map).value();
    p.light_beams = st.light_beams;
    return p;
}

Picture reference_picture(const Scene& scene, const SceneFrame& frame, int w, int h, bool fresnel) {
    reference::ReferenceOptions o = test::options(w, h);
    o.max_depth = 1;
    o.fresnel = fresnel;
    o.shadows = true;
    o.shadows_first_directional_only = true;
    o.caustics = true;
    o.caustic_map_side = 256;
    o.caustic_photons = 4;
    o.exceeded = reference::ExceededShading::BaseColor;
    auto tracer = reference::ReferenceTracer::create(scene, frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? std::string() : tracer.error().message));
    Picture p;
    p.image = encode_srgb((*tracer)->render());
    p.map = (*tracer)->caustic_map().values;
    p.view = (*tracer)->caustic_map().view;
    p.refractor.resize(size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const auto hit = (*tracer)->intersect((*tracer)->camera_ray(x, y));
            p.refractor[size_t(y) * size_t(w) + size_t(x)] = hit && hit->kind == SurfaceKind::Refractor;
        }
    return p;
}

// The two maps' slabs summed per texel, box-blurred over 5 x 5 texels (the photons' noise), compared: relative L1
// (sum |gpu - ref| / sum ref); how far apart the centres of their brightest texels lie (texels); and the shadows'
// intersection over union (texels darker than a third of the reference's mean lit texel, among those either map lights
// or a neighbour does).
struct MapComparison {
    double l1 = 1.0, brightest_distance = 1e9, shadow_iou = 0.0;
    size_t shadow_texels = 0;
};

MapComparison compare_maps(const Picture& gpu, const Picture& ref) {
    REQUIRE(gpu.view.params.x == ref.view.params.x);
    REQUIRE(gpu.view.params.y == ref.view.params.y);
    const int side = int(ref.view.params.x), slabs = int(ref.view.params.y);
    const auto flat = [&](const std::vector<uint32_t>& m) {
        std::vector<double> out(size_t(side) * size_t(side), 0.0);
        for (int s = 0; s < slabs; ++s)
            for (size_t i = 0; i < out.size(); ++i)
                out[i] += double(m[size_t(s) * out.size() + i]) / NLBT_CAUSTIC_SCALE;
        std::vector<double> blurred(out.size(), 0.0);
        for (int y = 2; y < side - 2; ++y)
            for (int x = 2; x < side - 2; ++x) {
                double sum = 0.0;
                for (int j = -2; j <= 2; ++j)
                    for (int i = -2; i <= 2; ++i) sum += out[size_t(y + j) * size_t(side) + size_t(x + i)];
                blurred[size_t(y) * size_t(side) + size_t(x)] = sum / 25.0;
            }
        return blurred;
    };
    const std::vector<double> g = flat(gpu.map), r = flat(ref.map);
    MapComparison c;
    double diff = 0.0, total = 0.0, lit_sum = 0.0;
    size_t lit = 0;
    for (size_t i = 0; i < r.size(); ++i) {
        diff += std::abs(g[i] - r[i]);
        total += r[i];
        if (r[i] > 0.05) lit_sum += r[i], ++lit;
    }
    c.l1 = total > 0.0 ? diff / total : 1.0;
    // The brightest half per cent of each map's texels: their centre (texels).
    const auto brightest = [&](const std::vector<double>& m) {
        std::vector<double> sorted = m;
        const size_t top = std::max<size_t>(1, sorted.size() / 200);
        std::nth_element(sorted.begin(), sorted.end() - long(top), sorted.end());
        const double cut = *(sorted.end() - long(top));
        glm::dvec2 sum(0.0);
        double n = 0.0;
        for (size_t i = 0; i < m.size(); ++i)
            if (m[i] >= cut && m[i] > 0.0)
                sum += glm::dvec2(double(i % size_t(side)), double(i / size_t(side))), n += 1.0;
        return n > 0.0 ? sum / n : glm::dvec2(0.0);
    };
    c.brightest_distance = glm::length(brightest(g) - brightest(r));
    // Shadows inside the lit region: dark texels whose 9 x 9 neighbourhood holds lit ones in the reference.
    const double threshold = lit ? lit_sum / double(lit) / 3.0 : 0.0;
    size_t both = 0, either = 0;
    for (int y = 6; y < side - 6; ++y)
        for (int x = 6; x < side - 6; ++x) {
            const size_t i = size_t(y) * size_t(side) + size_t(x);
            bool near_light = false;
            for (int j = -4; j <= 4 && !near_light; ++j)
                for (int k = -4; k <= 4 && !near_light; ++k)
                    near_light = r[size_t(y + j) * size_t(side) + size_t(x + k)] > threshold;
            if (!near_light) continue;
            const bool a = g[i] < threshold, b = r[i] < threshold;
            both += a && b;
            either += a || b;
            c.shadow_texels += b;
        }
    c.shadow_iou = either ? double(both) / double(either) : 0.0;
    return c;
}

}  // namespace

TEST_CASE("light beams through flat water light the bed as the photon reference does") {
    const test::TestScene pond = test::flat_pond({0, -1, 0}, false);
    for (bool fresnel : {false, true}) {
        CAPTURE(fresnel);
        const Picture gpu = gpu_picture(pond.scene, pond.frame, 128, 128, fresnel);
        const Picture ref = reference_picture(pond.scene, pond.frame, 128, 128, fresnel);
        const std::vector<uint8_t> all(128 * 128, 1);
        const double within8 = test::fraction_within(gpu.image, ref.image, all, 8);
        const double l1 = compare_maps(gpu, ref).l1;
        MESSAGE("flat pond: " << gpu.light_beams << " light beams, all px " << 100.0 * within8
                              << " % within 8/255, caustic maps' relative L1 " << l1);
        CHECK(gpu.light_beams > 0u);
        CHECK(within8 >= 0.97);
        CHECK(l1 <= 0.05);
    }
    test::check_no_messages();
}

TEST_CASE("a shadow cast through the water falls where the photon reference puts it (a nonlinear shadow)") {
    const float theta = 30.0f * 3.14159265f / 180.0f;
    const test::TestScene pond = test::flat_pond({std::sin(theta), -std::cos(theta), 0.0f}, true);
    const int w = 256, h = 256;
    const Picture gpu = gpu_picture(pond.scene, pond.frame, w, h, false);
    const Picture ref = reference_picture(pond.scene, pond.frame, w, h, false);
    const std::vector<uint8_t> all(size_t(w) * size_t(h), 1);
    const double within16 = test::fraction_within(gpu.image, ref.image, all, 16);
    // Shadow pixels: darker than half the lit bed's brightness, among those the camera sees through the water.
    const auto dark = [&](const Image8& im, size_t i) { return im.rgba[4 * i] < 60; };
    size_t both = 0, either = 0, count = 0;
    for (size_t i = 0; i < all.size(); ++i) {
        if (!ref.refractor[i]) continue;
        const bool a = dark(gpu.image, i), b = dark(ref.image, i);
        both += a && b;
        either += a || b;
        count += b;
    }
    const double iou = either ? double(both) / double(either) : 0.0;
    MESSAGE("slanted pond: all px " << 100.0 * within16 << " % within 16/255; the shadow through the water " << count
                                    << " px, intersection over union " << iou << "; maps' relative L1 "
                                    << compare_maps(gpu, ref).l1);
    CHECK(count > 150u);  // the square's shadow: 0.6 of the 9.6 units the picture spans
    CHECK(iou >= 0.85);
    CHECK(within16 >= 0.95);
    CHECK(write_png(test::artifact_dir() + "/pond_shadow." + test::backend_label() + ".png", gpu.image).has_value());
    CHECK(write_png(test::artifact_dir() + "/pond_shadow." + test::backend_label() + ".embree.png", ref.image)
              .has_value());
    test::check_no_messages();
}

TEST_CASE("the lake's caustics and the shadows cast through its water against the photon reference") {
    samples::TeapotSceneOptions so;
    so.view = 'b';
    samples::MirrorTeapotScene lake = samples::build_lake_scene(so);
    samples::update_mirror_teapot_scene(lake, 1.0f);
    EvaluateOptions eo;
    eo.time = 1.0f;
    eo.aspect = 4.0f / 3.0f;
    const SceneFrame frame = evaluate_scene(lake.scene, eo);
    const int w = 192, h = 144;
    const Picture gpu = gpu_picture(lake.scene, frame, w, h, true);
    const Picture ref = reference_picture(lake.scene, frame, w, h, true);
    size_t water_px = 0;
    const double within16 = test::fraction_within(gpu.image, ref.image, ref.refractor, 16, &water_px);
    const MapComparison c = compare_maps(gpu, ref);
    MESSAGE("lake (view b): " << gpu.light_beams << " light beams, " << water_px << " water px, " << 100.0 * within16
                              << " % within 16/255; caustic maps after a 5-texel blur: relative L1 " << c.l1
                              << ", brightest texels " << c.brightest_distance << " texels apart, shadows ("
                              << c.shadow_texels << " texels) intersection over union " << c.shadow_iou);
    CHECK(water_px > 8000u);
    CHECK(within16 >= 0.95);
    CHECK(c.l1 <= 0.15);
    CHECK(c.brightest_distance <= 2.0);
    CHECK(c.shadow_texels > 100u);
    CHECK(c.shadow_iou >= 0.9);
    CHECK(write_png(test::artifact_dir() + "/lake_caustics." + test::backend_label() + ".png", gpu.image).has_value());
    test::check_no_messages();
}

TEST_CASE("caustics without shadows are an error naming the option") {
    const test::TestScene pond = test::flat_pond({0, -1, 0}, false);
    BeamOptions o = caustic_options(false);
    o.shadows = false;
    auto r = BeamRenderer::create(device(), pond.scene, o);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().message.find("caustics") != std::string::npos);
}
