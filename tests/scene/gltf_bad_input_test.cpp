// Bad glTF input: each file under tests/data/bad/ must give a one-line InvalidInput naming file and object.
#include <nlbt/gltf.hpp>
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>

using namespace nlbt;

namespace {

// Loads and checks the common shape of every load error; returns the message.
std::string load_error(const std::string& path) {
    auto scene = load_gltf(path);
    if (scene) {
        FAIL_CHECK(path << " loaded, but it should not");
        return {};
    }
    const Error& e = scene.error();
    CHECK(e.kind == ErrorKind::InvalidInput);
    CHECK(e.message.rfind(path + ": ", 0) == 0);  // names the file first
    CHECK(e.message.find('\n') == std::string::npos);
    return e.message;
}

std::vector<uint8_t> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

}  // namespace

TEST_CASE("every bad-input file fails with a message that says what and where") {
    struct Case {
        const char* file;
        const char* fragment;
    };
    const Case cases[] = {
        {"truncated.glb", "truncated GLB: the header says 2140 bytes, the file has 1284"},
        {"bad_magic.glb", "not a GLB file"},
        {"bin_chunk_overrun.glb", "truncated GLB: the BIN chunk"},
        {"malformed.gltf", "malformed JSON: parse error at line 2"},
        {"not_object.gltf", "the JSON root is not an object"},
        {"empty.gltf", "the file is empty"},
        {"version1.gltf", "asset.version is '1.0'"},
        {"missing_bin.gltf", "buffers[0]: file 'missing_bin.bin' not found"},
        {"missing_image.gltf", "images[0]: file 'does_not_exist.png' not found"},
        {"undecodable_image.gltf", "images[0]: cannot decode image"},
        {"accessor_out_of_range.gltf",
         "accessors[0] (POSITION of meshes[0].primitives[0]): byte range 0..96 exceeds bufferViews[0] (length 36)"},
        {"stride_too_small.gltf", "bufferViews[0].byteStride 8 is less than the element size 12"},
        {"view_out_of_buffer.gltf", "bufferViews[1]: byte range 36..4132 exceeds buffers[0] (length 72)"},
        {"index_out_of_range.gltf",
         "accessors[2] (indices of meshes[0].primitives[0]): index 7 at element 5 is out of range (POSITION has 3 "
         "vertices)"},
        {"nan_position.gltf", "accessors[0] (POSITION of meshes[0].primitives[0]): element 1 is NaN"},
        {"infinite_position.gltf", "accessors[0] (POSITION of meshes[0].primitives[0]): element 2 is infinite"},
        {"unsupported_extension.gltf", "extensionsRequired lists KHR_draco_mesh_compression"},
        {"cycle.gltf", "the node graph has a cycle"},
        {"self_cycle.gltf", "nodes[0] lists itself as a child"},
        {"two_parents.gltf", "nodes[3] has two parents (nodes[1] and nodes[2])"},
        {"bad_mesh_ref.gltf", "nodes[0]: meshes[5] does not exist (the file has 1)"},
        {"bad_material_ref.gltf", "meshes[0].primitives[0]: materials[2] does not exist"},
        {"bad_texture_ref.gltf", "materials[0].pbrMetallicRoughness.baseColorTexture: textures[3] does not exist"},
        {"bad_light_ref.gltf", "KHR_lights_punctual.lights[4] does not exist (the file has 1)"},
        {"bad_camera_ref.gltf", "nodes[0]: cameras[0] does not exist (the file has 0)"},
        {"animation_times.gltf",
         "animations[0].samplers[0]: input times are not strictly increasing (key 2: 1 after 1)"},
        {"animation_count.gltf", "animations[0].samplers[0]: output has 2 values for 3 keys"},
        {"sparse_index.gltf", "sparse index 9 at 0 is out of range (count 3)"},
    };
    for (const Case& c : cases) {
        const std::string path = test::source_path(std::string("tests/data/bad/") + c.file);
        CAPTURE(path);
        const std::string message = load_error(path);
        CHECK_MESSAGE(message.find(c.fragment) != std::string::npos, message);
    }
}

TEST_CASE("unreadable files") {
    const std::string missing = test::source_path("tests/data/bad/there_is_no_such_file.gltf");
    CHECK(load_error(missing).find("cannot read file (it does not exist)") != std::string::npos);
    const std::string folder = test::source_path("tests/data/bad");
    CHECK(load_error(folder).find("not a regular file") != std::string::npos);
}

TEST_CASE("warnings carry the file name and do not stop the load") {
    std::vector<std::string> warnings;
    LoadOptions options;
    options.warnings = &warnings;
    const std::string path = test::source_path("tests/data/gltf/modes.gltf");
    REQUIRE(load_gltf(path, options).has_value());
    REQUIRE(warnings.size() == 2);
    for (const auto& w : warnings) CHECK(w.rfind(path + ": ", 0) == 0);
}

// Truncations and byte substitutions of the good files: whatever comes out must be a scene that passes
// validate_scene or a clean one-line error, never a crash (run under ASan/UBSan to make this strong).
TEST_CASE("corrupted copies of the good files never crash the loader") {
    namespace fs = std::filesystem;
    const std::string dir = test::artifact_dir() + "/corrupt_gltf";
    fs::create_directories(dir);
    const std::string source = test::source_path("tests/data/gltf");
    for (const char* side : {"materials.bin", "materials_checker.png"})
        fs::copy_file(source + "/" + side, dir + "/" + side, fs::copy_options::overwrite_existing);

    const char* files[] = {"index_types.gltf", "layout.gltf", "materials.gltf",
                           "animation.gltf",   "box.glb",     "cameras_lights.gltf"};
    const uint8_t replacements[] = {'0', '9', '-', '"', '[', ']', '{', '}', ',', ':', 'e', 0xff, 0x00, 'A'};
    uint32_t rng = 12345;
    auto next = [&rng] { return rng = rng * 1664525u + 1013904223u; };
    int loaded = 0, rejected = 0;
    for (const char* name : files) {
        const std::vector<uint8_t> original = read_bytes(source + "/" + name);
        REQUIRE(!original.empty());
        const std::string path = dir + "/" + name;
        for (int trial = 0; trial < 60; ++trial) {
            std::vector<uint8_t> bytes = original;
            if (trial < 15) {
                bytes.resize(original.size() * size_t(trial) / 15);
            } else {
                for (int k = 0; k < 1 + trial % 3; ++k) {
                    const size_t at = next() % bytes.size();
                    bytes[at] = (trial % 2) ? replacements[next() % sizeof(replacements)] : uint8_t(next() >> 24);
                }
            }
            write_bytes(path, bytes);
            auto scene = load_gltf(path);
            if (scene) {
                ++loaded;
                CHECK(validate_scene(scene.value()).has_value());
            } else {
                ++rejected;
                CHECK(scene.error().kind == ErrorKind::InvalidInput);
                CHECK(scene.error().message.rfind(path + ": ", 0) == 0);
                CHECK(scene.error().message.find('\n') == std::string::npos);
            }
        }
    }
    MESSAGE("corrupted files: " << loaded << " loaded, " << rejected << " rejected");
    CHECK(rejected > 0);
}
