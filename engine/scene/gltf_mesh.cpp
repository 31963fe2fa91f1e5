// glTF meshes into indexed triangle lists: modes converted, indices checked, flat normals where none are given.
#include "scene/gltf_internal.hpp"

#include <glm/geometric.hpp>

#include <cmath>

namespace nlbt::gltf {

namespace {

const char* point_or_line_mode(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS: return "POINTS";
        case TINYGLTF_MODE_LINE: return "LINES";
        case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
        case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
        default: return nullptr;
    }
}

// Strips and fans become lists with the winding the glTF spec gives for each triangle.
Result<std::vector<uint32_t>> to_triangle_list(const Context& ctx, const std::string& name, int mode,
                                               std::vector<uint32_t> in) {
    const size_t n = in.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0)
            return ctx.fail(name + ": TRIANGLES with " + std::to_string(n) + " vertices, not a multiple of 3");
        return in;
    }
    std::vector<uint32_t> out;
    if (n < 3) {
        ctx.warn(name + ": a triangle strip or fan of " + std::to_string(n) + " vertices has no triangle");
        return out;
    }
    out.reserve((n - 2) * 3);
    for (size_t i = 0; i + 2 < n; ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            const size_t odd = i % 2;
            out.insert(out.end(), {in[i], in[i + 1 + odd], in[i + 2 - odd]});
        } else {
            out.insert(out.end(), {in[i + 1], in[i + 2], in[0]});
        }
    }
    return out;
}

glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 n = glm::cross(b - a, c - a);
    const float len = glm::length(n);
    // A degenerate triangle covers no pixel, so any unit normal will do.
    return len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
}

// The glTF spec asks for flat normals when NORMAL is absent: every triangle gets its own three vertices.
void unweld_with_flat_normals(Primitive& p) {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> texcoords;
    std::vector<glm::vec4> tangents;
    positions.reserve(p.indices.size());
    normals.reserve(p.indices.size());
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        const glm::vec3 n =
            face_normal(p.positions[p.indices[t]], p.positions[p.indices[t + 1]], p.positions[p.indices[t + 2]]);
        for (size_t k = 0; k < 3; ++k) {
            positions.push_back(p.positions[p.indices[t + k]]);
            normals.push_back(n);
            if (!p.texcoords.empty()) texcoords.push_back(p.texcoords[p.indices[t + k]]);
            if (!p.tangents.empty()) tangents.push_back(p.tangents[p.indices[t + k]]);
        }
    }
    for (size_t i = 0; i < p.indices.size(); ++i) p.indices[i] = uint32_t(i);
    p.positions = std::move(positions);
    p.normals = std::move(normals);
    p.texcoords = std::move(texcoords);
    p.tangents = std::move(tangents);
}

// Unit normals; a zero-length normal from the file takes the mean of its triangles' face normals.
void normalize_normals(const Context& ctx, const std::string& name, Primitive& p) {
    std::vector<bool> degenerate(p.normals.size(), false);
    bool any = false;
    for (size_t i = 0; i < p.normals.size(); ++i) {
        const float len = glm::length(p.normals[i]);
        if (len > 1e-20f && std::isfinite(len)) {
            p.normals[i] /= len;
        } else {
            degenerate[i] = any = true;
            p.normals[i] = glm::vec3(0.0f);
        }
    }
    if (!any) return;
    ctx.warn(name + ": NORMAL has zero-length normals; replaced by face normals");
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        const uint32_t* tri = &p.indices[t];
        const glm::vec3 n = face_normal(p.positions[tri[0]], p.positions[tri[1]], p.positions[tri[2]]);
        for (int k = 0; k < 3; ++k)
            if (degenerate[tri[k]]) p.normals[tri[k]] += n;
    }
    for (size_t i = 0; i < p.normals.size(); ++i) {
        if (!degenerate[i]) continue;
        const float len = glm::length(p.normals[i]);
        p.normals[i] = len > 1e-20f ? p.normals[i] / len : glm::vec3(0.0f, 0.0f, 1.0f);
    }
}

// Reads an optional attribute after checking its count matches POSITION's.
Result<std::vector<float>> read_attribute(const Context& ctx, const tinygltf::Primitive& src,
                                          const std::string& attribute, const std::string& name, int type,
                                          size_t vertex_count) {
    auto it = src.attributes.find(attribute);
    if (it == src.attributes.end()) return std::vector<float>{};
    const std::string use = attribute + " of " + name;
    if (it->second >= 0 && size_t(it->second) < ctx.model.accessors.size() &&
        accessor_count(ctx, it->second) != vertex_count)
        return ctx.fail(ref("accessors", it->second) + " (" + use + "): count " +
                        std::to_string(accessor_count(ctx, it->second)) + " differs from POSITION's " +
                        std::to_string(vertex_count));
    return read_floats(ctx, it->second, use, type, Components::FloatOrIntegers);
}

