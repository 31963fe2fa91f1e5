// glTF materials, textures, samplers and images (decoded here with stb_image) into the engine scene.
#include "scene/gltf_internal.hpp"

#include <stb/stb_image.h>

#include <climits>
#include <cmath>

namespace nlbt::gltf {

namespace {

// Images larger than this are refused before decoding: a hostile header must not make us allocate gigabytes.
constexpr int64_t kMaxImagePixels = int64_t(16384) * 16384;

bool in_unit_range(double v) {
    return std::isfinite(v) && v >= 0.0 && v <= 1.0;
}

Status check_texture_ref(const Context& ctx, int index, const std::string& who) {
    if (index < -1 || index >= int(ctx.model.textures.size()))
        return ctx.fail(who + ": " + ref("textures", index) + " does not exist (the file has " +
                        std::to_string(ctx.model.textures.size()) + ")");
    return ok();
}

// A number from an extension object, with its default when absent.
Result<double> extension_number(const Context& ctx, const tinygltf::Value& ext, const char* key, double fallback,
                                const std::string& who) {
    if (!ext.IsObject() || !ext.Has(key)) return fallback;
    const tinygltf::Value& v = ext.Get(key);
    if (!v.IsNumber()) return ctx.fail(who + "." + key + " is not a number");
    return v.GetNumberAsDouble();
}

Status convert_material(const Context& ctx, size_t index, Material& out) {
    const tinygltf::Material& m = ctx.model.materials[index];
    const std::string name = ref("materials", index);
    const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
    out.name = m.name;

    const std::string pbr_name = name + ".pbrMetallicRoughness";
    if (pbr.baseColorFactor.size() != 4)
        return ctx.fail(pbr_name + ".baseColorFactor has " + std::to_string(pbr.baseColorFactor.size()) +
                        " values, expected 4");
    for (int c = 0; c < 4; ++c) {
        if (!in_unit_range(pbr.baseColorFactor[size_t(c)]))
            return ctx.fail(pbr_name + ".baseColorFactor[" + std::to_string(c) + "] is not within 0..1");
        out.base_color[c] = float(pbr.baseColorFactor[size_t(c)]);
    }
    if (!in_unit_range(pbr.metallicFactor)) return ctx.fail(pbr_name + ".metallicFactor is not within 0..1");
    if (!in_unit_range(pbr.roughnessFactor)) return ctx.fail(pbr_name + ".roughnessFactor is not within 0..1");
    out.metallic = float(pbr.metallicFactor);
    out.roughness = float(pbr.roughnessFactor);

    NLBT_TRY(check_texture_ref(ctx, pbr.baseColorTexture.index, pbr_name + ".baseColorTexture"));
    NLBT_TRY(check_texture_ref(ctx, pbr.metallicRoughnessTexture.index, pbr_name + ".metallicRoughnessTexture"));
    NLBT_TRY(check_texture_ref(ctx, m.normalTexture.index, name + ".normalTexture"));
    NLBT_TRY(check_texture_ref(ctx, m.occlusionTexture.index, name + ".occlusionTexture"));
    NLBT_TRY(check_texture_ref(ctx, m.emissiveTexture.index, name + ".emissiveTexture"));
    out.base_color_texture = pbr.baseColorTexture.index;
    out.base_color_texcoord = pbr.baseColorTexture.texCoord;
    if (out.base_color_texcoord < 0) return ctx.fail(pbr_name + ".baseColorTexture.texCoord is negative");
    if (out.base_color_texture >= 0 && out.base_color_texcoord != 0)
        ctx.warn(pbr_name + ".baseColorTexture uses TEXCOORD_" + std::to_string(out.base_color_texcoord) +
                 ", but only TEXCOORD_0 is loaded");
    out.normal_texture = m.normalTexture.index;
    if (!std::isfinite(m.normalTexture.scale)) return ctx.fail(name + ".normalTexture.scale is not finite");
    out.normal_scale = float(m.normalTexture.scale);
    if (out.normal_texture >= 0 && m.normalTexture.texCoord != 0)
        ctx.warn(name + ".normalTexture uses TEXCOORD_" + std::to_string(m.normalTexture.texCoord) +
                 ", but only TEXCOORD_0 is loaded");
    out.double_sided = m.doubleSided;

    out.unlit = m.extensions.count("KHR_materials_unlit") != 0;
    if (auto it = m.extensions.find("KHR_materials_transmission"); it != m.extensions.end()) {
        const std::string who = name + ".extensions.KHR_materials_transmission";
        auto factor = extension_number(ctx, it->second, "transmissionFactor", 0.0, who);
        if (!factor) return factor.error();
        if (!in_unit_range(*factor)) return ctx.fail(who + ".transmissionFactor is not within 0..1");
        out.transmission = float(*factor);
        if (it->second.IsObject() && it->second.Has("transmissionTexture"))
            ctx.warn(who + ".transmissionTexture is ignored");
    }
    if (auto it = m.extensions.find("KHR_materials_ior"); it != m.extensions.end()) {
        const std::string who = name + ".extensions.KHR_materials_ior";
        auto ior = extension_number(ctx, it->second, "ior", 1.5, who);
        if (!ior) return ior.error();
        if (*ior == 0.0) {
            ctx.warn(who + ".ior 0 is not supported; 1.5 is used");
        } else if (!std::isfinite(*ior) || *ior < 1.0) {
            return ctx.fail(who + ".ior is less than 1");
        } else {
            out.ior = float(*ior);
        }
    }
    return ok();
}

Result<WrapMode> wrap_mode(const Context& ctx, int code, const std::string& who) {
    switch (code) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT: return WrapMode::Repeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return WrapMode::ClampToEdge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return WrapMode::MirroredRepeat;
        default: return ctx.fail(who + " " + std::to_string(code) + " is not a glTF wrap mode");
    }
}

// Only level 0 is ever sampled, so a mipmapped minification filter reduces to its within-level part.
Result<FilterMode> filter_mode(const Context& ctx, int code, bool minification, const std::string& who) {
    switch (code) {
        case -1: return FilterMode::Linear;
        case TINYGLTF_TEXTURE_FILTER_NEAREST: return FilterMode::Nearest;
        case TINYGLTF_TEXTURE_FILTER_LINEAR: return FilterMode::Linear;
        default: break;
    }
    if (minification) {
        switch (code) {
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: return FilterMode::Nearest;
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR: return FilterMode::Linear;
            default: break;
        }
    }
    return ctx.fail(who + " " + std::to_string(code) + " is not a glTF filter");
}

Status decode_image(const Context& ctx, size_t index, SceneImage& out) {
    const tinygltf::Image& image = ctx.model.images[index];
    std::string name = ref("images", index);
    if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) name += " ('" + image.uri + "')";
    out.name = image.name.empty() ? image.uri : image.name;

