// The dynamic interface (Fig. 9a/b) on the backend under test: a water surface whose vertices move every frame,
// its BT mesh (the grid's base) moving with it, both reflecting and refracting (Fresnel), against the Embree
// reference with the same rules; no popping between frames; a re-posed surface renders as one built at its pose.
#include "test_support.hpp"

#include <nlbt/scene.hpp>
#include "reference/reference_renderer.hpp"
#include "render/beam_renderer.hpp"
#include "scenes/lake.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace nlbt;
using test::fraction_within;

namespace {

constexpr int kWidth = 192, kHeight = 144;

gpu::Device& device() {
    static std::unique_ptr<gpu::Device> d = test::create_test_device();
    return *d;
}

// The lake sample's rules: Fresnel, one level.
BeamOptions lake_options() {
    BeamOptions o;
    o.fresnel = true;
    o.max_depth = 1;
    return o;
}

SceneFrame frame_at(samples::MirrorTeapotScene& lake, float t) {
    samples::update_mirror_teapot_scene(lake, t);
    EvaluateOptions eo;
    eo.time = t;
    eo.aspect = float(kWidth) / float(kHeight);
    return evaluate_scene(lake.scene, eo);
}

struct Reference {
    Image8 image;
    std::vector<uint8_t> water;  // the primary ray's first hit is the water
};

Reference reference_at(const samples::MirrorTeapotScene& lake, const SceneFrame& frame) {
    reference::ReferenceOptions o;
    o.width = kWidth;
    o.height = kHeight;
    o.max_depth = 1;
    o.fresnel = true;
    o.exceeded = reference::ExceededShading::BaseColor;
    auto tracer = reference::ReferenceTracer::create(lake.scene, frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? std::string() : tracer.error().message));
    Reference r;
    r.image = encode_srgb((*tracer)->render());
    r.water.resize(size_t(kWidth) * kHeight);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const auto hit = (*tracer)->intersect((*tracer)->camera_ray(x, y));
            r.water[size_t(y) * kWidth + size_t(x)] = hit && hit->kind == SurfaceKind::Refractor;
        }
    return r;
}

Image8 render(BeamRenderer& r, const SceneFrame& frame, BeamFrameStats* st = nullptr) {
    auto image = r.render(frame, kWidth, kHeight, st);
    REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
    return encode_srgb(*image);
}

}  // namespace

TEST_CASE("the lake: a moving water surface reflects and refracts as Embree's does, frame after frame") {
    for (const std::string view : {"a", "b"}) {
        CAPTURE(view);
        samples::TeapotSceneOptions so;
        so.view = view[0];
        samples::MirrorTeapotScene lake = samples::build_lake_scene(so);
        auto renderer = BeamRenderer::create(device(), lake.scene, lake_options());
        REQUIRE_MESSAGE(renderer.has_value(), (renderer ? std::string() : renderer.error().message));
        const std::vector<int> deforming = lake.deforming_meshes();
        std::vector<Image8> gpu, ref;
        std::vector<uint8_t> water;
        const float times[2] = {1.0f, 1.0f + 1.0f / 30.0f};
        for (int k = 0; k < 2; ++k) {
            CAPTURE(times[k]);
            const SceneFrame frame = frame_at(lake, times[k]);
            REQUIRE((*renderer)->update_meshes(deforming).has_value());
            BeamFrameStats st;
            gpu.push_back(render(**renderer, frame, &st));
            const Reference r = reference_at(lake, frame);
            ref.push_back(r.image);
            size_t water_px = 0;
            const double within16 = fraction_within(gpu.back(), r.image, r.water, 16, &water_px);
            const std::vector<uint8_t> all(r.water.size(), 1);
            const double all8 = fraction_within(gpu.back(), r.image, all, 8);
            REQUIRE(st.bt_meshes.size() == 1u);
            const BtMeshInfo& bt = st.bt_meshes[0];
            MESSAGE("view " << view << ", t " << times[k] << ": " << water_px << " water px, " << 100.0 * within16
                            << " % within 16/255, all px " << 100.0 * all8 << " % within 8/255; " << st.beams
                            << " beams (" << bt.bt_triangles << " BT triangles, re-posed " << bt.reposes
                            << " times), unmapped " << st.unmapped_mirror_px);
            CHECK(bt.given);
            CHECK(bt.reposes == size_t(k + 1));
            CHECK(water_px > 8000u);
            CHECK(st.unmapped_mirror_px <= water_px / 1000);
            CHECK(within16 >= 0.93);
            CHECK(all8 >= 0.93);
            if (water.empty()) water = r.water;
            for (size_t i = 0; i < water.size(); ++i) water[i] = water[i] && r.water[i];
            const std::string base =
                std::string("lake_") + view + "_" + std::to_string(k) + "." + test::backend_label();
            CHECK(write_png(test::artifact_dir() + "/" + base + ".png", gpu.back()).has_value());
            CHECK(write_png(test::artifact_dir() + "/" + base + ".embree.png", r.image).has_value());
        }
        // No popping: the water's picture changes between frames about as much as the ray tracer's does.
        size_t n = 0;
        const double gpu_same = fraction_within(gpu[0], gpu[1], water, 16, &n);
        const double ref_same = fraction_within(ref[0], ref[1], water, 16);
        MESSAGE("view " << view << ": " << n << " water px in both frames; changed by > 16/255: GPU "
                        << 100.0 * (1.0 - gpu_same) << " %, Embree " << 100.0 * (1.0 - ref_same) << " %");
        CHECK(1.0 - gpu_same <= 1.5 * (1.0 - ref_same) + 0.01);
    }
    test::check_no_messages();
}

