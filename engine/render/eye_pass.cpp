// Eye pass: uploads a scene once (vertex pulling buffers, materials, sRGB textures) and draws frames.
#include "render/eye_pass.hpp"
#include "core/clock.hpp"

#include "render/shading_data.hpp"
#include "shader/shader_compiler.hpp"

#include "shared/bindings.h"
#include "shared/frame_data.h"
#include "shared/shading.glsl"

#include <glm/gtc/packing.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace nlbt {

namespace {

struct PushData {
    glm::uvec4 draw;  // x = draw index, y = 1 when the world transform mirrors (front faces flip)
};

template <typename T>
Result<std::unique_ptr<T>> check(Result<std::unique_ptr<T>> r, const char* what) {
    if (!r) return Error{r.error().kind, std::string(what) + ": " + r.error().message};
    return r;
}

}  // namespace

struct EyePass::Impl {
    gpu::Device* device = nullptr;
    const Scene* scene = nullptr;

    struct PrimitiveRange {
        uint32_t first_index = 0;
        uint32_t index_count = 0;
        int32_t vertex_offset = 0;
    };
    std::vector<std::vector<PrimitiveRange>> ranges;  // [mesh][primitive]

    std::unique_ptr<gpu::Buffer> positions, normals, texcoords, indices, materials;
    std::unique_ptr<gpu::Buffer> draws, frame_ubo;
    size_t draws_capacity = 0;
    std::vector<std::unique_ptr<gpu::Texture>> textures;  // per SceneTexture
    std::vector<std::unique_ptr<gpu::Sampler>> samplers;  // per SceneTexture
    std::unique_ptr<gpu::Texture> white;
    std::unique_ptr<gpu::Sampler> white_sampler;
    std::unique_ptr<gpu::Texture> environment;  // Scene::environment_map, RGBA16Float; 1x1 black without one
    std::unique_ptr<gpu::Sampler> environment_sampler;
    // Shading of everything but the composited mirrors (passes/eye.glsl), by light maps (NLBT_LIGHT_MAPS: the
    // frame has a shadow or a caustic map; made on first use) and gpu::CullMode.
    std::unique_ptr<gpu::Shader> shaders[2][2];  // vertex, fragment
    std::unique_ptr<gpu::Pipeline> pipelines[2][3];
    std::unique_ptr<gpu::Shader> mirror_shaders[2];
    std::unique_ptr<gpu::Pipeline> mirror_pipelines[3];  // the composite's, by gpu::CullMode; made on first use
    // The environment behind everything (passes/eye_sky.*): where no draw wrote depth; made on first use.
    std::unique_ptr<gpu::Shader> sky_shaders[2];
    std::unique_ptr<gpu::Pipeline> sky_pipeline;
    std::unique_ptr<gpu::Texture> color, depth;
    // The directional light's shadow map (BeamOptions::shadows): depth only, drawn with eye.vert over a frame
    // record whose view_projection is the light's.
    int shadow_size = 0;
    ShadowView shadow;
    std::unique_ptr<gpu::Texture> shadow_map;
    std::unique_ptr<gpu::Shader> shadow_shaders[2];
    std::unique_ptr<gpu::Pipeline> shadow_pipeline;
    std::unique_ptr<gpu::Buffer> shadow_ubo;
    std::unique_ptr<gpu::Sampler> shadow_nearest;  // depth formats have no linear filtering: texel fetches
    glsl::CausticView caustic{};
    const gpu::Buffer* caustic_buffer = nullptr;
    std::unique_ptr<gpu::Buffer> no_caustics;  // 16 zero bytes
    Status create_shadow_pipeline();
    Status upload_draws(const SceneFrame& frame);
    // The copy into an application's targets (passes/eye_output.frag), per colour format and depth; made on use.
    struct OutputPipeline {
        gpu::Format format;
        bool depth;
        std::unique_ptr<gpu::Pipeline> pipeline;
    };
    std::vector<OutputPipeline> outputs;
    std::unique_ptr<gpu::Shader> output_shaders[2];
    std::unique_ptr<gpu::Sampler> nearest_sampler;  // the output pass's texel fetches
    Result<const gpu::Pipeline*> output_pipeline(gpu::Format color_format, bool with_depth);

    Status upload_geometry();
    Status upload_materials();
    Status make_pipelines(const char* vert_name, const std::string& frag_name, const std::string& frag_source,
                          std::vector<gpu::BindingDesc> bindings, const char* name,
                          std::unique_ptr<gpu::Shader> (&shaders)[2], std::unique_ptr<gpu::Pipeline> (&out)[3]);
    Status create_pipelines(bool light_maps);
    Status create_mirror_pipelines();
    Status create_sky_pipeline();
    Status ensure_targets(int width, int height);
};

