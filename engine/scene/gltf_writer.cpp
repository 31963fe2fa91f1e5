// glTF 2.0 writer: the Scene into a tinygltf model, serialised by tinygltf, files written atomically.
#include "scene/gltf_writer.hpp"

#include <stb/stb_image_write.h>
#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace nlbt {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

class ModelBuilder {
public:
    explicit ModelBuilder(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

    // Appends bytes (4-byte aligned) as a new buffer view.
    int view(const void* data, size_t size, int target) {
        Bytes& buffer = model_.buffers[0].data;
        buffer.resize((buffer.size() + 3) & ~size_t(3), 0);
        tinygltf::BufferView v;
        v.buffer = 0;
        v.byteOffset = buffer.size();
        v.byteLength = size;
        v.target = target;
        const auto* bytes = static_cast<const unsigned char*>(data);
        buffer.insert(buffer.end(), bytes, bytes + size);
        model_.bufferViews.push_back(v);
        return int(model_.bufferViews.size()) - 1;
    }

    template <typename T>
    int accessor(const std::vector<T>& values, int component_type, int type, int target, bool bounds = false) {
        tinygltf::Accessor a;
        a.bufferView = view(values.data(), values.size() * sizeof(T), target);
        a.componentType = component_type;
        a.type = type;
        a.count = values.size();
        if (bounds) {
            const int n = int(sizeof(T) / sizeof(float));
            a.minValues.assign(size_t(n), std::numeric_limits<double>::max());
            a.maxValues.assign(size_t(n), -std::numeric_limits<double>::max());
            for (const T& value : values) {
                const float* f = reinterpret_cast<const float*>(&value);
                for (int k = 0; k < n; ++k) {
                    a.minValues[size_t(k)] = std::min(a.minValues[size_t(k)], double(f[k]));
                    a.maxValues[size_t(k)] = std::max(a.maxValues[size_t(k)], double(f[k]));
                }
            }
        }
        model_.accessors.push_back(a);
        return int(model_.accessors.size()) - 1;
    }

    void use_extension(const std::string& name) {
        if (std::find(model_.extensionsUsed.begin(), model_.extensionsUsed.end(), name) == model_.extensionsUsed.end())
            model_.extensionsUsed.push_back(name);
    }

private:
    tinygltf::Model& model_;
};

std::vector<double> to_doubles(const float* v, int n) {
    return std::vector<double>(v, v + n);
}

int wrap_code(WrapMode m) {
    switch (m) {
        case WrapMode::ClampToEdge: return TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        case WrapMode::MirroredRepeat: return TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
        case WrapMode::Repeat: break;
    }
    return TINYGLTF_TEXTURE_WRAP_REPEAT;
}
int filter_code(FilterMode m) {
    return m == FilterMode::Nearest ? TINYGLTF_TEXTURE_FILTER_NEAREST : TINYGLTF_TEXTURE_FILTER_LINEAR;
}

Status check_references(const Scene& s) {
    const auto bad = [](const std::string& what) { return Error::invalid("write_gltf: " + what); };
    for (size_t m = 0; m < s.meshes.size(); ++m)
        for (size_t p = 0; p < s.meshes[m].primitives.size(); ++p) {
            const Primitive& prim = s.meshes[m].primitives[p];
            const std::string where = "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]";
            if (prim.positions.empty() || prim.indices.empty() || prim.indices.size() % 3 != 0)
                return bad(where + " has no triangles");
            for (uint32_t i : prim.indices)
                if (i >= prim.positions.size()) return bad(where + " has an index past its vertices");
            if ((!prim.normals.empty() && prim.normals.size() != prim.positions.size()) ||
                (!prim.texcoords.empty() && prim.texcoords.size() != prim.positions.size()) ||
                (!prim.tangents.empty() && prim.tangents.size() != prim.positions.size()))
                return bad(where + " has attributes of different lengths");
            if (prim.material >= int(s.materials.size())) return bad(where + " names a missing material");
        }
    for (size_t m = 0; m < s.materials.size(); ++m)
        for (int t : {s.materials[m].base_color_texture, s.materials[m].normal_texture})
            if (t >= int(s.textures.size())) return bad("materials[" + std::to_string(m) + "] names a missing texture");
    for (size_t t = 0; t < s.textures.size(); ++t)
        if (s.textures[t].image < 0 || s.textures[t].image >= int(s.images.size()))
            return bad("textures[" + std::to_string(t) + "] names a missing image");
    for (size_t i = 0; i < s.images.size(); ++i)
        if (s.images[i].width <= 0 || s.images[i].height <= 0 ||
            s.images[i].rgba.size() != size_t(s.images[i].width) * size_t(s.images[i].height) * 4)
            return bad("images[" + std::to_string(i) + "] has pixels that do not match its size");
    const auto in = [](int i, size_t n) { return i >= -1 && i < int(n); };
    for (size_t n = 0; n < s.nodes.size(); ++n) {
        const Node& node = s.nodes[n];
        if (!in(node.mesh, s.meshes.size()) || !in(node.camera, s.cameras.size()) || !in(node.light, s.lights.size()))
            return bad("nodes[" + std::to_string(n) + "] names a missing mesh, camera or light");
        for (int c : node.children)
            if (c < 0 || c >= int(s.nodes.size())) return bad("nodes[" + std::to_string(n) + "] has a missing child");
    }
    for (int r : s.roots)
        if (r < 0 || r >= int(s.nodes.size())) return bad("a scene root names a missing node");
    for (size_t a = 0; a < s.animations.size(); ++a)
        for (const AnimationChannel& c : s.animations[a].channels)
            if (c.node < 0 || c.node >= int(s.nodes.size()) || c.times.empty() ||
                c.values.size() != c.times.size() * (c.interpolation == Interpolation::CubicSpline ? 3 : 1))
                return bad("animations[" + std::to_string(a) + "] has a channel with a missing node or keys");
    return ok();
}

void add_materials(const Scene& s, tinygltf::Model& model, ModelBuilder& b) {
    for (const Material& m : s.materials) {
        tinygltf::Material out;
        out.name = m.name;
        out.pbrMetallicRoughness.baseColorFactor = to_doubles(&m.base_color.x, 4);
        out.pbrMetallicRoughness.metallicFactor = m.metallic;
        out.pbrMetallicRoughness.roughnessFactor = m.roughness;
        out.pbrMetallicRoughness.baseColorTexture.index = m.base_color_texture;
        out.pbrMetallicRoughness.baseColorTexture.texCoord = m.base_color_texcoord;
        out.normalTexture.index = m.normal_texture;
        out.normalTexture.scale = m.normal_scale;
        out.doubleSided = m.double_sided;
        if (m.unlit) {
            out.extensions["KHR_materials_unlit"] = tinygltf::Value(tinygltf::Value::Object());
            b.use_extension("KHR_materials_unlit");
        }
        if (m.transmission > 0.0f) {
            tinygltf::Value::Object t;
            t["transmissionFactor"] = tinygltf::Value(double(m.transmission));
            out.extensions["KHR_materials_transmission"] = tinygltf::Value(t);
            b.use_extension("KHR_materials_transmission");
        }
        if (m.ior != 1.5f) {
            tinygltf::Value::Object t;
            t["ior"] = tinygltf::Value(double(m.ior));
            out.extensions["KHR_materials_ior"] = tinygltf::Value(t);
            b.use_extension("KHR_materials_ior");
        }
        model.materials.push_back(out);
    }
}

void add_images_and_textures(const Scene& s, tinygltf::Model& model, ModelBuilder& b) {
    for (const SceneImage& image : s.images) {
        Bytes png;
        stbi_write_png_to_func(
            [](void* context, void* data, int size) {
                auto* out = static_cast<Bytes*>(context);
                out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
            },
            &png, image.width, image.height, 4, image.rgba.data(), image.width * 4);
        tinygltf::Image out;
        out.name = image.name;
        out.mimeType = "image/png";
        out.bufferView = b.view(png.data(), png.size(), 0);
        model.images.push_back(out);
    }
    for (const SceneTexture& t : s.textures) {
        tinygltf::Sampler sampler;
        sampler.wrapS = wrap_code(t.wrap_s);
        sampler.wrapT = wrap_code(t.wrap_t);
        sampler.magFilter = filter_code(t.mag);
        sampler.minFilter = filter_code(t.min);
        model.samplers.push_back(sampler);
        tinygltf::Texture out;
        out.sampler = int(model.samplers.size()) - 1;
        out.source = t.image;
        model.textures.push_back(out);
    }
}

void add_meshes(const Scene& s, tinygltf::Model& model, ModelBuilder& b) {
    for (const Mesh& mesh : s.meshes) {
        tinygltf::Mesh out;
        out.name = mesh.name;
        for (const Primitive& p : mesh.primitives) {
            tinygltf::Primitive prim;
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            prim.material = p.material;
            prim.attributes["POSITION"] = b.accessor(p.positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                                     TINYGLTF_TARGET_ARRAY_BUFFER, true);
            if (!p.normals.empty())
                prim.attributes["NORMAL"] = b.accessor(p.normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                                       TINYGLTF_TARGET_ARRAY_BUFFER);
            if (!p.texcoords.empty())
                prim.attributes["TEXCOORD_0"] = b.accessor(p.texcoords, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                           TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER);
            if (!p.tangents.empty())
                prim.attributes["TANGENT"] = b.accessor(p.tangents, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4,
                                                        TINYGLTF_TARGET_ARRAY_BUFFER);
            prim.indices = b.accessor(p.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                      TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
            out.primitives.push_back(prim);
        }
        model.meshes.push_back(out);
    }
}

void add_nodes_cameras_lights(const Scene& s, tinygltf::Model& model, ModelBuilder& b) {
    for (const Camera& c : s.cameras) {
        tinygltf::Camera out;
        out.name = c.name;
        out.type = "perspective";
        out.perspective.yfov = c.yfov;
        out.perspective.znear = c.znear;
        out.perspective.zfar = c.zfar.value_or(0.0f);  // 0 is dropped from the JSON: infinite
        out.perspective.aspectRatio = c.aspect_ratio.value_or(0.0f);
        model.cameras.push_back(out);
    }
    for (const Light& l : s.lights) {
        tinygltf::Light out;
        out.name = l.name;
        out.type = l.type == LightType::Directional ? "directional" : l.type == LightType::Spot ? "spot" : "point";
        out.color = to_doubles(&l.color.x, 3);
        out.intensity = l.intensity;
        out.range = l.range.value_or(0.0f);
        out.spot.innerConeAngle = l.inner_cone_angle;
        out.spot.outerConeAngle = l.outer_cone_angle;
        model.lights.push_back(out);
    }
    for (const Node& n : s.nodes) {
        tinygltf::Node out;
        out.name = n.name;
        out.children = n.children;
        out.mesh = n.mesh;
        out.camera = n.camera;
        if (n.matrix) {
            out.matrix = to_doubles(&(*n.matrix)[0][0], 16);  // column-major, as glTF
        } else {
            if (n.translation != glm::vec3(0.0f)) out.translation = to_doubles(&n.translation.x, 3);
            if (n.rotation != glm::quat(1.0f, 0.0f, 0.0f, 0.0f))
                out.rotation = {n.rotation.x, n.rotation.y, n.rotation.z, n.rotation.w};  // glTF: x, y, z, w
            if (n.scale != glm::vec3(1.0f)) out.scale = to_doubles(&n.scale.x, 3);
        }
        if (n.light >= 0) {
            tinygltf::Value::Object light;
            light["light"] = tinygltf::Value(n.light);
            out.extensions["KHR_lights_punctual"] = tinygltf::Value(light);
            b.use_extension("KHR_lights_punctual");
        }
        model.nodes.push_back(out);
    }
    tinygltf::Scene scene;
    scene.nodes = s.roots;
    model.scenes.push_back(scene);
    model.defaultScene = 0;
}

void add_animations(const Scene& s, tinygltf::Model& model, ModelBuilder& b) {
    for (const Animation& a : s.animations) {
        tinygltf::Animation out;
        out.name = a.name;
        for (const AnimationChannel& c : a.channels) {
            tinygltf::AnimationSampler sampler;
            sampler.input =
                b.accessor(c.times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, 0, /*bounds=*/true);
            if (c.path == AnimationPath::Rotation) {
                sampler.output = b.accessor(c.values, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 0);
            } else {
                std::vector<glm::vec3> xyz;
                for (const glm::vec4& v : c.values) xyz.emplace_back(v);
                sampler.output = b.accessor(xyz, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 0);
            }
            sampler.interpolation = c.interpolation == Interpolation::Step          ? "STEP"
                                    : c.interpolation == Interpolation::CubicSpline ? "CUBICSPLINE"
                                                                                    : "LINEAR";
            out.samplers.push_back(sampler);
            tinygltf::AnimationChannel channel;
            channel.sampler = int(out.samplers.size()) - 1;
            channel.target_node = c.node;
            channel.target_path = c.path == AnimationPath::Translation ? "translation"
                                  : c.path == AnimationPath::Rotation  ? "rotation"
                                                                       : "scale";
            out.channels.push_back(channel);
        }
        model.animations.push_back(out);
    }
}

// Writes beside the target and renames; the temporary goes on failure.
Status write_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
    std::vector<std::string> written;
    const auto cleanup = [&] {
        for (const std::string& t : written) std::remove(t.c_str());
    };
    for (const auto& [path, bytes] : files) {
        const std::string tmp = path + ".tmp-nlbt";
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        written.push_back(tmp);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        out.close();
        if (!out) {
            cleanup();
            return Error::runtime("write_gltf: cannot write " + path);
        }
    }
    for (const auto& [path, bytes] : files) {
        std::error_code ec;
        fs::rename(path + ".tmp-nlbt", path, ec);
        if (ec) {
            cleanup();
            return Error::runtime("write_gltf: cannot replace " + path + ": " + ec.message());
        }
    }
    return ok();
}

std::string glb_container(const std::string& json_text, const Bytes& bin) {
    std::string json = json_text;
    json.resize((json.size() + 3) & ~size_t(3), ' ');
    const size_t bin_size = (bin.size() + 3) & ~size_t(3);
    const uint32_t total = uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin_size));
    std::string out;
    const auto u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };  // little-endian hosts
    u32(0x46546C67u);                                                                        // "glTF"
    u32(2);
    u32(total);
    u32(uint32_t(json.size()));
    u32(0x4E4F534Au);  // "JSON"
    out += json;
    if (!bin.empty()) {
        u32(uint32_t(bin_size));
        u32(0x004E4942u);  // "BIN\0"
        out.append(reinterpret_cast<const char*>(bin.data()), bin.size());
        out.append(bin_size - bin.size(), '\0');
    }
    return out;
}

}  // namespace

