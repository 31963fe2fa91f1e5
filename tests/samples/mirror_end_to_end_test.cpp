// The mirror paths end to end on the backend under test, small: mirror_teapot --compare (two frames),
// `nlbt bench --scene teapot` and `nlbt render` of a glTF mirror scene, including the errors only a frame can show.
#include "program_run.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace {

using nlbt::test::artifact_dir;
using nlbt::test::backend_label;
using nlbt::test::ProgramRun;
using nlbt::test::run_program;

nlohmann::json read_json(const std::string& path) {
    std::ifstream f(path);
    return nlohmann::json::parse(f, nullptr, false);
}

std::string log_name() {
    return "mirror_e2e_" + backend_label() + ".log";
}

// Few BT triangles and a small atlas keep the beam passes short on a software rasterizer (the default two levels:
// about 700 beams in the second).
const std::string kSmallBeams = " --bt-triangles 64 --atlas 256";

}  // namespace

TEST_CASE("mirror_teapot --compare: images, the side-by-side strip and the error statistics of every frame") {
    const std::string out = artifact_dir() + "/mirror_teapot_" + backend_label();
    std::filesystem::remove_all(out);
    const std::string gltf = out + "_scene.glb";
    const ProgramRun r = run_program(MIRROR_TEAPOT_EXE,
                                     "--backend " + backend_label() +
                                         " --width 128 --height 96 --frames 2 --time 0.5 "
                                         "--compare --out " +
                                         out + " --write-gltf " + gltf + kSmallBeams,
                                     log_name());
    CAPTURE(r.output);
    REQUIRE(r.exit_code == 0);
    const std::string b = out + "/" + backend_label();
    for (const char* suffix : {"_0000.png", "_0001.png", "_0000_embree.png", "_0001_compare.png", "_stats.json"}) {
        const std::string file = b + suffix;
        CHECK_MESSAGE(std::filesystem::exists(file), file);
    }
    CHECK(std::filesystem::exists(gltf));
    CHECK(r.output.find("mirror pixels within 16/255") != std::string::npos);
    CHECK(r.output.find("frame 2 of 2") != std::string::npos);  // progress

    const nlohmann::json stats = read_json(b + "_stats.json");
    REQUIRE(stats.is_object());
    CHECK(stats["backend"] == backend_label());
    REQUIRE(stats["frames"].size() == 2);
    for (const auto& frame : stats["frames"]) {
        CAPTURE(frame.dump());
        CHECK(frame["beams"].get<int>() > 0);
        REQUIRE(frame["beams_per_level"].size() == 2);  // the teapot sees its spout, handle and lid
        CHECK(frame["beams_per_level"][0].get<int>() + frame["beams_per_level"][1].get<int>() ==
              frame["beams"].get<int>());
        CHECK(frame["atlas_bytes"].get<uint64_t>() == 256ull * 256 * (16 + 4 + 2 * 16));
        CHECK(frame["pairs_drawn"].get<int>() <= frame["pairs_before_cull"].get<int>());
        const auto& c = frame["compare"];
        // The teapot stands in the middle of the view: a good share of the pixels are mirror.
        CHECK(c["mirror_pixels"].get<int>() > 128 * 96 / 50);
        CHECK(c["mirror_pixels"].get<int>() < 128 * 96 / 2);
        CHECK(c["mirror_within_16"].get<double>() >= 0.0);
        CHECK(c["mirror_within_16"].get<double>() <= 1.0);
        // Outside the mirror both draw the same eye pass: nearly every pixel agrees.
        CHECK(c["all_within_8"].get<double>() > 0.8);
    }
    // The frames differ: the scene moves.
    CHECK(stats["frames"][0]["time"] != stats["frames"][1]["time"]);

    // The written scene loads and renders through `nlbt render` (beam traced: it has a mirror).
    const std::string png = out + "/from_gltf.png", json = out + "/from_gltf.json";
    const ProgramRun render = run_program(NLBT_EXE,
                                          "render " + gltf + " --backend " + backend_label() +
                                              " --width 96 --height 64 --out " + png + " --stats " + json + kSmallBeams,
                                          log_name());
    CAPTURE(render.output);
    REQUIRE(render.exit_code == 0);
    CHECK(std::filesystem::exists(png));
    const nlohmann::json render_stats = read_json(json);
    REQUIRE(render_stats.contains("beam"));
    CHECK(render_stats["beam"]["beams"].get<int>() > 0);
    CHECK(render_stats["beam"]["param"] == "s3");
    CHECK(render_stats["beam"]["bounding"] == "tight");
}

