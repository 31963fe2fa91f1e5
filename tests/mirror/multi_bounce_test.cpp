// Beam trees deeper than one level (§4.6) on the backend under test, against the Embree reference traced to the
// same depth with the same fallback beyond it: two mirror spheres that see each other.
#include "multi_bounce_scenes.hpp"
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
#include <map>

using namespace nlbt;
using test::fraction_within;
using test::glass_sphere;
using test::two_spheres;

namespace {

constexpr int kWidth = 256, kHeight = 192;

gpu::Device& device() {
    static std::unique_ptr<gpu::Device> d = test::create_test_device();
    return *d;
}

struct Reference {
    Image8 image;
    std::vector<uint8_t> mirror;  // the camera ray's first hit is a mirror or a refractor
    std::vector<uint8_t> deep;    // ... and its path bounces at least twice (or is cut at the depth)
    std::vector<uint8_t> miss;    // the camera ray hits nothing
};

Reference reference_of(const test::TestScene& s, int depth, bool placeholders, bool fresnel = false) {
    reference::ReferenceOptions o = test::options(kWidth, kHeight);
    o.max_depth = depth;
    o.fresnel = fresnel;
    o.exceeded = placeholders ? reference::ExceededShading::Placeholder : reference::ExceededShading::BaseColor;
    auto tracer = reference::ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? std::string() : tracer.error().message));
    Reference r;
    r.image = encode_srgb((*tracer)->render());
    r.mirror.resize(size_t(kWidth) * kHeight);
    r.deep.resize(r.mirror.size());
    r.miss.resize(r.mirror.size());
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const auto tr = (*tracer)->trace((*tracer)->camera_ray(x, y), true);
            const size_t i = size_t(y) * kWidth + size_t(x);
            r.mirror[i] = !tr.path.empty() &&
                          (tr.path[0].hit.kind == SurfaceKind::Mirror || tr.path[0].hit.kind == SurfaceKind::Refractor);
            r.deep[i] = r.mirror[i] && (tr.bounces >= 2 || (tr.depth_exceeded && depth >= 2));
            r.miss[i] = !tr.hit;
        }
    return r;
}

// The beam renderer's image of the scene (S3, 300 BT triangles, `depth` levels) and its statistics. ray_matched off:
// pictures read at each point's own barycentrics, as the paper.
Image8 render_beams(const test::TestScene& scene, int depth, BeamFrameStats& st, std::string& levels,
                    bool fresnel = false, int bt_triangles = 300, int atlas = 1024, bool ray_matched = true,
                    size_t max_beams = 65536) {
    BeamOptions o;
    o.parameterization = Parameterization::S3;
    o.bt_triangles = bt_triangles;
    o.max_beams = max_beams;
    o.atlas_size = atlas;
    o.max_depth = depth;
    o.fresnel = fresnel;
    o.ray_matched = ray_matched;
    auto renderer = BeamRenderer::create(device(), scene.scene, o);
    REQUIRE_MESSAGE(renderer.has_value(), (renderer ? std::string() : renderer.error().message));
    auto image = (*renderer)->render(scene.frame, kWidth, kHeight, &st);
    REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
    levels.clear();
    for (int n : st.beams_per_level) levels += (levels.empty() ? "" : " + ") + std::to_string(n);
    return encode_srgb(*image);
}

void write_pair(const std::string& base, const Image8& actual, const Image8& expected) {
    CHECK(write_png(test::artifact_dir() + "/" + base + "." + test::backend_label() + ".png", actual).has_value());
    CHECK(write_png(test::artifact_dir() + "/" + base + "." + test::backend_label() + ".embree.png", expected)
              .has_value());
}

}  // namespace

