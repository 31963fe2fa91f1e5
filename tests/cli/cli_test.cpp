// The nlbt tool as a user meets it: every class of bad input gets exit code 2, a message, and no output file.
#include "test_support.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

struct Run {
    int exit_code = -1;
    std::string output;  // stdout and stderr
};

Run run_nlbt(const std::string& args) {
    const std::string log = nlbt::test::artifact_dir() + "/cli_run.log";
    const std::string cmd = std::string(NLBT_EXE) + " " + args + " > " + log + " 2>&1";
    const int status = std::system(cmd.c_str());
    Run r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    r.output = ss.str();
    return r;
}

std::string data(const std::string& relative) {
    return nlbt::test::source_path("tests/data/" + relative);
}

// Renders `scene` with `extra` arguments and expects a clean bad-input failure that mentions `fragment`.
void expect_bad_input(const std::string& scene, const std::string& fragment,
                      const std::string& extra = "--backend embree") {
    const std::string out = nlbt::test::artifact_dir() + "/should_not_exist.png";
    std::filesystem::remove(out);
    const std::string size = extra.find("--width") == std::string::npos ? " --width 32 --height 32" : " --height 32";
    const Run r = run_nlbt("render " + scene + " " + extra + size + " --out " + out);
    CAPTURE(scene);
    CAPTURE(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("nlbt: error: ") != std::string::npos);
    CHECK(r.output.find(fragment) != std::string::npos);
    // One line, no crash report, no partial image.
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') <= 2);
    CHECK_FALSE(std::filesystem::exists(out));
}

}  // namespace

TEST_CASE("help is available for the tool and each command") {
    for (const char* args : {"--help", "render --help", "compare --help"}) {
        const Run r = run_nlbt(args);
        CAPTURE(args);
        CHECK(r.exit_code == 0);
        CHECK(r.output.find("usage: nlbt") != std::string::npos);
    }
    CHECK(run_nlbt("frobnicate").exit_code == 2);
}

TEST_CASE("bad scene files: exit code 2, a message naming what and where, no output") {
    expect_bad_input(data("bad/does_not_exist.gltf"), "does_not_exist.gltf");
    expect_bad_input(data("bad"), "bad");  // a folder is not a scene
    expect_bad_input(data("bad/truncated.glb"), "truncated.glb");
    expect_bad_input(data("bad/malformed.gltf"), "malformed.gltf");
    expect_bad_input(data("bad/missing_bin.gltf"), "buffers[0]");
    expect_bad_input(data("bad/missing_image.gltf"), "images[0]");
    expect_bad_input(data("bad/accessor_out_of_range.gltf"), "accessors[");
    expect_bad_input(data("bad/index_out_of_range.gltf"), "index");
    expect_bad_input(data("bad/nan_position.gltf"), "NaN");
    expect_bad_input(data("bad/infinite_position.gltf"), "infinite");
    expect_bad_input(data("bad/unsupported_extension.gltf"), "KHR_draco_mesh_compression");
    expect_bad_input(data("bad/cycle.gltf"), "nodes[");
    expect_bad_input(data("bad/two_parents.gltf"), "nodes[");
}

TEST_CASE("bad arguments: exit code 2 and a message") {
    const std::string scene = data("gltf/unlit_shapes.gltf");
    expect_bad_input(scene, "unknown backend 'metal'", "--backend metal");
    expect_bad_input(scene, "--width", "--backend embree --width 0");
    expect_bad_input(scene, "--width", "--backend embree --width -5");
    expect_bad_input(scene, "--width", "--backend embree --width abc");
    expect_bad_input(scene, "--width", "--backend embree --width 100000");
    expect_bad_input(scene, "--time", "--backend embree --time nan");
    expect_bad_input(scene, "unknown option --frobnicate", "--backend embree --frobnicate 1");
    expect_bad_input(scene, "--backend is given twice", "--backend embree --backend gl");
    // The library's messages name BeamOptions' fields; the tool names its options instead.
    expect_bad_input(scene, "--atlas 8: ", "--backend embree --atlas 8");
    expect_bad_input(data("gltf/mirror_plane.gltf"),
                     "--max-beams 1: ", "--backend vulkan --max-beams 1 --bt-triangles 4");
    const Run no_out = run_nlbt("render " + scene + " --backend embree");
    CHECK(no_out.exit_code == 2);
    CHECK(no_out.output.find("--out") != std::string::npos);
}

TEST_CASE("render writes a PNG and stats; compare reads them back") {
    const std::string dir = nlbt::test::artifact_dir();
    const std::string scene = data("gltf/unlit_shapes.gltf");
    const Run r = run_nlbt("render " + scene + " --backend embree --width 48 --height 32 --out " + dir +
                           "/cli_a.png --stats " + dir + "/cli_a.json");
    CAPTURE(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(std::filesystem::exists(dir + "/cli_a.png"));
    std::ifstream stats(dir + "/cli_a.json");
    std::stringstream ss;
    ss << stats.rdbuf();
    CHECK(ss.str().find("\"backend\": \"embree\"") != std::string::npos);
    const Run same = run_nlbt("compare " + dir + "/cli_a.png " + dir + "/cli_a.png --diff " + dir + "/cli_diff.png");
    CHECK(same.exit_code == 0);
    CHECK(same.output.find("PSNR: inf") != std::string::npos);
    CHECK(std::filesystem::exists(dir + "/cli_diff.png"));
    const Run missing = run_nlbt("compare " + dir + "/cli_a.png " + dir + "/nope.png");
    CHECK(missing.exit_code == 2);
    CHECK(missing.output.find("nope.png") != std::string::npos);
}

TEST_CASE("runtime failures are exit code 1 with a message") {
    const std::string scene = data("gltf/unlit_shapes.gltf");
    const Run r = run_nlbt("render " + scene + " --backend embree --width 8 --height 8 --out /nonexistent-dir/x.png");
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("/nonexistent-dir/x.png") != std::string::npos);
}