TEST_CASE("mirror_teapot --in-flight: frames recorded back to back, their time per frame in the stats") {
    const std::string out = artifact_dir() + "/mirror_teapot_in_flight_" + backend_label();
    std::filesystem::remove_all(out);
    const ProgramRun r =
        run_program(MIRROR_TEAPOT_EXE,
                    "--backend " + backend_label() + " --width 96 --height 64 --in-flight 3 --out " + out + kSmallBeams,
                    log_name());
    CAPTURE(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("3 frame(s) in flight") != std::string::npos);
    const nlohmann::json stats = read_json(out + "/" + backend_label() + "_stats.json");
    REQUIRE(stats.is_object());
    CHECK(stats["frames"].size() == 1);  // the --frames loop's, as without the option
    REQUIRE(stats.contains("in_flight"));
    const auto& f = stats["in_flight"];
    CHECK(f["frames"].get<int>() == 3);
    CHECK(f["ms_per_frame"].get<double>() > 0.0);
    REQUIRE(f["cpu_ms_per_frame"].size() == 3);
    for (const auto& ms : f["cpu_ms_per_frame"]) CHECK(ms.get<double>() > 0.0);
}

namespace {

// Runs a sample program with --compare at 128x96 (small BT meshes and atlas), checks the files it writes and returns
// its one frame's statistics.
nlohmann::json sample_compare_frame(const char* exe, const std::string& name, const std::string& beam_options) {
    const std::string out = artifact_dir() + "/" + name + "_" + backend_label();
    std::filesystem::remove_all(out);
    const ProgramRun r = run_program(exe,
                                     "--backend " + backend_label() + " --width 128 --height 96 --time 0.7 --compare " +
                                         beam_options + " --out " + out,
                                     log_name());
    CAPTURE(r.output);
    REQUIRE(r.exit_code == 0);
    const std::string b = out + "/" + backend_label();
    for (const char* suffix : {".png", "_embree.png", "_compare.png", "_stats.json"}) {
        const std::string file = b + suffix;
        CHECK_MESSAGE(std::filesystem::exists(file), file);
    }
    const nlohmann::json stats = read_json(b + "_stats.json");
    REQUIRE(stats.is_object());
    REQUIRE(stats["frames"].size() == 1);
    return stats["frames"][0];
}

}  // namespace

TEST_CASE("multi_bounce --compare: two teapots at depth 2, the reference to the same depth, under the sky") {
    const nlohmann::json frame =
        sample_compare_frame(MULTI_BOUNCE_EXE, "multi_bounce", "--bt-triangles 48 --atlas 512");
    CAPTURE(frame.dump());
    REQUIRE(frame["beams_per_level"].size() == 2);  // each teapot shows the other: a second level
    CHECK(frame["beams_per_level"][1].get<int>() > 0);
    CHECK(frame["unmapped_mirror_px"].get<int>() == 0);
    const auto& c = frame["compare"];
    CHECK(c["mirror_pixels"].get<int>() > 128 * 96 / 30);
    CHECK(c["all_within_8"].get<double>() > 0.8);  // the sky and the floor: the same eye pass
}

TEST_CASE("refraction --compare: a glass sphere into and out of the glass, the refractor's pixels compared") {
    const nlohmann::json frame = sample_compare_frame(REFRACTION_EXE, "refraction", "--bt-triangles 96 --atlas 512");
    CAPTURE(frame.dump());
    REQUIRE(frame["beams_per_level"].size() == 2);  // into the sphere, and out of it
    CHECK(frame["beams_per_level"][1].get<int>() > 0);
    REQUIRE(frame["bt_meshes"].size() == 1);
    CHECK(frame["bt_meshes"][0]["bt_triangles"].get<int>() >= 95);
    const auto& c = frame["compare"];
    CHECK(c["mirror_pixels"].get<int>() > 128 * 96 / 40);  // the glass counts as a specular surface
    CHECK(c["all_within_8"].get<double>() > 0.8);
}

