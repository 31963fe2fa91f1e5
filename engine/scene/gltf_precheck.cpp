// The JSON pre-check of a glTF file: syntax, version, required extensions, field types, and every URI's target.
//
// tinygltf ignores a field of the wrong type (a mesh whose "primitives" is not an array loads with no
// primitives) and reports missing files or undecodable data URIs without saying which object failed, so
// all of that is checked here, before tinygltf parses, with the glTF object named in each message.
#include "scene/gltf_internal.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <vector>

namespace nlbt::gltf {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::array<const char*, 6> kSupportedExtensions = {"KHR_materials_unlit",   "KHR_materials_transmission",
                                                             "KHR_materials_ior",     "KHR_lights_punctual",
                                                             "KHR_mesh_quantization", kBumpExtension};

Error fail(const std::string& file, const std::string& what) {
    return Error::invalid(file + ": " + what);
}

// The same decoding tinygltf applies to URIs before opening them, so that the check here finds what it will.
std::string decode_uri(const std::string& s) {
    auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;
    };
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '+') {
            out += ' ';
        } else if (s[i] == '%' && s.size() > i + 2) {
            out += char(hex(s[i + 1]) << 4 | hex(s[i + 2]));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

// Bytes a base64 payload decodes to, counted the way tinygltf decodes (it stops at '=' or a foreign char).
size_t base64_size(const std::string& payload) {
    size_t n = 0;
    for (char c : payload) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/')) break;
        ++n;
    }
    return n / 4 * 3 + (n % 4 ? n % 4 - 1 : 0);
}

std::string data_uri_payload(const std::string& uri, std::initializer_list<const char*> prefixes) {
    for (const char* p : prefixes)
        if (uri.rfind(p, 0) == 0) return uri.substr(std::strlen(p));
    return {};
}

// An external file a URI names, checked to exist; returns its size.
Result<uintmax_t> check_external(const std::string& file, const std::string& base_dir, const std::string& who,
                                 const std::string& uri) {
    if (uri.find("://") != std::string::npos)
        return fail(file, who + ": URI '" + uri + "' is not a relative file path");
    const std::string decoded = decode_uri(uri);
    const std::string path = base_dir.empty() ? decoded : base_dir + "/" + decoded;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        return fail(file, who + ": file '" + uri + "' not found (looked for " + path + ")");
    const uintmax_t size = fs::file_size(path, ec);
    if (ec) return fail(file, who + ": file '" + uri + "' cannot be read (" + ec.message() + ")");
    return size;
}

Status precheck_buffers(const std::string& file, const std::string& base_dir, const json& doc, const Framing& framing) {
    auto it = doc.find("buffers");
    if (it == doc.end() || !it->is_array()) return ok();
    for (size_t i = 0; i < it->size(); ++i) {
        const json& b = (*it)[i];
        const std::string name = ref("buffers", i);
        if (!b.is_object()) return fail(file, name + " is not an object");
        auto length_it = b.find("byteLength");
        if (length_it == b.end() || !length_it->is_number_unsigned() || length_it->get<uint64_t>() == 0)
            return fail(file, name + ".byteLength is missing or not a positive integer");
        const uint64_t length = length_it->get<uint64_t>();
        auto uri_it = b.find("uri");
        if (uri_it != b.end() && !uri_it->is_string()) return fail(file, name + ".uri is not a string");
        const std::string uri = uri_it == b.end() ? std::string() : uri_it->get<std::string>();
        if (uri.empty()) {
            if (!framing.glb || i != 0) return fail(file, name + " has no uri (only a GLB's first buffer may omit it)");
            if (framing.bin_size == 0)
                return fail(file, name + " refers to the GLB's BIN chunk, but the file has none");
            if (framing.bin_size < length)
                return fail(file, name + ".byteLength " + std::to_string(length) + " exceeds the GLB's BIN chunk (" +
                                      std::to_string(framing.bin_size) + " bytes)");
        } else if (uri.rfind("data:", 0) == 0) {
            const std::string payload = data_uri_payload(
                uri, {"data:application/octet-stream;base64,", "data:application/gltf-buffer;base64,"});
            if (payload.empty())
                return fail(file, name +
                                      ": unsupported data URI (expected base64 application/octet-stream or "
                                      "application/gltf-buffer)");
            if (base64_size(payload) != length)
                return fail(file, name + ": data URI holds " + std::to_string(base64_size(payload)) +
                                      " bytes, byteLength says " + std::to_string(length));
        } else {
            auto size = check_external(file, base_dir, name, uri);
            if (!size) return size.error();
            if (*size != length)  // tinygltf insists on an exact match
                return fail(file, name + ": file '" + uri + "' has " + std::to_string(*size) +
                                      " bytes, byteLength says " + std::to_string(length));
        }
    }
    return ok();
}