Status write_gltf(const Scene& scene, const std::string& path, const GltfWriteOptions& options) {
    const std::string ext = fs::path(path).extension().string();
    if (ext != ".gltf" && ext != ".glb")
        return Error::invalid("write_gltf: " + path + ": the file name must end in .gltf or .glb");
    NLBT_TRY(check_references(scene));

    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "nlbt";
    ModelBuilder builder(model);
    add_materials(scene, model, builder);
    add_images_and_textures(scene, model, builder);
    add_meshes(scene, model, builder);
    add_nodes_cameras_lights(scene, model, builder);
    add_animations(scene, model, builder);
    const Bytes bin = model.buffers[0].data;
    if (bin.empty()) model.buffers.clear();  // glTF has no empty buffers

    // tinygltf serialises the model (buffer embedded); the few things it cannot say are set after.
    std::ostringstream text;
    tinygltf::TinyGLTF gltf;
    if (!gltf.WriteGltfSceneToStream(&model, text, false, false))
        return Error::runtime("write_gltf: tinygltf could not serialise the scene for " + path);
    nlohmann::json json = nlohmann::json::parse(text.str(), nullptr, false);
    if (json.is_discarded()) return Error::runtime("write_gltf: tinygltf produced unreadable JSON for " + path);
    for (size_t c = 0; c < scene.cameras.size(); ++c)
        if (!scene.cameras[c].zfar) json["cameras"][c]["perspective"].erase("zfar");  // absent: infinite
    const std::string bin_name = fs::path(path).stem().string() + ".bin";
    const fs::path bin_path = fs::path(path).replace_extension(".bin");
    std::vector<std::pair<std::string, std::string>> files;
    if (!bin.empty()) {
        nlohmann::json& buffer = json["buffers"][0];
        if (ext == ".glb") {
            buffer.erase("uri");
        } else if (!options.embed_buffers) {
            buffer["uri"] = bin_name;
            files.emplace_back(bin_path.string(), std::string(bin.begin(), bin.end()));
        }
    }
    const std::string dumped = json.dump(options.pretty && ext == ".gltf" ? 2 : -1);
    files.emplace_back(path, ext == ".glb" ? glb_container(dumped, bin) : dumped + "\n");
    return write_atomically(files);
}

}  // namespace nlbt
