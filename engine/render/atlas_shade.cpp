// Atlas shading: buffers, the pipelines and one draw per shading group.
#include "render/atlas_shade.hpp"

#include "render/shading_data.hpp"
#include "shader/shader_compiler.hpp"
#include "shared/bindings.h"

#include <algorithm>
#include <string>

namespace nlbt {

struct AtlasShadePass::Impl {
    gpu::Device* device = nullptr;
    const Scene* scene = nullptr;
    std::unique_ptr<gpu::Shader> vert, classify_frag, sky_frag;
    // classify: each hit texel's shading group as depth; shade: one draw per group, depth test EQUAL, by the
    // variant of atlas_shade.glsl the group needs (index: NLBT_SHADE_SPECULAR + 2 NLBT_LIGHT_MAPS), made on
    // first use.
    std::unique_ptr<gpu::Pipeline> classify;
    gpu::GraphicsPipelineDesc shade_desc;
    std::unique_ptr<gpu::Shader> frags[4];
    std::unique_ptr<gpu::Pipeline> pipelines[4];
    std::unique_ptr<gpu::Pipeline> sky;  // the texels without a hit: the environment along their rays
    std::unique_ptr<gpu::Buffer> triangles, frame_ubo;
    std::unique_ptr<gpu::QueryPool> texels;  // one occlusion query per group draw: the texels it shaded
    std::unique_ptr<gpu::Sampler> nearest;
    // Bound where AtlasLevel gives nothing (the shader declares every binding; the flags say what it reads).
    std::unique_ptr<gpu::Buffer> empty;
    std::unique_ptr<gpu::Texture> empty_atlas;
    std::vector<int> groups;  // texture groups in use: 0 = untextured, k + 1 = scene texture k
    // Per group: whether a mirror or refractor material uses it (a draw of the specular variant when pictures are
    // read).
    std::vector<bool> specular_groups;
    // Draws per shade() call, each with its occlusion query: every group's diffuse draw and its specular one.
    uint32_t draws_per_level() const { return uint32_t(groups.size()) * 2u; }
    uint32_t shaded = 0;   // shade() calls since begin_frame()
    uint32_t queries = 0;  // occlusion queries those calls issued (each call resets draws_per_level() from here on)

    Result<gpu::Pipeline*> pipeline(bool specular, bool light_maps) {
        const int v = (specular ? 1 : 0) + (light_maps ? 2 : 0);
        if (pipelines[v]) return pipelines[v].get();
        std::vector<std::string> defines;
        if (specular) defines.push_back("NLBT_SHADE_SPECULAR 1");
        if (light_maps) defines.push_back("NLBT_LIGHT_MAPS 1");
        const std::string source = shader::variant_source("passes/atlas_shade.glsl", defines);
        const std::string name = std::string("passes/atlas_shade") + (specular ? "_specular" : "") +
                                 (light_maps ? "_light_maps" : "") + ".frag";
        auto f = device->create_shader({gpu::ShaderStage::Fragment, name, source});
        if (!f) return f.error();
        frags[v] = std::move(f).value();
        gpu::GraphicsPipelineDesc desc = shade_desc;
        desc.fragment = frags[v].get();
        auto p = device->create_pipeline(desc);
        if (!p) return p.error();
        pipelines[v] = std::move(p).value();
        return pipelines[v].get();
    }