Status precheck_images(const std::string& file, const std::string& base_dir, const json& doc) {
    auto it = doc.find("images");
    if (it == doc.end() || !it->is_array()) return ok();
    for (size_t i = 0; i < it->size(); ++i) {
        const json& image = (*it)[i];
        const std::string name = ref("images", i);
        if (!image.is_object()) return fail(file, name + " is not an object");
        auto uri_it = image.find("uri");
        const bool has_view = image.contains("bufferView");
        if (uri_it == image.end()) {
            if (!has_view) return fail(file, name + " has neither uri nor bufferView");
            continue;
        }
        if (has_view) return fail(file, name + " has both uri and bufferView");
        if (!uri_it->is_string()) return fail(file, name + ".uri is not a string");
        const std::string uri = uri_it->get<std::string>();
        if (uri.rfind("data:", 0) == 0) {
            if (data_uri_payload(uri, {"data:image/png;base64,", "data:image/jpeg;base64,", "data:image/bmp;base64,",
                                       "data:image/gif;base64,"})
                    .empty())
                return fail(file, name + ": unsupported data URI (expected base64 PNG, JPEG, BMP or GIF)");
        } else {
            auto size = check_external(file, base_dir, name, uri);
            if (!size) return size.error();
            if (*size == 0) return fail(file, name + ": file '" + uri + "' is empty");
        }
    }
    return ok();
}

// ---- field types: what tinygltf would silently replace by a default ----

enum class Kind { Index, Integer, Number, Boolean, String, Object, Indices, Numbers, Objects };

const char* kind_text(Kind kind) {
    switch (kind) {
        case Kind::Index: return "a non-negative integer";
        case Kind::Integer: return "an integer";
        case Kind::Number: return "a number";
        case Kind::Boolean: return "a boolean";
        case Kind::String: return "a string";
        case Kind::Object: return "an object";
        case Kind::Indices: return "an array of non-negative integers";
        case Kind::Numbers: return "an array of numbers";
        case Kind::Objects: return "an array of objects";
    }
    return "";
}

bool is_index(const json& v) {
    return v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
}

bool matches(const json& v, Kind kind) {
    auto all = [&](auto&& test) { return v.is_array() && std::all_of(v.begin(), v.end(), test); };
    switch (kind) {
        case Kind::Index: return is_index(v);
        case Kind::Integer: return v.is_number_integer();
        case Kind::Number: return v.is_number();
        case Kind::Boolean: return v.is_boolean();
        case Kind::String: return v.is_string();
        case Kind::Object: return v.is_object();
        case Kind::Indices: return all([](const json& e) { return is_index(e); });
        case Kind::Numbers: return all([](const json& e) { return e.is_number(); });
        case Kind::Objects: return all([](const json& e) { return e.is_object(); });
    }
    return false;
}

struct Field {
    const char* key;
    Kind kind;
    bool required = false;
};

// Checks the fields of obj that are present (and that the required ones are); "extensions" and "extras"
// are checked for every object: extensions must map names to objects, as tinygltf drops anything else.
// An empty name is the document itself.
Status check_fields(const std::string& file, const json& obj, const std::string& name,
                    const std::vector<Field>& fields) {
    if (!obj.is_object()) return fail(file, name + " is not an object");
    const std::string prefix = name.empty() ? std::string() : name + ".";
    for (const Field& f : fields) {
        auto it = obj.find(f.key);
        if (it == obj.end()) {
            if (f.required) return fail(file, prefix + f.key + " is missing");
            continue;
        }
        if (!matches(*it, f.kind)) return fail(file, prefix + f.key + " is not " + kind_text(f.kind));
    }
    if (auto it = obj.find("name"); it != obj.end() && !it->is_string())
        return fail(file, prefix + "name is not a string");
    if (auto it = obj.find("extensions"); it != obj.end()) {
        if (!it->is_object()) return fail(file, prefix + "extensions is not an object");
        for (const auto& [key, value] : it->items())
            if (!value.is_object()) return fail(file, prefix + "extensions." + key + " is not an object");
    }
    return ok();
}

