// The beam pass: buffers of one batch, the three pipelines (fan, fan + colour, bound prepass), one draw per beam.
#include "beam/beam_pass.hpp"
#include "beam/cpu_bounds.hpp"
#include "core/clock.hpp"
#include "shader/shader_compiler.hpp"

#include "shared/beam_bounds.glsl"
#include "shared/bindings.h"
#include "shared/pair_pass.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>

namespace nlbt {

namespace {

template <typename T>
Result<std::unique_ptr<T>> named(Result<std::unique_ptr<T>> r, const std::string& what) {
    if (!r) return Error{r.error().kind, "beam pass: " + what + ": " + r.error().message};
    return r;
}

bool finite(glm::vec4 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

}  // namespace

const char* bound_source_name(BoundSource source) {
    switch (source) {
        case BoundSource::PerVertex: return "per-vertex";
        case BoundSource::GpuPrepass: return "gpu-prepass";
        case BoundSource::Cpu: return "cpu";
        case BoundSource::CpuTriangle: return "cpu-triangle";
    }
    return "?";
}

const char* bound_mode_name(unsigned mode) {
    switch (mode) {
        case NLBT_BOUND_PAPER: return "paper";
        case NLBT_BOUND_HOU: return "hou";
        case NLBT_BOUND_FULL: return "full";
        case NLBT_BOUND_TIGHT: return "tight";
    }
    return "?";
}

glsl::BeamRegion beam_region(glm::vec2 p1, glm::vec2 p2, glm::vec2 p3) {
    return {glm::vec4(p1, p2), glm::vec4(p3, 0.0f, 0.0f)};
}

glsl::BeamRegion beam_region(const AtlasRegion& region) {
    return beam_region(region.corner[0], region.corner[1], region.corner[2]);
}

Result<BeamTargets> BeamTargets::create(gpu::Device& device, uint32_t width, uint32_t height, bool color) {
    const uint32_t max_size = device.info().max_texture_size;
    if (width == 0 || height == 0 || (max_size && (width > max_size || height > max_size)))
        return Error::invalid("beam targets: an atlas of " + std::to_string(width) + "x" + std::to_string(height) +
                              " is not supported by this device (1.." + std::to_string(max_size) + ")");
    BeamTargets t;
    auto hits = named(device.create_texture({width, height, gpu::Format::RGBA32Uint,
                                             gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "beam hits"}),
                      "hit target");
    if (!hits) return hits.error();
    auto depth =
        named(device.create_texture({width, height, gpu::Format::D32Float, gpu::TextureUsageDepthTarget, "beam depth"}),
              "depth target");
    if (!depth) return depth.error();
    t.hits = std::move(hits).value();
    t.depth = std::move(depth).value();
    if (color) {
        auto c = named(device.create_texture({width, height, gpu::Format::RGBA32Float,
                                              gpu::TextureUsageColorTarget | gpu::TextureUsageSampled, "beam colour"}),
                       "colour target");
        if (!c) return c.error();
        t.color = std::move(c).value();
    }
    return t;
}

struct BeamPass::Impl {
    gpu::Device* device = nullptr;
    // Pipelines are created on first use: with every bound mode inlined a vertex shader takes seconds to
    // compile on a software rasterizer, and most callers use one bound source.
    std::unique_ptr<gpu::Shader> shaders[7];                         // by ShaderId
    std::unique_ptr<gpu::Shader> triangle_frags[kPassVariants][2];   // CpuTriangle: [pass_variant][colour target]
    std::unique_ptr<gpu::Pipeline> fans[2][2];                       // [inline bound][colour target]
    std::unique_ptr<gpu::Pipeline> triangle_fans[kPassVariants][2];  // CpuTriangle: [pass_variant][colour target]
    std::unique_ptr<gpu::Pipeline> prepass;
    bool prepass_tried = false;
    std::string prepass_error;

    BeamBatch batch;
    std::vector<uint32_t> pair_offset;  // per draw: its first pair within its chunk
    struct Chunk {                      // draws that share one submission and one polygon buffer
        size_t first_draw = 0, draws = 0;
        size_t first_pair = 0, pairs = 0;  // first_pair: in the whole batch
    };
    std::vector<Chunk> chunks;
    size_t pairs = 0;
    size_t max_pairs = BeamPass::kMaxPairsPerSubmission;
    std::unique_ptr<gpu::Buffer> beams, regions, triangles, ids, polys, counters;
    // Mapped bump beams' directions (BeamDraw::directions), or a 1x1 stand-in; read by texelFetch.
    std::unique_ptr<gpu::Texture> no_directions;
    std::unique_ptr<gpu::Sampler> nearest;
    const gpu::Texture* directions = nullptr;

    // BeamDraw::compute_small, made on first use: the depth and ids passes of passes/beam_small.glsl per beam kind,
    // the merge into the hit target, the per-texel buffers (nearest t, its triangle, its hit record), and each
    // part's boxes and hit masks (kept for the ids pass).
    std::unique_ptr<gpu::Shader> small_cs[kPassVariants][2], merge_vs, merge_fs;
    std::unique_ptr<gpu::ComputePipeline> small[kPassVariants][2];  // [pass_variant][ids]
    std::unique_ptr<gpu::Pipeline> merge;
    std::unique_ptr<gpu::Buffer> small_depth, small_winner, small_records, small_uvs;
    std::vector<std::unique_ptr<gpu::Buffer>> part_boxes, part_masks;
    Status ensure_small(size_t texels);