TEST_CASE("nlbt bench --scene fig8b: the glass sphere, two levels, every mode") {
    const std::string path = artifact_dir() + "/bench_fig8b_" + backend_label() + ".json";
    const std::string cmd = std::string(NLBT_EXE) + " bench --scene fig8b --backend " + backend_label() +
                            " --frames 1 --embree-frames 1 --warmup 0 --width 64 --height 48 --json" + kSmallBeams +
                            " > " + path + " 2>/dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    const nlohmann::json j = read_json(path);
    CAPTURE(j.dump());
    CHECK(j["scene"].get<std::string>().find("fig8b") != std::string::npos);
    for (const char* mode : {"paper", "hou", "tight"}) {
        CAPTURE(mode);
        REQUIRE(j["modes"][mode]["beams_per_level"].size() == 2);
        CHECK(j["modes"][mode]["beams_per_level"][1].get<int>() > 0);
    }
}

TEST_CASE("nlbt bench --scene teapot: every bounding mode of one run in the bench JSON") {
    const std::string path = artifact_dir() + "/bench_teapot_" + backend_label() + ".json";
    const std::string cmd = std::string(NLBT_EXE) + " bench --scene teapot --scale small --backend " + backend_label() +
                            " --frames 1 --embree-frames 1 --warmup 0 --width 96 --height 64 --json" + kSmallBeams +
                            " > " + path + " 2>/dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    const nlohmann::json j = read_json(path);
    REQUIRE(j.is_object());
    CAPTURE(j.dump());
    CHECK(j["backend"] == backend_label());
    CHECK(j["width"] == 96);
    CHECK(j["height"] == 64);
    CHECK(j["warmup"] == 0);
    for (const char* mode : {"paper", "hou", "tight"}) {
        CAPTURE(mode);
        const auto& m = j["modes"][mode];
        CHECK(m["fps"].get<double>() > 0.0);
        REQUIRE(m["beams_per_level"].size() == 2);  // the default depth; the teapot sees itself
        CHECK(m["beams_per_level"][0].get<double>() + m["beams_per_level"][1].get<double>() ==
              doctest::Approx(m["beams"].get<double>()));
        // GPU time of the stages where the device has timestamps (both of this machine's drivers do).
        CHECK(m["gpu_ms"].is_object());
        if (m["gpu_ms"].is_object()) {
            CHECK(m["gpu_ms"]["beams"].get<double>() > 0.0);
            CHECK(m["gpu_ms"]["shade"].get<double>() > 0.0);
            // One queue, and the frame waits for its image: the GPU's spans fit in the frame's wall time.
            const double gpu = m["gpu_ms"]["beams"].get<double>() + m["gpu_ms"]["shade"].get<double>() +
                               m["gpu_ms"]["composite"].get<double>();
            CHECK(gpu <= m["ms"]["wall"].get<double>() * 1.05 + 1.0);
        }
        for (const char* stage : {"tree", "cull", "beams", "composite", "total"}) CHECK(m["ms"].contains(stage));
        CHECK(m["beams"].get<double>() > 0.0);
        CHECK(m["scene_triangles"].get<double>() > 2000.0);
        CHECK(m["pairs_drawn"].get<double>() > 0.0);
        CHECK(m["fragments"].get<double>() > 0.0);
        CHECK(m["overdraw"].get<double>() >= 1.0);
    }
    // The same beams in every mode: only the bounding triangles differ.
    CHECK(j["modes"]["paper"]["beams"] == j["modes"]["hou"]["beams"]);
    CHECK(j["embree"]["ms"].get<double>() > 0.0);
    CHECK(j["ratio_paper_over_hou"].get<double>() > 0.0);
    CHECK(j["ratio_tight_over_hou"].get<double>() > 0.0);
}

TEST_CASE("beam budget and atlas size are checked on the frame: exit code 2, the option named, no image") {
    const std::string out = artifact_dir() + "/mirror_budget_" + backend_label();
    std::filesystem::remove_all(out);
    const std::string base = "--backend " + backend_label() + " --width 64 --height 48 --bt-triangles 64 --out " + out;
    const ProgramRun beams = run_program(MIRROR_TEAPOT_EXE, base + " --max-beams 3", log_name());
    CAPTURE(beams.output);
    CHECK(beams.exit_code == 2);
    CHECK(beams.output.find("mirror_teapot: error: ") != std::string::npos);
    CHECK(beams.output.find("beams") != std::string::npos);
    const ProgramRun atlas = run_program(MIRROR_TEAPOT_EXE, base + " --atlas 32", log_name());
    CAPTURE(atlas.output);
    CHECK(atlas.exit_code == 2);
    CHECK(atlas.output.find("atlas") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out + "/" + backend_label() + ".png"));
}