// The member `key` of obj, or null when absent.
const json& member(const json& obj, const char* key) {
    static const json kNull;
    auto it = obj.find(key);
    return it == obj.end() ? kNull : *it;
}

// Runs check(element, name) over an array member of objects (already type-checked as Objects).
template <typename Check>
Status each(const json& obj, const char* key, const std::string& prefix, Check&& check) {
    const json& array = member(obj, key);
    if (!array.is_array()) return ok();
    for (size_t i = 0; i < array.size(); ++i)
        NLBT_TRY(check(array[i], prefix + std::string(key) + "[" + std::to_string(i) + "]"));
    return ok();
}

Status check_texture_info(const std::string& file, const json& parent, const char* key, const std::string& name) {
    const json& info = member(parent, key);
    if (info.is_null()) return ok();
    return check_fields(
        file, info, name + "." + key,
        {{"index", Kind::Index, true}, {"texCoord", Kind::Index}, {"scale", Kind::Number}, {"strength", Kind::Number}});
}

Status check_material(const std::string& file, const json& m, const std::string& name) {
    NLBT_TRY(check_fields(file, m, name,
                          {{"pbrMetallicRoughness", Kind::Object},
                           {"normalTexture", Kind::Object},
                           {"occlusionTexture", Kind::Object},
                           {"emissiveTexture", Kind::Object},
                           {"emissiveFactor", Kind::Numbers},
                           {"alphaMode", Kind::String},
                           {"alphaCutoff", Kind::Number},
                           {"doubleSided", Kind::Boolean}}));
    for (const char* key : {"normalTexture", "occlusionTexture", "emissiveTexture"})
        NLBT_TRY(check_texture_info(file, m, key, name));
    if (const json& pbr = member(m, "pbrMetallicRoughness"); !pbr.is_null()) {
        const std::string pbr_name = name + ".pbrMetallicRoughness";
        NLBT_TRY(check_fields(file, pbr, pbr_name,
                              {{"baseColorFactor", Kind::Numbers},
                               {"metallicFactor", Kind::Number},
                               {"roughnessFactor", Kind::Number},
                               {"baseColorTexture", Kind::Object},
                               {"metallicRoughnessTexture", Kind::Object}}));
        NLBT_TRY(check_texture_info(file, pbr, "baseColorTexture", pbr_name));
        NLBT_TRY(check_texture_info(file, pbr, "metallicRoughnessTexture", pbr_name));
    }
    const json& ext = member(m, "extensions");
    if (const json& t = member(ext, "KHR_materials_transmission"); !t.is_null())
        NLBT_TRY(check_fields(file, t, name + ".extensions.KHR_materials_transmission",
                              {{"transmissionFactor", Kind::Number}, {"transmissionTexture", Kind::Object}}));
    if (const json& ior = member(ext, "KHR_materials_ior"); !ior.is_null())
        NLBT_TRY(check_fields(file, ior, name + ".extensions.KHR_materials_ior", {{"ior", Kind::Number}}));
    if (const json& bump = member(ext, kBumpExtension); !bump.is_null())
        NLBT_TRY(
            check_fields(file, bump, name + ".extensions." + kBumpExtension,
                         {{"frequency", Kind::Number}, {"angleDegrees", Kind::Number}, {"resolution", Kind::Index}}));
    return ok();
}

Status check_accessor(const std::string& file, const json& a, const std::string& name) {
    NLBT_TRY(check_fields(file, a, name,
                          {{"bufferView", Kind::Index},
                           {"byteOffset", Kind::Index},
                           {"componentType", Kind::Integer, true},
                           {"normalized", Kind::Boolean},
                           {"count", Kind::Index, true},
                           {"type", Kind::String, true},
                           {"sparse", Kind::Object},
                           {"min", Kind::Numbers},
                           {"max", Kind::Numbers}}));
    const json& sparse = member(a, "sparse");
    if (sparse.is_null()) return ok();
    const std::string s = name + ".sparse";
    NLBT_TRY(
        check_fields(file, sparse, s,
                     {{"count", Kind::Index, true}, {"indices", Kind::Object, true}, {"values", Kind::Object, true}}));
    NLBT_TRY(check_fields(
        file, sparse["indices"], s + ".indices",
        {{"bufferView", Kind::Index, true}, {"byteOffset", Kind::Index}, {"componentType", Kind::Integer, true}}));
    return check_fields(file, sparse["values"], s + ".values",
                        {{"bufferView", Kind::Index, true}, {"byteOffset", Kind::Index}});
}

