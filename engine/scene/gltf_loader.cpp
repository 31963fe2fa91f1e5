// load_gltf: file framing (.gltf / .glb), a JSON pre-check for clear messages, tinygltf parsing, conversion.
//
// tinygltf parses; this loader decides. Before tinygltf sees the file, the GLB framing is checked here and
// the JSON by gltf_precheck.cpp, because tinygltf's messages for those do not say which object failed and it
// drops mistyped fields silently. After parsing, nothing tinygltf read is trusted: the conversion
// (gltf_mesh.cpp, gltf_material.cpp, gltf_nodes.cpp) checks each index and byte range before use, and the
// result passes validate_scene.
//
// Choices worth knowing: orthographic cameras are skipped with a warning (nodes using them act as if they
// had none); point and line primitives, morph targets, skins and weight animations are skipped with a
// warning; a file without scenes draws every root node; texCoord sets other than 0 are kept in the material
// but only TEXCOORD_0 is loaded.
#include <nlbt/gltf.hpp>

#include "scene/gltf_internal.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace nlbt {

namespace {

namespace fs = std::filesystem;

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

Error fail(const std::string& file, const std::string& what) {
    return Error::invalid(file + ": " + what);
}

Result<std::vector<uint8_t>> read_whole_file(const std::string& file, const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return fail(file, "cannot read file (it does not exist)");
    if (!fs::is_regular_file(path, ec)) return fail(file, "cannot read file (it is not a regular file)");
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail(file, std::string("cannot read file (") + std::strerror(errno) + ")");
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return fail(file, "cannot read file (read error)");
    return bytes;
}

uint32_t read_u32(const uint8_t* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// Where the JSON and BIN chunks of a GLB lie, after checking the framing against the file's real size.
struct GlbChunks {
    size_t total = 0;  // the header's length: bytes handed to tinygltf
    const uint8_t* json = nullptr;
    size_t json_size = 0;
    size_t bin_size = 0;  // 0: no BIN chunk
};

Result<GlbChunks> frame_glb(const std::string& file, const std::vector<uint8_t>& bytes) {
    const size_t size = bytes.size();
    if (size < 12) return fail(file, "truncated GLB: " + std::to_string(size) + " bytes, the header alone needs 12");
    const uint32_t version = read_u32(&bytes[4]);
    const uint32_t length = read_u32(&bytes[8]);
    if (version != 2) return fail(file, "GLB container version " + std::to_string(version) + " is not 2");
    if (length > size)
        return fail(file, "truncated GLB: the header says " + std::to_string(length) + " bytes, the file has " +
                              std::to_string(size));
    if (length < 20) return fail(file, "truncated GLB: " + std::to_string(length) + " bytes leave no room for a chunk");
    GlbChunks chunks;
    chunks.total = length;
    const uint32_t json_length = read_u32(&bytes[12]);
    if (read_u32(&bytes[16]) != kChunkJson) return fail(file, "GLB: the first chunk is not JSON");
    if (uint64_t(json_length) + 20 > length)
        return fail(file, "truncated GLB: the JSON chunk of " + std::to_string(json_length) +
                              " bytes runs past the end (" + std::to_string(length) + " bytes)");
    if (json_length == 0) return fail(file, "GLB: the JSON chunk is empty");
    chunks.json = &bytes[20];
    chunks.json_size = json_length;
    const size_t bin_start = 20 + size_t(json_length);
    if (bin_start == length) return chunks;
    if (bin_start + 8 > length)
        return fail(file, "truncated GLB: " + std::to_string(length - bin_start) +
                              " bytes after the JSON chunk are too few for a chunk header");
    const uint32_t bin_length = read_u32(&bytes[bin_start]);
    if (read_u32(&bytes[bin_start + 4]) != kChunkBin) return fail(file, "GLB: the second chunk is not BIN");
    if (uint64_t(bin_start) + 8 + bin_length > length)
        return fail(file, "truncated GLB: the BIN chunk of " + std::to_string(bin_length) +
                              " bytes runs past the end (" + std::to_string(length) + " bytes)");
    if (bin_length < 4 || bin_length % 4 != 0)
        return fail(file,
                    "GLB: the BIN chunk length " + std::to_string(bin_length) + " is not a positive multiple of 4");
    chunks.bin_size = bin_length;
    return chunks;
}

// tinygltf's file access without its shell-style path expansion; the pre-check has already found each file.
tinygltf::FsCallbacks plain_file_access() {
    tinygltf::FsCallbacks callbacks{};
    callbacks.FileExists = [](const std::string& path, void*) {
        std::error_code ec;
        return fs::is_regular_file(path, ec);
    };
    callbacks.ExpandFilePath = [](const std::string& path, void*) { return path; };
    callbacks.ReadWholeFile = [](std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
        std::ifstream in(path, std::ios::binary);
        if (!in) {
            if (err) *err += "cannot open " + path;
            return false;
        }
        out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        return !in.bad();
    };
    callbacks.WriteWholeFile = nullptr;
    callbacks.user_data = nullptr;
    return callbacks;
}

// Keeps the encoded bytes of URI images for decode_image. Images in bufferViews are skipped: tinygltf hands
// them over without a bounds check, so they are read later through a checked view.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
    if (image->bufferView >= 0) return true;
    if (bytes && size > 0) image->image.assign(bytes, bytes + size);
    return true;
}

// tinygltf's messages end in newlines and may hold several lines; ours are one line.
std::string one_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
    std::replace(text.begin(), text.end(), '\n', ';');
    return text.empty() ? std::string("unknown error") : text;
}

}  // namespace