TEST_CASE("two mirror spheres that see each other, depth 1 to 3, against Embree at the same depth") {
    const test::TestScene scene = two_spheres();
    for (int depth : {1, 2, 3}) {
        CAPTURE(depth);
        const Reference ref = reference_of(scene, depth, false);
        BeamFrameStats st;
        std::string levels;
        const Image8 actual = render_beams(scene, depth, st, levels);
        size_t mirror_px = 0, deep_px = 0;
        const double within16 = fraction_within(actual, ref.image, ref.mirror, 16, &mirror_px);
        const double deep16 = fraction_within(actual, ref.image, ref.deep, 16, &deep_px);
        MESSAGE("depth " << depth << ": " << mirror_px << " mirror px " << 100.0 * within16 << " % within 16/255; "
                         << deep_px << " that bounce twice or more: " << 100.0 * deep16 << " %; beams " << levels
                         << ", overdraw " << st.overdraw << ", atlas " << st.atlas_bytes / (1 << 20) << " MiB");
        CHECK(mirror_px > 8000u);
        CHECK(st.unmapped_mirror_px == 0u);
        CHECK(int(st.beams_per_level.size()) == depth);
        CHECK(within16 >= 0.965);  // 97.8 / 97.5 / 97.4 % at depth 1 / 2 / 3 (95.8 / 95.3 / 95.1 % read as the paper)
        // The pixels that bounce twice see a minified room in a strongly curved field: 92.8 % (90.1 % at depth 3)
        // within 16/255 at 300 BT triangles (the 95 % goal is not met yet; docs/PERFORMANCE.md).
        if (depth >= 2) {
            CHECK(deep_px > 1000u);
            CHECK(deep16 >= 0.89);
        }
        write_pair("two_spheres_depth" + std::to_string(depth), actual, ref.image);
        if (depth == 2) {
            // The paper's lookup (each point's own barycentrics) for comparison: the beams' interpolated directions
            // show as an angular error there.
            BeamFrameStats paper_st;
            const Image8 paper = render_beams(scene, depth, paper_st, levels, false, 300, 1024, false);
            const double paper16 = fraction_within(paper, ref.image, ref.mirror, 16);
            const double paper_deep16 = fraction_within(paper, ref.image, ref.deep, 16);
            MESSAGE("depth 2 read as the paper: " << 100.0 * paper16 << " % of mirror px, " << 100.0 * paper_deep16
                                                  << " % of those that bounce twice");
            CHECK(paper16 >= 0.94);
            CHECK(within16 > paper16 + 0.01);
            CHECK(deep16 > paper_deep16 + 0.03);
        }
    }
    test::check_no_messages();
}

// Refraction: the exit beams' directions are 3.6 deg off on average (the direction test below); the ray-matched lookup
// reads the exit pictures along the exact refracted rays (the entry keeps the paper's lookup, mirror_lookup.glsl).
// 93.1 % of the refractor's pixels within 16/255 at depth 2 (the goal is 95 %; docs/PERFORMANCE.md).
TEST_CASE("a glass sphere refracts the room through its near and far sides (depth 2) against Embree") {
    const test::TestScene scene = glass_sphere();
    for (int depth : {2}) {
        CAPTURE(depth);
        const Reference ref = reference_of(scene, depth, false);
        BeamFrameStats st;
        std::string levels;
        const Image8 actual = render_beams(scene, depth, st, levels);
        size_t glass_px = 0;
        const double within16 = fraction_within(actual, ref.image, ref.mirror, 16, &glass_px);
        MESSAGE("glass depth " << depth << ": " << glass_px << " refractor px " << 100.0 * within16
                               << " % within 16/255; beams " << levels << ", overdraw " << st.overdraw);
        CHECK(glass_px > 8000u);
        CHECK(st.unmapped_mirror_px == 0u);
        CHECK(within16 >= 0.92);  // 93.1 % (90.5 % read as the paper), target 95 %
        write_pair("glass_sphere_depth" + std::to_string(depth), actual, ref.image);
    }
    test::check_no_messages();
}

// The accuracy targets at finer settings than the default tests' (docs/PERFORMANCE.md, "The ray-matched lookup"): two
// mirror spheres of 800 BT triangles each in a 4096 atlas at depth 2 and 3, all mirror pixels and the twice-bounced
// ones; the glass sphere at 600 BT triangles in a 2048 atlas (45 s a backend on lavapipe).
TEST_CASE("targets at finer BT meshes and atlases: two mirror spheres and the glass sphere") {
    {
        const test::TestScene scene = two_spheres();
        for (int depth : {2, 3}) {
            CAPTURE(depth);
            const Reference ref = reference_of(scene, depth, false);
            BeamFrameStats st;
            std::string levels;
            const Image8 actual = render_beams(scene, depth, st, levels, false, 800, 4096);
            const double within16 = fraction_within(actual, ref.image, ref.mirror, 16);
            const double deep16 = fraction_within(actual, ref.image, ref.deep, 16);
            MESSAGE("two spheres, 800 BT triangles, 4096 atlas, depth "
                    << depth << ": " << 100.0 * within16 << " % of mirror px, " << 100.0 * deep16
                    << " % of those that bounce twice; beams " << levels);
            CHECK(within16 >= 0.95);  // 99.2 % at both depths
            CHECK(deep16 >= 0.95);    // 97.8 % / 97.1 %
        }
    }
    const test::TestScene scene = glass_sphere();
    const Reference ref = reference_of(scene, 2, false);
    BeamFrameStats st;
    std::string levels;
    const Image8 actual = render_beams(scene, 2, st, levels, false, 600, 2048);
    const double within16 = fraction_within(actual, ref.image, ref.mirror, 16);
    MESSAGE("glass sphere, 600 BT triangles, 2048 atlas, depth 2: " << 100.0 * within16 << " % of refractor px; beams "
                                                                    << levels);
    CHECK(within16 >= 0.95);  // 96.3 %
    test::check_no_messages();
}

