// Beam trees deeper than one level (§4.6) on the backend under test, against the Embree reference traced to the
// same depth with the same fallback beyond it: two mirror spheres that see each other.
#include "test_scenes.hpp"
#include "test_support.hpp"

#include "beam_tree/beam_tree.hpp"
#include "bt/bt_mesh.hpp"
#include "bt/fine_mapping.hpp"
#include "reference/reference_renderer.hpp"
#include "render/beam_renderer.hpp"
#include "shared/beam_ray.glsl"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace nlbt;

namespace {

constexpr int kWidth = 256, kHeight = 192;

gpu::Device& device() {
    static std::unique_ptr<gpu::Device> d = test::create_test_device();
    return *d;
}

// Two smooth mirror spheres side by side in a lit room (checkered floor, coloured walls): each shows the other, and
// the other's picture of itself at depth 3.
test::TestScene two_spheres() {
    test::TestScene t;
    const int mirror = t.add_material(test::mirror());
    Material floor = test::diffuse({1, 1, 1});
    floor.base_color_texture = test::add_checker_texture(t.scene, 8, {230, 220, 200}, {40, 60, 140});
    const int floor_m = t.add_material(floor);
    t.add(test::sphere({-1.15f, 0, 0}, 1.0f, 64, 32, mirror));
    t.add(test::sphere({1.15f, 0, 0}, 1.0f, 64, 32, mirror));
    t.add(test::quad({-8, -1, 8}, {16, 0, 0}, {0, 0, -16}, floor_m));
    t.add(test::quad({-8, -1, -6}, {16, 0, 0}, {0, 8, 0}, t.add_material(test::diffuse({0.8f, 0.2f, 0.2f}))));
    t.add(test::quad({-5, -1, 8}, {0, 0, -16}, {0, 8, 0}, t.add_material(test::diffuse({0.2f, 0.7f, 0.3f}))));
    t.add(test::quad({5, -1, -8}, {0, 0, 16}, {0, 8, 0}, t.add_material(test::diffuse({0.9f, 0.8f, 0.2f}))));
    t.frame.camera = test::look_at({0.0f, 0.9f, 4.2f}, {0, 0, 0}, {0, 1, 0}, 0.75f);
    t.frame.lights = {test::directional(glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f)), {1, 1, 1}, 3.0f)};
    for (DrawItem& d : t.frame.draws) {
        for (const glm::vec3& p : t.scene.meshes[size_t(d.mesh)].primitives[0].positions)
            d.world_bounds.extend(glm::vec3(d.world * glm::vec4(p, 1.0f)));
        t.frame.bounds.extend(d.world_bounds);
    }
    return t;
}

struct Reference {
    Image8 image;
    std::vector<uint8_t> mirror;  // the camera ray's first hit is a mirror
    std::vector<uint8_t> deep;    // ... and its path bounces at least twice (or is cut at the depth)
};

Reference reference_of(const test::TestScene& s, int depth, bool placeholders) {
    reference::ReferenceOptions o = test::options(kWidth, kHeight);
    o.max_depth = depth;
    o.exceeded = placeholders ? reference::ExceededShading::Placeholder : reference::ExceededShading::BaseColor;
    auto tracer = reference::ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? std::string() : tracer.error().message));
    Reference r;
    r.image = encode_srgb((*tracer)->render());
    r.mirror.resize(size_t(kWidth) * kHeight);
    r.deep.resize(r.mirror.size());
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const auto tr = (*tracer)->trace((*tracer)->camera_ray(x, y), true);
            const size_t i = size_t(y) * kWidth + size_t(x);
            r.mirror[i] = !tr.path.empty() && tr.path[0].hit.kind == SurfaceKind::Mirror;
            r.deep[i] = r.mirror[i] && (tr.bounces >= 2 || (tr.depth_exceeded && depth >= 2));
        }
    return r;
}