// One glTF primitive; nothing is appended when it is skipped (points, lines, no POSITION).
Status convert_primitive(const Context& ctx, const std::string& name, const tinygltf::Primitive& src,
                         std::vector<Primitive>& out) {
    const int mode = src.mode < 0 ? TINYGLTF_MODE_TRIANGLES : src.mode;
    if (const char* skipped = point_or_line_mode(mode)) {
        ctx.warn(name + ": " + skipped + " primitives are not drawn (only triangles are)");
        return ok();
    }
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
        return ctx.fail(name + ": mode " + std::to_string(mode) + " is not a glTF primitive mode");
    if (src.material < -1 || src.material >= int(ctx.model.materials.size()))
        return ctx.fail(name + ": " + ref("materials", src.material) + " does not exist (the file has " +
                        std::to_string(ctx.model.materials.size()) + ")");
    if (!src.targets.empty()) ctx.warn(name + ": morph targets are ignored");
    if (src.extensions.count("KHR_draco_mesh_compression"))
        return ctx.fail(name + ": KHR_draco_mesh_compression is not supported");

    auto position_it = src.attributes.find("POSITION");
    if (position_it == src.attributes.end()) {
        ctx.warn(name + ": has no POSITION and is not drawn");
        return ok();
    }
    auto positions =
        read_floats(ctx, position_it->second, "POSITION of " + name, TINYGLTF_TYPE_VEC3, Components::FloatOrIntegers);
    if (!positions) return positions.error();
    const size_t vertex_count = positions->size() / 3;
    auto normals = read_attribute(ctx, src, "NORMAL", name, TINYGLTF_TYPE_VEC3, vertex_count);
    if (!normals) return normals.error();
    auto texcoords = read_attribute(ctx, src, "TEXCOORD_0", name, TINYGLTF_TYPE_VEC2, vertex_count);
    if (!texcoords) return texcoords.error();
    auto tangents = read_attribute(ctx, src, "TANGENT", name, TINYGLTF_TYPE_VEC4, vertex_count);
    if (!tangents) return tangents.error();

    std::vector<uint32_t> indices;
    if (src.indices >= 0) {
        const std::string use = "indices of " + name;
        auto read = read_indices(ctx, src.indices, use);
        if (!read) return read.error();
        indices = std::move(read.value());
        for (size_t i = 0; i < indices.size(); ++i) {
            if (indices[i] >= vertex_count)
                return ctx.fail(ref("accessors", src.indices) + " (" + use + "): index " + std::to_string(indices[i]) +
                                " at element " + std::to_string(i) + " is out of range (POSITION has " +
                                std::to_string(vertex_count) + " vertices)");
        }
    } else {
        indices.resize(vertex_count);
        for (size_t i = 0; i < vertex_count; ++i) indices[i] = uint32_t(i);
    }
    auto list = to_triangle_list(ctx, name, mode, std::move(indices));
    if (!list) return list.error();

    Primitive p;
    p.material = src.material;
    p.indices = std::move(list.value());
    p.positions.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i)
        p.positions[i] = glm::vec3((*positions)[3 * i], (*positions)[3 * i + 1], (*positions)[3 * i + 2]);
    if (!texcoords->empty()) {
        p.texcoords.resize(vertex_count);
        for (size_t i = 0; i < vertex_count; ++i)
            p.texcoords[i] = glm::vec2((*texcoords)[2 * i], (*texcoords)[2 * i + 1]);
    }
    if (!tangents->empty()) {
        // Unit xyz and w = ±1 by the spec; tolerate files that are slightly off, refuse ones that say nothing.
        p.tangents.resize(vertex_count);
        for (size_t i = 0; i < vertex_count; ++i) {
            const glm::vec4 t((*tangents)[4 * i], (*tangents)[4 * i + 1], (*tangents)[4 * i + 2],
                              (*tangents)[4 * i + 3]);
            const float len = glm::length(glm::vec3(t));
            if (!(len > 0.0f) || !std::isfinite(len) || !std::isfinite(t.w))
                return ctx.fail(name + ": TANGENT " + std::to_string(i) + " has no direction");
            p.tangents[i] = glm::vec4(glm::vec3(t) / len, t.w < 0.0f ? -1.0f : 1.0f);
        }
    }
    if (normals->empty()) {
        unweld_with_flat_normals(p);
    } else {
        p.normals.resize(vertex_count);
        for (size_t i = 0; i < vertex_count; ++i)
            p.normals[i] = glm::vec3((*normals)[3 * i], (*normals)[3 * i + 1], (*normals)[3 * i + 2]);
        normalize_normals(ctx, name, p);
    }
    for (const glm::vec3& v : p.positions) p.bounds.extend(v);
    out.push_back(std::move(p));
    return ok();
}

}  // namespace

Status convert_meshes(const Context& ctx, Scene& scene) {
    scene.meshes.resize(ctx.model.meshes.size());
    for (size_t m = 0; m < ctx.model.meshes.size(); ++m) {
        const tinygltf::Mesh& src = ctx.model.meshes[m];
        Mesh& mesh = scene.meshes[m];
        mesh.name = src.name;
        for (size_t k = 0; k < src.primitives.size(); ++k) {
            const std::string name = ref("meshes", m) + "." + ref("primitives", k);
            NLBT_TRY(convert_primitive(ctx, name, src.primitives[k], mesh.primitives));
        }
    }
    return ok();
}

}  // namespace nlbt::gltf