Status EyePass::Impl::upload_geometry() {
    std::vector<glm::vec4> pos, nrm;
    std::vector<glm::vec2> uv;
    std::vector<uint32_t> idx;
    ranges.resize(scene->meshes.size());
    for (size_t m = 0; m < scene->meshes.size(); ++m) {
        for (const Primitive& p : scene->meshes[m].primitives) {
            PrimitiveRange r;
            r.first_index = uint32_t(idx.size());
            r.index_count = uint32_t(p.indices.size());
            r.vertex_offset = int32_t(pos.size());
            ranges[m].push_back(r);
            for (size_t v = 0; v < p.positions.size(); ++v) {
                pos.emplace_back(p.positions[v], 1.0f);
                nrm.emplace_back(v < p.normals.size() ? p.normals[v] : glm::vec3(0, 0, 1), 0.0f);
                uv.push_back(v < p.texcoords.size() ? p.texcoords[v] : glm::vec2(0.0f));
            }
            idx.insert(idx.end(), p.indices.begin(), p.indices.end());
        }
    }
    // Zero-sized buffers are not portable; an empty scene still gets one element.
    if (pos.empty()) pos.emplace_back(0.0f), nrm.emplace_back(0.0f), uv.emplace_back(0.0f);
    if (idx.empty()) idx.push_back(0);
    auto make = [&](std::unique_ptr<gpu::Buffer>& out, const void* data, size_t bytes, uint32_t usage,
                    const char* name) -> Status {
        auto b = check(device->create_buffer({bytes, usage, name}), name);
        if (!b) return b.error();
        out = std::move(b).value();
        device->write_buffer(*out, 0, data, bytes);
        return ok();
    };
    NLBT_TRY(make(positions, pos.data(), pos.size() * sizeof(glm::vec4), gpu::BufferUsageStorage, "eye positions"));
    NLBT_TRY(make(normals, nrm.data(), nrm.size() * sizeof(glm::vec4), gpu::BufferUsageStorage, "eye normals"));
    NLBT_TRY(make(texcoords, uv.data(), uv.size() * sizeof(glm::vec2), gpu::BufferUsageStorage, "eye texcoords"));
    // Storage too: mirror draws pull their indices in the vertex stage (eye_mirror.vert).
    NLBT_TRY(make(indices, idx.data(), idx.size() * sizeof(uint32_t), gpu::BufferUsageIndex | gpu::BufferUsageStorage,
                  "eye indices"));
    return ok();
}

Status EyePass::Impl::upload_materials() {
    // Material -1 (the glTF default) is stored last.
    std::vector<glsl::MaterialData> data;
    for (size_t i = 0; i <= scene->materials.size(); ++i) {
        const Material& m = scene->material(i < scene->materials.size() ? int(i) : -1);
        glsl::MaterialData d{};
        d.base_color = m.base_color;
        d.flags = glm::uvec4(surface_kind_code(m.kind()), uint32_t(m.base_color_texture + 1), m.double_sided ? 1u : 0u,
                             uint32_t(m.base_color_texcoord));
        d.params = glm::vec4(m.metallic, m.roughness, m.transmission, m.ior);
        data.push_back(d);
    }
    auto b =
        check(device->create_buffer({data.size() * sizeof(glsl::MaterialData), gpu::BufferUsageStorage, "materials"}),
              "materials");
    if (!b) return b.error();
    materials = std::move(b).value();
    device->write_buffer(*materials, 0, data.data(), data.size() * sizeof(glsl::MaterialData));

    // Level 0 only, filtered by the mag filter also when minified: exactly what the reference samples.
    for (const SceneTexture& t : scene->textures) {
        const SceneImage& img = scene->images[size_t(t.image)];
        auto tex = check(device->create_texture({uint32_t(img.width), uint32_t(img.height), gpu::Format::RGBA8Srgb,
                                                 gpu::TextureUsageSampled, img.name}),
                         "texture");
        if (!tex) return tex.error();
        device->write_texture(**tex, img.rgba.data());
        textures.push_back(std::move(tex).value());
        auto s = check(device->create_sampler(sampler_desc_of(t)), "sampler");
        if (!s) return s.error();
        samplers.push_back(std::move(s).value());
    }
    auto w = check(device->create_texture({1, 1, gpu::Format::RGBA8Srgb, gpu::TextureUsageSampled, "white"}), "white");
    if (!w) return w.error();
    white = std::move(w).value();
    const uint8_t texel[4] = {255, 255, 255, 255};
    device->write_texture(*white, texel);
    auto ws = check(device->create_sampler({}), "sampler");
    if (!ws) return ws.error();
    white_sampler = std::move(ws).value();

    // The environment map, linear, as half floats (filterable on every device).
    const ImageF& map = scene->environment_map;
    const bool has_map = map.width > 0 && map.height > 0;
    if (has_map && map.rgba.size() != size_t(map.width) * size_t(map.height) * 4)
        return Error::invalid("Scene::environment_map: " + std::to_string(map.rgba.size()) + " floats for a " +
                              std::to_string(map.width) + "x" + std::to_string(map.height) + " RGBA image");
    if (scene->environment == Environment::Map && !has_map)
        return Error::invalid("Scene::environment is Map but Scene::environment_map is empty");
    const uint32_t ew = has_map ? uint32_t(map.width) : 1u, eh = has_map ? uint32_t(map.height) : 1u;
    std::vector<uint16_t> halves(size_t(ew) * eh * 4, 0);
    if (has_map)
        for (size_t i = 0; i < halves.size(); ++i) halves[i] = glm::packHalf1x16(std::min(map.rgba[i], 65504.0f));
    else
        halves[3] = glm::packHalf1x16(1.0f);
    auto et = check(device->create_texture({ew, eh, gpu::Format::RGBA16Float, gpu::TextureUsageSampled, "environment"}),
                    "environment map");
    if (!et) return et.error();
    environment = std::move(et).value();
    device->write_texture(*environment, halves.data());
    auto es = check(device->create_sampler({gpu::Filter::Linear, gpu::Filter::Linear, gpu::AddressMode::Repeat,
                                            gpu::AddressMode::ClampToEdge}),
                    "environment sampler");
    if (!es) return es.error();
    environment_sampler = std::move(es).value();
    return ok();
}

