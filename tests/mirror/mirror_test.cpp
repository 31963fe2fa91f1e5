// The mirror renderer (beam tree → beam passes → atlas shading → composite) against the Embree reference on the
// Fig. 1 scene, on the backend under test: accuracy on the mirror, temporal coherence, parameter errors.
#include "test_scenes.hpp"
#include "test_support.hpp"

#include <nlbt/scene.hpp>
#include "reference/reference_renderer.hpp"
#include "render/beam_renderer.hpp"
#include "scenes/dynamic_scene.hpp"

#include <doctest/doctest.h>

#include <optional>

#include <algorithm>
#include <cmath>

using namespace nlbt;
using test::fraction_within;

namespace {

constexpr int kWidth = 256, kHeight = 192;

struct Shared {
    std::unique_ptr<gpu::Device> device = test::create_test_device();
    samples::MirrorTeapotScene scene = samples::build_mirror_teapot_scene();
};
Shared& shared() {
    static Shared s;
    return s;
}

SceneFrame frame_at(float t) {
    samples::update_mirror_teapot_scene(shared().scene, t);
    EvaluateOptions eo;
    eo.time = t;
    eo.aspect = float(kWidth) / float(kHeight);
    return evaluate_scene(shared().scene.scene, eo);
}

std::vector<int> dynamic_meshes() {
    std::vector<int> m = {shared().scene.creature_mesh};
    m.insert(m.end(), shared().scene.butterfly_meshes.begin(), shared().scene.butterfly_meshes.end());
    return m;
}

struct Reference {
    ImageF image;
    std::vector<uint8_t> mirror;  // per pixel: the primary ray hits the mirror
    // Mirror pixels whose reflected ray meets the mirror again (the teapot's spout in its body, its knob in the lid):
    // the second level's beams, or the fallback beyond it.
    std::vector<uint8_t> self;
};

// Traced by the beam renderer's default rules: its depth, the base-colour fallback beyond it.
Reference reference_at(const SceneFrame& frame) {
    reference::ReferenceOptions o;
    o.width = kWidth;
    o.height = kHeight;
    o.max_depth = BeamOptions{}.max_depth;
    o.exceeded = reference::ExceededShading::BaseColor;
    auto tracer = reference::ReferenceTracer::create(shared().scene.scene, frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? std::string() : tracer.error().message));
    Reference r;
    r.image = (*tracer)->render();
    r.mirror.resize(size_t(kWidth) * kHeight);
    r.self.resize(r.mirror.size());
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const auto tr = (*tracer)->trace((*tracer)->camera_ray(x, y), true);
            const size_t i = size_t(y) * kWidth + size_t(x);
            r.mirror[i] = !tr.path.empty() && tr.path[0].hit.kind == SurfaceKind::Mirror;
            r.self[i] = r.mirror[i] && (tr.bounces >= 2 || tr.depth_exceeded);
        }
    return r;
}

Image8 render(BeamRenderer& r, const SceneFrame& frame, BeamFrameStats* st = nullptr) {
    auto image = r.render(frame, kWidth, kHeight, st);
    REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
    return encode_srgb(*image);
}

std::unique_ptr<BeamRenderer> make(Parameterization p, unsigned bounding = NLBT_BOUND_TIGHT) {
    BeamOptions o;
    o.parameterization = p;
    o.bounding = Bounds(bounding);
    o.bt_triangles = 200;
    o.atlas_size = 1024;
    auto r = BeamRenderer::create(*shared().device, shared().scene.scene, o);
    REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
    return std::move(r).value();
}

