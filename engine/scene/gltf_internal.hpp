// Internals shared by the glTF loader's files: the load context (messages) and checked accessor reads.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"

#include <tiny_gltf.h>

#include <cstdint>
#include <string>
#include <vector>

namespace nlbt::gltf {

// nlbt's own material extension: the paper's procedural bump (BumpField: frequency, angleDegrees, resolution),
// baked into the material's normal texture on load. Written back as the baked normal texture.
inline constexpr const char* kBumpExtension = "NLBT_materials_bump";

// What one load needs to say where a problem is. Every message starts with the file as the caller named it.
struct Context {
    const tinygltf::Model& model;
    std::string file;
    std::vector<std::string>* warnings = nullptr;

    Error fail(const std::string& what) const { return Error::invalid(file + ": " + what); }
    void warn(const std::string& what) const {
        if (warnings) warnings->push_back(file + ": " + what);
    }
};

// "accessors[3]", the glTF way of naming an object.
std::string ref(const char* array, size_t index);
std::string ref(const char* array, int index);

// Which integer encodings an attribute may use besides float (KHR_mesh_quantization widens these; we
// accept them all, since reading them is the same code). Unsigned 32-bit is for indices only.
enum class Components { FloatOnly, FloatOrIntegers };

// Reads a whole accessor as count × components floats after checking everything that could make the read
// go wrong: the index, type, component type, count, the bufferView and buffer bounds, the stride, sparse
// substitution, and that every value is finite. `use` says what the accessor is for, in messages
// ("POSITION of meshes[0].primitives[1]"). Normalized integers are mapped as the glTF spec says.
Result<std::vector<float>> read_floats(const Context& ctx, int accessor, const std::string& use, int expected_type,
                                       Components components);

// Reads an index accessor (SCALAR of u8, u16 or u32) with the same checks; values are not range-checked here.
Result<std::vector<uint32_t>> read_indices(const Context& ctx, int accessor, const std::string& use);

// The number of elements of an accessor that exists (for matching attribute counts before reading).
size_t accessor_count(const Context& ctx, int accessor);

// Bytes of a bufferView after checking it lies within its buffer; for images stored in a GLB.
Result<std::pair<const uint8_t*, size_t>> buffer_view_bytes(const Context& ctx, int view, const std::string& use);

// How the JSON was framed: a GLB's first buffer may be its BIN chunk.
struct Framing {
    bool glb = false;
    size_t bin_size = 0;  // 0: no BIN chunk
};

// Checks, before tinygltf parses: JSON syntax, asset.version, extensionsRequired, the type of every field the
// loader reads (tinygltf silently drops mistyped ones), and that each buffer and image URI can be read.
Status precheck_json(const std::string& file, const std::string& base_dir, const uint8_t* text, size_t size,
                     const Framing& framing);

// The scene's parts, each from its glTF arrays. Indices stay those of the file so messages agree.
Status convert_meshes(const Context& ctx, Scene& scene);
Status convert_materials(const Context& ctx, Scene& scene);
Status convert_textures(const Context& ctx, Scene& scene);
Status convert_cameras_and_lights(const Context& ctx, Scene& scene, std::vector<bool>& orthographic);
Status convert_nodes(const Context& ctx, Scene& scene, const std::vector<bool>& orthographic);
Status convert_animations(const Context& ctx, Scene& scene);

}  // namespace nlbt::gltf