    const uint8_t* bytes = image.image.data();
    size_t size = image.image.size();
    if (image.bufferView >= 0) {
        auto view = buffer_view_bytes(ctx, image.bufferView, name);
        if (!view) return view.error();
        std::tie(bytes, size) = view.value();
    }
    if (size == 0) return ctx.fail(name + ": no image data could be read");
    if (size > size_t(INT_MAX)) return ctx.fail(name + ": encoded image is larger than 2 GiB");
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes, int(size), &w, &h, &channels))
        return ctx.fail(name + ": cannot decode image (" + stbi_failure_reason() + ")");
    if (w <= 0 || h <= 0 || int64_t(w) * h > kMaxImagePixels)
        return ctx.fail(name + ": image of " + std::to_string(w) + "x" + std::to_string(h) + " pixels is too large");
    stbi_uc* pixels = stbi_load_from_memory(bytes, int(size), &w, &h, &channels, 4);
    if (!pixels) return ctx.fail(name + ": cannot decode image (" + stbi_failure_reason() + ")");
    out.width = w;
    out.height = h;
    out.rgba.assign(pixels, pixels + size_t(w) * size_t(h) * 4);
    stbi_image_free(pixels);
    return ok();
}

}  // namespace

Status convert_materials(const Context& ctx, Scene& scene) {
    scene.materials.resize(ctx.model.materials.size());
    for (size_t i = 0; i < ctx.model.materials.size(); ++i) NLBT_TRY(convert_material(ctx, i, scene.materials[i]));
    // NLBT_materials_bump: the paper's procedural bump (BumpField), baked into the material's normal texture.
    for (size_t i = 0; i < ctx.model.materials.size(); ++i) {
        const auto it = ctx.model.materials[i].extensions.find(kBumpExtension);
        if (it == ctx.model.materials[i].extensions.end()) continue;
        const std::string who = ref("materials", i) + ".extensions." + kBumpExtension;
        if (!it->second.IsObject()) return ctx.fail(who + " is not an object");
        BumpField field;
        auto f = extension_number(ctx, it->second, "frequency", field.frequency, who);
        if (!f) return f.error();
        auto a = extension_number(ctx, it->second, "angleDegrees", field.angle_degrees, who);
        if (!a) return a.error();
        auto r = extension_number(ctx, it->second, "resolution", field.resolution, who);
        if (!r) return r.error();
        if (*r != std::floor(*r)) return ctx.fail(who + ".resolution is not an integer");
        if (scene.materials[i].normal_texture >= 0) ctx.warn(who + " replaces the material's normalTexture");
        field.frequency = float(*f);
        field.angle_degrees = float(*a);
        field.resolution = std::abs(*r) < 1e9 ? int(*r) : -1;
        auto added = add_procedural_bump(scene, int(i), field);
        if (!added) return ctx.fail(who + ": " + added.error().message);
    }
    return ok();
}

