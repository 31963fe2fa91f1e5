// Writes an engine Scene as glTF 2.0: .gltf (buffers embedded or in a .bin beside it) or .glb.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"

#include <string>

namespace nlbt {

struct GltfWriteOptions {
    // For .gltf: the binary data as a base64 data URI inside the JSON instead of a .bin file named
    // after the .gltf (scene.gltf -> scene.bin). A .glb always holds it in its BIN chunk.
    bool embed_buffers = false;
    bool pretty = true;  // indented JSON
};

// Meshes (positions with min/max, normals, TEXCOORD_0, 32-bit indices), materials
// (KHR_materials_unlit, KHR_materials_transmission, KHR_materials_ior where they differ from
// plain PBR), textures with their samplers and PNG images (stored in the buffer), cameras, lights
// (KHR_lights_punctual), node transforms (TRS or matrix) and animations. The format follows the
// extension of path (.gltf or .glb). Every file goes through a temporary beside it and a rename,
// so a failure leaves no partial output. Errors: an unknown extension or a reference out of range
// (InvalidInput, naming the object); a file that cannot be written (Runtime).
Status write_gltf(const Scene& scene, const std::string& path, const GltfWriteOptions& options = {});

}  // namespace nlbt
