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
    std::unique_ptr<gpu::Shader> vert, frag;
    std::unique_ptr<gpu::Pipeline> pipeline;
    std::unique_ptr<gpu::Buffer> triangles, frame_ubo, counters;
    std::unique_ptr<gpu::Sampler> nearest;
    std::vector<int> groups;  // texture groups in use: 0 = untextured, k + 1 = scene texture k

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
    auto f = device.create_shader({gpu::ShaderStage::Fragment, "passes/atlas_shade.frag", ""});
    if (!f) return f.error();
    im->vert = std::move(v).value();
    im->frag = std::move(f).value();
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = im->vert.get();
    desc.fragment = im->frag.get();
    desc.bindings = {{NLBT_SLOT_FRAME, gpu::BindingType::UniformBuffer},
                     {NLBT_SLOT_MATERIALS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_SHADE_TRIANGLES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_SHADE_COUNTERS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BASE_COLOR, gpu::BindingType::SampledTexture},
                     {NLBT_SLOT_ATLAS_HITS, gpu::BindingType::SampledTexture}};
    desc.push_constant_bytes = sizeof(glm::uvec4);
    desc.cull = gpu::CullMode::None;
    desc.color_formats = {gpu::Format::RGBA32Float};
    desc.debug_name = "atlas shading";
    auto p = device.create_pipeline(desc);
    if (!p) return p.error();
    im->pipeline = std::move(p).value();
    auto ubo = device.create_buffer({sizeof(glsl::FrameData), gpu::BufferUsageUniform, "shade frame"});
    if (!ubo) return ubo.error();
    im->frame_ubo = std::move(ubo).value();
    auto c = device.create_buffer(
        {NLBT_COUNTER_SLOTS * NLBT_COUNTER_STRIDE * sizeof(uint32_t), gpu::BufferUsageStorage, "shade counters"});
    if (!c) return c.error();
    im->counters = std::move(c).value();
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
    return std::unique_ptr<AtlasShadePass>(new AtlasShadePass(std::move(im)));
}

Result<uint64_t> AtlasShadePass::shade(const EyePass& eye, const SceneFrame& frame,
                                       std::span<const glsl::ShadeTriangle> triangles, const gpu::Texture& hits,
                                       gpu::Texture& color, gpu::TimerStage timer) {
    Impl& s = *impl_;
    if (hits.desc().width != color.desc().width || hits.desc().height != color.desc().height)
        return Error::invalid("atlas shading: hit and colour targets differ in size");
    NLBT_TRY(s.ensure_triangles(triangles.size_bytes()));
    if (!triangles.empty()) s.device->write_buffer(*s.triangles, 0, triangles.data(), triangles.size_bytes());
    const glsl::FrameData fd = make_frame_data(frame, 1.0f);  // the camera is not used here
    s.device->write_buffer(*s.frame_ubo, 0, &fd, sizeof(fd));
    uint32_t counts[NLBT_COUNTER_SLOTS * NLBT_COUNTER_STRIDE] = {};
    s.device->write_buffer(*s.counters, 0, counts, sizeof(counts));

    auto cmd = s.device->create_command_list();
    timer.begin(*cmd);
    gpu::RenderPassDesc pass;
    gpu::ColorAttachment c;
    c.texture = &color;
    c.load = gpu::LoadOp::Clear;
    c.clear_color[3] = 1.0f;  // background: opaque black
    pass.colors = {c};
    cmd->begin_render_pass(pass);
    cmd->set_viewport({0.0f, 0.0f, float(color.desc().width), float(color.desc().height), 0.0f, 1.0f});
    cmd->bind_pipeline(*s.pipeline);
    cmd->bind_buffer(NLBT_SLOT_FRAME, *s.frame_ubo);
    cmd->bind_buffer(NLBT_SLOT_MATERIALS, eye.materials());
    cmd->bind_buffer(NLBT_SLOT_SHADE_TRIANGLES, *s.triangles);
    cmd->bind_buffer(NLBT_SLOT_SHADE_COUNTERS, *s.counters);
    cmd->bind_texture(NLBT_SLOT_ATLAS_HITS, hits, *s.nearest);
    for (int group : s.groups) {
        cmd->bind_texture(NLBT_SLOT_BASE_COLOR, eye.texture(group - 1), eye.sampler(group - 1));
        const glm::uvec4 push(uint32_t(group), 0u, 0u, 0u);
        cmd->push_constants(&push, sizeof(push));
        cmd->draw(3);
    }
    cmd->end_render_pass();
    timer.end(*cmd);
    s.device->wait(s.device->submit(*cmd));
    s.device->read_buffer(*s.counters, 0, sizeof(counts), counts);
    uint64_t covered = 0;
    for (uint32_t slot = 0; slot < NLBT_COUNTER_SLOTS; ++slot) covered += counts[slot * NLBT_COUNTER_STRIDE];
    return covered;
}

}  // namespace nlbt
