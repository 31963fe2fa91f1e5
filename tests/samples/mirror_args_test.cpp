// Bad arguments of the mirror paths: mirror_teapot, `nlbt render` of a mirror scene and `nlbt bench --scene teapot`
// all refuse them before any work with exit code 2, a one-line message naming the option, and no output.
#include "program_run.hpp"

#include <doctest/doctest.h>

#include <filesystem>

namespace {

using nlbt::test::artifact_dir;
using nlbt::test::ProgramRun;
using nlbt::test::run_program;

void expect_refused(const ProgramRun& r, const std::string& prefix, const std::string& fragment) {
    CAPTURE(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(prefix + ": error: ") != std::string::npos);
    CHECK(r.output.find(fragment) != std::string::npos);
    CHECK(r.lines() == 1);
}

void expect_sample_refuses(const std::string& args, const std::string& fragment) {
    const std::string out = artifact_dir() + "/mirror_args_sample_out";
    std::filesystem::remove_all(out);
    CAPTURE(args);
    expect_refused(run_program(MIRROR_TEAPOT_EXE, "--out " + out + " " + args, "mirror_args.log"), "mirror_teapot",
                   fragment);
    CHECK_FALSE(std::filesystem::exists(out));
}

void expect_render_refuses(const std::string& args, const std::string& fragment) {
    const std::string out = artifact_dir() + "/mirror_args_should_not_exist.png";
    std::filesystem::remove(out);
    const std::string scene = nlbt::test::source_path("tests/data/gltf/mirror_plane.gltf");
    CAPTURE(args);
    expect_refused(run_program(NLBT_EXE, "render " + scene + " --width 16 --height 16 --out " + out + " " + args,
                               "mirror_args.log"),
                   "nlbt", fragment);
    CHECK_FALSE(std::filesystem::exists(out));
}

void expect_bench_refuses(const std::string& args, const std::string& fragment) {
    CAPTURE(args);
    const ProgramRun r = run_program(NLBT_EXE, "bench " + args, "mirror_args.log");
    expect_refused(r, "nlbt", fragment);
    CHECK(r.output.find('{') == std::string::npos);  // no JSON
}

}  // namespace

TEST_CASE("mirror_teapot: help, and every bad argument refused with exit code 2 before anything is written") {
    const ProgramRun help = run_program(MIRROR_TEAPOT_EXE, "--help", "mirror_args.log");
    CHECK(help.exit_code == 0);
    CHECK(help.output.find("usage: mirror_teapot") != std::string::npos);
    CHECK(help.output.find("--compare") != std::string::npos);
    CHECK(help.output.find("--bt-triangles") != std::string::npos);
    CHECK(help.output.find("--butterflies") != std::string::npos);

    expect_sample_refuses("--backend metal", "--backend metal");
    expect_sample_refuses("--backend embree", "--backend embree");  // the reference comes with --compare
    expect_sample_refuses("--scale huge", "--scale huge");
    expect_sample_refuses("--width 0", "--width 0");
    expect_sample_refuses("--height abc", "--height abc");
    expect_sample_refuses("--frames 0", "--frames 0");
    expect_sample_refuses("--in-flight -1", "--in-flight -1");
    expect_sample_refuses("--time nan", "--time nan");
    expect_sample_refuses("--butterflies -1", "--butterflies -1");
    expect_sample_refuses("--butterflies many", "--butterflies many");
    expect_sample_refuses("--param c2", "--param c2");
    expect_sample_refuses("--bounding loose", "--bounding loose");
    expect_sample_refuses("--bt-triangles 0", "--bt-triangles 0");
    expect_sample_refuses("--bt-triangles -3", "--bt-triangles -3");
    expect_sample_refuses("--atlas 0", "--atlas 0");
    expect_sample_refuses("--max-beams 0", "--max-beams 0");
    expect_sample_refuses("--raster software", "--raster software");
    expect_sample_refuses("--lod maybe", "--lod maybe");
    expect_sample_refuses("--lod on --lod-error 0", "--lod-error 0");
    expect_sample_refuses("--small-raster quads", "--small-raster quads");
    expect_sample_refuses("--lod on --lod-error nan", "--lod-error nan");
    expect_sample_refuses("--lod-error 2", "--lod-error: only with --lod on");
    expect_sample_refuses("--write-gltf scene.obj", "--write-gltf scene.obj");
    expect_sample_refuses("--frobnicate", "unknown option --frobnicate");
    expect_sample_refuses("teapot.gltf", "unexpected argument 'teapot.gltf'");
    expect_sample_refuses("--frames", "--frames needs a value");
    expect_sample_refuses("--max-depth 0", "--max-depth 0");
    expect_sample_refuses("--max-depth 9", "--max-depth 9");
    expect_sample_refuses("--environment fog", "--environment fog");
}