    enum ShaderId { FanVert, FanInlineVert, HitFrag, ColorFrag, BoundVert, BoundFrag, TriangleVert };
    Result<gpu::Shader*> shader(ShaderId id);
    gpu::GraphicsPipelineDesc base_desc() const;
    Result<gpu::Shader*> triangle_frag(uint32_t param, bool color);
    // triangle_param: a CpuTriangle pipeline for beams of that shader variant (pass_variant); -1: a fan pipeline.
    Result<gpu::Pipeline*> fan(bool inline_bound, bool color, int triangle_param = -1);
    Status ensure_prepass();
    Status make_buffer(std::unique_ptr<gpu::Buffer>& out, const void* data, size_t bytes, const char* name);
    void bind_all(gpu::CommandList& cmd) const;
};

Result<gpu::Shader*> BeamPass::Impl::shader(ShaderId id) {
    static const char* names[] = {"passes/beam.vert",       "passes/beam_inline.vert", "passes/beam.frag",
                                  "passes/beam_color.frag", "passes/beam_bound.vert",  "passes/beam_bound.frag",
                                  "passes/beam_tri.vert"};
    if (!shaders[id]) {
        const bool vertex = id == FanVert || id == FanInlineVert || id == BoundVert || id == TriangleVert;
        auto s = named(
            device->create_shader({vertex ? gpu::ShaderStage::Vertex : gpu::ShaderStage::Fragment, names[id], ""}),
            names[id]);
        if (!s) return s.error();
        shaders[id] = std::move(s).value();
    }
    return shaders[id].get();
}

Result<gpu::Shader*> BeamPass::Impl::triangle_frag(uint32_t param, bool color) {
    std::unique_ptr<gpu::Shader>& slot = triangle_frags[param][color];
    if (!slot) {
        // beam_fragment.glsl for one parameterization, the scene triangle in flat inputs (beam_tri.vert), no
        // fragment counter (the CPU counts): every branch of the shader runs on llvmpipe, taken or not.
        std::vector<std::string> defines = {"NLBT_BEAM_FLAT_TRIANGLE 1",
                                            "NLBT_BEAM_PARAM " + std::to_string(std::min(param, NLBT_BEAM_BUMP)) + "u"};
        if (param == kMappedVariant) defines.push_back("NLBT_BEAM_MAPPED_ONLY 1");
        if (color) defines.push_back("NLBT_BEAM_COLOR_TARGET 1");
        const std::string source = shader::variant_source("passes/beam_fragment.glsl", defines);
        const std::string name = "passes/beam_tri_" + std::to_string(param) + (color ? "_color" : "") + ".frag";
        auto s = named(device->create_shader({gpu::ShaderStage::Fragment, name, source}), name);
        if (!s) return s.error();
        slot = std::move(s).value();
    }
    return slot.get();
}

gpu::GraphicsPipelineDesc BeamPass::Impl::base_desc() const {
    gpu::GraphicsPipelineDesc desc;
    desc.bindings = {{NLBT_SLOT_BEAMS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_REGIONS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_TRIANGLES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_TRIANGLE_IDS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_POLYS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_COUNTERS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_DIRECTIONS, gpu::BindingType::SampledTexture}};
    desc.push_constant_bytes = sizeof(glsl::BeamPush);
    desc.cull = gpu::CullMode::None;  // region maps may flip the polygon's winding
    desc.color_formats = {gpu::Format::RGBA32Uint};
    return desc;
}

Result<gpu::Pipeline*> BeamPass::Impl::fan(bool inline_bound, bool color, int triangle_param) {
    const bool triangles = triangle_param >= 0;
    std::unique_ptr<gpu::Pipeline>& slot = triangles ? triangle_fans[triangle_param][color] : fans[inline_bound][color];
    if (!slot) {
        auto v = shader(triangles ? TriangleVert : inline_bound ? FanInlineVert : FanVert);
        if (!v) return v.error();
        auto f = triangles ? triangle_frag(uint32_t(triangle_param), color) : shader(color ? ColorFrag : HitFrag);
        if (!f) return f.error();
        gpu::GraphicsPipelineDesc desc = base_desc();
        desc.vertex = *v;
        desc.fragment = *f;
        desc.depth_test = true;
        desc.depth_write = true;
        desc.depth_compare = gpu::CompareOp::Less;  // equal t: the earlier triangle of the range stays
        if (color) desc.color_formats.push_back(gpu::Format::RGBA32Float);
        desc.has_depth = true;
        desc.depth_format = gpu::Format::D32Float;
        desc.debug_name = std::string("beam pass") +
                          (triangles ? ", enclosing triangles, variant " + std::to_string(triangle_param) : "") +
                          (inline_bound ? ", per-vertex bounds" : "") + (color ? ", colour" : "");
        auto p = named(device->create_pipeline(desc), desc.debug_name);
        if (!p) return p.error();
        slot = std::move(p).value();
    }
    return slot.get();
}

Status BeamPass::Impl::ensure_prepass() {
    if (!prepass_tried) {
        prepass_tried = true;
        // The prepass writes storage buffers from the vertex stage, an optional device feature: without it
        // the pass still works with the other bound sources.
        auto v = shader(BoundVert);
        if (!v) return v.error();
        auto f = shader(BoundFrag);
        if (!f) return f.error();
        gpu::GraphicsPipelineDesc desc = base_desc();
        desc.vertex = *v;
        desc.fragment = *f;
        desc.debug_name = "beam bound prepass";
        auto p = device->create_pipeline(desc);
        if (p)
            prepass = std::move(p).value();
        else
            prepass_error = p.error().message;
    }
    if (!prepass)
        return Error::runtime("beam pass: the gpu-prepass bound source is not available on this device (" +
                              prepass_error + "); use per-vertex or cpu");
    return ok();
}

Status BeamPass::Impl::ensure_small(size_t texels) {
    if (!merge) {
        for (uint32_t param = 0; param < kPassVariants; ++param)
            for (int ids = 0; ids < 2; ++ids) {
                std::vector<std::string> defines = {"NLBT_BEAM_PARAM " +
                                                    std::to_string(std::min(param, NLBT_BEAM_BUMP)) + "u"};
                if (ids) defines.push_back("NLBT_SMALL_IDS 1");
                if (param == kMappedVariant) defines.push_back("NLBT_BEAM_MAPPED_ONLY 1");
                const std::string source = shader::variant_source("passes/beam_small.glsl", defines);
                const std::string name =
                    "passes/beam_small_" + std::to_string(param) + (ids ? "_ids" : "_depth") + ".comp";
                auto cs = named(device->create_shader({gpu::ShaderStage::Compute, name, source}), name);
                if (!cs) return cs.error();
                small_cs[param][ids] = std::move(cs).value();
                gpu::ComputePipelineDesc d;
                d.compute = small_cs[param][ids].get();
                for (uint32_t slot :
                     {NLBT_SLOT_BEAMS, NLBT_SLOT_BEAM_REGIONS, NLBT_SLOT_BEAM_TRIANGLES, NLBT_SLOT_BEAM_TRIANGLE_IDS,
                      NLBT_SLOT_SMALL_BOXES, NLBT_SLOT_SMALL_MASKS, NLBT_SLOT_PAIR_DEPTH, NLBT_SLOT_PAIR_WINNER,
                      NLBT_SLOT_SMALL_RECORDS, NLBT_SLOT_SMALL_UVS})
                    d.bindings.push_back({slot, gpu::BindingType::StorageBuffer});
                // Normal-mapped bump beams: their rays, from the direction atlas.
                if (param == kMappedVariant)
                    d.bindings.push_back({NLBT_SLOT_BEAM_DIRECTIONS, gpu::BindingType::SampledTexture});
                d.push_constant_bytes = sizeof(glm::uvec4);
                d.debug_name = name;
                auto p = named(device->create_compute_pipeline(d), name);
                if (!p) return p.error();
                small[param][ids] = std::move(p).value();
            }
        auto vs = named(device->create_shader({gpu::ShaderStage::Vertex, "passes/fullscreen.vert", ""}), "merge");
        if (!vs) return vs.error();
        merge_vs = std::move(vs).value();
        auto fs = named(device->create_shader({gpu::ShaderStage::Fragment, "passes/beam_small_merge.frag", ""}),
                        "passes/beam_small_merge.frag");
        if (!fs) return fs.error();
        merge_fs = std::move(fs).value();
        gpu::GraphicsPipelineDesc d;
        d.vertex = merge_vs.get();
        d.fragment = merge_fs.get();
        d.bindings = {{NLBT_SLOT_PAIR_WINNER, gpu::BindingType::StorageBuffer},
                      {NLBT_SLOT_SMALL_RECORDS, gpu::BindingType::StorageBuffer},
                      {NLBT_SLOT_SMALL_UVS, gpu::BindingType::StorageBuffer}};
        d.push_constant_bytes = sizeof(glm::uvec4);
        d.cull = gpu::CullMode::None;
        d.color_formats = {gpu::Format::RGBA32Uint};
        d.has_depth = true;
        d.depth_format = gpu::Format::D32Float;
        d.depth_test = true;
        d.depth_write = true;
        d.depth_compare = gpu::CompareOp::Less;  // the rasterized hit stays where t is equal
        d.debug_name = "beam pass, compute hits into the hit target";
        auto p = named(device->create_pipeline(d), d.debug_name);
        if (!p) return p.error();
        merge = std::move(p).value();
    }
    NLBT_TRY(make_buffer(small_depth, nullptr, texels * 4, "beam pass compute depth"));
    NLBT_TRY(make_buffer(small_winner, nullptr, texels * 4, "beam pass compute winners"));
    NLBT_TRY(make_buffer(small_records, nullptr, texels * 8, "beam pass compute hit records"));
    NLBT_TRY(make_buffer(small_uvs, nullptr, texels * 8, "beam pass compute hit barycentrics"));
    return ok();
}

Status BeamPass::Impl::make_buffer(std::unique_ptr<gpu::Buffer>& out, const void* data, size_t bytes,
                                   const char* name) {
    // Zero-sized buffers are not portable: every buffer holds at least 16 bytes.
    const size_t size = std::max<size_t>(bytes, 16);
    if (!out || out->desc().size < size) {
        auto b = named(device->create_buffer({size, gpu::BufferUsageStorage, name}), name);
        if (!b) return b.error();
        out = std::move(b).value();
    }
    if (bytes > 0 && data) device->write_buffer(*out, 0, data, bytes);
    return ok();
}

void BeamPass::Impl::bind_all(gpu::CommandList& cmd) const {
    cmd.bind_buffer(NLBT_SLOT_BEAMS, *beams);
    cmd.bind_buffer(NLBT_SLOT_BEAM_REGIONS, *regions);
    cmd.bind_buffer(NLBT_SLOT_BEAM_TRIANGLES, *triangles);
    cmd.bind_buffer(NLBT_SLOT_BEAM_TRIANGLE_IDS, *ids);
    cmd.bind_buffer(NLBT_SLOT_BEAM_POLYS, *polys);
    cmd.bind_buffer(NLBT_SLOT_BEAM_COUNTERS, *counters);
    cmd.bind_texture(NLBT_SLOT_BEAM_DIRECTIONS, directions ? *directions : *no_directions, *nearest);
}

BeamPass::BeamPass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BeamPass::~BeamPass() = default;

Result<std::unique_ptr<BeamPass>> BeamPass::create(gpu::Device& device) {
    auto impl = std::make_unique<Impl>();
    impl->device = &device;
    auto nd = named(device.create_texture({1, 1, gpu::Format::RGBA32Float, gpu::TextureUsageSampled, "no directions"}),
                    "direction stand-in");
    if (!nd) return nd.error();
    impl->no_directions = std::move(nd).value();
    const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    device.write_texture(*impl->no_directions, zero);
    auto ns = named(device.create_sampler({gpu::Filter::Nearest, gpu::Filter::Nearest, gpu::AddressMode::ClampToEdge,
                                           gpu::AddressMode::ClampToEdge}),
                    "nearest sampler");
    if (!ns) return ns.error();
    impl->nearest = std::move(ns).value();
    // The small pipeline that every source but per-vertex uses: shader errors show up here, not mid-frame.
    auto fan = impl->fan(false, false);
    if (!fan) return fan.error();
    std::unique_ptr<BeamPass> pass(new BeamPass(std::move(impl)));
    NLBT_TRY(pass->upload(BeamBatch{}));
    return pass;
}

bool BeamPass::supports(BoundSource source) const {
    return source != BoundSource::GpuPrepass || impl_->ensure_prepass().has_value();
}

gpu::Device& BeamPass::device() const {
    return *impl_->device;
}
const BeamBatch& BeamPass::batch() const {
    return impl_->batch;
}
size_t BeamPass::pair_count() const {
    return impl_->pairs;
}

void BeamPass::limit_pairs_per_submission(size_t pairs) {
    impl_->max_pairs = std::clamp<size_t>(pairs, 1, kMaxPairsPerSubmission);
}
size_t BeamPass::submissions() const {
    return std::max<size_t>(impl_->chunks.size(), 1);
}

Status validate(const BeamBatch& batch) {
    const size_t n = batch.beams.size();
    if (batch.regions.size() != n)
        return Error::invalid("beam pass: " + std::to_string(n) + " beams need as many regions, got " +
                              std::to_string(batch.regions.size()));
    if (batch.triangles.size() != 3 * batch.triangle_ids.size())
        return Error::invalid("beam pass: " + std::to_string(batch.triangle_ids.size()) + " triangle ids need " +
                              std::to_string(3 * batch.triangle_ids.size()) + " positions, got " +
                              std::to_string(batch.triangles.size()));
    for (size_t i = 0; i < batch.triangles.size(); ++i)
        if (!finite(batch.triangles[i]))
            return Error::invalid("beam pass: scene triangle " + std::to_string(i / 3) + " has a non-finite corner");
    for (size_t i = 0; i < batch.triangle_ids.size(); ++i)
        if (batch.triangle_ids[i] == 0xffffffffu)
            return Error::invalid("beam pass: triangle id of triangle " + std::to_string(i) +
                                  " is 2^32 - 1; the hit target stores id + 1");
    for (size_t b = 0; b < n; ++b)
        if (!finite(batch.regions[b].p12) || !finite(batch.regions[b].p3))
            return Error::invalid("beam pass: region of beam " + std::to_string(b) + " is not finite");
    for (size_t d = 0; d < batch.draws.size(); ++d) {
        const BeamBatch::Draw r = batch.draws[d];
        if (r.beam >= n)
            return Error::invalid("beam pass: draw " + std::to_string(d) + " names beam " + std::to_string(r.beam) +
                                  " of " + std::to_string(n));
        if (size_t(r.first) + r.count > batch.triangle_ids.size())
            return Error::invalid("beam pass: draw " + std::to_string(d) + " (beam " + std::to_string(r.beam) +
                                  ") draws triangles " + std::to_string(r.first) + ".." +
                                  std::to_string(size_t(r.first) + r.count) + " of " +
                                  std::to_string(batch.triangle_ids.size()));
    }
    return ok();
}

Status BeamPass::upload(const BeamBatch& batch) {
    Impl& s = *impl_;
    NLBT_TRY(validate(batch));
    const size_t n = batch.beams.size();
    for (const BeamBatch::Draw& d : batch.draws)
        if (d.cull || d.exclude_bt != BeamBatch::kNoExclusion)
            return Error::invalid(
                "beam pass: draws that cull or exclude triangles need the pair pipeline (PairPipeline)");
    // Draws larger than one submission's polygon buffer are split; then submissions are cut between draws.
    BeamBatch stored;
    stored.beams = batch.beams;
    stored.regions = batch.regions;
    stored.triangles = batch.triangles;
    stored.triangle_ids = batch.triangle_ids;
    std::vector<Impl::Chunk> chunks;
    std::vector<uint32_t> offsets;
    size_t pairs = 0;
    for (size_t d = 0; d < batch.draws.size(); ++d) {
        const BeamBatch::Draw r = batch.draws[d];
        for (uint32_t done = 0; done < r.count || (r.count == 0 && done == 0);) {
            const uint32_t count = uint32_t(std::min<size_t>(r.count - done, s.max_pairs));
            if (chunks.empty() || chunks.back().pairs + count > s.max_pairs)
                chunks.push_back({stored.draws.size(), 0, pairs, 0});
            BeamBatch::Draw part{r.beam, r.first + done, count};
            part.sides = r.sides;
            stored.draws.push_back(part);
            offsets.push_back(uint32_t(pairs - chunks.back().first_pair));
            chunks.back().draws++;
            chunks.back().pairs += count;
            pairs += count;
            if (count == 0) break;
            done += count;
        }
    }
    NLBT_TRY(s.make_buffer(s.beams, batch.beams.data(), n * sizeof(glsl::BeamInfo), "beam infos"));
    NLBT_TRY(s.make_buffer(s.regions, batch.regions.data(), n * sizeof(glsl::BeamRegion), "beam regions"));
    NLBT_TRY(s.make_buffer(s.triangles, batch.triangles.data(), batch.triangles.size() * sizeof(glm::vec4),
                           "beam scene triangles"));
    NLBT_TRY(s.make_buffer(s.ids, batch.triangle_ids.data(), batch.triangle_ids.size() * sizeof(uint32_t),
                           "beam triangle ids"));
    // CpuTriangle's enclosing triangles share the buffer, in less room per pair.
    static_assert(CpuBounds::kTriangleVec4s * sizeof(glm::vec4) <= sizeof(glsl::BeamPairPoly));
    NLBT_TRY(s.make_buffer(s.polys, nullptr, std::min(pairs, s.max_pairs) * sizeof(glsl::BeamPairPoly),
                           "beam pair polygons"));
    NLBT_TRY(s.make_buffer(s.counters, nullptr, n * NLBT_COUNTER_SLOTS * NLBT_COUNTER_STRIDE * sizeof(uint32_t),
                           "beam fragment counters"));
    s.batch = std::move(stored);
    s.pair_offset = std::move(offsets);
    s.chunks = std::move(chunks);
    s.pairs = pairs;
    return ok();
}

Result<BeamRenderStats> BeamPass::render(const BeamDraw& draw, BeamTargets& targets) {
    Impl& s = *impl_;
    const BeamBatch& batch = s.batch;
    if (draw.mode > NLBT_BOUND_TIGHT)
        return Error::invalid("beam pass: unknown bounding mode " + std::to_string(draw.mode));
    BeamRenderStats st;
    st.source = supports(draw.source) ? draw.source : BoundSource::PerVertex;
    const bool cpu = st.source == BoundSource::Cpu || st.source == BoundSource::CpuTriangle;
    const bool triangles = st.source == BoundSource::CpuTriangle;
    // CpuTriangle binds the pipeline of each draw's beam kind; the others one pipeline for all.
    auto fan = s.fan(st.source == BoundSource::PerVertex, targets.color != nullptr);
    if (!fan) return fan.error();
    auto pipeline_of = [&](size_t d) -> Result<gpu::Pipeline*> {
        if (!triangles) return *fan;
        return s.fan(false, targets.color != nullptr, int(pass_variant(batch.beams[batch.draws[d].beam])));
    };
    if (!targets.hits || !targets.depth) return Error::invalid("beam pass: targets have no hit or depth texture");
    if (draw.directions &&
        (draw.directions->desc().width != targets.width() || draw.directions->desc().height != targets.height() ||
         draw.directions->desc().format != gpu::Format::RGBA32Float))
        return Error::invalid("beam pass: the direction atlas must be RGBA32Float of the targets' size");
    bool mapped = false;
    for (const glsl::BeamInfo& b : batch.beams) mapped |= (b.info.y & NLBT_BEAM_FLAG_MAPPED) != 0u;
    if (mapped && !draw.directions)
        return Error::invalid("beam pass: the batch has normal-mapped bump beams but no direction atlas");
    s.directions = draw.directions;
    const float w = float(targets.width()), h = float(targets.height());
    for (size_t b = 0; b < batch.beams.size(); ++b) {
        const glsl::BeamRegion& r = batch.regions[b];
        for (glm::vec2 p : {glm::vec2(r.p12.x, r.p12.y), glm::vec2(r.p12.z, r.p12.w), glm::vec2(r.p3.x, r.p3.y)})
            if (p.x < 0.0f || p.y < 0.0f || p.x > w || p.y > h)
                return Error::invalid("beam pass: region of beam " + std::to_string(b) + " reaches outside the " +
                                      std::to_string(targets.width()) + "x" + std::to_string(targets.height()) +
                                      " atlas");
    }
    const auto t0 = Clock::now();
    const size_t counter_words = batch.beams.size() * NLBT_COUNTER_SLOTS * NLBT_COUNTER_STRIDE;
    const std::vector<uint32_t> zeros(counter_words, 0u);
    if (!zeros.empty()) s.device->write_buffer(*s.counters, 0, zeros.data(), zeros.size() * sizeof(uint32_t));
    const bool keep_polygons =
        st.source == BoundSource::Cpu || (draw.read_polygons && (st.source == BoundSource::GpuPrepass || triangles));
    if (keep_polygons) st.polygons.resize(s.pairs);
    CpuBounds cpu_bounds;
    CpuBoundJob job;
    if (cpu) {
        const auto tb = Clock::now();
        job.mode = draw.mode;
        job.quick = draw.quick;
        job.margin_px = draw.margin_px;
        job.shrink = draw.shrink;
        job.polygons = keep_polygons;
        job.triangles = triangles;
        job.count_pixels = triangles && draw.rasterize;
        job.width = targets.width();
        job.height = targets.height();
        // Enclosing triangles are bounded a part at a time, each submitted as soon as it is ready (below), so that
        // the GPU rasterizes a part while the CPU bounds the next.
        if (!triangles) {
            cpu_bounds = compute_cpu_bounds(batch, job);
            if (keep_polygons) st.polygons = std::move(cpu_bounds.polygons);
            st.quick = cpu_bounds.quick;
            st.quick_empty = cpu_bounds.quick_empty;
            st.bound_ms = ms_since(tb);
        }
    }
    std::vector<uint64_t> triangle_pixels;  // CpuTriangle: per beam, summed over the parts
    // Small projections in compute (BeamDraw::compute_small): each part's boxes are rasterized after its triangles,
    // the ids pass and the merge once every part's depth is in.
    // Its per-texel buffers (8 bytes a texel the largest) must fit one storage binding: larger atlases go as
    // triangles.
    const size_t texels = size_t(targets.width()) * targets.height();
    const uint64_t range = s.device->info().max_storage_buffer_range;
    const bool small = triangles && draw.quick && draw.compute_small && s.device->info().features.compute &&
                       !targets.color && draw.rasterize && (range == 0 || uint64_t(texels) * 8 <= range);
    if (small) {
        NLBT_TRY(s.ensure_small(texels));
        job.small_box_px = BeamDraw::kComputeBoxPx;
    }
    // Per part buffer used by this render: its boxes per beam kind (first, count).
    std::vector<std::array<glm::uvec2, kPassVariants>> part_boxes;
    const auto dispatch_boxes = [&](gpu::CommandList& cmd, int ids, size_t part) {
        for (uint32_t kind = 0; kind < kPassVariants; ++kind) {
            const glm::uvec2 range = part_boxes[part][kind];
            if (range.y == 0) continue;
            cmd.bind_compute_pipeline(*s.small[kind][ids]);
            cmd.bind_buffer(NLBT_SLOT_BEAMS, *s.beams);
            cmd.bind_buffer(NLBT_SLOT_BEAM_REGIONS, *s.regions);
            cmd.bind_buffer(NLBT_SLOT_BEAM_TRIANGLES, *s.triangles);
            cmd.bind_buffer(NLBT_SLOT_BEAM_TRIANGLE_IDS, *s.ids);
            cmd.bind_buffer(NLBT_SLOT_SMALL_BOXES, *s.part_boxes[part]);
            cmd.bind_buffer(NLBT_SLOT_SMALL_MASKS, *s.part_masks[part]);
            cmd.bind_buffer(NLBT_SLOT_PAIR_DEPTH, *s.small_depth);
            cmd.bind_buffer(NLBT_SLOT_PAIR_WINNER, *s.small_winner);
            cmd.bind_buffer(NLBT_SLOT_SMALL_RECORDS, *s.small_records);
            cmd.bind_buffer(NLBT_SLOT_SMALL_UVS, *s.small_uvs);
            if (kind == kMappedVariant)
                cmd.bind_texture(NLBT_SLOT_BEAM_DIRECTIONS, s.directions ? *s.directions : *s.no_directions,
                                 *s.nearest);
            const glm::uvec4 push(range.x, range.y, targets.width(), 0u);
            cmd.push_constants(&push, sizeof(push));
            const size_t groups = (size_t(range.y) + 63) / 64;
            const uint32_t gx = uint32_t(std::min<size_t>(groups, NLBT_PAIR_GROUPS_X));
            cmd.dispatch(gx, uint32_t((groups + gx - 1) / gx));
        }
    };
    auto push_for = [&](size_t d, uint32_t chunk_base) {
        glsl::BeamPush push{};
        const BeamBatch::Draw r = batch.draws[d];
        push.draw = glm::uvec4(r.beam, r.first, r.count, draw.mode);
        const uint32_t source = st.source == BoundSource::PerVertex ? NLBT_BEAM_SOURCE_INLINE : NLBT_BEAM_SOURCE_BUFFER;
        // CpuTriangle: the draw's first kept pair within its chunk's upload.
        const uint32_t offset = triangles ? cpu_bounds.draw_first[d] - chunk_base : s.pair_offset[d];
        const uint32_t sides = r.sides == BeamBatch::Draw::Sides::CounterClockwise ? NLBT_BEAM_DRAW_CCW_ONLY
                               : r.sides == BeamBatch::Draw::Sides::Clockwise      ? NLBT_BEAM_DRAW_CW_ONLY
                                                                                   : 0u;
        push.select = glm::uvec4(r.beam, source, offset, (draw.rasterize ? 0u : NLBT_BEAM_DRAW_NO_RASTER) | sides);
        push.raster = glm::vec4(draw.margin_px, draw.shrink, 2.0f / w, 2.0f / h);
        return push;
    };
    // An empty batch still clears the targets.
    const std::vector<Impl::Chunk> no_work{{0, 0, 0, 0}};
    std::vector<Impl::Chunk> parts;
    if (triangles) {
        // Each chunk cut between draws into parts of about kCpuPartPairs pairs.
        for (const Impl::Chunk& chunk : s.chunks)
            for (size_t d = chunk.first_draw, pair = chunk.first_pair; d < chunk.first_draw + chunk.draws; ++d) {
                if (parts.empty() || parts.back().first_draw < chunk.first_draw ||
                    parts.back().pairs + batch.draws[d].count > kCpuPartPairs)
                    parts.push_back({d, 0, pair, 0});
                parts.back().draws++;
                parts.back().pairs += batch.draws[d].count;
                pair += batch.draws[d].count;
            }
    }
    const std::vector<Impl::Chunk>& chunks = triangles ? parts : s.chunks;
    const std::vector<Impl::Chunk>& submissions = chunks.empty() ? no_work : chunks;
    for (size_t c = 0; c < submissions.size(); ++c) {
        const Impl::Chunk& chunk = submissions[c];
        if (st.source == BoundSource::Cpu && chunk.pairs > 0)
            s.device->write_buffer(*s.polys, 0, &st.polygons[chunk.first_pair],
                                   chunk.pairs * sizeof(glsl::BeamPairPoly));
        if (triangles && chunk.draws > 0) {
            const auto tb = Clock::now();
            job.first_draw = chunk.first_draw;
            job.draws = chunk.draws;
            cpu_bounds = compute_cpu_bounds(batch, job);
            if (keep_polygons)
                std::copy(cpu_bounds.polygons.begin(), cpu_bounds.polygons.end(),
                          st.polygons.begin() + ptrdiff_t(chunk.first_pair));
            st.quick += cpu_bounds.quick;
            st.quick_empty += cpu_bounds.quick_empty;
            st.compute_pairs += cpu_bounds.boxed;
            if (!cpu_bounds.boxes.empty()) {
                const size_t part = part_boxes.size();
                if (s.part_boxes.size() <= part) {
                    s.part_boxes.emplace_back();
                    s.part_masks.emplace_back();
                }
                const size_t n = cpu_bounds.boxes.size();
                NLBT_TRY(s.make_buffer(s.part_boxes[part], cpu_bounds.boxes.data(), n * sizeof(glm::uvec4),
                                       "beam pass compute boxes"));
                NLBT_TRY(s.make_buffer(s.part_masks[part], nullptr, n * sizeof(glm::uvec2), "beam pass box masks"));
                std::array<glm::uvec2, kPassVariants> ranges;
                for (uint32_t kind = 0; kind < kPassVariants; ++kind)
                    ranges[size_t(kind)] = glm::uvec2(cpu_bounds.box_first[kind], cpu_bounds.box_count[kind]);
                part_boxes.push_back(ranges);
                st.compute_boxes += n;
            }
            if (job.count_pixels) {
                triangle_pixels.resize(cpu_bounds.pixels.size(), 0);
                for (size_t b = 0; b < cpu_bounds.pixels.size(); ++b) triangle_pixels[b] += cpu_bounds.pixels[b];
            }
            st.bound_ms += ms_since(tb);
        }
        // CpuTriangle: the part's kept pairs, CpuBounds::kTriangleVec4s vec4 each.
        uint32_t chunk_base = 0, chunk_kept = 0;
        if (triangles && chunk.draws > 0) {
            const size_t last = chunk.first_draw + chunk.draws - 1;
            chunk_base = cpu_bounds.draw_first[chunk.first_draw];
            chunk_kept = cpu_bounds.draw_first[last] + cpu_bounds.draw_count[last] - chunk_base;
            if (chunk_kept > 0)
                s.device->write_buffer(*s.polys, 0, &cpu_bounds.triangles[CpuBounds::kTriangleVec4s * chunk_base],
                                       CpuBounds::kTriangleVec4s * chunk_kept * sizeof(glm::vec4));
        }
        auto cmd = s.device->create_command_list();
        draw.timer.begin(*cmd);
        if (small && c == 0) {
            cmd->fill_buffer(*s.small_depth, 0, texels * 4, NLBT_PAIR_NO_HIT);
            cmd->fill_buffer(*s.small_winner, 0, texels * 4, NLBT_PAIR_NO_HIT);
        }
        if (st.source == BoundSource::GpuPrepass && chunk.pairs > 0) {
            // A pass of its own: its storage writes must be visible to the fan's vertex stage.
            gpu::RenderPassDesc pre;
            pre.colors = {{targets.hits.get(), gpu::LoadOp::Load}};
            pre.area = {0, 0, 1, 1};
            cmd->begin_render_pass(pre);
            cmd->bind_pipeline(*s.prepass);
            s.bind_all(*cmd);
            for (size_t d = chunk.first_draw; d < chunk.first_draw + chunk.draws; ++d) {
                if (batch.draws[d].count == 0) continue;
                const glsl::BeamPush push = push_for(d, 0);
                cmd->push_constants(&push, sizeof(push));
                cmd->draw((batch.draws[d].count + 2) / 3 * 3);  // whole triangles; the padding does nothing
            }
            cmd->end_render_pass();
        }
        const gpu::LoadOp load = c == 0 ? gpu::LoadOp::Clear : gpu::LoadOp::Load;
        gpu::RenderPassDesc pass;
        gpu::ColorAttachment hits;
        hits.texture = targets.hits.get();
        hits.load = load;
        pass.colors = {hits};
        if (targets.color) {
            gpu::ColorAttachment col;
            col.texture = targets.color.get();
            col.load = load;
            col.clear_color[3] = 0.0f;
            pass.colors.push_back(col);
        }
        pass.depth = targets.depth.get();
        pass.depth_load = load;
        pass.clear_depth = 1.0f;
        cmd->begin_render_pass(pass);
        cmd->set_viewport({0.0f, 0.0f, w, h, 0.0f, 1.0f});
        gpu::Pipeline* bound = nullptr;
        const size_t end = chunk.first_draw + chunk.draws;
        for (size_t d = chunk.first_draw; d < end; ++d) {
            uint32_t count = triangles ? cpu_bounds.draw_count[d] : batch.draws[d].count;
            if (count == 0) continue;
            // CpuTriangle: the draws that follow with the same beam and side rule are one draw (their triangles
            // follow each other in the upload; the scene triangle rides in each).
            const size_t first = d;
            if (triangles)
                while (d + 1 < end && batch.draws[d + 1].beam == batch.draws[first].beam &&
                       batch.draws[d + 1].sides == batch.draws[first].sides) {
                    ++d;
                    count += cpu_bounds.draw_count[d];
                }
            auto pipeline = pipeline_of(first);
            if (!pipeline) return pipeline.error();
            if (*pipeline != bound) {
                bound = *pipeline;
                cmd->bind_pipeline(*bound);
                s.bind_all(*cmd);
            }
            const glsl::BeamPush push = push_for(first, chunk_base);
            cmd->push_constants(&push, sizeof(push));
            cmd->draw(count * (triangles ? 3u : NLBT_BEAM_FAN_VERTICES));
        }
        cmd->end_render_pass();
        if (small && triangles && chunk.draws > 0 && !cpu_bounds.boxes.empty())
            dispatch_boxes(*cmd, 0, part_boxes.size() - 1);
        // The last part: the compute hits' triangles and records, then into the hit target beside the rasterized
        // ones.
        if (small && c + 1 == submissions.size() && !part_boxes.empty()) {
            for (size_t part = 0; part < part_boxes.size(); ++part) dispatch_boxes(*cmd, 1, part);
            gpu::RenderPassDesc merge;
            merge.colors = {{targets.hits.get(), gpu::LoadOp::Load}};
            merge.depth = targets.depth.get();
            merge.depth_load = gpu::LoadOp::Load;
            cmd->begin_render_pass(merge);
            cmd->set_viewport({0.0f, 0.0f, w, h, 0.0f, 1.0f});
            cmd->bind_pipeline(*s.merge);
            cmd->bind_buffer(NLBT_SLOT_PAIR_WINNER, *s.small_winner);
            cmd->bind_buffer(NLBT_SLOT_SMALL_RECORDS, *s.small_records);
            cmd->bind_buffer(NLBT_SLOT_SMALL_UVS, *s.small_uvs);
            const glm::uvec4 push(0u, 0u, targets.width(), 0u);
            cmd->push_constants(&push, sizeof(push));
            cmd->draw(3);
            cmd->end_render_pass();
        }
        draw.timer.end(*cmd);
        // No wait: the next chunk's uploads are ordered after this submission's reads (the backends track it), and
        // readbacks wait for what they read.
        s.device->submit(*cmd);
        if (keep_polygons && st.source == BoundSource::GpuPrepass && chunk.pairs > 0) {
            const auto tc = Clock::now();
            s.device->read_buffer(*s.polys, 0, chunk.pairs * sizeof(glsl::BeamPairPoly),
                                  &st.polygons[chunk.first_pair]);
            st.counters_ms += ms_since(tc);
        }
    }
    st.render_ms = ms_since(t0) - st.counters_ms;

    const auto tc = Clock::now();
    std::vector<uint32_t> counts(counter_words, 0u);
    // CpuTriangle counts its fragments on the CPU: nothing to read back, and no wait for the GPU here.
    if (!counts.empty() && !triangles) {
        if (draw.defer_counters) {
            st.counters = s.device->read_buffer_later(*s.counters, 0, counts.size() * sizeof(uint32_t));
            st.counter_words = counts.size();
        } else {
            s.device->read_buffer(*s.counters, 0, counts.size() * sizeof(uint32_t), counts.data());
        }
    }
    st.bounding_px = beam_fragments(counts.data(), batch.beams.size());
    for (size_t b = 0; b < triangle_pixels.size(); ++b) st.bounding_px[b] += triangle_pixels[b];
    st.counters_ms += ms_since(tc);
    return st;
}

std::vector<uint64_t> beam_fragments(const uint32_t* counters, size_t beams) {
    std::vector<uint64_t> px(beams, 0);
    for (size_t b = 0; b < beams; ++b)
        for (uint32_t slot = 0; slot < NLBT_COUNTER_SLOTS; ++slot)
            px[b] += counters[(b * NLBT_COUNTER_SLOTS + slot) * NLBT_COUNTER_STRIDE];
    return px;
}

std::vector<glm::uvec4> BeamPass::read_hits(const BeamTargets& targets, gpu::Rect rect) const {
    if (rect.width == 0) rect = {0, 0, targets.width(), targets.height()};
    std::vector<glm::uvec4> out(size_t(rect.width) * rect.height);
    impl_->device->read_texture(*targets.hits, rect, out.data());
    return out;
}

}  // namespace nlbt
