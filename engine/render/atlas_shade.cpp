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
    std::unique_ptr<gpu::Shader> vert, classify_frag, frag;
    // classify: each hit texel's texture group as depth; shade: one draw per group, depth test EQUAL.
    std::unique_ptr<gpu::Pipeline> classify, pipeline;
    std::unique_ptr<gpu::Buffer> triangles, frame_ubo;
    std::unique_ptr<gpu::QueryPool> texels;  // one occlusion query per group draw: the texels it shaded
    std::unique_ptr<gpu::Sampler> nearest;
    std::vector<int> groups;  // texture groups in use: 0 = untextured, k + 1 = scene texture k
    bool counted = false;     // the last shade() recorded its occlusion queries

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
                     {NLBT_SLOT_ATLAS_HITS, gpu::BindingType::SampledTexture}};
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
    auto ubo = device.create_buffer({sizeof(glsl::FrameData), gpu::BufferUsageUniform, "shade frame"});
    if (!ubo) return ubo.error();
    im->frame_ubo = std::move(ubo).value();
    auto s = device.create_sampler({gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge,
                                    gpu::AddressMode::ClampToEdge});
    if (!s) return s.error();
    im->nearest = std::move(s).value();
    // Groups: untextured materials (and the default material), then each texture some material uses.
    im->groups.push_back(0);
    for (const Material& m : scene.materials)
        if (m.base_color_texture >= 0 &&
            std::find(im->groups.begin(), im->groups.end(), m.base_color_texture + 1) == im->groups.end())
            im->groups.push_back(m.base_color_texture + 1);
    // Exact occlusion counts are optional (Vulkan's occlusionQueryPrecise): without them the covered texels are
    // not counted.
    if (auto q = device.create_query_pool({gpu::QueryType::Occlusion, uint32_t(im->groups.size())}))
        im->texels = std::move(q).value();
    return std::unique_ptr<AtlasShadePass>(new AtlasShadePass(std::move(im)));
}

Status AtlasShadePass::shade(const EyePass& eye, const SceneFrame& frame, std::span<const glsl::ShadeTriangle> triangles,
                             const gpu::Texture& hits, gpu::Texture& color, gpu::Texture& depth,
                             gpu::TimerStage timer) {
    Impl& s = *impl_;
    if (hits.desc().width != color.desc().width || hits.desc().height != color.desc().height)
        return Error::invalid("atlas shading: hit and colour targets differ in size");
    if (depth.desc().width != hits.desc().width || depth.desc().height != hits.desc().height ||
        depth.desc().format != gpu::Format::D32Float)
        return Error::invalid("atlas shading: the depth target must be D32Float of the hit target's size");
    NLBT_TRY(s.ensure_triangles(triangles.size_bytes()));
    if (!triangles.empty()) s.device->write_buffer(*s.triangles, 0, triangles.data(), triangles.size_bytes());
    const glsl::FrameData fd = make_frame_data(frame, 1.0f);  // the camera is not used here
    s.device->write_buffer(*s.frame_ubo, 0, &fd, sizeof(fd));

    auto cmd = s.device->create_command_list();
    timer.begin(*cmd);
    if (s.texels) cmd->reset_queries(*s.texels, 0, uint32_t(s.groups.size()));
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
    c.clear_color[3] = 1.0f;  // background: opaque black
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
    for (size_t g = 0; g < s.groups.size(); ++g) {
        const int group = s.groups[g];
        cmd->bind_texture(NLBT_SLOT_BASE_COLOR, eye.texture(group - 1), eye.sampler(group - 1));
        const glm::uvec4 push(uint32_t(group), 0u, 0u, 0u);
        cmd->push_constants(&push, sizeof(push));
        if (s.texels) cmd->begin_query(*s.texels, uint32_t(g));
        cmd->draw(3);
        if (s.texels) cmd->end_query(*s.texels, uint32_t(g));
    }
    cmd->end_render_pass();
    timer.end(*cmd);
    s.device->submit(*cmd);
    s.counted = s.texels != nullptr;
    return ok();
}

uint64_t AtlasShadePass::covered_texels() {
    Impl& s = *impl_;
    if (!s.counted) return 0;
    std::vector<uint64_t> counts(s.groups.size(), 0);
    s.device->read_queries(*s.texels, 0, uint32_t(counts.size()), counts.data());
    uint64_t covered = 0;
    for (uint64_t n : counts) covered += n;
    return covered;
}

}  // namespace nlbt