TEST_CASE("nlbt render: the beam options are checked, on every backend, with the option named") {
    for (const char* backend : {"embree", "vulkan", "gl"}) {
        const std::string b = std::string("--backend ") + backend;
        expect_render_refuses(b + " --bt-triangles 0", "--bt-triangles 0");
        expect_render_refuses(b + " --bt-triangles many", "--bt-triangles many");
        expect_render_refuses(b + " --param c2", "--param c2");
        expect_render_refuses(b + " --bounding loose", "--bounding loose");
        expect_render_refuses(b + " --atlas 0", "--atlas 0");
        expect_render_refuses(b + " --max-beams 0", "--max-beams 0");
        expect_render_refuses(b + " --raster fast", "--raster fast");
        expect_render_refuses(b + " --lod 1", "--lod 1");
        expect_render_refuses(b + " --lod on --lod-error -1", "--lod-error -1");
        expect_render_refuses(b + " --max-depth 0", "--max-depth 0");
        expect_render_refuses(b + " --environment fog", "--environment fog");
        expect_render_refuses(b + " --bt-error 0", "--bt-error 0");
        expect_render_refuses(b + " --bt-max 0", "--bt-max 0");
        expect_render_refuses(b + " --bt-triangles auto --bt-error 95", "--bt-error 95");
    }
    // A file that is not an image, as the environment: refused, the file named.
    const std::string not_image = nlbt::test::source_path("tests/data/gltf/mirror_plane.gltf");
    expect_render_refuses("--backend vulkan --environment " + not_image, "cannot read the image");
    const ProgramRun help = run_program(NLBT_EXE, "render --help", "mirror_args.log");
    CHECK(help.exit_code == 0);
    for (const char* option :
         {"--param", "--bounding", "--bt-triangles", "--atlas", "--max-beams", "--raster", "--lod", "--lod-error",
          "--max-depth", "--placeholders", "--environment", "--bt-error", "--bt-max", "--fresnel", "--small-raster"})
        CHECK_MESSAGE(help.output.find(option) != std::string::npos, option);
}

TEST_CASE("nlbt bench --scene: bad scene names, scales and combinations are refused") {
    expect_bench_refuses("--scene castle --backend vulkan", "--scene castle");
    expect_bench_refuses("--scene teapot --backend embree", "--backend vulkan|gl");
    expect_bench_refuses("--scene teapot --backend metal", "unknown backend 'metal'");
    expect_bench_refuses("--scene teapot --scale huge --backend vulkan", "--scale huge");
    expect_bench_refuses("--scene teapot --backend vulkan --frames 0", "--frames 0");
    expect_bench_refuses("--scene teapot --backend vulkan --embree-frames -1", "--embree-frames -1");
    expect_bench_refuses("--scene teapot --backend vulkan --warmup -1", "--warmup -1");
    expect_bench_refuses("--scene teapot --backend vulkan --bt-triangles 0", "--bt-triangles 0");
    expect_bench_refuses("--scene teapot --backend gl --param q", "--param q");
    const std::string scene = nlbt::test::source_path("tests/data/gltf/mirror_plane.gltf");
    expect_bench_refuses(scene + " --scene teapot --backend vulkan", "not both");
    expect_bench_refuses(scene + " --scale paper --backend vulkan", "--scale applies to --scene");
    expect_bench_refuses("--scene fig8a --backend embree", "--backend vulkan|gl");
    expect_bench_refuses("--scene fig8c --backend vulkan", "--scene fig8c");
    expect_bench_refuses("--scene teapot --backend vulkan --environment fog", "--environment fog");
    expect_bench_refuses("--scene teapot --backend vulkan --max-depth 9", "--max-depth 9");
    expect_bench_refuses("--backend vulkan", "--scene teapot");
}