Result<Scene> load_gltf(const std::string& path, const LoadOptions& options) {
    const std::string& file = path;
    auto bytes = read_whole_file(file, path);
    if (!bytes) return bytes.error();
    if (bytes->size() > size_t(UINT32_MAX)) return fail(file, "file is larger than 4 GiB");
    const std::string base_dir = fs::path(path).parent_path().string();

    tinygltf::TinyGLTF parser;
    parser.SetFsCallbacks(plain_file_access());
    parser.SetImageLoader(&keep_encoded_image, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    bool parsed = false;
    const bool is_glb = bytes->size() >= 4 && read_u32(bytes->data()) == kGlbMagic;
    if (is_glb) {
        auto chunks = frame_glb(file, *bytes);
        if (!chunks) return chunks.error();
        NLBT_TRY(gltf::precheck_json(file, base_dir, chunks->json, chunks->json_size, {true, chunks->bin_size}));
        parsed = parser.LoadBinaryFromMemory(&model, &err, &warn, bytes->data(), unsigned(chunks->total), base_dir);
    } else {
        if (fs::path(path).extension() == ".glb") return fail(file, "not a GLB file (the magic 'glTF' is missing)");
        if (bytes->empty()) return fail(file, "the file is empty");
        NLBT_TRY(gltf::precheck_json(file, base_dir, bytes->data(), bytes->size(), {}));
        parsed = parser.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes->data()),
                                            unsigned(bytes->size()), base_dir);
    }
    if (!parsed) return fail(file, one_line(err));
    if (options.warnings && !warn.empty()) options.warnings->push_back(file + ": " + one_line(warn));

    const gltf::Context ctx{model, file, options.warnings};
    Scene scene;
    scene.source = file;
    std::vector<bool> orthographic;
    NLBT_TRY(gltf::convert_textures(ctx, scene));
    NLBT_TRY(gltf::convert_materials(ctx, scene));
    NLBT_TRY(gltf::convert_meshes(ctx, scene));
    NLBT_TRY(gltf::convert_cameras_and_lights(ctx, scene, orthographic));
    NLBT_TRY(gltf::convert_nodes(ctx, scene, orthographic));
    NLBT_TRY(gltf::convert_animations(ctx, scene));
    NLBT_TRY(validate_scene(scene));
    return scene;
}

}  // namespace nlbt