// Fresnel (--fresnel): every refractor BT triangle spawns its refraction and a reflection; the atlas shading and the
// composite blend them by Schlick's term at each pixel's ray, as the reference splits its paths.
namespace {

void check_fresnel_glass(int depth, int bt_triangles, int atlas, double within, size_t max_beams = 65536) {
    const test::TestScene scene = glass_sphere();
    const Reference ref = reference_of(scene, depth, false, true);
    BeamFrameStats st;
    std::string levels;
    const Image8 actual = render_beams(scene, depth, st, levels, true, bt_triangles, atlas, true, max_beams);
    size_t glass_px = 0;
    const double within16 = fraction_within(actual, ref.image, ref.mirror, 16, &glass_px);
    MESSAGE("glass with Fresnel, depth " << depth << ", " << bt_triangles << " BT triangles: " << glass_px
                                         << " refractor px " << 100.0 * within16 << " % within 16/255; beams " << levels
                                         << ", " << st.ms.total << " ms");
    CHECK(glass_px > 8000u);
    CHECK(st.unmapped_mirror_px == 0u);
    CHECK(within16 >= within);
    write_pair("glass_sphere_fresnel_depth" + std::to_string(depth) + "_bt" + std::to_string(bt_triangles), actual,
               ref.image);
    // Not the image without Fresnel: the rim reflects the room.
    const Reference plain = reference_of(scene, depth, false, false);
    CHECK(test::fraction_within(ref.image, plain.image, ref.mirror, 16) < 0.99);
    test::check_no_messages();
}

}  // namespace

TEST_CASE("a glass sphere with Fresnel: reflection and refraction blended, depth 2, against Embree") {
    check_fresnel_glass(2, 300, 1024, 0.89);  // 90.5 % measured (87.7 % read as the paper); target 95 %
}

// The target at the finer settings of "targets at finer BT meshes and atlases" (478 + 3,764 beams, 6 s a frame).
TEST_CASE("a glass sphere with Fresnel at 600 BT triangles and a 2048 atlas: depth 2 within the target") {
    check_fresnel_glass(2, 600, 2048, 0.95);  // 95.5 % measured
}

// Depth 3 with Fresnel: every refractor BT triangle spawns two beams a level and inside the glass the reflections
// bounce on — 29,008 third-level beams at 100 BT triangles, 66,178 at 300, 90,010 at 450 — and on lavapipe the frame
// takes two minutes: skipped by default, run as its own ctest entries labelled slow (ctest -L slow). Refractor pixels
// within 16/255: 81.9 % at 100 BT triangles and a 2048 atlas, 91.2 % at 200 / 4096, 93.7 % at 300 / 4096, 95.9 % at
// 450 / 8192 (the target, 95 %).
TEST_CASE("a glass sphere with Fresnel: depth 3 against Embree" * doctest::skip()) {
    check_fresnel_glass(3, 450, 8192, 0.95, 131072);  // 95.9 % measured
}

