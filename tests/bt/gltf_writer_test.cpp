// The glTF writer: .gltf with a .bin, embedded .gltf and .glb, read back as JSON and by tinygltf.
#include "scene/gltf_writer.hpp"
#include "scenes/dynamic_scene.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>
#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace nlbt {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

fs::path out_dir() {
    const fs::path dir = fs::path(test::artifact_dir()) / "gltf_writer";
    fs::create_directories(dir);
    return dir;
}

// The small Fig. 1 scene plus one of everything else the writer knows.
Scene test_scene() {
    Scene s = samples::build_mirror_teapot_scene({samples::SceneScale::Small}).scene;
    Material glass;
    glass.name = "glass";
    glass.transmission = 1.0f;
    glass.ior = 1.33f;
    s.materials.push_back(glass);
    Material glow;
    glow.name = "glow";
    glow.unlit = true;
    s.materials.push_back(glow);
    s.meshes[1].primitives[0].material = int(s.materials.size()) - 2;  // the floor turns to glass
    Light spot;
    spot.name = "spot";
    spot.type = LightType::Spot;
    spot.range = 30.0f;
    spot.inner_cone_angle = 0.2f;
    spot.outer_cone_angle = 0.4f;
    s.lights.push_back(spot);
    Node holder;
    holder.name = "spot holder";
    holder.light = int(s.lights.size()) - 1;
    holder.matrix = glm::mat4(1.0f);
    (*holder.matrix)[3] = glm::vec4(1.0f, 6.0f, 2.0f, 1.0f);
    s.nodes.push_back(holder);
    s.nodes[0].children.push_back(int(s.nodes.size()) - 1);  // under the teapot
    s.cameras[0].zfar.reset();
    Animation spin;
    spin.name = "spin";
    AnimationChannel c;
    c.node = 0;
    c.path = AnimationPath::Rotation;
    c.times = {0.0f, 1.0f};
    c.values = {{0, 0, 0, 1}, {0, 0.7071f, 0, 0.7071f}};
    spin.channels.push_back(c);
    s.animations.push_back(spin);
    return s;
}

size_t accessors_expected(const Scene& s) {
    size_t n = 0;
    for (const Mesh& m : s.meshes)
        for (const Primitive& p : m.primitives) n += 2 + (p.normals.empty() ? 0 : 1) + (p.texcoords.empty() ? 0 : 1);
    for (const Animation& a : s.animations) n += 2 * a.channels.size();
    return n;
}