    Status ensure_triangles(size_t bytes) {
        bytes = std::max<size_t>(bytes, 16);
        if (triangles && triangles->desc().size >= bytes) return ok();
        auto b = device->create_buffer({bytes + bytes / 2, gpu::BufferUsageStorage, "shade triangles"});
        if (!b) return b.error();
        triangles = std::move(b).value();
        return ok();
    }
};

AtlasShadePass::AtlasShadePass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AtlasShadePass::~AtlasShadePass() = default;

Result<std::unique_ptr<AtlasShadePass>> AtlasShadePass::create(gpu::Device& device, const Scene& scene) {
    auto im = std::make_unique<Impl>();
    im->device = &device;
    im->scene = &scene;
    auto v = device.create_shader({gpu::ShaderStage::Vertex, "passes/atlas_shade.vert", ""});
    if (!v) return v.error();
    auto c = device.create_shader({gpu::ShaderStage::Fragment, "passes/atlas_classify.frag", ""});
    if (!c) return c.error();
    im->vert = std::move(v).value();
    im->classify_frag = std::move(c).value();
    gpu::GraphicsPipelineDesc cd;
    cd.vertex = im->vert.get();
    cd.fragment = im->classify_frag.get();
    cd.bindings = {{NLBT_SLOT_MATERIALS, gpu::BindingType::StorageBuffer},
                   {NLBT_SLOT_SHADE_TRIANGLES, gpu::BindingType::StorageBuffer},
                   {NLBT_SLOT_ATLAS_HITS, gpu::BindingType::SampledTexture}};
    cd.push_constant_bytes = sizeof(glm::uvec4);
    cd.cull = gpu::CullMode::None;
    cd.has_depth = true;
    cd.depth_test = true;
    cd.depth_write = true;
    cd.depth_compare = gpu::CompareOp::Always;
    cd.debug_name = "atlas shading: classify";
    auto cp = device.create_pipeline(cd);
    if (!cp) return cp.error();
    im->classify = std::move(cp).value();
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = im->vert.get();
    desc.bindings = {{NLBT_SLOT_FRAME, gpu::BindingType::UniformBuffer},
                     {NLBT_SLOT_MATERIALS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_SHADE_TRIANGLES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BASE_COLOR, gpu::BindingType::SampledTexture},
                     {NLBT_SLOT_ATLAS_HITS, gpu::BindingType::SampledTexture},
                     {NLBT_SLOT_MIRROR_DRAWS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_FINE_CANDIDATES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BT_VERTICES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BT_TRIANGLES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_CHILD_RANGES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_CHILD_BEAMS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_CHILD_ATLAS, gpu::BindingType::SampledTexture},
                     {NLBT_SLOT_SHADE_BEAMS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_SHADE_CAUSTICS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_SHADE_SHADOW_MAP, gpu::BindingType::SampledTexture}};
    desc.push_constant_bytes = sizeof(glm::uvec4);
    desc.cull = gpu::CullMode::None;
    desc.color_formats = {gpu::Format::RGBA32Float};
    desc.has_depth = true;
    desc.depth_test = true;
    desc.depth_write = false;
    desc.depth_compare = gpu::CompareOp::Equal;
    desc.debug_name = "atlas shading";
    im->shade_desc = desc;
    // The variant every frame uses, made here so that a shader error shows at creation.
    if (auto p = im->pipeline(false, false); !p) return p.error();
    auto sf = device.create_shader({gpu::ShaderStage::Fragment, "passes/atlas_sky.frag", ""});
    if (!sf) return sf.error();
    im->sky_frag = std::move(sf).value();
    gpu::GraphicsPipelineDesc sky = desc;
    sky.fragment = im->sky_frag.get();
    sky.bindings = {{NLBT_SLOT_FRAME, gpu::BindingType::UniformBuffer},
                    {NLBT_SLOT_BEAMS, gpu::BindingType::StorageBuffer},
                    {NLBT_SLOT_BEAM_REGIONS, gpu::BindingType::StorageBuffer},
                    {NLBT_SLOT_ENVIRONMENT, gpu::BindingType::SampledTexture},
                    {NLBT_SLOT_BEAM_DIRECTIONS, gpu::BindingType::SampledTexture}};
    sky.debug_name = "atlas shading: environment";
    auto skp = device.create_pipeline(sky);
    if (!skp) return skp.error();
    im->sky = std::move(skp).value();
    auto ubo = device.create_buffer({sizeof(glsl::FrameData), gpu::BufferUsageUniform, "shade frame"});
    if (!ubo) return ubo.error();
    im->frame_ubo = std::move(ubo).value();
    auto s = device.create_sampler(
        {gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge, gpu::AddressMode::ClampToEdge});
    if (!s) return s.error();
    im->nearest = std::move(s).value();
    auto e = device.create_buffer({256, gpu::BufferUsageStorage, "atlas shading: no mirrors"});
    if (!e) return e.error();
    im->empty = std::move(e).value();
    const std::vector<uint8_t> zeros(256, 0);
    device.write_buffer(*im->empty, 0, zeros.data(), zeros.size());
    auto ea = device.create_texture(
        {1, 1, gpu::Format::RGBA32Float, gpu::TextureUsageSampled, "atlas shading: no child atlas"});
    if (!ea) return ea.error();
    im->empty_atlas = std::move(ea).value();
    const float black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    device.write_texture(*im->empty_atlas, black);
    // Groups: untextured materials (and the default material), then each texture some material uses.
    im->groups.push_back(0);
    for (const Material& m : scene.materials)
        if (m.base_color_texture >= 0 &&
            std::find(im->groups.begin(), im->groups.end(), m.base_color_texture + 1) == im->groups.end())
            im->groups.push_back(m.base_color_texture + 1);
    im->specular_groups.assign(im->groups.size(), false);
    for (const Material& m : scene.materials) {
        if (m.kind() != SurfaceKind::Mirror && m.kind() != SurfaceKind::Refractor) continue;
        const auto g = std::find(im->groups.begin(), im->groups.end(), std::max(m.base_color_texture + 1, 0));
        if (g != im->groups.end()) im->specular_groups[size_t(g - im->groups.begin())] = true;
    }
    // Exact occlusion counts are optional (Vulkan's occlusionQueryPrecise): without them the covered texels are
    // not counted.
    if (auto q = device.create_query_pool({gpu::QueryType::Occlusion, im->draws_per_level() * kMaxLevels}))
        im->texels = std::move(q).value();
    return std::unique_ptr<AtlasShadePass>(new AtlasShadePass(std::move(im)));
}

Status AtlasShadePass::shade(const EyePass& eye, const SceneFrame& frame,
                             std::span<const glsl::ShadeTriangle> triangles, const gpu::Texture& hits,
                             gpu::Texture& color, gpu::Texture& depth, const AtlasLevel* mirrors,
                             gpu::TimerStage timer) {
    Impl& s = *impl_;
    if (hits.desc().width != color.desc().width || hits.desc().height != color.desc().height)
        return Error::invalid("atlas shading: hit and colour targets differ in size");
    if (depth.desc().width != hits.desc().width || depth.desc().height != hits.desc().height ||
        depth.desc().format != gpu::Format::D32Float)
        return Error::invalid("atlas shading: the depth target must be D32Float of the hit target's size");
    NLBT_TRY(s.ensure_triangles(triangles.size_bytes()));
    if (!triangles.empty()) s.device->write_buffer(*s.triangles, 0, triangles.data(), triangles.size_bytes());
    glsl::FrameData fd = make_frame_data(frame, 1.0f);  // the camera is not used here
    set_shadow(fd, eye.shadow_view());
    fd.caustic = eye.caustic_view();
    s.device->write_buffer(*s.frame_ubo, 0, &fd, sizeof(fd));

    if (s.shaded >= kMaxLevels)
        return Error::invalid("atlas shading: more than " + std::to_string(kMaxLevels) + " levels in one frame");
    const AtlasLevel none_given;
    const AtlasLevel& m = mirrors ? *mirrors : none_given;
    const bool children = m.mirror_draws && m.fine_candidates && m.bt_vertices && m.bt_triangles && m.child_ranges &&
                          m.child_beams && m.child_atlas && m.tree_beams && m.cell > 0 && m.columns > 0;
    const uint32_t flags = (children ? NLBT_SHADE_CHILDREN : 0u) | (m.placeholders ? NLBT_SHADE_PLACEHOLDER : 0u) |
                           (children && m.fresnel ? NLBT_SHADE_FRESNEL : 0u) |
                           (children && m.ray_matched ? NLBT_SHADE_MATCHED : 0u);
    // Mirror and refractor hits get their own groups (the variant with the picture lookup) where they read pictures.
    const bool specular_draws = (flags & (NLBT_SHADE_CHILDREN | NLBT_SHADE_PLACEHOLDER)) != 0u;
    const bool light_maps = fd.shadow.x != 0.0f || fd.caustic.light.w != 0.0f;
    gpu::Pipeline* variants[2] = {nullptr, nullptr};
    for (int specular = 0; specular < (specular_draws ? 2 : 1); ++specular) {
        auto p = s.pipeline(specular != 0, light_maps);
        if (!p) return p.error();
        variants[specular] = p.value();
    }

    auto cmd = s.device->create_command_list();
    timer.begin(*cmd);
    if (s.texels) cmd->reset_queries(*s.texels, s.queries, s.draws_per_level());
    const gpu::Viewport viewport{0.0f, 0.0f, float(color.desc().width), float(color.desc().height), 0.0f, 1.0f};
    gpu::RenderPassDesc classify;
    classify.depth = &depth;
    classify.depth_load = gpu::LoadOp::Clear;
    classify.clear_depth = 1.0f;
    cmd->begin_render_pass(classify);
    cmd->set_viewport(viewport);
    cmd->bind_pipeline(*s.classify);
    cmd->bind_buffer(NLBT_SLOT_MATERIALS, eye.materials());
    cmd->bind_buffer(NLBT_SLOT_SHADE_TRIANGLES, *s.triangles);
    cmd->bind_texture(NLBT_SLOT_ATLAS_HITS, hits, *s.nearest);
    const glm::uvec4 classify_push(0u, 0u, 0u, flags);
    cmd->push_constants(&classify_push, sizeof(classify_push));
    cmd->draw(3);
    cmd->end_render_pass();

    gpu::RenderPassDesc pass;
    gpu::ColorAttachment c;
    c.texture = &color;
    c.load = gpu::LoadOp::Clear;
    // Background: black, alpha 0 (no hit: the depth the ray-matched lookup reads; the shading writes each hit's ray
    // parameter there).
    pass.colors = {c};
    pass.depth = &depth;
    pass.depth_load = gpu::LoadOp::Load;
    cmd->begin_render_pass(pass);
    cmd->set_viewport(viewport);
    const auto buffer_or_empty = [&](const gpu::Buffer* b) -> const gpu::Buffer& { return b ? *b : *s.empty; };
    uint32_t queries = 0;
    for (int specular = 0; specular < 2 && variants[specular]; ++specular) {
        cmd->bind_pipeline(*variants[specular]);
        cmd->bind_buffer(NLBT_SLOT_FRAME, *s.frame_ubo);
        cmd->bind_buffer(NLBT_SLOT_MATERIALS, eye.materials());
        cmd->bind_buffer(NLBT_SLOT_SHADE_TRIANGLES, *s.triangles);
        cmd->bind_texture(NLBT_SLOT_ATLAS_HITS, hits, *s.nearest);
        cmd->bind_buffer(NLBT_SLOT_MIRROR_DRAWS, buffer_or_empty(m.mirror_draws));
        cmd->bind_buffer(NLBT_SLOT_FINE_CANDIDATES, buffer_or_empty(m.fine_candidates));
        cmd->bind_buffer(NLBT_SLOT_BT_VERTICES, buffer_or_empty(m.bt_vertices));
        cmd->bind_buffer(NLBT_SLOT_BT_TRIANGLES, buffer_or_empty(m.bt_triangles));
        cmd->bind_buffer(NLBT_SLOT_CHILD_RANGES, buffer_or_empty(m.child_ranges));
        cmd->bind_buffer(NLBT_SLOT_CHILD_BEAMS, buffer_or_empty(m.child_beams));
        cmd->bind_texture(NLBT_SLOT_CHILD_ATLAS, m.child_atlas ? *m.child_atlas : *s.empty_atlas, *s.nearest);
        cmd->bind_buffer(NLBT_SLOT_SHADE_BEAMS, buffer_or_empty(m.tree_beams));
        cmd->bind_buffer(NLBT_SLOT_SHADE_CAUSTICS, eye.caustic_map());
        cmd->bind_texture(NLBT_SLOT_SHADE_SHADOW_MAP, eye.shadow_map(), eye.shadow_sampler());
        for (size_t g = 0; g < s.groups.size(); ++g) {
            if (specular && !s.specular_groups[g]) continue;  // no mirror or refractor material has this texture
            const int group = s.groups[g];
            cmd->bind_texture(NLBT_SLOT_BASE_COLOR, eye.texture(group - 1), eye.sampler(group - 1));
            const glm::uvec4 push(NLBT_SHADE_GROUP(uint32_t(group), specular != 0), m.cell, m.columns, flags);
            cmd->push_constants(&push, sizeof(push));
            if (s.texels) cmd->begin_query(*s.texels, s.queries + queries);
            cmd->draw(3);
            if (s.texels) cmd->end_query(*s.texels, s.queries + queries);
            ++queries;
        }
    }
    if (frame.environment != Environment::Black && m.beams && m.regions && m.beam_count > 0 && m.cell > 0) {
        cmd->bind_pipeline(*s.sky);
        cmd->bind_buffer(NLBT_SLOT_FRAME, *s.frame_ubo);
        cmd->bind_buffer(NLBT_SLOT_BEAMS, *m.beams);
        cmd->bind_buffer(NLBT_SLOT_BEAM_REGIONS, *m.regions);
        cmd->bind_texture(NLBT_SLOT_ENVIRONMENT, eye.environment_map(), eye.environment_sampler());
        cmd->bind_texture(NLBT_SLOT_BEAM_DIRECTIONS, m.directions ? *m.directions : *s.empty_atlas, *s.nearest);
        const glm::uvec4 push(NLBT_SHADE_NO_HIT_GROUP, m.cell, m.columns, m.beam_count);
        cmd->push_constants(&push, sizeof(push));
        cmd->draw(3);
    }
    cmd->end_render_pass();
    timer.end(*cmd);
    s.device->submit(*cmd);
    ++s.shaded;
    s.queries += queries;
    return ok();
}

void AtlasShadePass::begin_frame() {
    impl_->shaded = 0;
    impl_->queries = 0;
}

gpu::Readback AtlasShadePass::covered_texels_later(uint32_t& count) {
    Impl& s = *impl_;
    count = s.texels ? s.queries : 0u;
    if (count == 0) return 0;
    return s.device->read_queries_later(*s.texels, 0, count);
}

}  // namespace nlbt