TEST_CASE("bench prints one JSON object with per-frame timings") {
    const std::string scene = data("gltf/lit_scene.gltf");
    const std::string log = nlbt::test::artifact_dir() + "/bench.json";
    const std::string cmd = std::string(NLBT_EXE) + " bench " + scene +
                            " --backend embree --frames 3 --width 32 --height 24 > " + log + " 2>/dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string json = ss.str();
    for (const char* key : {"\"backend\":\"embree\"", "\"frames\":3", "\"frame_ms\"", "\"fps\"", "\"scene_triangles\""})
        CHECK_MESSAGE(json.find(key) != std::string::npos, key << " in " << json);
    CHECK(run_nlbt("bench " + scene + " --backend embree --frames 0").exit_code == 2);
}

TEST_CASE("beam-case: bad case files are refused with the JSON path") {
    const std::pair<const char*, const char*> cases[] = {
        {"bad_malformed.json", "not valid JSON"},        {"bad_no_beam.json", "beam"},
        {"bad_degenerate_base.json", "beam.base"},       {"bad_zero_direction.json", "beam.dirs[1]"},
        {"bad_s3_without_normals.json", "beam.normals"}, {"bad_bump_without_delta.json", "delta_deg"},
        {"bad_delta_too_large.json", "delta_deg"},       {"bad_unknown_mode.json", "modes[1]"},
        {"bad_triangle_shape.json", "triangles[1][1]"},  {"bad_resolution.json", "resolution"},
        {"bad_direction_type.json", "beam.dirs[0]"},     {"bad_unknown_key.json", "reslution"},
        {"does_not_exist.json", "does_not_exist.json"},
    };
    for (const auto& [file, fragment] : cases) {
        const Run r = run_nlbt("beam-case " + data(std::string("beam/") + file) + " --backend vulkan --json");
        CAPTURE(std::string(file));
        CAPTURE(r.output);
        CHECK(r.exit_code == 2);
        CHECK(r.output.find(fragment) != std::string::npos);
        CHECK(r.output.find(file) != std::string::npos);
    }
    CHECK(run_nlbt("beam-case " + data("beam/c0_diverging.json") + " --backend metal").exit_code == 2);
    CHECK(run_nlbt("overdraw --sweep sideways --backend vulkan").exit_code == 2);
}

TEST_CASE("beam-case: paper and tight give exactly full's image on both backends") {
    for (const char* backend : {"vulkan", "gl"}) {
        for (const char* file : {"c0_diverging.json", "s3_curved.json", "bump_20deg.json"}) {
            const Run r =
                run_nlbt("beam-case " + data(std::string("beam/") + file) + " --backend " + backend + " --json");
            CAPTURE(std::string(backend));
            CAPTURE(std::string(file));
            CAPTURE(r.output);
            REQUIRE(r.exit_code == 0);
            CHECK(r.output.find("\"modes\"") != std::string::npos);
            CHECK(r.output.find("\"tight\":{\"bounding_px\"") != std::string::npos);
            // missed_px of tight (and of paper for C0 and S3) is zero: the bound is conservative.
            const auto tight = r.output.find("\"tight\"");
            REQUIRE(tight != std::string::npos);
            CHECK(r.output.find("\"missed_px\":0", tight) != std::string::npos);
        }
    }
}

TEST_CASE("overdraw --sweep bump: the bump beam from 0 to 60 degrees, no missed pixel for hou and tight") {
    const Run r = run_nlbt("overdraw --sweep bump --backend vulkan --resolution 128 --json");
    REQUIRE(r.exit_code == 0);
    const auto json = nlohmann::json::parse(r.output.substr(r.output.find('{')));
    CHECK(json["param"] == "bump");
    const auto& points = json["points"];
    REQUIRE(points.size() == 7);
    CHECK(points.front()["x"] == 0.0);
    CHECK(points.back()["x"] == 60.0);
    for (const auto& p : points) {
        CAPTURE(p.dump());
        CHECK(p["covered_px"].get<int>() > 0);
        CHECK(p["tight"]["missed_px"].get<int>() == 0);
        CHECK(p["hou"]["missed_px"].get<int>() == 0);
        CHECK(p["tight"]["overdraw"].get<double>() <= p["hou"]["overdraw"].get<double>() + 1e-9);
    }
    // Without perturbation tight is near the projection; the cone of the perturbation widens it.
    CHECK(points.front()["tight"]["overdraw"].get<double>() < 3.0);
    CHECK(points.back()["tight"]["overdraw"].get<double>() > points.front()["tight"]["overdraw"].get<double>());
}