// A smooth mirror sphere in a lit room: a checkered floor, coloured walls and a box, the camera close.
test::TestScene sphere_room() {
    test::TestScene t;
    const int mirror = t.add_material(test::mirror());
    Material floor = test::diffuse({1, 1, 1});
    floor.base_color_texture = test::add_checker_texture(t.scene, 8, {230, 220, 200}, {40, 60, 140});
    const int floor_m = t.add_material(floor);
    t.add(test::sphere({0, 0, 0}, 1.0f, 64, 32, mirror));
    t.add(test::quad({-8, -1, 8}, {16, 0, 0}, {0, 0, -16}, floor_m));
    t.add(test::quad({-8, -1, -6}, {16, 0, 0}, {0, 8, 0}, t.add_material(test::diffuse({0.8f, 0.2f, 0.2f}))));
    t.add(test::quad({-5, -1, 8}, {0, 0, -16}, {0, 8, 0}, t.add_material(test::diffuse({0.2f, 0.7f, 0.3f}))));
    t.add(test::quad({5, -1, -8}, {0, 0, 16}, {0, 8, 0}, t.add_material(test::diffuse({0.9f, 0.8f, 0.2f}))));
    t.add(test::quad({-1.5f, -1, 2.5f}, {1, 0, 0}, {0, 1.2f, 0}, t.add_material(test::diffuse({0.3f, 0.5f, 0.9f}))));
    t.frame.camera = test::look_at({0.3f, 0.5f, 3.0f}, {0, 0, 0}, {0, 1, 0}, 0.75f);
    t.frame.lights = {test::directional(glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f)), {1, 1, 1}, 3.0f)};
    for (DrawItem& d : t.frame.draws) {
        for (const glm::vec3& p : t.scene.meshes[size_t(d.mesh)].primitives[0].positions)
            d.world_bounds.extend(glm::vec3(d.world * glm::vec4(p, 1.0f)));
        t.frame.bounds.extend(d.world_bounds);
    }
    return t;
}

}  // namespace

TEST_CASE("a smooth mirror sphere against Embree: S3 within 16/255 on at least 95 % of the mirror, 93 % at defaults") {
    test::TestScene room = sphere_room();
    reference::ReferenceOptions o = test::options(kWidth, kHeight);
    o.max_depth = BeamOptions{}.max_depth;
    o.exceeded = reference::ExceededShading::BaseColor;
    auto tracer = reference::ReferenceTracer::create(room.scene, room.frame, o);
    REQUIRE(tracer.has_value());
    const Image8 expected = encode_srgb((*tracer)->render());
    std::vector<uint8_t> mirror(size_t(kWidth) * kHeight);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const auto hit = (*tracer)->intersect((*tracer)->camera_ray(x, y));
            mirror[size_t(y) * kWidth + size_t(x)] = hit && hit->kind == SurfaceKind::Mirror;
        }
    // 300 BT triangles, and the defaults (the BT count chosen by the error bound): as a new user renders it.
    struct Config {
        const char* name;
        Parameterization param;
        std::optional<int> bt_triangles;
        double within;
    };
    for (const Config& c :
         {Config{"s3", Parameterization::S3, 300, 0.95}, Config{"c0", Parameterization::C0, 300, 0.85},
          Config{"default", BeamOptions{}.parameterization, std::nullopt, 0.93}}) {
        const std::string name = c.name;
        CAPTURE(name);
        BeamOptions ro;
        ro.parameterization = c.param;
        ro.bt_triangles = c.bt_triangles;
        auto renderer = BeamRenderer::create(*shared().device, room.scene, ro);
        REQUIRE_MESSAGE(renderer.has_value(), (renderer ? std::string() : renderer.error().message));
        BeamFrameStats st;
        auto image = (*renderer)->render(room.frame, kWidth, kHeight, &st);
        REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
        const Image8 actual = encode_srgb(*image);
        size_t mirror_px = 0;
        const double within16 = fraction_within(actual, expected, mirror, 16, &mirror_px);
        MESSAGE("sphere " << name << ": " << mirror_px << " mirror px, " << 100.0 * within16
                          << " % within 16/255; beams " << st.beams << ", overdraw " << st.overdraw << ", unmapped "
                          << st.unmapped_mirror_px);
        CHECK(mirror_px > 10000u);
        CHECK(st.unmapped_mirror_px == 0u);
        CHECK(within16 >= c.within);
        REQUIRE(st.bt_meshes.size() == 1);
        CHECK(st.bt_meshes[0].chosen == !c.bt_triangles);
        if (!c.bt_triangles) {
            MESSAGE("default BT mesh: " << st.bt_meshes[0].bt_triangles << " of " << st.bt_meshes[0].fine_triangles
                                        << " triangles, reflection error q95 " << st.bt_meshes[0].error_degrees);
            CHECK(st.bt_meshes[0].bound_met);
            CHECK(st.bt_meshes[0].error_degrees <= BeamOptions{}.bt_error_degrees);
        }
        const std::string base = "mirror_sphere_" + name + "." + test::backend_label();
        CHECK(write_png(test::artifact_dir() + "/" + base + ".png", actual).has_value());
        CHECK(write_png(test::artifact_dir() + "/" + base + ".embree.png", expected).has_value());
    }
    test::check_no_messages();
}

