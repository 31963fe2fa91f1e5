// The caustic splat (passes/caustic_splat.frag) over the light beams' atlas.
#include "render/caustic_pass.hpp"

#include "render/shading_data.hpp"
#include "shared/bindings.h"

namespace nlbt {

struct CausticPass::Impl {
    gpu::Device* device = nullptr;
    std::unique_ptr<gpu::Shader> vert, frag;
    std::unique_ptr<gpu::Pipeline> pipeline;
    std::unique_ptr<gpu::Buffer> map, triangles, frame_ubo;
    std::unique_ptr<gpu::Sampler> nearest;
};

CausticPass::CausticPass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CausticPass::~CausticPass() = default;

Result<std::unique_ptr<CausticPass>> CausticPass::create(gpu::Device& device) {
    auto im = std::make_unique<Impl>();
    im->device = &device;
    auto v = device.create_shader({gpu::ShaderStage::Vertex, "passes/fullscreen.vert", ""});
    if (!v) return v.error();
    auto f = device.create_shader({gpu::ShaderStage::Fragment, "passes/caustic_splat.frag", ""});
    if (!f) return f.error();
    im->vert = std::move(v).value();
    im->frag = std::move(f).value();
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = im->vert.get();
    desc.fragment = im->frag.get();
    desc.bindings = {{NLBT_SLOT_FRAME, gpu::BindingType::UniformBuffer},
                     {NLBT_SLOT_MATERIALS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_SHADE_TRIANGLES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_ATLAS_HITS, gpu::BindingType::SampledTexture},
                     {NLBT_SLOT_CAUSTIC_BEAMS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_CAUSTIC_REGIONS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_CAUSTIC_MAP, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_CAUSTIC_SHADOW, gpu::BindingType::SampledTexture},
                     {NLBT_SLOT_CAUSTIC_SHARES, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = 2 * sizeof(glm::vec4);
    desc.cull = gpu::CullMode::None;
    desc.color_formats = {gpu::Format::RGBA32Float};
    desc.debug_name = "caustics: photon splat";
    auto p = device.create_pipeline(desc);
    if (!p) return p.error();
    im->pipeline = std::move(p).value();
    auto ubo = device.create_buffer({sizeof(glsl::FrameData), gpu::BufferUsageUniform, "caustic frame"});
    if (!ubo) return ubo.error();
    im->frame_ubo = std::move(ubo).value();
    auto s = device.create_sampler(
        {gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge, gpu::AddressMode::ClampToEdge});
    if (!s) return s.error();
    im->nearest = std::move(s).value();
    return std::unique_ptr<CausticPass>(new CausticPass(std::move(im)));
}

const gpu::Buffer* CausticPass::map() const {
    return impl_->map.get();
}

Status CausticPass::splat(EyePass& eye, const SceneFrame& frame, const glsl::CausticView& view,
                          std::span<const glsl::ShadeTriangle> triangles, const LightBeams& light) {
    Impl& s = *impl_;
    const uint64_t entries = uint64_t(view.params.x) * uint64_t(view.params.x) * uint64_t(view.params.y);
    const uint64_t bytes = std::max<uint64_t>(entries * 4, 16);
    if (!s.map || s.map->desc().size < bytes) {
        s.map.reset();  // the eye pass must not hold the old one past this frame
        auto b = s.device->create_buffer({bytes, gpu::BufferUsageStorage, "caustic map"});
        if (!b) return b.error();
        s.map = std::move(b).value();
    }
    const size_t tri_bytes = std::max<size_t>(triangles.size_bytes(), 16);
    if (!s.triangles || s.triangles->desc().size < tri_bytes) {
        auto b = s.device->create_buffer({tri_bytes + tri_bytes / 4, gpu::BufferUsageStorage, "caustic triangles"});
        if (!b) return b.error();
        s.triangles = std::move(b).value();
    }
    if (!triangles.empty()) s.device->write_buffer(*s.triangles, 0, triangles.data(), triangles.size_bytes());
    glsl::FrameData fd = make_frame_data(frame, 1.0f);
    set_shadow(fd, eye.shadow_view());
    fd.caustic = view;
    s.device->write_buffer(*s.frame_ubo, 0, &fd, sizeof(fd));

    auto cmd = s.device->create_command_list();
    cmd->fill_buffer(*s.map, 0, bytes, 0u);
    if (light.count > 0 && light.owned[0] > 0 && light.owned[1] > 0) {
        gpu::RenderPassDesc pass;
        gpu::ColorAttachment c;
        c.texture = light.scratch;
        c.load = gpu::LoadOp::DontCare;
        pass.colors = {c};
        cmd->begin_render_pass(pass);
        cmd->bind_pipeline(*s.pipeline);
        cmd->bind_buffer(NLBT_SLOT_FRAME, *s.frame_ubo);
        cmd->bind_buffer(NLBT_SLOT_MATERIALS, eye.materials());
        cmd->bind_buffer(NLBT_SLOT_SHADE_TRIANGLES, *s.triangles);
        cmd->bind_texture(NLBT_SLOT_ATLAS_HITS, *light.hits, *s.nearest);
        cmd->bind_buffer(NLBT_SLOT_CAUSTIC_BEAMS, *light.beams);
        cmd->bind_buffer(NLBT_SLOT_CAUSTIC_REGIONS, *light.regions);
        cmd->bind_buffer(NLBT_SLOT_CAUSTIC_MAP, *s.map);
        cmd->bind_texture(NLBT_SLOT_CAUSTIC_SHADOW, eye.shadow_map(), eye.shadow_sampler());
        cmd->bind_buffer(NLBT_SLOT_CAUSTIC_SHARES, *light.shares);
        struct {
            glm::uvec4 group;
            glm::vec4 power;
        } push{glm::uvec4(light.cell, light.columns, light.count, 0u),
               glm::vec4(1.0f / (float(light.owned[0]) * view.params.w), 1.0f / (float(light.owned[1]) * view.params.w),
                         0.0f, 0.0f)};
        cmd->push_constants(&push, sizeof push);
        cmd->draw(3);
        cmd->end_render_pass();
    }
    s.device->submit(*cmd);
    eye.set_caustics(view, s.map.get());
    return ok();
}

}  // namespace nlbt
