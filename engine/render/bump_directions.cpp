// Bump directions: the scene's normal maps, the pipeline, one draw per normal map.
#include "render/bump_directions.hpp"

#include "render/shading_data.hpp"
#include "shared/bindings.h"

#include <algorithm>
#include <numeric>
#include <string>

namespace nlbt {
namespace {

struct Push {
    glm::uvec4 first;
    glm::vec4 scale;
};

}  // namespace

struct BumpDirectionPass::Impl {
    gpu::Device* device = nullptr;
    const Scene* scene = nullptr;
    std::unique_ptr<gpu::Shader> vert, frag;
    std::unique_ptr<gpu::Pipeline> pipeline;
    std::unique_ptr<gpu::Buffer> beams;
    // Per scene texture, made when a normal-mapped beam first needs it.
    std::vector<std::unique_ptr<gpu::Texture>> maps;
    std::vector<std::unique_ptr<gpu::Sampler>> samplers;

    Status ensure_map(int t) {
        if (maps[size_t(t)]) return ok();
        const SceneTexture& st = scene->textures[size_t(t)];
        const SceneImage& img = scene->images[size_t(st.image)];
        auto tex = device->create_texture({uint32_t(img.width), uint32_t(img.height), gpu::Format::RGBA8Unorm,
                                           gpu::TextureUsageSampled, "normal map " + img.name});
        if (!tex) return Error{tex.error().kind, "normal map '" + img.name + "': " + tex.error().message};
        device->write_texture(**tex, img.rgba.data());
        auto s = device->create_sampler(sampler_desc_of(st));
        if (!s) return Error{s.error().kind, "normal map sampler: " + s.error().message};
        maps[size_t(t)] = std::move(tex).value();
        samplers[size_t(t)] = std::move(s).value();
        return ok();
    }
};

BumpDirectionPass::BumpDirectionPass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BumpDirectionPass::~BumpDirectionPass() = default;

Result<std::unique_ptr<BumpDirectionPass>> BumpDirectionPass::create(gpu::Device& device, const Scene& scene) {
    auto im = std::make_unique<Impl>();
    im->device = &device;
    im->scene = &scene;
    auto v = device.create_shader({gpu::ShaderStage::Vertex, "passes/bump_directions.vert", ""});
    if (!v) return v.error();
    auto f = device.create_shader({gpu::ShaderStage::Fragment, "passes/bump_directions.frag", ""});
    if (!f) return f.error();
    im->vert = std::move(v).value();
    im->frag = std::move(f).value();
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = im->vert.get();
    desc.fragment = im->frag.get();
    desc.bindings = {{NLBT_SLOT_BUMP_BEAMS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_NORMAL_MAP, gpu::BindingType::SampledTexture}};
    desc.push_constant_bytes = sizeof(Push);
    desc.cull = gpu::CullMode::None;  // the atlas layout may flip a region's winding
    desc.color_formats = {gpu::Format::RGBA32Float};
    desc.debug_name = "bump directions";
    auto p = device.create_pipeline(desc);
    if (!p) return p.error();
    im->pipeline = std::move(p).value();
    im->maps.resize(scene.textures.size());
    im->samplers.resize(scene.textures.size());
    return std::unique_ptr<BumpDirectionPass>(new BumpDirectionPass(std::move(im)));
}

Status BumpDirectionPass::render(std::span<const glsl::BumpBeam> beams, std::span<const int> normal_texture,
                                 gpu::Texture& directions, gpu::TimerStage timer) {
    Impl& s = *impl_;
    if (beams.size() != normal_texture.size())
        return Error::invalid("bump directions: " + std::to_string(beams.size()) + " beams but " +
                              std::to_string(normal_texture.size()) + " normal textures");
    if (directions.desc().format != gpu::Format::RGBA32Float)
        return Error::invalid("bump directions: the direction atlas must be RGBA32Float");
    for (size_t i = 0; i < normal_texture.size(); ++i)
        if (normal_texture[i] < 0 || size_t(normal_texture[i]) >= s.maps.size())
            return Error::invalid("bump directions: beam " + std::to_string(i) + " names texture " +
                                  std::to_string(normal_texture[i]) + " of " + std::to_string(s.maps.size()));
    // Beams grouped by normal map, one draw per group.
    std::vector<size_t> order(beams.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return normal_texture[a] < normal_texture[b]; });
    for (int t : normal_texture) NLBT_TRY(s.ensure_map(t));  // before recording: uploads come first
    std::vector<glsl::BumpBeam> sorted;
    sorted.reserve(beams.size());
    for (size_t i : order) sorted.push_back(beams[i]);
    const size_t bytes = std::max<size_t>(sorted.size() * sizeof(glsl::BumpBeam), 16);
    if (!s.beams || s.beams->desc().size < bytes) {
        auto b = s.device->create_buffer({bytes + bytes / 4, gpu::BufferUsageStorage, "bump beams"});
        if (!b) return b.error();
        s.beams = std::move(b).value();
    }
    if (!sorted.empty()) s.device->write_buffer(*s.beams, 0, sorted.data(), sorted.size() * sizeof(glsl::BumpBeam));

    auto cmd = s.device->create_command_list();
    timer.begin(*cmd);
    gpu::RenderPassDesc pass;
    gpu::ColorAttachment c;
    c.texture = &directions;
    c.load = gpu::LoadOp::Clear;  // texels of other beams: no direction, owned by none (w = -1)
    c.clear_color[3] = -1.0f;
    pass.colors = {c};
    cmd->begin_render_pass(pass);
    const float w = float(directions.desc().width), h = float(directions.desc().height);
    cmd->set_viewport({0.0f, 0.0f, w, h, 0.0f, 1.0f});
    cmd->bind_pipeline(*s.pipeline);
    cmd->bind_buffer(NLBT_SLOT_BUMP_BEAMS, *s.beams);
    for (size_t first = 0; first < order.size();) {
        const int t = normal_texture[order[first]];
        size_t end = first;
        while (end < order.size() && normal_texture[order[end]] == t) ++end;
        cmd->bind_texture(NLBT_SLOT_NORMAL_MAP, *s.maps[size_t(t)], *s.samplers[size_t(t)]);
        // The fragment stage filters level 0 itself (texelFetch), by the sampler's wrap modes and mag filter.
        const SceneTexture& tex = s.scene->textures[size_t(t)];
        const Push push{glm::uvec4(uint32_t(first), uint32_t(tex.wrap_s), uint32_t(tex.wrap_t),
                                   tex.mag == FilterMode::Nearest ? 0u : 1u),
                        glm::vec4(0.0f, 0.0f, 2.0f / w, 2.0f / h)};
        cmd->push_constants(&push, sizeof(push));
        cmd->draw(uint32_t(3 * (end - first)));
        first = end;
    }
    cmd->end_render_pass();
    timer.end(*cmd);
    s.device->submit(*cmd);
    return ok();
}

}  // namespace nlbt