TEST_CASE("Fresnel beams: a refraction and a reflection per refractor BT triangle, same parent, own media") {
    const test::TestScene s = glass_sphere();
    auto mesh = build_bt_mesh(s.scene.meshes[size_t(s.frame.draws[0].mesh)].primitives[0], 120);
    REQUIRE(mesh.has_value());
    auto interfaces = find_beam_interfaces(s.scene, s.frame, [&](int, int) { return &*mesh; });
    REQUIRE(interfaces.has_value());
    BeamTreeOptions to;
    to.max_depth = 2;
    to.atlas.width = to.atlas.height = 1024;
    to.aspect = float(kWidth) / float(kHeight);
    auto plain = build_beam_tree(s.scene, s.frame, *interfaces, to);
    to.fresnel = true;
    auto fresnel = build_beam_tree(s.scene, s.frame, *interfaces, to);
    REQUIRE(plain.has_value());
    REQUIRE(fresnel.has_value());
    REQUIRE(fresnel->stats.beams_per_level.size() == 2);
    CHECK(fresnel->stats.beams_per_level[0] == 2 * plain->stats.beams_per_level[0]);
    CHECK(fresnel->stats.beams_per_level[1] > plain->stats.beams_per_level[1]);
    const glm::vec3 eye(s.frame.camera.world[3]);
    size_t pairs = 0;
    for (const TreeBeam& b : fresnel->beams) {
        if (!b.fresnel_reflection) continue;
        // The sibling: the same parent and BT triangle, refracting.
        const TreeBeam* sibling = nullptr;
        for (const TreeBeam& o : fresnel->beams)
            if (&o != &b && o.parent == b.parent && o.draw == b.draw && o.bt_triangle == b.bt_triangle &&
                !o.fresnel_reflection)
                sibling = &o;
        REQUIRE(sibling != nullptr);
        ++pairs;
        CHECK(b.medium == (b.parent < 0 ? -1 : fresnel->beams[size_t(b.parent)].medium));
        if (b.level == 1) {
            CHECK(sibling->medium == b.interface);  // the refraction enters the glass, the reflection stays outside
            for (int k = 0; k < 3; ++k) {
                const glm::vec3 p = glsl::beam_xyz(b.beam.base[k]),
                                n = glm::normalize(glsl::beam_xyz(b.beam.normals[k]));
                const glm::vec3 expected = glm::reflect(glm::normalize(p - eye), n);
                CHECK(glm::dot(glm::normalize(glsl::beam_xyz(b.beam.dirs[k])), expected) > 0.9999f);
            }
        }
    }
    CHECK(pairs >= size_t(fresnel->stats.beams_per_level[0]) / 2);
}

namespace {

// Two mirror spheres without walls under the scene's environment, depth 2: the share of the mirror pixels within
// 16/255 of Embree, of the others (the environment itself, the floor) within 2/255, and how many see the environment.
struct EnvironmentFigures {
    Image8 actual, expected;
    double mirror16 = 0.0, rest2 = 0.0;
    size_t mirror_px = 0, rest_px = 0, miss_px = 0;
};

EnvironmentFigures environment_figures(test::TestScene scene, const char* what) {
    // Without the walls (draws 3..5: the spheres and the floor stay), so that the environment shows behind them too.
    scene.frame.draws.resize(3);
    const Reference ref = reference_of(scene, 2, false);
    BeamFrameStats st;
    std::string levels;
    EnvironmentFigures f;
    f.actual = render_beams(scene, 2, st, levels);
    f.expected = ref.image;
    std::vector<uint8_t> rest(ref.mirror.size());
    for (size_t i = 0; i < rest.size(); ++i) rest[i] = !ref.mirror[i];
    f.mirror16 = fraction_within(f.actual, ref.image, ref.mirror, 16, &f.mirror_px);
    f.rest2 = fraction_within(f.actual, ref.image, rest, 2, &f.rest_px);
    for (size_t i = 0; i < rest.size(); ++i) f.miss_px += ref.miss[i];
    MESSAGE(std::string(what) << ": " << f.mirror_px << " mirror px " << 100.0 * f.mirror16
                              << " % within 16/255; the other " << f.rest_px << " px (" << f.miss_px
                              << " of them the environment) " << 100.0 * f.rest2 << " % within 2/255");
    return f;
}

}  // namespace

// The environment (shared/environment.glsl): camera rays, beam rays of every level and the reference's rays that
// leave the scene all see the same procedural sky.
TEST_CASE("under the procedural sky: the eye pass's background and the mirrors' reflections of it match Embree") {
    test::TestScene scene = two_spheres();
    scene.scene.environment = Environment::Sky;
    scene.frame.environment = Environment::Sky;
    const EnvironmentFigures f = environment_figures(scene, "sky");
    CHECK(f.miss_px > 2000u);
    CHECK(f.mirror_px > 2000u);
    CHECK(f.rest2 >= 0.995);
    CHECK(f.mirror16 >= 0.965);  // 97.6 % (95.0 % read as the paper)
    write_pair("two_spheres_sky", f.actual, f.expected);
    test::check_no_messages();
}