Status convert_textures(const Context& ctx, Scene& scene) {
    const auto& m = ctx.model;
    scene.textures.resize(m.textures.size());
    for (size_t i = 0; i < m.textures.size(); ++i) {
        const tinygltf::Texture& t = m.textures[i];
        const std::string name = ref("textures", i);
        SceneTexture& out = scene.textures[i];
        if (t.source == -1) return ctx.fail(name + ": has no source image (texture extensions are not supported)");
        if (t.source < 0 || size_t(t.source) >= m.images.size())
            return ctx.fail(name + ": " + ref("images", t.source) + " does not exist (the file has " +
                            std::to_string(m.images.size()) + ")");
        out.image = t.source;
        if (t.sampler == -1) continue;  // glTF's default sampler: repeat, linear
        if (t.sampler < 0 || size_t(t.sampler) >= m.samplers.size())
            return ctx.fail(name + ": " + ref("samplers", t.sampler) + " does not exist (the file has " +
                            std::to_string(m.samplers.size()) + ")");
        const tinygltf::Sampler& s = m.samplers[size_t(t.sampler)];
        const std::string sampler = ref("samplers", t.sampler);
        auto wrap_s = wrap_mode(ctx, s.wrapS, sampler + ".wrapS");
        if (!wrap_s) return wrap_s.error();
        auto wrap_t = wrap_mode(ctx, s.wrapT, sampler + ".wrapT");
        if (!wrap_t) return wrap_t.error();
        auto mag = filter_mode(ctx, s.magFilter, false, sampler + ".magFilter");
        if (!mag) return mag.error();
        auto min = filter_mode(ctx, s.minFilter, true, sampler + ".minFilter");
        if (!min) return min.error();
        out.wrap_s = *wrap_s;
        out.wrap_t = *wrap_t;
        out.mag = *mag;
        out.min = *min;
    }
    scene.images.resize(m.images.size());
    for (size_t i = 0; i < m.images.size(); ++i) NLBT_TRY(decode_image(ctx, i, scene.images[i]));
    return ok();
}

}  // namespace nlbt::gltf