// The teapot reflects its spout, handle and lid (a mirror in a mirror: the second level's beams), and its small, curved
// reflection of the checkered floor is high-frequency at this size, so single samples disagree more than on the sphere:
// these thresholds pin today's figures (docs/PERFORMANCE.md).
TEST_CASE("the mirror teapot against Embree") {
    const SceneFrame frame = frame_at(0.7f);
    const Reference ref = reference_at(frame);
    const Image8 expected = encode_srgb(ref.image);
    for (Parameterization p : {Parameterization::S3, Parameterization::C0}) {
        const std::string name = p == Parameterization::S3 ? "s3" : "c0";
        CAPTURE(name);
        auto renderer = make(p);
        REQUIRE(renderer->update_meshes(dynamic_meshes()).has_value());
        BeamFrameStats st;
        const Image8 actual = render(*renderer, frame, &st);
        size_t mirror_px = 0, single_px = 0;
        const double within16 = fraction_within(actual, expected, ref.mirror, 16, &mirror_px);
        std::vector<uint8_t> single(ref.mirror.size());
        for (size_t i = 0; i < single.size(); ++i) single[i] = ref.mirror[i] && !ref.self[i];
        const double single16 = fraction_within(actual, expected, single, 16, &single_px);
        std::vector<uint8_t> all(ref.mirror.size(), 1);
        const double all8 = fraction_within(actual, expected, all, 8);
        MESSAGE(name << ": " << mirror_px << " mirror px, " << 100.0 * within16 << " % within 16/255; the " << single_px
                     << " that reflect no mirror: " << 100.0 * single16 << " %; all pixels " << 100.0 * all8
                     << " % within 8/255; beams " << st.beams << ", pairs " << st.pairs_drawn << " of "
                     << st.pairs_before_cull << ", overdraw " << st.overdraw << ", unmapped " << st.unmapped_mirror_px);
        CHECK(mirror_px > 2000u);
        CHECK(st.unmapped_mirror_px <= mirror_px / 1000);
        CHECK(single16 >= 0.74);
        CHECK(within16 >= 0.72);
        CHECK(all8 >= 0.97);
        const std::string base = "mirror_teapot_" + name + "." + test::backend_label();
        test::expect_images_close(base, actual, expected, 16, 1.0);  // writes nothing unless it fails
        CHECK(write_png(test::artifact_dir() + "/" + base + ".png", actual).has_value());
        CHECK(write_png(test::artifact_dir() + "/" + base + ".embree.png", expected).has_value());
    }
    test::check_no_messages();
}