// An equirectangular environment map (Environment::Map): the eye pass's background, the beams' rays that leave the
// scene and the reference all read the same image, bilinearly, u repeating (the seam behind the camera at -z... +z).
TEST_CASE("under an equirectangular environment map: background and reflections of it match Embree") {
    test::TestScene scene = test::two_spheres_under_map();
    const EnvironmentFigures f = environment_figures(scene, "environment map");
    CHECK(f.miss_px > 2000u);
    CHECK(f.mirror_px > 2000u);
    CHECK(f.rest2 >= 0.99);
    CHECK(f.mirror16 >= 0.965);  // 97.8 % (95.6 % read as the paper)
    write_pair("two_spheres_map", f.actual, f.expected);

    // Environment::Map without an image is an error, not a black sky.
    scene.scene.environment_map = ImageF();
    BeamOptions o;
    o.bt_triangles = 64;
    auto bad = BeamRenderer::create(device(), scene.scene, o);
    REQUIRE(!bad);
    CHECK(bad.error().message.find("environment_map") != std::string::npos);
    test::check_no_messages();
}

// The level-2 beams' rays against the reference's second bounce: for camera rays that meet two interfaces (one
// sphere, then the other; or a glass sphere's near side, then its far side), the child beam that the level-1 beam
// holding the first hit spawned on the BT triangle holding the second must exist, and its ray there must leave in the
// reference's direction (both measured at the reference's hit points, so the level-1 beams' own error, S3 against the
// smooth sphere, is part of it).
struct DirectionStats {
    size_t samples = 0, missing = 0, beyond2 = 0, beyond10 = 0, first_beyond2 = 0;
    double mean = 0.0, worst = 0.0, first_mean = 0.0;
};