TEST_CASE("a water surface re-posed frame by frame renders as one built at that pose") {
    samples::MirrorTeapotScene lake = samples::build_lake_scene();
    auto moved = BeamRenderer::create(device(), lake.scene, lake_options());
    REQUIRE(moved.has_value());
    SceneFrame frame;
    for (float t : {0.4f, 0.8f, 1.3f}) {
        frame = frame_at(lake, t);
        REQUIRE((*moved)->update_meshes(lake.deforming_meshes()).has_value());
    }
    const Image8 followed = render(**moved, frame);
    auto built = BeamRenderer::create(device(), lake.scene, lake_options());  // its BT mesh and map made at t = 1.3
    REQUIRE(built.has_value());
    const Image8 fresh = render(**built, frame);
    CHECK(test::expect_images_close("lake_reposed." + test::backend_label(), followed, fresh, 1, 0.001));
    // A deforming mirror keeps its counts: one that loses a vertex is an error naming it.
    Primitive& water = lake.scene.meshes[size_t(lake.water_mesh)].primitives[0];
    const glm::vec3 last = water.positions.back();
    water.positions.pop_back();
    const int mesh[] = {lake.water_mesh};
    auto refused = (*moved)->update_meshes(mesh);
    REQUIRE_FALSE(refused.has_value());
    CHECK(refused.error().message.find("'water'") != std::string::npos);
    CHECK(refused.error().message.find("keeps its counts") != std::string::npos);
    water.positions.push_back(last);
    test::check_no_messages();
}

// The photon reference of the lake's light (ReferenceOptions::caustics, CPU): the waves focus the sun into caustics on
// the bed, and the light that enters the water is all there.
TEST_CASE("the lake's photon reference: the waves focus sunlight into caustics on the bed") {
    samples::TeapotSceneOptions so;
    so.view = 'b';  // looking down at the bed
    samples::MirrorTeapotScene lake = samples::build_lake_scene(so);
    const SceneFrame frame = frame_at(lake, 1.0f);
    reference::ReferenceOptions o;
    o.width = kWidth;
    o.height = kHeight;
    o.max_depth = 1;
    o.shadows = true;
    o.caustics = true;
    o.fresnel = true;
    o.caustic_map_side = 256;
    auto tracer = reference::ReferenceTracer::create(lake.scene, frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? std::string() : tracer.error().message));
    const reference::CausticMap& map = (*tracer)->caustic_map();
    REQUIRE(map.view.light.w == 1.0f);
    // The bed's flat middle (2.5 deep): the gathered power's mean and spread.
    double sum = 0.0, sum2 = 0.0, lo = 1e9, hi = 0.0;
    int n = 0;
    for (float x = -6.0f; x <= 6.0f; x += 0.05f)
        for (float z = -6.0f; z <= 6.0f; z += 0.05f, ++n) {
            const double e = reference::caustic_gather(map, {x, -2.5f, z});
            sum += e;
            sum2 += e * e;
            lo = std::min(lo, e);
            hi = std::max(hi, e);
        }
    const double mean = sum / n, spread = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    MESSAGE("lake bed: gathered power mean " << mean << ", spread " << spread << ", range " << lo << " .. " << hi
                                             << "; " << map.photons << " photons, " << map.landed << " landed, "
                                             << map.seconds << " s");
    // About what enters the water (the sun ~57° high: 1 - F ≈ 0.97), redistributed by the waves into bright lines
    // and dark gaps; fish shadows darken a little of it.
    CHECK(mean > 0.85);
    CHECK(mean < 1.02);
    CHECK(hi > 1.3 * mean);
    CHECK(lo < 0.7 * mean);
    CHECK(spread > 0.05);
    // Its picture (the ground truth the GPU's light beams are to meet).
    CHECK(write_png(test::artifact_dir() + "/lake_caustics.embree.png", encode_srgb((*tracer)->render())).has_value());
}