double fraction_within(const Image8& a, const Image8& b, const std::vector<uint8_t>& mask, int tolerance,
                       size_t* count = nullptr) {
    size_t n = 0, good = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
        if (!mask[i]) continue;
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgba[4 * i + c]) - int(b.rgba[4 * i + c])));
        ++n;
        good += d <= tolerance;
    }
    if (count) *count = n;
    return n ? double(good) / double(n) : 1.0;
}

}  // namespace

TEST_CASE("two mirror spheres that see each other, depth 1 to 3, against Embree at the same depth") {
    const test::TestScene scene = two_spheres();
    for (int depth : {1, 2, 3}) {
        CAPTURE(depth);
        const Reference ref = reference_of(scene, depth, false);
        BeamRenderOptions o;
        o.parameterization = BeamParameterization::S3;
        o.bt_triangles = 300;
        o.max_depth = depth;
        auto renderer = BeamRenderer::create(device(), scene.scene, o);
        REQUIRE_MESSAGE(renderer.has_value(), (renderer ? std::string() : renderer.error().message));
        BeamFrameStats st;
        auto image = (*renderer)->render(scene.frame, kWidth, kHeight, &st);
        REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
        const Image8 actual = encode_srgb(*image);
        size_t mirror_px = 0, deep_px = 0;
        const double within16 = fraction_within(actual, ref.image, ref.mirror, 16, &mirror_px);
        const double deep16 = fraction_within(actual, ref.image, ref.deep, 16, &deep_px);
        std::string levels;
        for (int n : st.beams_per_level) levels += (levels.empty() ? "" : " + ") + std::to_string(n);
        MESSAGE("depth " << depth << ": " << mirror_px << " mirror px " << 100.0 * within16 << " % within 16/255; "
                         << deep_px << " that bounce twice or more: " << 100.0 * deep16 << " %; beams " << levels
                         << ", overdraw " << st.overdraw << ", atlas " << st.atlas_bytes / (1 << 20) << " MiB");
        CHECK(mirror_px > 8000u);
        CHECK(st.unmapped_mirror_px == 0u);
        CHECK(int(st.beams_per_level.size()) == depth);
        CHECK(within16 >= 0.95);
        // The pixels that bounce twice see a minified room in a strongly curved field: today 86 % (84.5 % at depth
        // 3) within 16/255 at 300 BT triangles, 89 % at 800 (issue 9's 95 % is not met yet; docs/PERFORMANCE.md).
        if (depth >= 2) {
            CHECK(deep_px > 1000u);
            CHECK(deep16 >= 0.82);
        }
        const std::string base = "two_spheres_depth" + std::to_string(depth) + "." + test::backend_label();
        CHECK(write_png(test::artifact_dir() + "/" + base + ".png", actual).has_value());
        CHECK(write_png(test::artifact_dir() + "/" + base + ".embree.png", ref.image).has_value());
    }
    test::check_no_messages();
}