// The eye pass's pipelines over one shader pair: one per cull mode, depth-tested, into RGBA32F + D32. frag_source:
// the fragment shader's text (empty: the library's file frag_name).
Status EyePass::Impl::make_pipelines(const char* vert_name, const std::string& frag_name,
                                     const std::string& frag_source, std::vector<gpu::BindingDesc> bindings,
                                     const char* name, std::unique_ptr<gpu::Shader> (&shaders)[2],
                                     std::unique_ptr<gpu::Pipeline> (&out)[3]) {
    auto v = device->create_shader({gpu::ShaderStage::Vertex, vert_name, ""});
    if (!v) return v.error();
    auto f = device->create_shader({gpu::ShaderStage::Fragment, frag_name, frag_source});
    if (!f) return f.error();
    shaders[0] = std::move(v).value();
    shaders[1] = std::move(f).value();
    for (gpu::CullMode cull : {gpu::CullMode::None, gpu::CullMode::Back, gpu::CullMode::Front}) {
        gpu::GraphicsPipelineDesc desc;
        desc.vertex = shaders[0].get();
        desc.fragment = shaders[1].get();
        desc.bindings = bindings;
        desc.push_constant_bytes = sizeof(PushData);
        desc.cull = cull;
        desc.depth_test = true;
        desc.depth_write = true;
        desc.depth_compare = gpu::CompareOp::Less;
        desc.color_formats = {gpu::Format::RGBA32Float};
        desc.has_depth = true;
        desc.depth_format = gpu::Format::D32Float;
        desc.debug_name = name;
        auto p = device->create_pipeline(desc);
        if (!p) return p.error();
        out[int(cull)] = std::move(p).value();
    }
    return ok();
}

Status EyePass::Impl::create_sky_pipeline() {
    if (sky_pipeline) return ok();
    auto v = device->create_shader({gpu::ShaderStage::Vertex, "passes/eye_sky.vert", ""});
    if (!v) return v.error();
    auto f = device->create_shader({gpu::ShaderStage::Fragment, "passes/eye_sky.frag", ""});
    if (!f) return f.error();
    sky_shaders[0] = std::move(v).value();
    sky_shaders[1] = std::move(f).value();
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = sky_shaders[0].get();
    desc.fragment = sky_shaders[1].get();
    desc.bindings = {{NLBT_SLOT_FRAME, gpu::BindingType::UniformBuffer},
                     {NLBT_SLOT_ENVIRONMENT, gpu::BindingType::SampledTexture}};
    desc.cull = gpu::CullMode::None;
    desc.depth_test = true;
    desc.depth_write = false;
    desc.depth_compare = gpu::CompareOp::LessOrEqual;  // at the far plane: only where nothing was drawn
    desc.color_formats = {gpu::Format::RGBA32Float};
    desc.has_depth = true;
    desc.depth_format = gpu::Format::D32Float;
    desc.debug_name = "eye pass: environment";
    auto p = device->create_pipeline(desc);
    if (!p) return p.error();
    sky_pipeline = std::move(p).value();
    return ok();
}