Status check_mesh(const std::string& file, const json& mesh, const std::string& name) {
    NLBT_TRY(check_fields(file, mesh, name, {{"primitives", Kind::Objects, true}, {"weights", Kind::Numbers}}));
    return each(mesh, "primitives", name + ".", [&](const json& p, const std::string& pn) -> Status {
        NLBT_TRY(check_fields(file, p, pn,
                              {{"attributes", Kind::Object, true},
                               {"indices", Kind::Index},
                               {"material", Kind::Index},
                               {"mode", Kind::Integer},
                               {"targets", Kind::Objects}}));
        for (const auto& [semantic, accessor] : p["attributes"].items())
            if (!is_index(accessor))
                return fail(file, pn + ".attributes." + semantic + " is not " + kind_text(Kind::Index));
        return ok();
    });
}

Status check_node(const std::string& file, const json& n, const std::string& name) {
    NLBT_TRY(check_fields(file, n, name,
                          {{"children", Kind::Indices},
                           {"mesh", Kind::Index},
                           {"camera", Kind::Index},
                           {"skin", Kind::Index},
                           {"matrix", Kind::Numbers},
                           {"rotation", Kind::Numbers},
                           {"scale", Kind::Numbers},
                           {"translation", Kind::Numbers},
                           {"weights", Kind::Numbers}}));
    const json& light = member(member(n, "extensions"), "KHR_lights_punctual");
    if (light.is_null()) return ok();
    return check_fields(file, light, name + ".extensions.KHR_lights_punctual", {{"light", Kind::Index, true}});
}

Status check_camera(const std::string& file, const json& c, const std::string& name) {
    NLBT_TRY(check_fields(
        file, c, name, {{"type", Kind::String, true}, {"perspective", Kind::Object}, {"orthographic", Kind::Object}}));
    const std::string type = c["type"].get<std::string>();
    if (type != "perspective" && type != "orthographic")
        return fail(file, name + ".type '" + type + "' is not perspective or orthographic");
    if (!c.contains(type)) return fail(file, name + " has type " + type + " but no " + type + " object");
    if (type == "orthographic") return ok();
    return check_fields(file, c["perspective"], name + ".perspective",
                        {{"yfov", Kind::Number, true},
                         {"znear", Kind::Number, true},
                         {"zfar", Kind::Number},
                         {"aspectRatio", Kind::Number}});
}

Status check_animation(const std::string& file, const json& a, const std::string& name) {
    NLBT_TRY(check_fields(file, a, name, {{"channels", Kind::Objects, true}, {"samplers", Kind::Objects, true}}));
    NLBT_TRY(each(a, "channels", name + ".", [&](const json& c, const std::string& cn) -> Status {
        NLBT_TRY(check_fields(file, c, cn, {{"sampler", Kind::Index, true}, {"target", Kind::Object, true}}));
        return check_fields(file, c["target"], cn + ".target", {{"node", Kind::Index}, {"path", Kind::String, true}});
    }));
    return each(a, "samplers", name + ".", [&](const json& s, const std::string& sn) {
        return check_fields(
            file, s, sn,
            {{"input", Kind::Index, true}, {"output", Kind::Index, true}, {"interpolation", Kind::String}});
    });
}

Status check_lights(const std::string& file, const json& doc) {
    const json& ext = member(member(doc, "extensions"), "KHR_lights_punctual");
    if (ext.is_null()) return ok();
    const std::string name = "extensions.KHR_lights_punctual";
    NLBT_TRY(check_fields(file, ext, name, {{"lights", Kind::Objects}}));
    return each(ext, "lights", "KHR_lights_punctual.", [&](const json& l, const std::string& ln) -> Status {
        NLBT_TRY(check_fields(file, l, ln,
                              {{"type", Kind::String, true},
                               {"color", Kind::Numbers},
                               {"intensity", Kind::Number},
                               {"range", Kind::Number},
                               {"spot", Kind::Object}}));
        const json& spot = member(l, "spot");
        if (l["type"] == "spot" && spot.is_null()) return fail(file, ln + " is a spot light without a spot object");
        if (spot.is_null()) return ok();
        return check_fields(file, spot, ln + ".spot",
                            {{"innerConeAngle", Kind::Number}, {"outerConeAngle", Kind::Number}});
    });
}