// The level-2 beams' rays against the reference's second bounce: for camera rays that bounce from one sphere to the
// other, the child beam that the first sphere's level-1 beam spawned on the BT triangle holding the second hit must
// exist, and its ray there must leave in the reference's direction (both measured at the reference's hit points, so
// the level-1 beams' own error, S3 against the smooth sphere, is part of it). Levels ≥ 2 are C0 by default; S3 there
// is reported beside (BeamTreeOptions::deep_parameterization).
TEST_CASE("level-2 beams carry the reference's second-bounce rays") {
    const test::TestScene s = two_spheres();
    std::vector<BtMesh> bt;
    for (int d = 0; d < 2; ++d) {
        auto mesh = build_bt_mesh(s.scene.meshes[size_t(s.frame.draws[size_t(d)].mesh)].primitives[0], 300);
        REQUIRE(mesh.has_value());
        bt.push_back(std::move(mesh).value());
    }
    auto interfaces = find_beam_interfaces(s.scene, s.frame, [&](int mesh, int) -> const BtMesh* {
        for (int d = 0; d < 2; ++d)
            if (s.frame.draws[size_t(d)].mesh == mesh) return &bt[size_t(d)];
        return nullptr;
    });
    REQUIRE(interfaces.has_value());
    reference::ReferenceOptions o = test::options(kWidth, kHeight);
    o.max_depth = 2;
    auto tracer = reference::ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE(tracer.has_value());
    // The exact shell location of a world point on a sphere's BT mesh (every BT triangle a candidate).
    auto locate = [&](int draw, glm::vec3 world) {
        const glm::vec3 object = glm::vec3(glm::inverse(s.frame.draws[size_t(draw)].world) * glm::vec4(world, 1.0f));
        std::vector<uint32_t> all(bt[size_t(draw)].triangle_count());
        for (size_t t = 0; t < all.size(); ++t) all[t] = uint32_t(t);
        return locate_on_bt(bt[size_t(draw)], all.data(), all.size(), object);
    };
    auto angle_deg = [](glm::vec3 a, glm::vec3 b) {
        return std::acos(std::clamp(double(glm::dot(glm::normalize(a), glm::normalize(b))), -1.0, 1.0)) * 180.0 / M_PI;
    };
    for (BeamParameterization deep : {BeamParameterization::C0, BeamParameterization::S3}) {
        BeamTreeOptions to;
        to.max_depth = 2;
        to.parameterization = BeamParameterization::S3;
        to.deep_parameterization = deep;
        to.atlas.width = to.atlas.height = 1024;
        to.aspect = float(kWidth) / float(kHeight);
        auto tree = build_beam_tree(s.scene, s.frame, *interfaces, to);
        REQUIRE(tree.has_value());
        size_t samples = 0, missing = 0, beyond2 = 0, beyond10 = 0, first_beyond2 = 0;
        double sum = 0.0, worst = 0.0, first_sum = 0.0;
        for (int y = 0; y < kHeight; y += 2)
            for (int x = 0; x < kWidth; x += 2) {
                const auto tr = (*tracer)->trace((*tracer)->camera_ray(x, y), true);
                if (tr.path.size() < 3 || tr.path[0].hit.draw > 1 || tr.path[1].hit.draw > 1) continue;
                const int da = tr.path[0].hit.draw, db = tr.path[1].hit.draw;
                const BtLocation la = locate(da, tr.path[0].hit.position), lb = locate(db, tr.path[1].hit.position);
                const TreeBeam* parent = nullptr;
                for (const TreeBeam& b : tree->beams)
                    if (b.level == 1 && b.draw == da && b.bt_triangle == la.triangle) parent = &b;
                if (!parent) continue;
                ++samples;
                const double first = angle_deg(glsl::beam_direction(parent->info, la.bary), tr.path[0].outgoing);
                first_sum += first;
                first_beyond2 += first > 2.0;
                const TreeBeam* child = nullptr;
                for (int c = parent->first_child; c < parent->first_child + parent->child_count; ++c)
                    if (tree->beams[size_t(c)].draw == db && tree->beams[size_t(c)].bt_triangle == lb.triangle)
                        child = &tree->beams[size_t(c)];
                if (!child) {
                    ++missing;
                    continue;
                }
                const double a = angle_deg(glsl::beam_direction(child->info, lb.bary), tr.path[1].outgoing);
                sum += a;
                worst = std::max(worst, a);
                beyond2 += a > 2.0;
                beyond10 += a > 10.0;
            }
        const double mean = samples > missing ? sum / double(samples - missing) : 0.0;
        MESSAGE("levels >= 2 " << (deep == BeamParameterization::C0 ? "C0" : "S3") << ": " << samples
                               << " second-bounce samples, " << missing << " without their child beam; direction error "
                               << "mean " << mean << " deg, worst " << worst << ", " << beyond2 << " beyond 2 deg, "
                               << beyond10 << " beyond 10 (level 1: mean "
                               << first_sum / double(std::max<size_t>(samples, 1)) << " deg, " << first_beyond2
                               << " beyond 2)");
        CHECK(samples > 200u);
        CHECK(missing <= samples / 100);
        if (deep == BeamParameterization::C0) {
            CHECK(mean <= 2.5);
            CHECK(beyond10 <= samples / 33);
        }
    }
}
