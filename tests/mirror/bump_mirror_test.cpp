// Bump-mapped reflection (§4.3.2, Fig. 7) on the backend under test: a normal-mapped mirror sphere against the
// Embree reference that reflects about the same perturbed normals, and the bump beams' bounds against the whole base.
#include "multi_bounce_scenes.hpp"
#include "test_scenes.hpp"
#include "test_support.hpp"

#include "reference/reference_renderer.hpp"
#include "render/beam_renderer.hpp"

#include <doctest/doctest.h>

using namespace nlbt;

namespace {

gpu::Device& device() {
    static std::unique_ptr<gpu::Device> d = test::create_test_device();
    return *d;
}

Image8 render(const test::TestScene& scene, int width, int height, Bounds bounds, int bt_triangles, int atlas,
              BeamFrameStats& st, bool split = true, bool compute_small = true) {
    BeamOptions o;
    o.bump_split = split;
    o.compute_small = compute_small;
    o.bt_triangles = bt_triangles;
    o.atlas_size = atlas;
    o.max_depth = 1;
    o.bounding = bounds;
    auto renderer = BeamRenderer::create(device(), scene.scene, o);
    REQUIRE_MESSAGE(renderer.has_value(), (renderer ? std::string() : renderer.error().message));
    auto image = (*renderer)->render(scene.frame, width, height, &st);
    REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
    return encode_srgb(*image);
}

struct Reference {
    Image8 image;
    std::vector<uint8_t> mirror;  // the camera ray's first hit is the mirror
};

Reference reference_of(const test::TestScene& s, int width, int height) {
    reference::ReferenceOptions o = test::options(width, height);
    o.max_depth = 1;
    o.exceeded = reference::ExceededShading::BaseColor;
    auto tracer = reference::ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? std::string() : tracer.error().message));
    Reference r;
    r.image = encode_srgb((*tracer)->render());
    r.mirror.resize(size_t(width) * size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const auto tr = (*tracer)->trace((*tracer)->camera_ray(x, y), true);
            r.mirror[size_t(y) * size_t(width) + size_t(x)] =
                !tr.path.empty() && tr.path[0].hit.kind == SurfaceKind::Mirror;
        }
    return r;
}

}  // namespace

TEST_CASE("a bump-mapped mirror sphere against Embree, which reflects about the same normals") {
    const int w = 192, h = 144;
    const test::TestScene bumpy = test::bump_sphere(4.0f, 8.0f);
    const Reference ref = reference_of(bumpy, w, h);
    BeamFrameStats st;
    const Image8 actual = render(bumpy, w, h, Bounds::Tight, 200, 512, st);
    size_t mirror_px = 0;
    const double within16 = test::fraction_within(actual, ref.image, ref.mirror, 16, &mirror_px);
    MESSAGE("bump sphere: " << mirror_px << " mirror px, " << 100.0 * within16 << " % within 16/255; " << st.bump_beams
                            << " of " << st.beams << " beams bumped (" << st.bump_sub_beams << " sub-beams), overdraw "
                            << st.overdraw << ", " << st.ms.total << " ms");
    CHECK(mirror_px > 5000u);
    CHECK(st.bump_beams > 0u);
    CHECK(st.unmapped_mirror_px == 0u);
    CHECK(within16 >= 0.90);
    CHECK(write_png(test::artifact_dir() + "/bump_sphere." + test::backend_label() + ".png", actual).has_value());
    CHECK(write_png(test::artifact_dir() + "/bump_sphere." + test::backend_label() + ".embree.png", ref.image)
              .has_value());
    // The bumps show: the smooth sphere's picture differs from the bumpy reference.
    const test::TestScene smooth = test::bump_sphere(4.0f, 0.0f);  // a flat map: every beam C0
    const Reference plain = reference_of(smooth, w, h);
    CHECK(test::fraction_within(plain.image, ref.image, ref.mirror, 16) < 0.95);
    test::check_no_messages();
}

TEST_CASE("bump beams miss no pixel: tight and hou give the whole base's picture; paper's misses counted") {
    // With sub-beams (the default) and with the paper's one δ per BT triangle: each against the whole base of the
    // same beams (the split changes the rays a little, so each is its own ground truth).
    const int w = 128, h = 96;
    const test::TestScene bumpy = test::bump_sphere(3.0f, 3.0f);
    BeamFrameStats full_st, st;
    const Image8 full = render(bumpy, w, h, Bounds::Full, 80, 256, full_st);
    for (Bounds b : {Bounds::Paper, Bounds::Hou, Bounds::Tight}) {
        CAPTURE(int(b));
        const Image8 image = render(bumpy, w, h, b, 80, 256, st);
        const std::vector<uint8_t> all(size_t(w) * size_t(h), 1);
        const double same = test::fraction_within(image, full, all, 0);
        MESSAGE("bounds " << int(b) << ": " << 100.0 * same << " % of pixels equal to full's, overdraw " << st.overdraw
                          << " (full " << full_st.overdraw << ")");
        if (b != Bounds::Paper) CHECK(test::expect_images_close("bump_conservative", image, full, 0, 0.0));
        // Fragments against fragments: tight's compute raster counts every pixel of its boxes (tested, if only for
        // ownership), which for sub-regions of a few texels is more than the region's own fragments.
        BeamFrameStats raster_st;
        const Image8 rasterized = render(bumpy, w, h, b, 80, 256, raster_st, true, false);
        CHECK(test::expect_images_close("bump_conservative_raster", rasterized, full, 0, 0.0));
        CHECK(raster_st.overdraw <= full_st.overdraw * 1.0001);
    }
    BeamFrameStats whole_full, whole_tight;
    const Image8 full_whole = render(bumpy, w, h, Bounds::Full, 80, 256, whole_full, false);
    const Image8 tight_whole = render(bumpy, w, h, Bounds::Tight, 80, 256, whole_tight, false);
    CHECK(test::expect_images_close("bump_conservative_whole", tight_whole, full_whole, 0, 0.0));
    MESSAGE("one δ per BT triangle: tight overdraw " << whole_tight.overdraw << "; split into " << st.bump_sub_beams
                                                     << " sub-beams: " << st.overdraw);
    CHECK(whole_tight.bump_sub_beams == 0u);
    CHECK(st.bump_sub_beams > st.bump_beams);
    test::check_no_messages();
}