Status EyePass::Impl::create_pipelines(bool light_maps) {
    const int v = light_maps ? 1 : 0;
    if (pipelines[v][0]) return ok();
    const std::string source = shader::variant_source(
        "passes/eye.glsl", light_maps ? std::vector<std::string>{"NLBT_LIGHT_MAPS 1"} : std::vector<std::string>{});
    return make_pipelines("passes/eye.vert", light_maps ? "passes/eye_light_maps.frag" : "passes/eye.frag", source,
                          {{NLBT_SLOT_FRAME, gpu::BindingType::UniformBuffer},
                           {NLBT_SLOT_POSITIONS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_NORMALS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_TEXCOORDS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_DRAWS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_MATERIALS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_BASE_COLOR, gpu::BindingType::SampledTexture},
                           {NLBT_SLOT_EYE_SHADOW_MAP, gpu::BindingType::SampledTexture},
                           {NLBT_SLOT_EYE_CAUSTICS, gpu::BindingType::StorageBuffer}},
                          light_maps ? "eye pass, light maps" : "eye pass", shaders[v], pipelines[v]);
}

Status EyePass::Impl::create_shadow_pipeline() {
    if (shadow_pipeline) return ok();
    auto v = device->create_shader({gpu::ShaderStage::Vertex, "passes/eye.vert", ""});
    if (!v) return v.error();
    auto f = device->create_shader({gpu::ShaderStage::Fragment, "passes/shadow_depth.frag", ""});
    if (!f) return f.error();
    shadow_shaders[0] = std::move(v).value();
    shadow_shaders[1] = std::move(f).value();
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = shadow_shaders[0].get();
    desc.fragment = shadow_shaders[1].get();
    desc.bindings = {{NLBT_SLOT_FRAME, gpu::BindingType::UniformBuffer},
                     {NLBT_SLOT_POSITIONS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_NORMALS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_TEXCOORDS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_DRAWS, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = sizeof(PushData);
    desc.cull = gpu::CullMode::None;  // every surface occludes from either side, as the reference's shadow rays
    desc.depth_test = true;
    desc.depth_write = true;
    desc.depth_compare = gpu::CompareOp::Less;
    desc.has_depth = true;
    desc.depth_format = gpu::Format::D32Float;
    desc.debug_name = "shadow map";
    auto p = device->create_pipeline(desc);
    if (!p) return p.error();
    shadow_pipeline = std::move(p).value();
    auto ubo = check(device->create_buffer({sizeof(glsl::FrameData), gpu::BufferUsageUniform, "shadow frame"}),
                     "shadow frame");
    if (!ubo) return ubo.error();
    shadow_ubo = std::move(ubo).value();
    auto n = check(device->create_sampler({gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge,
                                           gpu::AddressMode::ClampToEdge}),
                   "shadow sampler");
    if (!n) return n.error();
    shadow_nearest = std::move(n).value();
    return ok();
}

Status EyePass::Impl::upload_draws(const SceneFrame& frame) {
    // One DrawData per draw item.
    std::vector<glsl::DrawData> records;
    records.reserve(frame.draws.size());
    for (const DrawItem& d : frame.draws) {
        glsl::DrawData g{};
        g.world = d.world;
        g.normal_matrix = glm::mat4(d.normal_matrix);
        const int material = scene->meshes[size_t(d.mesh)].primitives[size_t(d.primitive)].material;
        g.info = glm::uvec4(material < 0 ? uint32_t(scene->materials.size()) : uint32_t(material), 0, 0, 0);
        records.push_back(g);
    }
    if (records.empty()) records.emplace_back();
    if (records.size() > draws_capacity) {
        auto b =
            check(device->create_buffer({records.size() * sizeof(glsl::DrawData), gpu::BufferUsageStorage, "draws"}),
                  "draw records");
        if (!b) return b.error();
        draws = std::move(b).value();
        draws_capacity = records.size();
    }
    device->write_buffer(*draws, 0, records.data(), records.size() * sizeof(glsl::DrawData));
    return ok();
}

void EyePass::set_caustics(const glsl::CausticView& view, const gpu::Buffer* map) {
    impl_->caustic = map ? view : glsl::CausticView{};
    impl_->caustic_buffer = map;
}

const glsl::CausticView& EyePass::caustic_view() const {
    return impl_->caustic;
}

const gpu::Buffer& EyePass::caustic_map() const {
    return impl_->caustic_buffer ? *impl_->caustic_buffer : *impl_->no_caustics;
}

void EyePass::set_shadows(int size) {
    impl_->shadow_size = std::max(0, size);
    if (size <= 0) impl_->shadow = ShadowView{};
}

const ShadowView& EyePass::shadow_view() const {
    return impl_->shadow;
}

const gpu::Texture& EyePass::shadow_map() const {
    return impl_->shadow.light >= 0 && impl_->shadow_map ? *impl_->shadow_map : *impl_->white;
}

const gpu::Sampler& EyePass::shadow_sampler() const {
    return impl_->shadow.light >= 0 && impl_->shadow_map ? *impl_->shadow_nearest : *impl_->white_sampler;
}

Status EyePass::draw_shadow_map(const SceneFrame& frame) {
    Impl& s = *impl_;
    s.shadow = fit_shadow_view(frame, s.shadow_size);
    if (s.shadow.light < 0) return ok();
    NLBT_TRY(s.create_shadow_pipeline());
    const uint32_t size = uint32_t(s.shadow_size);
    if (!s.shadow_map || s.shadow_map->desc().width != size) {
        auto t =
            check(s.device->create_texture({size, size, gpu::Format::D32Float,
                                            gpu::TextureUsageDepthTarget | gpu::TextureUsageSampled, "shadow map"}),
                  "shadow map");
        if (!t) return t.error();
        s.shadow_map = std::move(t).value();
    }
    NLBT_TRY(s.upload_draws(frame));
    glsl::FrameData fd = make_frame_data(frame, 1.0f);
    fd.view_projection = s.shadow.matrix;
    s.device->write_buffer(*s.shadow_ubo, 0, &fd, sizeof(fd));
    auto cmd = s.device->create_command_list();
    gpu::RenderPassDesc pass;
    pass.depth = s.shadow_map.get();
    pass.depth_load = gpu::LoadOp::Clear;
    pass.clear_depth = 1.0f;
    cmd->begin_render_pass(pass);
    cmd->bind_pipeline(*s.shadow_pipeline);
    cmd->bind_buffer(NLBT_SLOT_FRAME, *s.shadow_ubo);
    cmd->bind_buffer(NLBT_SLOT_POSITIONS, *s.positions);
    cmd->bind_buffer(NLBT_SLOT_NORMALS, *s.normals);
    cmd->bind_buffer(NLBT_SLOT_TEXCOORDS, *s.texcoords);
    cmd->bind_buffer(NLBT_SLOT_DRAWS, *s.draws);
    cmd->bind_index_buffer(*s.indices);
    for (size_t i = 0; i < frame.draws.size(); ++i) {
        const DrawItem& d = frame.draws[i];
        const auto& r = s.ranges[size_t(d.mesh)][size_t(d.primitive)];
        if (r.index_count == 0) continue;
        PushData push{glm::uvec4(uint32_t(i), 0u, 0u, 0u)};
        cmd->push_constants(&push, sizeof(push));
        cmd->draw_indexed(r.index_count, 1, r.first_index, r.vertex_offset);
    }
    cmd->end_render_pass();
    s.device->submit(*cmd);
    return ok();
}

Status EyePass::Impl::create_mirror_pipelines() {
    if (mirror_pipelines[0]) return ok();
    return make_pipelines("passes/eye_mirror.vert", "passes/eye_mirror.frag", "",
                          {{NLBT_SLOT_FRAME, gpu::BindingType::UniformBuffer},
                           {NLBT_SLOT_POSITIONS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_NORMALS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_DRAWS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_INDICES, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_MIRROR_DRAWS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_FINE_CANDIDATES, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_BT_VERTICES, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_BT_TRIANGLES, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_BT_REGIONS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_COMPOSITE_BEAMS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_COMPOSITE_COUNTERS, gpu::BindingType::StorageBuffer},
                           {NLBT_SLOT_ATLAS, gpu::BindingType::SampledTexture}},
                          "eye pass, mirrors from the atlas", mirror_shaders, mirror_pipelines);
}

Status EyePass::Impl::ensure_targets(int width, int height) {
    if (color && color->desc().width == uint32_t(width) && color->desc().height == uint32_t(height)) return ok();
    auto c = check(device->create_texture({uint32_t(width), uint32_t(height), gpu::Format::RGBA32Float,
                                           gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "eye color"}),
                   "eye colour target");
    if (!c) return c.error();
    auto d = check(device->create_texture({uint32_t(width), uint32_t(height), gpu::Format::D32Float,
                                           gpu::TextureUsageDepthTarget | gpu::TextureUsageSampled, "eye depth"}),
                   "eye depth target");
    if (!d) return d.error();
    color = std::move(c).value();
    depth = std::move(d).value();
    return ok();
}

EyePass::EyePass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EyePass::~EyePass() = default;

Result<std::unique_ptr<EyePass>> EyePass::create(gpu::Device& device, const Scene& scene) {
    auto impl = std::make_unique<Impl>();
    impl->device = &device;
    impl->scene = &scene;
    NLBT_TRY(impl->upload_geometry());
    NLBT_TRY(impl->upload_materials());
    NLBT_TRY(impl->create_pipelines(false));
    auto ubo = check(device.create_buffer({sizeof(glsl::FrameData), gpu::BufferUsageUniform, "frame"}), "frame");
    if (!ubo) return ubo.error();
    impl->frame_ubo = std::move(ubo).value();
    auto none = check(device.create_buffer({16, gpu::BufferUsageStorage, "no caustic map"}), "caustic map");
    if (!none) return none.error();
    impl->no_caustics = std::move(none).value();
    const uint32_t zeros[4] = {0, 0, 0, 0};
    device.write_buffer(*impl->no_caustics, 0, zeros, sizeof zeros);
    return std::unique_ptr<EyePass>(new EyePass(std::move(impl)));
}

Status EyePass::update_mesh(int mesh) {
    Impl& s = *impl_;
    if (mesh < 0 || size_t(mesh) >= s.scene->meshes.size())
        return Error::invalid("eye pass: mesh " + std::to_string(mesh) + " does not exist");
    const Mesh& m = s.scene->meshes[size_t(mesh)];
    for (size_t p = 0; p < m.primitives.size(); ++p) {
        const Primitive& prim = m.primitives[p];
        const Impl::PrimitiveRange& r = s.ranges[size_t(mesh)][p];
        const size_t next =
            p + 1 < m.primitives.size() ? size_t(s.ranges[size_t(mesh)][p + 1].vertex_offset) : size_t(-1);
        if (prim.indices.size() != r.index_count ||
            (next != size_t(-1) && prim.positions.size() != next - size_t(r.vertex_offset)))
            return Error::invalid("eye pass: mesh " + std::to_string(mesh) + " primitive " + std::to_string(p) +
                                  " changed its vertex or index count; only positions and normals may change");
        std::vector<glm::vec4> pos, nrm;
        pos.reserve(prim.positions.size());
        nrm.reserve(prim.positions.size());
        for (size_t v = 0; v < prim.positions.size(); ++v) {
            pos.emplace_back(prim.positions[v], 1.0f);
            nrm.emplace_back(v < prim.normals.size() ? prim.normals[v] : glm::vec3(0, 0, 1), 0.0f);
        }
        if (pos.empty()) continue;
        const size_t offset = size_t(r.vertex_offset) * sizeof(glm::vec4);
        if (offset + pos.size() * sizeof(glm::vec4) > s.positions->desc().size)
            return Error::invalid("eye pass: mesh " + std::to_string(mesh) +
                                  " grew; only positions and normals may change");
        s.device->write_buffer(*s.positions, offset, pos.data(), pos.size() * sizeof(glm::vec4));
        s.device->write_buffer(*s.normals, offset, nrm.data(), nrm.size() * sizeof(glm::vec4));
    }
    return ok();
}

const gpu::Buffer& EyePass::materials() const {
    return *impl_->materials;
}
const gpu::Texture& EyePass::texture(int scene_texture) const {
    return scene_texture < 0 ? *impl_->white : *impl_->textures[size_t(scene_texture)];
}
const gpu::Sampler& EyePass::sampler(int scene_texture) const {
    return scene_texture < 0 ? *impl_->white_sampler : *impl_->samplers[size_t(scene_texture)];
}

const gpu::Texture& EyePass::environment_map() const {
    return *impl_->environment;
}

const gpu::Sampler& EyePass::environment_sampler() const {
    return *impl_->environment_sampler;
}

Result<ImageF> EyePass::render(const SceneFrame& frame, int width, int height, EyePassStats* stats,
                               const EyeComposite* composite, gpu::TimerStage timer) {
    NLBT_TRY(draw(frame, width, height, stats, composite, timer));
    const auto t0 = Clock::now();
    ImageF image = read_image();
    if (stats) stats->readback_ms = ms_since(t0);
    return image;
}

ImageF EyePass::read_image() const {
    const Impl& s = *impl_;
    if (!s.color) return {};
    const uint32_t w = s.color->desc().width, h = s.color->desc().height;
    ImageF image{int(w), int(h)};
    s.device->read_texture(*s.color, {0, 0, w, h}, image.rgba.data());  // waits for the frame
    for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = std::min(image.rgba[i], 1.0f);  // the mask's mark
    return image;
}

Result<const gpu::Pipeline*> EyePass::Impl::output_pipeline(gpu::Format color_format, bool with_depth) {
    for (const OutputPipeline& o : outputs)
        if (o.format == color_format && o.depth == with_depth) return o.pipeline.get();
    if (!output_shaders[0]) {
        auto n = check(device->create_sampler({gpu::Filter::Nearest, gpu::Filter::Nearest,
                                               gpu::AddressMode::ClampToEdge, gpu::AddressMode::ClampToEdge}),
                       "output sampler");
        if (!n) return n.error();
        nearest_sampler = std::move(n).value();
        auto v = device->create_shader({gpu::ShaderStage::Vertex, "passes/fullscreen.vert", ""});
        if (!v) return v.error();
        auto f = device->create_shader({gpu::ShaderStage::Fragment, "passes/eye_output.frag", ""});
        if (!f) return f.error();
        output_shaders[0] = std::move(v).value();
        output_shaders[1] = std::move(f).value();
    }
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = output_shaders[0].get();
    desc.fragment = output_shaders[1].get();
    desc.bindings = {{NLBT_SLOT_OUTPUT_COLOR, gpu::BindingType::SampledTexture},
                     {NLBT_SLOT_OUTPUT_DEPTH, gpu::BindingType::SampledTexture}};
    desc.push_constant_bytes = sizeof(glm::uvec4);
    desc.cull = gpu::CullMode::None;
    desc.color_formats = {color_format};
    desc.has_depth = with_depth;
    desc.depth_test = with_depth;
    desc.depth_write = with_depth;
    desc.depth_compare = gpu::CompareOp::Always;
    desc.depth_format = gpu::Format::D32Float;
    desc.debug_name = "eye pass: output into the application's targets";
    auto p = device->create_pipeline(desc);
    if (!p) return p.error();
    outputs.push_back({color_format, with_depth, std::move(p).value()});
    return outputs.back().pipeline.get();
}

Status EyePass::output(gpu::Texture& color, gpu::Texture* depth, bool reverse_depth, bool reflections_only) {
    Impl& s = *impl_;
    if (!s.color) return Error::invalid("eye pass output: nothing drawn yet");
    const gpu::TextureDesc& d = s.color->desc();
    auto same_size = [&](const gpu::Texture& t) { return t.desc().width == d.width && t.desc().height == d.height; };
    if (!same_size(color) || (depth && !same_size(*depth)))
        return Error::invalid("eye pass output: the targets are not " + std::to_string(d.width) + "x" +
                              std::to_string(d.height) + " as the frame");
    auto pipeline = s.output_pipeline(color.desc().format, depth != nullptr);
    if (!pipeline) return pipeline.error();
    auto cmd = s.device->create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{&color, gpu::LoadOp::DontCare}};  // every pixel is written
    if (depth) {
        pass.depth = depth;
        pass.depth_load = gpu::LoadOp::DontCare;
    }
    cmd->begin_render_pass(pass);
    cmd->bind_pipeline(**pipeline);
    cmd->bind_texture(NLBT_SLOT_OUTPUT_COLOR, *s.color, *s.nearest_sampler);
    cmd->bind_texture(NLBT_SLOT_OUTPUT_DEPTH, *s.depth, *s.nearest_sampler);
    const glm::uvec4 push(reverse_depth ? 1u : 0u, reflections_only ? 1u : 0u, 0u, 0u);
    cmd->push_constants(&push, sizeof push);
    cmd->draw(3);
    cmd->end_render_pass();
    s.device->submit(*cmd);
    return ok();
}

Status EyePass::draw(const SceneFrame& frame, int width, int height, EyePassStats* stats, const EyeComposite* composite,
                     gpu::TimerStage timer) {
    Impl& s = *impl_;
    if (composite) NLBT_TRY(s.create_mirror_pipelines());
    if (frame.environment != Environment::Black) NLBT_TRY(s.create_sky_pipeline());
    const uint32_t max_size = s.device->info().max_texture_size;
    if (width <= 0 || height <= 0 || (max_size && (uint32_t(width) > max_size || uint32_t(height) > max_size)))
        return Error::invalid("image size " + std::to_string(width) + "x" + std::to_string(height) +
                              " is not supported by this device (1.." + std::to_string(max_size) + ")");
    NLBT_TRY(s.ensure_targets(width, height));
    EyePassStats local;
    EyePassStats& st = stats ? *stats : local;

    auto t0 = Clock::now();
    // Per-frame records: one DrawData per draw item, the camera and the lights (and the shadow map's view).
    NLBT_TRY(s.upload_draws(frame));
    glsl::FrameData fd = make_frame_data(frame, float(width) / float(height));
    set_shadow(fd, s.shadow);
    fd.caustic = s.caustic;
    const bool light_maps = fd.shadow.x != 0.0f || fd.caustic.light.w != 0.0f;
    NLBT_TRY(s.create_pipelines(light_maps));
    s.device->write_buffer(*s.frame_ubo, 0, &fd, sizeof(fd));
    st.upload_ms = ms_since(t0);

    t0 = Clock::now();
    auto cmd = s.device->create_command_list();
    timer.begin(*cmd);
    gpu::RenderPassDesc pass;
    gpu::ColorAttachment c;
    c.texture = s.color.get();
    c.load = gpu::LoadOp::Clear;
    c.clear_color[3] = 1.0f;  // background: black, opaque
    pass.colors = {c};
    pass.depth = s.depth.get();
    pass.depth_load = gpu::LoadOp::Clear;
    pass.clear_depth = 1.0f;
    cmd->begin_render_pass(pass);
    int bound_pipeline = -1;
    st.draws = 0;
    st.triangles = 0;
    for (size_t i = 0; i < frame.draws.size(); ++i) {
        const DrawItem& d = frame.draws[i];
        const Primitive& prim = s.scene->meshes[size_t(d.mesh)].primitives[size_t(d.primitive)];
        const Material& m = s.scene->material(prim.material);
        gpu::CullMode cull =
            m.double_sided ? gpu::CullMode::None : (d.mirrored ? gpu::CullMode::Front : gpu::CullMode::Back);
        const auto& r = s.ranges[size_t(d.mesh)][size_t(d.primitive)];
        if (composite && i < composite->composited.size() && composite->composited[i]) {
            cmd->bind_pipeline(*s.mirror_pipelines[int(cull)]);
            cmd->bind_buffer(NLBT_SLOT_FRAME, *s.frame_ubo);
            cmd->bind_buffer(NLBT_SLOT_POSITIONS, *s.positions);
            cmd->bind_buffer(NLBT_SLOT_NORMALS, *s.normals);
            cmd->bind_buffer(NLBT_SLOT_DRAWS, *s.draws);
            cmd->bind_buffer(NLBT_SLOT_INDICES, *s.indices);
            cmd->bind_buffer(NLBT_SLOT_MIRROR_DRAWS, *composite->mirror_draws);
            cmd->bind_buffer(NLBT_SLOT_FINE_CANDIDATES, *composite->fine_candidates);
            cmd->bind_buffer(NLBT_SLOT_BT_VERTICES, *composite->bt_vertices);
            cmd->bind_buffer(NLBT_SLOT_BT_TRIANGLES, *composite->bt_triangles);
            cmd->bind_buffer(NLBT_SLOT_BT_REGIONS, *composite->bt_regions);
            cmd->bind_buffer(NLBT_SLOT_COMPOSITE_BEAMS, *composite->tree_beams);
            cmd->bind_buffer(NLBT_SLOT_COMPOSITE_COUNTERS, *composite->counters);
            cmd->bind_texture(NLBT_SLOT_ATLAS, *composite->atlas, *composite->atlas_sampler);
            bound_pipeline = -1;
            PushData push{glm::uvec4(uint32_t(i), d.mirrored ? 1u : 0u, r.first_index, uint32_t(r.vertex_offset))};
            cmd->push_constants(&push, sizeof(push));
            cmd->draw(r.index_count);
            ++st.draws;
            st.triangles += r.index_count / 3;
            continue;
        }
        if (int(cull) != bound_pipeline) {
            cmd->bind_pipeline(*s.pipelines[light_maps ? 1 : 0][int(cull)]);
            cmd->bind_buffer(NLBT_SLOT_FRAME, *s.frame_ubo);
            cmd->bind_buffer(NLBT_SLOT_POSITIONS, *s.positions);
            cmd->bind_buffer(NLBT_SLOT_NORMALS, *s.normals);
            cmd->bind_buffer(NLBT_SLOT_TEXCOORDS, *s.texcoords);
            cmd->bind_buffer(NLBT_SLOT_DRAWS, *s.draws);
            cmd->bind_buffer(NLBT_SLOT_MATERIALS, *s.materials);
            cmd->bind_index_buffer(*s.indices);
            bound_pipeline = int(cull);
        }
        cmd->bind_texture(NLBT_SLOT_EYE_SHADOW_MAP, EyePass::shadow_map(), shadow_sampler());
        cmd->bind_buffer(NLBT_SLOT_EYE_CAUSTICS, caustic_map());
        if (m.base_color_texture >= 0)
            cmd->bind_texture(NLBT_SLOT_BASE_COLOR, *s.textures[size_t(m.base_color_texture)],
                              *s.samplers[size_t(m.base_color_texture)]);
        else
            cmd->bind_texture(NLBT_SLOT_BASE_COLOR, *s.white, *s.white_sampler);
        PushData push{glm::uvec4(uint32_t(i), d.mirrored ? 1u : 0u, 0u, 0u)};
        cmd->push_constants(&push, sizeof(push));
        cmd->draw_indexed(r.index_count, 1, r.first_index, r.vertex_offset);
        ++st.draws;
        st.triangles += r.index_count / 3;
    }
    if (frame.environment != Environment::Black) {
        cmd->bind_pipeline(*s.sky_pipeline);
        cmd->bind_buffer(NLBT_SLOT_FRAME, *s.frame_ubo);
        cmd->bind_texture(NLBT_SLOT_ENVIRONMENT, *s.environment, *s.environment_sampler);
        cmd->draw(3);
    }
    cmd->end_render_pass();
    timer.end(*cmd);
    s.device->submit(*cmd);  // no wait: read_image or the output pass follow in order
    st.render_ms = ms_since(t0);
    return ok();
}

}  // namespace nlbt