Status check_schema(const std::string& file, const json& doc) {
    const std::vector<Field> top = {
        {"scene", Kind::Index},        {"scenes", Kind::Objects},    {"nodes", Kind::Objects},
        {"meshes", Kind::Objects},     {"accessors", Kind::Objects}, {"bufferViews", Kind::Objects},
        {"buffers", Kind::Objects},    {"materials", Kind::Objects}, {"textures", Kind::Objects},
        {"images", Kind::Objects},     {"samplers", Kind::Objects},  {"cameras", Kind::Objects},
        {"animations", Kind::Objects}, {"skins", Kind::Objects}};
    NLBT_TRY(check_fields(file, doc, "", top));
    auto simple = [&](std::vector<Field> fields) {
        return [&file, fields = std::move(fields)](const json& o, const std::string& n) {
            return check_fields(file, o, n, fields);
        };
    };
    NLBT_TRY(each(doc, "scenes", "", simple({{"nodes", Kind::Indices}})));
    NLBT_TRY(each(doc, "nodes", "", [&](const json& o, const std::string& n) { return check_node(file, o, n); }));
    NLBT_TRY(each(doc, "meshes", "", [&](const json& o, const std::string& n) { return check_mesh(file, o, n); }));
    NLBT_TRY(
        each(doc, "accessors", "", [&](const json& o, const std::string& n) { return check_accessor(file, o, n); }));
    NLBT_TRY(each(doc, "bufferViews", "",
                  simple({{"buffer", Kind::Index, true},
                          {"byteOffset", Kind::Index},
                          {"byteLength", Kind::Index, true},
                          {"byteStride", Kind::Index}})));
    NLBT_TRY(
        each(doc, "materials", "", [&](const json& o, const std::string& n) { return check_material(file, o, n); }));
    NLBT_TRY(each(doc, "textures", "", simple({{"source", Kind::Index}, {"sampler", Kind::Index}})));
    NLBT_TRY(each(doc, "images", "", simple({{"bufferView", Kind::Index}, {"mimeType", Kind::String}})));
    NLBT_TRY(each(doc, "samplers", "",
                  simple({{"magFilter", Kind::Integer},
                          {"minFilter", Kind::Integer},
                          {"wrapS", Kind::Integer},
                          {"wrapT", Kind::Integer}})));
    NLBT_TRY(each(doc, "cameras", "", [&](const json& o, const std::string& n) { return check_camera(file, o, n); }));
    NLBT_TRY(
        each(doc, "animations", "", [&](const json& o, const std::string& n) { return check_animation(file, o, n); }));
    NLBT_TRY(each(
        doc, "skins", "",
        simple({{"joints", Kind::Indices, true}, {"inverseBindMatrices", Kind::Index}, {"skeleton", Kind::Index}})));
    return check_lights(file, doc);
}
}  // namespace

// What tinygltf would report vaguely or not at all, checked with the object named.
Status precheck_json(const std::string& file, const std::string& base_dir, const uint8_t* text, size_t size,
                     const Framing& framing) {
    json doc;
    try {
        doc = json::parse(text, text + size);
    } catch (const json::exception& e) {
        std::string what = e.what();
        if (auto close = what.find("] "); what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
            what = what.substr(close + 2);
        return fail(file, "malformed JSON: " + what);
    }
    if (!doc.is_object()) return fail(file, "the JSON root is not an object");
    auto asset = doc.find("asset");
    if (asset == doc.end() || !asset->is_object()) return fail(file, "asset is missing (not a glTF file?)");
    auto version = asset->find("version");
    if (version == asset->end() || !version->is_string()) return fail(file, "asset.version is missing");
    if (version->get<std::string>().rfind("2.", 0) != 0)
        return fail(file, "asset.version is '" + version->get<std::string>() + "'; only glTF 2.x is supported");
    if (auto required = doc.find("extensionsRequired"); required != doc.end()) {
        if (!required->is_array()) return fail(file, "extensionsRequired is not an array");
        for (const auto& ext : *required) {
            if (!ext.is_string()) return fail(file, "extensionsRequired holds a value that is not a string");
            const std::string name = ext.get<std::string>();
            if (std::find(kSupportedExtensions.begin(), kSupportedExtensions.end(), name) == kSupportedExtensions.end())
                return fail(file, "extensionsRequired lists " + name + ", which nlbt does not support");
        }
    }
    NLBT_TRY(check_schema(file, doc));
    NLBT_TRY(precheck_buffers(file, base_dir, doc, framing));
    NLBT_TRY(precheck_images(file, base_dir, doc));
    return ok();
}

}  // namespace nlbt::gltf
