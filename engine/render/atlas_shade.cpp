// Atlas shading: buffers, the pipeline and one draw per texture group.
#include "render/atlas_shade.hpp"

#include "render/shading_data.hpp"
#include "shared/bindings.h"

#include <algorithm>
#include <string>

namespace nlbt {

struct AtlasShadePass::Impl {
    gpu::Device* device = nullptr;
    const Scene* scene = nullptr;
    std::unique_ptr<gpu::Shader> vert, classify_frag, frag, sky_frag;
    // classify: each hit texel's texture group as depth; shade: one draw per group, depth test EQUAL.
    std::unique_ptr<gpu::Pipeline> classify, pipeline;
    std::unique_ptr<gpu::Pipeline> sky;  // the texels without a hit: the environment along their rays
    std::unique_ptr<gpu::Buffer> triangles, frame_ubo;
    std::unique_ptr<gpu::QueryPool> texels;  // one occlusion query per group draw: the texels it shaded
    std::unique_ptr<gpu::Sampler> nearest;
    // Bound where AtlasLevel gives nothing (the shader declares every binding; the flags say what it reads).
    std::unique_ptr<gpu::Buffer> empty;
    std::unique_ptr<gpu::Texture> empty_atlas;
    std::vector<int> groups;  // texture groups in use: 0 = untextured, k + 1 = scene texture k
    uint32_t shaded = 0;      // shade() calls since begin_frame(): each uses the next set of queries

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
    auto f = device.create_shader({gpu::ShaderStage::Fragment, "passes/atlas_shade.frag", ""});
    if (!f) return f.error();
    im->vert = std::move(v).value();
    im->classify_frag = std::move(c).value();
    im->frag = std::move(f).value();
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
    desc.fragment = im->frag.get();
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
    auto p = device.create_pipeline(desc);
    if (!p) return p.error();
    im->pipeline = std::move(p).value();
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
    // Exact occlusion counts are optional (Vulkan's occlusionQueryPrecise): without them the covered texels are
    // not counted.
    if (auto q = device.create_query_pool({gpu::QueryType::Occlusion, uint32_t(im->groups.size()) * kMaxLevels}))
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
    const uint32_t first_query = s.shaded * uint32_t(s.groups.size());
    auto cmd = s.device->create_command_list();
    timer.begin(*cmd);
    if (s.texels) cmd->reset_queries(*s.texels, first_query, uint32_t(s.groups.size()));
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
    const glm::uvec4 none(0u);
    cmd->push_constants(&none, sizeof(none));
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
    cmd->bind_pipeline(*s.pipeline);
    cmd->bind_buffer(NLBT_SLOT_FRAME, *s.frame_ubo);
    cmd->bind_buffer(NLBT_SLOT_MATERIALS, eye.materials());
    cmd->bind_buffer(NLBT_SLOT_SHADE_TRIANGLES, *s.triangles);
    cmd->bind_texture(NLBT_SLOT_ATLAS_HITS, hits, *s.nearest);
    const AtlasLevel none_given;
    const AtlasLevel& m = mirrors ? *mirrors : none_given;
    const auto buffer_or_empty = [&](const gpu::Buffer* b) -> const gpu::Buffer& { return b ? *b : *s.empty; };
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
    const bool children = m.mirror_draws && m.fine_candidates && m.bt_vertices && m.bt_triangles && m.child_ranges &&
                          m.child_beams && m.child_atlas && m.tree_beams && m.cell > 0 && m.columns > 0;
    const uint32_t flags = (children ? NLBT_SHADE_CHILDREN : 0u) | (m.placeholders ? NLBT_SHADE_PLACEHOLDER : 0u) |
                           (children && m.fresnel ? NLBT_SHADE_FRESNEL : 0u) |
                           (children && m.ray_matched ? NLBT_SHADE_MATCHED : 0u);
    for (size_t g = 0; g < s.groups.size(); ++g) {
        const int group = s.groups[g];
        cmd->bind_texture(NLBT_SLOT_BASE_COLOR, eye.texture(group - 1), eye.sampler(group - 1));
        const glm::uvec4 push(uint32_t(group), m.cell, m.columns, flags);
        cmd->push_constants(&push, sizeof(push));
        if (s.texels) cmd->begin_query(*s.texels, first_query + uint32_t(g));
        cmd->draw(3);
        if (s.texels) cmd->end_query(*s.texels, first_query + uint32_t(g));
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
    return ok();
}

void AtlasShadePass::begin_frame() {
    impl_->shaded = 0;
}

gpu::Readback AtlasShadePass::covered_texels_later(uint32_t& count) {
    Impl& s = *impl_;
    count = s.texels ? uint32_t(s.groups.size() * s.shaded) : 0u;
    if (count == 0) return 0;
    return s.device->read_queries_later(*s.texels, 0, count);
}

}  // namespace nlbt
