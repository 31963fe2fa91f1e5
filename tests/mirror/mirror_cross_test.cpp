// GL against Vulkan on the mirror renderer: the same beams, atlas and composite, so at most 0.5 % of the pixels
// may differ by more than 2/255.
#include "multi_bounce_scenes.hpp"
#include "test_support.hpp"

#include <nlbt/scene.hpp>
#include "render/beam_renderer.hpp"
#include "scenes/dynamic_scene.hpp"
#include "scenes/lake.hpp"

#include <doctest/doctest.h>

using namespace nlbt;

TEST_CASE("GL and Vulkan render the same mirror teapot") {
    samples::MirrorTeapotScene scene = samples::build_mirror_teapot_scene();
    samples::update_mirror_teapot_scene(scene, 0.7f);
    EvaluateOptions eo;
    eo.time = 0.7f;
    eo.aspect = 4.0f / 3.0f;
    const SceneFrame frame = evaluate_scene(scene.scene, eo);
    std::vector<Image8> images;
    for (gpu::BackendType type : {gpu::BackendType::OpenGL, gpu::BackendType::Vulkan}) {
        auto device = gpu::create_device(type, test::test_device_options());
        REQUIRE_MESSAGE(device.has_value(), (device ? std::string() : device.error().message));
        for (const Parameterization p : {Parameterization::S3}) {
            BeamOptions o;
            o.parameterization = p;
            o.bt_triangles = 200;
            auto r = BeamRenderer::create(**device, scene.scene, o);
            REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
            auto image = (*r)->render(frame, 256, 192);
            REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
            images.push_back(encode_srgb(*image));
        }
    }
    CHECK(test::expect_images_close("mirror_cross", images[0], images[1], 2, 0.005));
    test::check_no_messages();
}

// The multiple-bounce scenes (depth 2): mirrors seen in mirrors, a refractor's near and far side, the refractor with
// Fresnel (two children blended per pixel), mirrors under an environment map.
TEST_CASE("GL and Vulkan render the same two mirror spheres and glass sphere at depth 2") {
    const test::TestScene scenes[4] = {test::two_spheres(), test::glass_sphere(), test::glass_sphere(),
                                       test::two_spheres_under_map()};
    const char* names[4] = {"two_spheres_cross", "glass_sphere_cross", "glass_sphere_fresnel_cross",
                            "two_spheres_map_cross"};
    for (int k = 0; k < 4; ++k) {
        CAPTURE(names[k]);
        std::vector<Image8> images;
        for (gpu::BackendType type : {gpu::BackendType::OpenGL, gpu::BackendType::Vulkan}) {
            auto device = gpu::create_device(type, test::test_device_options());
            REQUIRE_MESSAGE(device.has_value(), (device ? std::string() : device.error().message));
            BeamOptions o;
            o.bt_triangles = 300;
            o.max_depth = 2;
            o.fresnel = k == 2;
            auto r = BeamRenderer::create(**device, scenes[k].scene, o);
            REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
            auto image = (*r)->render(scenes[k].frame, 256, 192);
            REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
            images.push_back(encode_srgb(*image));
        }
        CHECK(test::expect_images_close(names[k], images[0], images[1], 2, 0.005));
    }
    test::check_no_messages();
}

// Bump-mapped reflection (Fig. 7): the normal map's lookups, the direction pass and the sub-beams, under the sky
// (the perturbed rays that leave the room read the environment).
TEST_CASE("GL and Vulkan render the same bump-mapped mirror sphere") {
    const test::TestScene scene = test::bump_sphere(4.0f, 8.0f);
    std::vector<Image8> images;
    for (gpu::BackendType type : {gpu::BackendType::OpenGL, gpu::BackendType::Vulkan}) {
        auto device = gpu::create_device(type, test::test_device_options());
        REQUIRE_MESSAGE(device.has_value(), (device ? std::string() : device.error().message));
        BeamOptions o;
        o.bt_triangles = 200;
        o.atlas_size = 512;
        o.max_depth = 1;
        auto r = BeamRenderer::create(**device, scene.scene, o);
        REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
        BeamFrameStats st;
        auto image = (*r)->render(scene.frame, 192, 144, &st);
        REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
        CHECK(st.bump_sub_beams > 0u);
        images.push_back(encode_srgb(*image));
    }
    CHECK(test::expect_images_close("bump_sphere_cross", images[0], images[1], 2, 0.005));
    test::check_no_messages();
}

// The lake (Fig. 9a): a moving water surface with Fresnel, its BT mesh re-posed before the frame.
TEST_CASE("GL and Vulkan render the same moving lake") {
    samples::MirrorTeapotScene lake = samples::build_lake_scene();
    std::vector<Image8> images;
    for (gpu::BackendType type : {gpu::BackendType::OpenGL, gpu::BackendType::Vulkan}) {
        auto device = gpu::create_device(type, test::test_device_options());
        REQUIRE_MESSAGE(device.has_value(), (device ? std::string() : device.error().message));
        samples::update_mirror_teapot_scene(lake, 0.0f);
        BeamOptions o;
        o.fresnel = true;
        o.max_depth = 1;
        auto r = BeamRenderer::create(**device, lake.scene, o);
        REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
        samples::update_mirror_teapot_scene(lake, 2.0f);
        REQUIRE((*r)->update_meshes(lake.deforming_meshes()).has_value());
        EvaluateOptions eo;
        eo.time = 2.0f;
        eo.aspect = 4.0f / 3.0f;
        auto image = (*r)->render(evaluate_scene(lake.scene, eo), 256, 192);
        REQUIRE_MESSAGE(image.has_value(), (image ? std::string() : image.error().message));
        images.push_back(encode_srgb(*image));
    }
    CHECK(test::expect_images_close("lake_cross", images[0], images[1], 2, 0.005));
    test::check_no_messages();
}
