// glTF 2.0 (.gltf with external or embedded buffers, .glb) into the engine scene graph.
#pragma once

#include <nlbt/result.hpp>
#include <nlbt/scene.hpp>

#include <string>
#include <vector>

namespace nlbt {

struct LoadOptions {
    // Messages that are worth telling but do not stop the load (ignored point/line primitives, ...).
    std::vector<std::string>* warnings = nullptr;
};

// Every failure comes back as an InvalidInput error whose message names the file and the glTF
// object (e.g. "scene.gltf: accessors[3]: ..."). A scene that loads has passed validate_scene.
// Skipped with a warning, not refused: orthographic cameras (nodes using one act as camera-less), point and
// line primitives, morph targets, skins, weights channels. Required extensions other than KHR_lights_punctual,
// KHR_materials_unlit/transmission/ior and KHR_mesh_quantization are refused.
Result<Scene> load_gltf(const std::string& path, const LoadOptions& options = {});

// The checks every scene passes before rendering, also for scenes built in code: node graph is a
// forest (no cycles, no node with two parents), indices in range, positions finite, references valid.
Status validate_scene(const Scene& scene);

}  // namespace nlbt
