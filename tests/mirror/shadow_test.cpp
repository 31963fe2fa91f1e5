// Shadows of a directional light (BeamOptions::shadows) on the backend under test: the shadow map in the eye pass and
// in the atlas shading of a mirror's beams, against the Embree reference's shadow rays.
#include "multi_bounce_scenes.hpp"
#include "test_scenes.hpp"
#include "test_support.hpp"

#include "reference/reference_renderer.hpp"
#include "render/beam_renderer.hpp"

#include <doctest/doctest.h>

#include <algorithm>

using namespace nlbt;

namespace {

constexpr int kWidth = 256, kHeight = 192;

gpu::Device& device() {
    static std::unique_ptr<gpu::Device> d = test::create_test_device();
    return *d;
}

Image8 render(const test::TestScene& s, bool shadows, BeamFrameStats* st = nullptr) {
    BeamOptions o;
    o.bt_triangles = 300;
    o.max_depth = 1;
    o.shadows = shadows;
    auto r = BeamRenderer::create(device(), s.scene, o);
    REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
    auto image = (*r)->render(s.frame, kWidth, kHeight, st);
    REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
    return encode_srgb(*image);
}

struct Reference {
    Image8 image;
    std::vector<uint8_t> mirror;
};

Reference traced(const test::TestScene& s, bool shadows) {
    reference::ReferenceOptions o = test::options(kWidth, kHeight);
    o.max_depth = 1;
    o.shadows = shadows;
    o.shadows_first_directional_only = true;
    o.exceeded = reference::ExceededShading::BaseColor;
    auto tracer = reference::ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? std::string() : tracer.error().message));
    Reference r;
    r.image = encode_srgb((*tracer)->render());
    r.mirror.resize(size_t(kWidth) * kHeight);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const auto hit = (*tracer)->intersect((*tracer)->camera_ray(x, y));
            r.mirror[size_t(y) * kWidth + size_t(x)] = hit && hit->kind == SurfaceKind::Mirror;
        }
    return r;
}

// Pixels that the shadows darken by more than 24/255 in some channel.
std::vector<uint8_t> darkened(const Image8& lit, const Image8& shadowed) {
    std::vector<uint8_t> out(size_t(lit.width) * size_t(lit.height), 0);
    for (int y = 0; y < lit.height; ++y)
        for (int x = 0; x < lit.width; ++x) {
            const auto a = lit.pixel(x, y), b = shadowed.pixel(x, y);
            int d = 0;
            for (int c = 0; c < 3; ++c) d = std::max(d, int(a[c]) - int(b[c]));
            out[size_t(y) * size_t(lit.width) + size_t(x)] = d > 24;
        }
    return out;
}

}  // namespace

TEST_CASE("a directional light's shadows, seen directly and in a mirror, against Embree's shadow rays") {
    const test::TestScene room = test::shadowed_room();
    const Reference ref_lit = traced(room, false), ref = traced(room, true);
    BeamFrameStats st;
    const Image8 lit = render(room, false), shadowed = render(room, true, &st);
    const std::vector<uint8_t> all(size_t(kWidth) * kHeight, 1);
    size_t mirror_px = 0;
    const double all16 = test::fraction_within(shadowed, ref.image, all, 16);
    const double mirror16 = test::fraction_within(shadowed, ref.image, ref.mirror, 16, &mirror_px);
    // The shadow regions: where shadows darken each renderer's own picture.
    const std::vector<uint8_t> ref_shadow = darkened(ref_lit.image, ref.image), gpu_shadow = darkened(lit, shadowed);
    size_t both = 0, either = 0, ref_count = 0, in_mirror = 0;
    for (size_t i = 0; i < all.size(); ++i) {
        both += ref_shadow[i] && gpu_shadow[i];
        either += ref_shadow[i] || gpu_shadow[i];
        ref_count += ref_shadow[i];
        in_mirror += ref_shadow[i] && ref.mirror[i];
    }
    const double iou = either ? double(both) / double(either) : 0.0;
    MESSAGE("shadowed room: all px " << 100.0 * all16 << " % within 16/255, the " << mirror_px << " mirror px "
                                     << 100.0 * mirror16 << " %; shadow " << ref_count << " px (" << in_mirror
                                     << " in the mirror), intersection over union " << iou);
    CHECK(ref_count > 1500u);
    CHECK(in_mirror > 100u);
    CHECK(iou >= 0.9);
    CHECK(all16 >= 0.98);
    CHECK(mirror16 >= 0.9);
    CHECK(write_png(test::artifact_dir() + "/shadowed_room." + test::backend_label() + ".png", shadowed).has_value());
    CHECK(write_png(test::artifact_dir() + "/shadowed_room." + test::backend_label() + ".embree.png", ref.image)
              .has_value());
    test::check_no_messages();
}

TEST_CASE("a shadow map size that cannot work is an error naming the option") {
    const test::TestScene room = test::shadowed_room();
    BeamOptions o;
    o.shadows = true;
    o.shadow_map_size = 8;
    auto r = BeamRenderer::create(device(), room.scene, o);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().message.find("shadow_map_size 8") != std::string::npos);
}
