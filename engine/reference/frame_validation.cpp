// What the reference tracer checks before building: a frame it accepts can be traced without any further check.
#include "reference/tracer_impl.hpp"

#include <cmath>
#include <string>

namespace nlbt::reference {
namespace {

std::string where(size_t draw) {
    return "reference: draws[" + std::to_string(draw) + "]: ";
}

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

Status check_material(const Scene& scene, int index) {
    const std::string name = "reference: materials[" + std::to_string(index) + "]: ";
    const Material& m = scene.material(index);
    if (m.kind() == SurfaceKind::Refractor && !(m.ior > 0.0f && std::isfinite(m.ior)))
        return Error::invalid(name + "ior " + std::to_string(m.ior) + " is not a positive number");
    if (m.base_color_texture < 0) return ok();
    if (size_t(m.base_color_texture) >= scene.textures.size())
        return Error::invalid(name + "base colour texture " + std::to_string(m.base_color_texture) +
                              " out of range (scene has " + std::to_string(scene.textures.size()) + " textures)");
    const SceneTexture& t = scene.textures[size_t(m.base_color_texture)];
    if (t.image < 0 || size_t(t.image) >= scene.images.size())
        return Error::invalid(name + "texture " + std::to_string(m.base_color_texture) + " names image " +
                              std::to_string(t.image) + ", out of range (scene has " +
                              std::to_string(scene.images.size()) + " images)");
    const SceneImage& image = scene.images[size_t(t.image)];
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
        return Error::invalid(name + "image " + std::to_string(t.image) + " has " + std::to_string(image.width) + "x" +
                              std::to_string(image.height) + " pixels but " + std::to_string(image.rgba.size()) +
                              " bytes");
    return ok();
}

Status check_draw(const Scene& scene, const DrawItem& item, size_t d) {
    if (item.mesh < 0 || size_t(item.mesh) >= scene.meshes.size())
        return Error::invalid(where(d) + "mesh " + std::to_string(item.mesh) + " out of range (scene has " +
                              std::to_string(scene.meshes.size()) + " meshes)");
    const Mesh& mesh = scene.meshes[size_t(item.mesh)];
    if (item.primitive < 0 || size_t(item.primitive) >= mesh.primitives.size())
        return Error::invalid(where(d) + "primitive " + std::to_string(item.primitive) + " out of range (mesh " +
                              std::to_string(item.mesh) + " has " + std::to_string(mesh.primitives.size()) + ")");
    if (!finite(item.world)) return Error::invalid(where(d) + "world matrix is not finite");
    const Primitive& p = mesh.primitives[size_t(item.primitive)];
    if (p.material < -1 || p.material >= int(scene.materials.size()))
        return Error::invalid(where(d) + "material " + std::to_string(p.material) + " out of range (scene has " +
                              std::to_string(scene.materials.size()) + " materials)");
    NLBT_TRY(check_material(scene, p.material));
    if (p.indices.size() % 3 != 0)
        return Error::invalid(where(d) + std::to_string(p.indices.size()) +
                              " indices is not a whole number of triangles");
    if (p.normals.size() != p.positions.size())
        return Error::invalid(where(d) + std::to_string(p.normals.size()) + " normals for " +
                              std::to_string(p.positions.size()) + " positions");
    if (!p.texcoords.empty() && p.texcoords.size() != p.positions.size())
        return Error::invalid(where(d) + std::to_string(p.texcoords.size()) + " texcoords for " +
                              std::to_string(p.positions.size()) + " positions");
    for (size_t i = 0; i < p.indices.size(); ++i)
        if (p.indices[i] >= p.positions.size())
            return Error::invalid(where(d) + "index " + std::to_string(i) + " is " + std::to_string(p.indices[i]) +
                                  ", past the " + std::to_string(p.positions.size()) + " vertices");
    for (size_t i = 0; i < p.positions.size(); ++i) {
        const glm::vec4 w = item.world * glm::vec4(p.positions[i], 1.0f);
        if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z))
            return Error::invalid(where(d) + "vertex " + std::to_string(i) + " is not finite in world space");
    }
    return ok();
}

}  // namespace

Status validate_frame(const Scene& scene, const SceneFrame& frame, const ReferenceOptions& options) {
    constexpr int kMaxSize = 16384;
    if (options.width <= 0 || options.height <= 0 || options.width > kMaxSize || options.height > kMaxSize)
        return Error::invalid("reference: image size " + std::to_string(options.width) + "x" +
                              std::to_string(options.height) + " is not within 1.." + std::to_string(kMaxSize));
    if (options.caustics && !options.shadows)
        return Error::invalid(
            "reference: caustics need shadows (the refractors must block the light's straight path, "
            "or what lies behind them is lit twice)");
    if (options.caustics &&
        (options.caustic_map_side < 16 || options.caustic_map_side > 4096 || options.caustic_slabs < 1 ||
         options.caustic_slabs > 256 || options.caustic_photons < 1 || options.caustic_photons > 16))
        return Error::invalid("reference: caustic map " + std::to_string(options.caustic_map_side) + " texels, " +
                              std::to_string(options.caustic_slabs) + " slabs, " +
                              std::to_string(options.caustic_photons) +
                              " photons a texel side: expected 16..4096, 1..256 and 1..16");
    if (options.max_depth < 0 || options.max_depth > 1000)
        return Error::invalid("reference: max_depth " + std::to_string(options.max_depth) + " is not within 0..1000");
    if (Status s = validate_camera(frame.camera); !s) return Error::invalid("reference: " + s.error().message);
    // The eye pass has room for NLBT_MAX_LIGHTS; shading more here would make the two disagree silently.
    if (frame.lights.size() > NLBT_MAX_LIGHTS)
        return Error::invalid("reference: " + std::to_string(frame.lights.size()) +
                              " lights, the shaders take at most " + std::to_string(NLBT_MAX_LIGHTS));
    for (size_t d = 0; d < frame.draws.size(); ++d) NLBT_TRY(check_draw(scene, frame.draws[d], d));
    return ok();
}

}  // namespace nlbt::reference