// Geometry LOD (§4.7.2): each (beam, object) pair draws the coarsest level whose error stays within lod_error_px
// atlas texels, so the reflection changes only near the reflected objects' edges, and hardly against Embree.
TEST_CASE("geometry LOD draws fewer pairs and stays within its error budget of full detail") {
    const SceneFrame frame = frame_at(0.7f);
    const Reference ref = reference_at(frame);
    const Image8 expected = encode_srgb(ref.image);
    std::vector<uint8_t> single(ref.mirror.size());
    for (size_t i = 0; i < single.size(); ++i) single[i] = ref.mirror[i] && !ref.self[i];
    Image8 images[3];
    BeamFrameStats stats[3];
    const float budgets[3] = {0.0f, 1.0f, 4.0f};  // 0: LOD off
    for (int k = 0; k < 3; ++k) {
        BeamOptions o;
        o.parameterization = Parameterization::C0;
        o.bt_triangles = 200;
        o.atlas_size = 1024;
        o.lod = budgets[k] > 0.0f;
        if (o.lod) o.lod_error_px = budgets[k];
        auto r = BeamRenderer::create(*shared().device, shared().scene.scene, o);
        REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
        REQUIRE((*r)->update_meshes(dynamic_meshes()).has_value());
        images[k] = render(**r, frame, &stats[k]);
        CHECK(stats[k].lod == o.lod);
    }
    const double off16 = fraction_within(images[0], expected, single, 16);
    for (int k = 1; k < 3; ++k) {
        CAPTURE(budgets[k]);
        size_t n = 0;
        const double same = fraction_within(images[k], images[0], single, 16, &n);
        const double within16 = fraction_within(images[k], expected, single, 16);
        MESSAGE("LOD at " << budgets[k] << " texel(s): " << stats[k].lod_object_pairs
                          << " (beam, object) pairs coarser, " << stats[k].pairs_after_object_cull
                          << " pairs after object culling (off: " << stats[0].pairs_after_object_cull << "), "
                          << 100.0 * (1.0 - same) << " % of " << n << " mirror px changed by > 16/255; against Embree "
                          << 100.0 * within16 << " % within 16/255 (off " << 100.0 * off16 << " %)");
        CHECK(stats[k].lod_object_pairs > 0u);
        CHECK(stats[k].lod_pairs_saved > 0u);
        CHECK(stats[k].pairs_after_object_cull + stats[k].lod_pairs_saved == stats[0].pairs_after_object_cull);
        CHECK(n > 2000u);
        CHECK(1.0 - same <= 0.01 * budgets[k]);
        CHECK(within16 >= off16 - 0.005 * budgets[k]);
    }
    CHECK(stats[2].lod_pairs_saved >= stats[1].lod_pairs_saved);
    test::expect_images_close("mirror_teapot_lod." + test::backend_label(), images[1], images[0], 16, 0.01);
    CHECK(write_png(test::artifact_dir() + "/mirror_teapot_lod." + test::backend_label() + ".png", images[2])
              .has_value());
    test::check_no_messages();
}

TEST_CASE("a moving object changes the mirror's image no more than it changes the reference's") {
    auto renderer = make(Parameterization::S3);
    const float t0 = 1.0f, t1 = 1.04f;
    std::vector<Image8> gpu, ref;
    std::vector<uint8_t> mirror;
    for (float t : {t0, t1}) {
        const SceneFrame frame = frame_at(t);
        REQUIRE(renderer->update_meshes(dynamic_meshes()).has_value());
        gpu.push_back(render(*renderer, frame));
        Reference r = reference_at(frame);
        ref.push_back(encode_srgb(r.image));
        if (mirror.empty()) mirror = r.mirror;
        for (size_t i = 0; i < mirror.size(); ++i) mirror[i] = mirror[i] && r.mirror[i] && !r.self[i];
    }
    size_t n = 0;
    const double gpu_same = fraction_within(gpu[0], gpu[1], mirror, 16, &n);
    const double ref_same = fraction_within(ref[0], ref[1], mirror, 16);
    MESSAGE("frames " << t0 << " -> " << t1 << ": " << n << " mirror px; changed by > 16/255: GPU "
                      << 100.0 * (1.0 - gpu_same) << " %, Embree " << 100.0 * (1.0 - ref_same) << " %");
    CHECK(n > 2000u);
    // No popping or flicker at BT borders: the GPU's reflection changes about as much as the ray tracer's.
    CHECK(1.0 - gpu_same <= 1.5 * (1.0 - ref_same) + 0.01);
    test::check_no_messages();
}