DirectionStats second_bounce_directions(const test::TestScene& s, Parameterization deep,
                                        DirectionBlend blend = DirectionBlend::Covering) {
    std::map<int, BtMesh> bt;  // per interface draw
    for (size_t d = 0; d < s.frame.draws.size(); ++d) {
        const Primitive& prim = s.scene.meshes[size_t(s.frame.draws[d].mesh)].primitives[0];
        const SurfaceKind kind = s.scene.material(prim.material).kind();
        if (kind != SurfaceKind::Mirror && kind != SurfaceKind::Refractor) continue;
        auto mesh = build_bt_mesh(prim, 300);
        REQUIRE(mesh.has_value());
        bt[int(d)] = std::move(mesh).value();
    }
    auto interfaces = find_beam_interfaces(s.scene, s.frame, [&](int mesh, int) -> const BtMesh* {
        for (const auto& [d, m] : bt)
            if (s.frame.draws[size_t(d)].mesh == mesh) return &m;
        return nullptr;
    });
    REQUIRE(interfaces.has_value());
    reference::ReferenceOptions o = test::options(kWidth, kHeight);
    o.max_depth = 2;
    auto tracer = reference::ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE(tracer.has_value());
    // The exact shell location of a world point on a BT mesh (every BT triangle a candidate).
    auto locate = [&](int draw, glm::vec3 world) {
        const glm::vec3 object = glm::vec3(glm::inverse(s.frame.draws[size_t(draw)].world) * glm::vec4(world, 1.0f));
        const BtMesh& m = bt.at(draw);
        std::vector<uint32_t> all(m.triangle_count());
        for (size_t t = 0; t < all.size(); ++t) all[t] = uint32_t(t);
        return locate_on_bt(m, all.data(), all.size(), object);
    };
    auto angle_deg = [](glm::vec3 a, glm::vec3 b) {
        return std::acos(std::clamp(double(glm::dot(glm::normalize(a), glm::normalize(b))), -1.0, 1.0)) * 180.0 / M_PI;
    };
    BeamTreeOptions to;
    to.max_depth = 2;
    to.parameterization = Parameterization::S3;
    to.deep_parameterization = deep;
    to.blend = blend;
    to.atlas.width = to.atlas.height = 1024;
    to.aspect = float(kWidth) / float(kHeight);
    auto tree = build_beam_tree(s.scene, s.frame, *interfaces, to);
    REQUIRE(tree.has_value());
    DirectionStats st;
    double sum = 0.0, first_sum = 0.0;
    for (int y = 0; y < kHeight; y += 2)
        for (int x = 0; x < kWidth; x += 2) {
            const auto tr = (*tracer)->trace((*tracer)->camera_ray(x, y), true);
            if (tr.path.size() < 3 || !bt.count(tr.path[0].hit.draw) || !bt.count(tr.path[1].hit.draw)) continue;
            const int da = tr.path[0].hit.draw, db = tr.path[1].hit.draw;
            const BtLocation la = locate(da, tr.path[0].hit.position), lb = locate(db, tr.path[1].hit.position);
            const TreeBeam* parent = nullptr;
            for (const TreeBeam& b : tree->beams)
                if (b.level == 1 && b.draw == da && b.bt_triangle == la.triangle) parent = &b;
            if (!parent) continue;
            ++st.samples;
            const double first = angle_deg(glsl::beam_direction(parent->info, la.bary), tr.path[0].outgoing);
            first_sum += first;
            st.first_beyond2 += first > 2.0;
            const TreeBeam* child = nullptr;
            for (int c = parent->first_child; c < parent->first_child + parent->child_count; ++c)
                if (tree->beams[size_t(c)].draw == db && tree->beams[size_t(c)].bt_triangle == lb.triangle)
                    child = &tree->beams[size_t(c)];
            if (!child) {
                ++st.missing;
                continue;
            }
            const double a = angle_deg(glsl::beam_direction(child->info, lb.bary), tr.path[1].outgoing);
            sum += a;
            st.worst = std::max(st.worst, a);
            st.beyond2 += a > 2.0;
            st.beyond10 += a > 10.0;
        }
    st.mean = st.samples > st.missing ? sum / double(st.samples - st.missing) : 0.0;
    st.first_mean = first_sum / double(std::max<size_t>(st.samples, 1));
    MESSAGE("levels >= 2 " << (deep == Parameterization::C0 ? "C0" : "S3")
                           << std::string(blend == DirectionBlend::Covering ? ", covering" : ", Eq. 5") << ": "
                           << st.samples << " second-bounce samples, " << st.missing
                           << " without their child beam; direction error "
                           << "mean " << st.mean << " deg, worst " << st.worst << ", " << st.beyond2
                           << " beyond 2 deg, " << st.beyond10 << " beyond 10 (level 1: mean " << st.first_mean
                           << " deg, " << st.first_beyond2 << " beyond 2)");
    return st;
}

// Levels ≥ 2 are C0 by default; S3 there is reported beside (BeamTreeOptions::deep_parameterization).
TEST_CASE("level-2 beams carry the reference's second-bounce rays: two mirror spheres") {
    for (Parameterization deep : {Parameterization::C0, Parameterization::S3}) {
        const DirectionStats st = second_bounce_directions(two_spheres(), deep);
        CHECK(st.samples > 200u);
        CHECK(st.missing <= st.samples / 100);
        if (deep == Parameterization::C0) {
            CHECK(st.mean <= 2.0);  // 1.37 deg with the fitted directions (2.03 with Covering alone)
            CHECK(st.beyond10 <= st.samples / 100);
        }
    }
    // The paper's Eq. 5 beside: about the same mean, more outliers.
    const DirectionStats eq5 = second_bounce_directions(two_spheres(), Parameterization::C0, DirectionBlend::Eq5);
    CHECK(eq5.samples > 200u);
}

// Today's figures, pinned: mean 3.6 deg, 279 of 4,800 samples beyond 10 deg, with the directions fitted to the
// parents' landed rays (Covering alone: 13.5 deg and 2,201; Eq. 5 alone: 35.7 deg).
TEST_CASE("level-2 beams carry the reference's second-bounce rays: a glass sphere's exit") {
    const DirectionStats covering = second_bounce_directions(glass_sphere(), Parameterization::C0);
    CHECK(covering.samples > 2000u);
    CHECK(covering.missing <= covering.samples / 100);
    CHECK(covering.mean <= 4.5);
    CHECK(covering.beyond10 <= covering.samples / 10);
    const DirectionStats eq5 = second_bounce_directions(glass_sphere(), Parameterization::C0, DirectionBlend::Eq5);
    CHECK(covering.mean < eq5.mean);
}