void check_structure(const nlohmann::json& j, const Scene& s) {
    CHECK(j["asset"]["version"] == "2.0");
    CHECK(j["nodes"].size() == s.nodes.size());
    CHECK(j["meshes"].size() == s.meshes.size());
    CHECK(j["materials"].size() == s.materials.size());
    CHECK(j["accessors"].size() == accessors_expected(s));
    CHECK(j["scenes"][0]["nodes"].size() == s.roots.size());
    CHECK(j["images"].size() == 1);
    CHECK(j["images"][0]["mimeType"] == "image/png");
    CHECK(j["images"][0].contains("bufferView"));
    CHECK(j["textures"].size() == 1);
    CHECK(j["animations"].size() == 1);
    const auto& used = j["extensionsUsed"];
    for (const char* e :
         {"KHR_materials_unlit", "KHR_materials_transmission", "KHR_materials_ior", "KHR_lights_punctual"})
        CHECK(std::find(used.begin(), used.end(), e) != used.end());
    CHECK(j["extensions"]["KHR_lights_punctual"]["lights"].size() == 2);
    CHECK(j["extensions"]["KHR_lights_punctual"]["lights"][1]["type"] == "spot");
    CHECK(j["nodes"].back()["extensions"]["KHR_lights_punctual"]["light"] == 1);
    CHECK(j["nodes"].back()["matrix"][13] == doctest::Approx(6.0));
    CHECK_FALSE(j["cameras"][0]["perspective"].contains("zfar"));  // infinite
    // Defaults (metallic 1, roughness 1) may be left out of the JSON.
    const auto& mirror = j["materials"][0]["pbrMetallicRoughness"];
    CHECK(mirror.value("metallicFactor", 1.0) == 1.0);
    CHECK(mirror.value("roughnessFactor", 1.0) == 0.0);
    const auto& glass = j["materials"][s.materials.size() - 2];
    CHECK(glass["extensions"]["KHR_materials_transmission"]["transmissionFactor"] == 1.0);
    CHECK(glass["extensions"]["KHR_materials_ior"]["ior"] == doctest::Approx(1.33));
    // The teapot's positions: count and bounds.
    const auto& position = j["accessors"][j["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()];
    CHECK(position["count"] == s.meshes[0].primitives[0].positions.size());
    CHECK(position["max"][1] == doctest::Approx(3.15).epsilon(1e-4));
}

void check_loads(const fs::path& path, bool binary, const Scene& s) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const bool loaded = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                               : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
    INFO(err);
    REQUIRE(loaded);
    CHECK(err.empty());
    CHECK(model.meshes.size() == s.meshes.size());
    REQUIRE(model.images.size() == 1);
    CHECK(model.images[0].width == s.images[0].width);
    CHECK(std::memcmp(model.images[0].image.data(), s.images[0].rgba.data(), s.images[0].rgba.size()) == 0);
    const tinygltf::Accessor& indices = model.accessors[size_t(model.meshes[2].primitives[0].indices)];
    CHECK(indices.count == s.meshes[2].primitives[0].indices.size());
}

TEST_CASE("gltf writer: .gltf with a .bin beside it") {
    const Scene s = test_scene();
    const fs::path path = out_dir() / "teapot_scene.gltf";
    REQUIRE(write_gltf(s, path.string()).has_value());
    const nlohmann::json j = nlohmann::json::parse(read_all(path));
    check_structure(j, s);
    CHECK(j["buffers"][0]["uri"] == "teapot_scene.bin");
    CHECK(fs::file_size(out_dir() / "teapot_scene.bin") == j["buffers"][0]["byteLength"].get<size_t>());
    check_loads(path, false, s);
    CHECK_FALSE(fs::exists(path.string() + ".tmp-nlbt"));
}

TEST_CASE("gltf writer: embedded .gltf and .glb") {
    const Scene s = test_scene();
    GltfWriteOptions embedded;
    embedded.embed_buffers = true;
    const fs::path gltf = out_dir() / "embedded.gltf";
    REQUIRE(write_gltf(s, gltf.string(), embedded).has_value());
    const nlohmann::json j = nlohmann::json::parse(read_all(gltf));
    check_structure(j, s);
    CHECK(j["buffers"][0]["uri"].get<std::string>().rfind("data:application/octet-stream;base64,", 0) == 0);
    CHECK_FALSE(fs::exists(out_dir() / "embedded.bin"));
    check_loads(gltf, false, s);

    const fs::path glb = out_dir() / "teapot_scene.glb";
    REQUIRE(write_gltf(s, glb.string()).has_value());
    const std::string bytes = read_all(glb);
    REQUIRE(bytes.size() > 28);
    uint32_t header[5];
    std::memcpy(header, bytes.data(), sizeof(header));
    CHECK(header[0] == 0x46546C67u);
    CHECK(header[1] == 2);
    CHECK(header[2] == bytes.size());
    CHECK(header[4] == 0x4E4F534Au);
    const nlohmann::json k = nlohmann::json::parse(bytes.substr(20, header[3]));
    check_structure(k, s);
    CHECK_FALSE(k["buffers"][0].contains("uri"));
    uint32_t bin_chunk[2];
    std::memcpy(bin_chunk, bytes.data() + 20 + header[3], sizeof(bin_chunk));
    CHECK(bin_chunk[1] == 0x004E4942u);
    CHECK(bin_chunk[0] >= k["buffers"][0]["byteLength"].get<uint32_t>());
    check_loads(glb, true, s);
}

TEST_CASE("gltf writer: bad requests are errors and leave nothing behind") {
    Scene s = test_scene();
    auto ext = write_gltf(s, (out_dir() / "scene.obj").string());
    REQUIRE_FALSE(ext.has_value());
    CHECK(ext.error().kind == ErrorKind::InvalidInput);
    auto dir = write_gltf(s, (out_dir() / "no such folder" / "scene.gltf").string());
    REQUIRE_FALSE(dir.has_value());
    CHECK(dir.error().kind == ErrorKind::Runtime);
    s.meshes[0].primitives[0].indices.back() = 1000000;
    const fs::path bad = out_dir() / "bad.gltf";
    auto refs = write_gltf(s, bad.string());
    REQUIRE_FALSE(refs.has_value());
    CHECK(refs.error().message.find("meshes[0].primitives[0]") != std::string::npos);
    CHECK_FALSE(fs::exists(bad));
    CHECK_FALSE(fs::exists(out_dir() / "bad.bin"));
}

}  // namespace
}  // namespace nlbt