TEST_CASE("parameters that cannot work are errors that name the option") {
    auto message = [](const auto& r) { return r.has_value() ? std::string("(no error)") : r.error().message; };
    const Scene& scene = shared().scene.scene;
    BeamOptions o;
    o.bt_triangles = 0;
    CHECK(message(BeamRenderer::create(*shared().device, scene, o)).find("bt_triangles 0") != std::string::npos);
    o = {};
    o.atlas_size = 8;
    CHECK(message(BeamRenderer::create(*shared().device, scene, o)).find("atlas_size 8") != std::string::npos);
    const SceneFrame frame = frame_at(0.0f);
    o = {};
    o.bt_triangles = 200;
    o.atlas_size = 64;  // 150 beams do not fit
    auto small = BeamRenderer::create(*shared().device, scene, o);
    REQUIRE(small.has_value());
    const std::string atlas = message((*small)->render(frame, 64, 48));
    CHECK(atlas.find("atlas_size 64") != std::string::npos);
    MESSAGE(atlas);
    o.atlas_size = 1024;
    o.max_beams = 10;
    auto few = BeamRenderer::create(*shared().device, scene, o);
    REQUIRE(few.has_value());
    const std::string budget = message((*few)->render(frame, 64, 48));
    CHECK(budget.find("10") != std::string::npos);
    CHECK(budget.find("beam") != std::string::npos);
    MESSAGE(budget);
    test::check_no_messages();
}

// The GPU-driven pair pipeline (culling, quick bounds and the compute raster) gives the hardware path's
// image: the same rays, the same nearest hits. `full` through it holds every hit, so a bound that lost one
// would show as a difference between its tight and full images.
// Skipped by default: its compute shaders take minutes to compile on a cold Mesa cache (test_mirror_pair.*, ctest -L
// slow).
TEST_CASE("the pair pipeline renders the hardware path's image, and its tight bounds miss nothing against full" *
          doctest::skip()) {
    test::TestScene room = sphere_room();
    auto render_with = [&](BeamOptions::Raster raster, unsigned bounding, BeamFrameStats& st) {
        BeamOptions ro;
        ro.parameterization = Parameterization::C0;
        ro.bounding = Bounds(bounding);
        ro.bt_triangles = 100;
        ro.atlas_size = 512;
        ro.raster = raster;
        auto renderer = BeamRenderer::create(*shared().device, room.scene, ro);
        REQUIRE_MESSAGE(renderer.has_value(), (renderer ? std::string() : renderer.error().message));
        auto image = (*renderer)->render(room.frame, kWidth, kHeight, &st);
        REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
        return encode_srgb(*image);
    };
    BeamFrameStats hw, tight, full;
    const Image8 hardware = render_with(BeamOptions::Raster::Hardware, NLBT_BOUND_TIGHT, hw);
    const Image8 pair_tight = render_with(BeamOptions::Raster::PairPipeline, NLBT_BOUND_TIGHT, tight);
    const Image8 pair_full = render_with(BeamOptions::Raster::PairPipeline, NLBT_BOUND_FULL, full);
    CHECK(tight.pair_pipeline);
    CHECK_FALSE(hw.pair_pipeline);
    std::vector<uint8_t> all(size_t(kWidth) * kHeight, 1);
    const double same_hw = fraction_within(pair_tight, hardware, all, 1);
    const double same_full = fraction_within(pair_tight, pair_full, all, 0);
    MESSAGE("pair pipeline: " << 100.0 * same_hw << " % of pixels within 1/255 of the hardware path; tight vs full "
                              << 100.0 * same_full << " % identical; pairs " << tight.pairs_drawn << " (quick "
                              << tight.pairs_quick << ", large " << tight.pairs_large << "), fragments "
                              << tight.fragments << " (full " << full.fragments << ", hardware " << hw.fragments
                              << ")");
    CHECK(same_hw >= 0.999);
    CHECK(same_full == 1.0);
    CHECK(tight.covered_px == full.covered_px);
    CHECK(tight.covered_px == hw.covered_px);
    CHECK(tight.fragments < full.fragments);
    CHECK(tight.pairs_quick > 0u);
    const std::string base = "mirror_pair_pipeline." + test::backend_label();
    CHECK(write_png(test::artifact_dir() + "/" + base + ".png", pair_tight).has_value());
    CHECK(write_png(test::artifact_dir() + "/" + base + ".hardware.png", hardware).has_value());
    test::check_no_messages();
}
