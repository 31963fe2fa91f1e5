// The pair pipeline: per-frame buffers grown on demand, the compute stages and the resolve draw, one submission.
#include "beam/pair_pipeline.hpp"
#include "core/clock.hpp"

#include "shared/bindings.h"
#include "shared/pair_pass.h"

#include <algorithm>
#include <array>
#include <string>

namespace nlbt {

namespace {

using gpu::BindingType;

constexpr uint32_t kStorage = gpu::BufferUsageStorage;

// 2D group counts covering `groups` groups (NLBT_PAIR_GROUPS_X wide), for direct dispatches.
glm::uvec2 group_grid(size_t groups) {
    const size_t x = std::min<size_t>(groups, NLBT_PAIR_GROUPS_X);
    return {uint32_t(x), uint32_t((groups + NLBT_PAIR_GROUPS_X - 1) / NLBT_PAIR_GROUPS_X)};
}

}  // namespace

struct PairPipeline::Impl {
    gpu::Device* device = nullptr;
    std::unique_ptr<gpu::Shader> cull_cs, bound_cs, raster_cs, resolve_vs, resolve_fs;
    std::unique_ptr<gpu::ComputePipeline> cull, bound, raster;
    std::unique_ptr<gpu::Pipeline> resolve;
    std::unique_ptr<gpu::Buffer> beams, regions, triangles, ids, chunks, pairs, counts, small_hits, large, polys, tiles,
        fragments, depth, winner, owner, no_exclusions;
    // List capacities (entries); grown when a frame's counts exceed them.
    size_t pair_cap = 0, small_cap = 0, large_cap = 0, tile_cap = 0;

    Status ensure(std::unique_ptr<gpu::Buffer>& b, size_t bytes, const char* name, uint32_t usage = kStorage) {
        bytes = std::max<size_t>((bytes + 15) / 16 * 16, 16);
        if (b && b->desc().size >= bytes) return ok();
        b.reset();
        auto r = device->create_buffer({bytes, usage, name});
        if (!r) return Error{r.error().kind, "pair pipeline: " + r.error().message};
        b = std::move(r).value();
        return ok();
    }
    Status upload(std::unique_ptr<gpu::Buffer>& b, const void* data, size_t bytes, const char* name) {
        NLBT_TRY(ensure(b, bytes, name));
        if (bytes) device->write_buffer(*b, 0, data, bytes);
        return ok();
    }
    Result<std::unique_ptr<gpu::ComputePipeline>> make(std::unique_ptr<gpu::Shader>& shader, const char* name,
                                                       std::vector<uint32_t> slots) {
        auto s = device->create_shader({gpu::ShaderStage::Compute, name, ""});
        if (!s) return s.error();
        shader = std::move(s).value();
        gpu::ComputePipelineDesc d;
        d.compute = shader.get();
        for (uint32_t slot : slots) d.bindings.push_back({slot, BindingType::StorageBuffer});
        d.push_constant_bytes = sizeof(glsl::PairPush);
        d.debug_name = name;
        return device->create_compute_pipeline(d);
    }
};

PairPipeline::PairPipeline(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PairPipeline::~PairPipeline() = default;

Result<std::unique_ptr<PairPipeline>> PairPipeline::create(gpu::Device& device) {
    if (!device.info().features.compute) return Error::runtime("pair pipeline: the device has no compute pipelines");
    auto s = std::make_unique<Impl>();
    s->device = &device;
    auto cull = s->make(s->cull_cs, "passes/pair_cull.comp",
                        {NLBT_SLOT_BEAMS, NLBT_SLOT_BEAM_TRIANGLES, NLBT_SLOT_PAIR_CHUNKS, NLBT_SLOT_PAIR_LIST,
                         NLBT_SLOT_PAIR_COUNTS, NLBT_SLOT_PAIR_EXCLUDE});
    if (!cull) return cull.error();
    s->cull = std::move(cull).value();
    auto bound = s->make(s->bound_cs, "passes/pair_bound.comp",
                         {NLBT_SLOT_BEAMS, NLBT_SLOT_BEAM_REGIONS, NLBT_SLOT_BEAM_TRIANGLES, NLBT_SLOT_BEAM_POLYS,
                          NLBT_SLOT_PAIR_COUNTS, NLBT_SLOT_PAIR_LARGE, NLBT_SLOT_PAIR_TILES});
    if (!bound) return bound.error();
    s->bound = std::move(bound).value();
    auto raster = s->make(
        s->raster_cs, "passes/pair_raster.comp",
        {NLBT_SLOT_BEAMS, NLBT_SLOT_BEAM_REGIONS, NLBT_SLOT_BEAM_TRIANGLES, NLBT_SLOT_BEAM_COUNTERS,
         NLBT_SLOT_BEAM_POLYS, NLBT_SLOT_PAIR_LIST, NLBT_SLOT_PAIR_COUNTS, NLBT_SLOT_PAIR_SMALL, NLBT_SLOT_PAIR_LARGE,
         NLBT_SLOT_PAIR_TILES, NLBT_SLOT_PAIR_DEPTH, NLBT_SLOT_PAIR_WINNER, NLBT_SLOT_PAIR_OWNER});
    if (!raster) return raster.error();
    s->raster = std::move(raster).value();

    auto vs = device.create_shader({gpu::ShaderStage::Vertex, "passes/fullscreen.vert", ""});
    if (!vs) return vs.error();
    s->resolve_vs = std::move(vs).value();
    auto fs = device.create_shader({gpu::ShaderStage::Fragment, "passes/pair_resolve.frag", ""});
    if (!fs) return fs.error();
    s->resolve_fs = std::move(fs).value();
    gpu::GraphicsPipelineDesc d;
    d.vertex = s->resolve_vs.get();
    d.fragment = s->resolve_fs.get();
    for (uint32_t slot :
         {NLBT_SLOT_BEAMS, NLBT_SLOT_BEAM_REGIONS, NLBT_SLOT_BEAM_TRIANGLES, NLBT_SLOT_BEAM_TRIANGLE_IDS,
          NLBT_SLOT_PAIR_DEPTH, NLBT_SLOT_PAIR_WINNER, NLBT_SLOT_PAIR_OWNER})
        d.bindings.push_back({slot, BindingType::StorageBuffer});
    d.push_constant_bytes = sizeof(glsl::PairPush);
    d.color_formats = {gpu::Format::RGBA32Uint};
    d.debug_name = "pair resolve";
    auto resolve = device.create_pipeline(d);
    if (!resolve) return resolve.error();
    s->resolve = std::move(resolve).value();
    const uint32_t none[4] = {0, 0, 0, 0};
    NLBT_TRY(s->upload(s->no_exclusions, none, sizeof none, "pair exclusions (none)"));
    return std::unique_ptr<PairPipeline>(new PairPipeline(std::move(s)));
}

Result<PairRenderStats> PairPipeline::render(const BeamBatch& batch, const gpu::Buffer* exclusion_lists,
                                             const PairDraw& draw, BeamTargets& targets) {
    Impl& s = *impl_;
    gpu::Device& dev = *s.device;
    NLBT_TRY(validate(batch));
    if (draw.mode > NLBT_BOUND_TIGHT)
        return Error::invalid("pair pipeline: unknown bounding mode " + std::to_string(draw.mode));
    for (size_t b = 0; b < batch.beams.size(); ++b)
        if ((batch.beams[b].info.y & NLBT_BEAM_FLAG_MAPPED) != 0u)
            return Error::invalid("pair pipeline: beam " + std::to_string(b) +
                                  " is a normal-mapped bump beam, which only the hardware raster renders "
                                  "(BeamOptions::Raster::Hardware)");
    const uint32_t width = targets.width(), height = targets.height();
    for (size_t b = 0; b < batch.regions.size(); ++b) {
        const glsl::BeamRegion& r = batch.regions[b];
        const float xs[3] = {r.p12.x, r.p12.z, r.p3.x}, ys[3] = {r.p12.y, r.p12.w, r.p3.y};
        for (int k = 0; k < 3; ++k)
            if (xs[k] < 0.0f || ys[k] < 0.0f || xs[k] > float(width) || ys[k] > float(height))
                return Error::invalid("pair pipeline: region of beam " + std::to_string(b) + " leaves the " +
                                      std::to_string(width) + "x" + std::to_string(height) + " atlas");
    }
    if (batch.triangle_ids.size() > size_t(NLBT_PAIR_TRIANGLE_MASK))
        return Error::invalid("pair pipeline: " + std::to_string(batch.triangle_ids.size()) +
                              " scene triangles; at most " + std::to_string(NLBT_PAIR_TRIANGLE_MASK));
    PairRenderStats st;
    const auto t_record = Clock::now();

    // The culling stage's work list: chunks of at most one workgroup's triangles.
    std::vector<glsl::PairChunk> chunks;
    for (const BeamBatch::Draw& d : batch.draws) {
        if (d.exclude_bt != BeamBatch::kNoExclusion && !exclusion_lists)
            return Error::invalid("pair pipeline: a draw excludes BT triangle " + std::to_string(d.exclude_bt) +
                                  " but no exclusion lists were given");
        st.candidates += d.count;
        const uint32_t flags = (d.cull ? NLBT_PAIR_CHUNK_CULL : 0u) |
                               (d.exclude_bt != BeamBatch::kNoExclusion ? NLBT_PAIR_CHUNK_EXCLUDE : 0u) |
                               (d.sides == BeamBatch::Draw::Sides::CounterClockwise ? NLBT_PAIR_CHUNK_CCW_ONLY : 0u) |
                               (d.sides == BeamBatch::Draw::Sides::Clockwise ? NLBT_PAIR_CHUNK_CW_ONLY : 0u);
        for (uint32_t done = 0; done < d.count; done += NLBT_PAIR_GROUP) {
            glsl::PairChunk c;
            c.draw = glm::uvec4(d.beam, d.first + done, std::min<uint32_t>(NLBT_PAIR_GROUP, d.count - done), flags);
            c.exclude = glm::uvec4(d.exclude_bt, d.exclude_lists, d.first, 0u);
            chunks.push_back(c);
        }
    }
    st.chunks = chunks.size();
    const size_t nbeams = std::max<size_t>(batch.beams.size(), 1);
    NLBT_TRY(s.upload(s.beams, batch.beams.data(), batch.beams.size() * sizeof(glsl::BeamInfo), "pair beams"));
    NLBT_TRY(
        s.upload(s.regions, batch.regions.data(), batch.regions.size() * sizeof(glsl::BeamRegion), "pair regions"));
    NLBT_TRY(
        s.upload(s.triangles, batch.triangles.data(), batch.triangles.size() * sizeof(glm::vec4), "pair triangles"));
    NLBT_TRY(
        s.upload(s.ids, batch.triangle_ids.data(), batch.triangle_ids.size() * sizeof(uint32_t), "pair triangle ids"));
    NLBT_TRY(s.upload(s.chunks, chunks.data(), chunks.size() * sizeof(glsl::PairChunk), "pair chunks"));
    const size_t texels = size_t(width) * height;
    NLBT_TRY(s.ensure(s.depth, texels * 4, "pair depth"));
    NLBT_TRY(s.ensure(s.winner, texels * 4, "pair winner"));
    NLBT_TRY(s.ensure(s.owner, texels * 4, "pair owner"));
    NLBT_TRY(s.ensure(s.fragments, nbeams * 4, "pair fragments"));
    NLBT_TRY(s.ensure(s.counts, NLBT_PAIR_COUNTER_UINTS * 4, "pair counters",
                      gpu::BufferUsageStorage | gpu::BufferUsageIndirect));
    // First capacities: every candidate may survive culling; few are large under `tight`.
    const bool quick = draw.quick && draw.mode == NLBT_BOUND_TIGHT;
    auto initial = [&](size_t& cap, size_t limit) { cap = std::max(cap, std::min(st.candidates, limit)); };
    // Near the paper-scale teapot's sizes (5.05 M kept pairs, 218 K large); its first frame still renders once
    // more while one list grows (pair_resubmits 1; 2 with smaller starts). Later frames keep the grown buffers.
    initial(s.pair_cap, size_t(1) << 23);
    initial(s.small_cap, size_t(1) << 22);
    initial(s.large_cap, quick ? size_t(1) << 18 : size_t(1) << 22);
    // Tiles: the paper-scale teapot needs ~6 M (218 K large pairs of ~27 tiles); 8 bytes a tile, 64 MiB at most.
    initial(s.tile_cap, size_t(1) << 23);
    std::array<uint32_t, NLBT_PAIR_COUNTER_UINTS> counts{};
    st.record_ms = ms_since(t_record);

    for (;;) {
        const auto t_pass = Clock::now();
        NLBT_TRY(s.ensure(s.pairs, std::max<size_t>(s.pair_cap, 1) * 8, "pair list"));
        NLBT_TRY(s.ensure(s.small_hits, std::max<size_t>(s.small_cap, 1) * sizeof(glsl::PairHit), "pair small hits"));
        NLBT_TRY(s.ensure(s.large, std::max<size_t>(s.large_cap, 1) * 16, "pair large list"));
        NLBT_TRY(s.ensure(s.polys, std::max<size_t>(s.large_cap, 1) * sizeof(glsl::BeamPairPoly), "pair polygons"));
        NLBT_TRY(s.ensure(s.tiles, s.tile_cap * 8, "pair tiles"));
        std::array<uint32_t, NLBT_PAIR_COUNTER_UINTS> init{};
        for (uint32_t at :
             {NLBT_PAIR_ARGS_PAIRS, NLBT_PAIR_ARGS_SMALL, NLBT_PAIR_ARGS_TILES, NLBT_PAIR_ARGS_LARGE_BOUND})
            init[at + 2] = 1;  // z of each dispatch; x and y grow on the GPU
        dev.write_buffer(*s.counts, 0, init.data(), sizeof init);

        glsl::PairPush push{};
        push.sizes =
            glm::uvec4(uint32_t(chunks.size()), uint32_t(s.pair_cap), uint32_t(s.small_cap), uint32_t(s.large_cap));
        push.mode = glm::uvec4(draw.mode, width, quick ? 1u : 0u, 0u);
        const bool refine = draw.refine_large == PairDraw::Refine::Always ||
                            (draw.refine_large == PairDraw::Refine::Auto && !dev.info().features.software);
        push.raster = glm::vec4(draw.margin_px, draw.shrink, refine ? 1.0f : 0.0f, 0.0f);
        push.tiles = glm::uvec4(uint32_t(s.tile_cap), 0u, 0u, 0u);
        auto cl = dev.create_command_list();
        draw.timer.begin(*cl);
        cl->fill_buffer(*s.depth, 0, texels * 4, NLBT_PAIR_NO_HIT);
        cl->fill_buffer(*s.winner, 0, texels * 4, NLBT_PAIR_NO_HIT);
        cl->fill_buffer(*s.fragments, 0, nbeams * 4, 0u);
        const gpu::Buffer& excl = exclusion_lists ? *exclusion_lists : *s.no_exclusions;
        // 1. Culling into the pair list.
        cl->bind_compute_pipeline(*s.cull);
        cl->bind_buffer(NLBT_SLOT_BEAMS, *s.beams);
        cl->bind_buffer(NLBT_SLOT_BEAM_TRIANGLES, *s.triangles);
        cl->bind_buffer(NLBT_SLOT_PAIR_CHUNKS, *s.chunks);
        cl->bind_buffer(NLBT_SLOT_PAIR_LIST, *s.pairs);
        cl->bind_buffer(NLBT_SLOT_PAIR_COUNTS, *s.counts);
        cl->bind_buffer(NLBT_SLOT_PAIR_EXCLUDE, excl);
        cl->push_constants(&push, sizeof push);
        if (!chunks.empty()) {
            const glm::uvec2 g = group_grid(chunks.size());
            cl->dispatch(g.x, g.y);
        }
        // 2. Raster of the pairs whose quick box fits a tile, 3. polygons and tiles of the large pairs,
        // 4. raster of those tiles, 5. the nearest hit's triangle per texel.
        auto bind_common = [&](const gpu::ComputePipeline& p) {
            cl->bind_compute_pipeline(p);
            cl->bind_buffer(NLBT_SLOT_BEAMS, *s.beams);
            cl->bind_buffer(NLBT_SLOT_BEAM_REGIONS, *s.regions);
            cl->bind_buffer(NLBT_SLOT_BEAM_TRIANGLES, *s.triangles);
            cl->bind_buffer(NLBT_SLOT_BEAM_POLYS, *s.polys);
            cl->bind_buffer(NLBT_SLOT_PAIR_COUNTS, *s.counts);
            cl->bind_buffer(NLBT_SLOT_PAIR_LARGE, *s.large);
            cl->bind_buffer(NLBT_SLOT_PAIR_TILES, *s.tiles);
        };
        auto raster_pass = [&](uint32_t pass, uint32_t args) {
            bind_common(*s.raster);
            cl->bind_buffer(NLBT_SLOT_BEAM_COUNTERS, *s.fragments);
            cl->bind_buffer(NLBT_SLOT_PAIR_LIST, *s.pairs);
            cl->bind_buffer(NLBT_SLOT_PAIR_SMALL, *s.small_hits);
            cl->bind_buffer(NLBT_SLOT_PAIR_DEPTH, *s.depth);
            cl->bind_buffer(NLBT_SLOT_PAIR_WINNER, *s.winner);
            cl->bind_buffer(NLBT_SLOT_PAIR_OWNER, *s.owner);
            push.mode.w = pass;
            cl->push_constants(&push, sizeof push);
            cl->dispatch_indirect(*s.counts, 4 * args);
        };
        raster_pass(NLBT_PAIR_PASS_PAIRS, NLBT_PAIR_ARGS_PAIRS);
        bind_common(*s.bound);
        push.mode.w = 0;
        cl->push_constants(&push, sizeof push);
        cl->dispatch_indirect(*s.counts, 4 * NLBT_PAIR_ARGS_LARGE_BOUND);
        raster_pass(NLBT_PAIR_PASS_TILES, NLBT_PAIR_ARGS_TILES);
        raster_pass(NLBT_PAIR_PASS_IDS, NLBT_PAIR_ARGS_SMALL);
        // 5. The visibility buffer into the hit target.
        gpu::RenderPassDesc rp;
        rp.colors = {{targets.hits.get(), gpu::LoadOp::DontCare}};
        cl->begin_render_pass(rp);
        cl->bind_pipeline(*s.resolve);
        cl->bind_buffer(NLBT_SLOT_BEAMS, *s.beams);
        cl->bind_buffer(NLBT_SLOT_BEAM_REGIONS, *s.regions);
        cl->bind_buffer(NLBT_SLOT_BEAM_TRIANGLES, *s.triangles);
        cl->bind_buffer(NLBT_SLOT_BEAM_TRIANGLE_IDS, *s.ids);
        cl->bind_buffer(NLBT_SLOT_PAIR_DEPTH, *s.depth);
        cl->bind_buffer(NLBT_SLOT_PAIR_WINNER, *s.winner);
        cl->bind_buffer(NLBT_SLOT_PAIR_OWNER, *s.owner);
        cl->push_constants(&push, sizeof push);
        cl->draw(3);
        cl->end_render_pass();
        draw.timer.end(*cl);
        const gpu::Fence fence = dev.submit(*cl);
        st.record_ms += ms_since(t_pass);
        const auto t_gpu = Clock::now();
        dev.wait(fence);
        dev.read_buffer(*s.counts, 0, sizeof counts, counts.data());
        st.gpu_ms += ms_since(t_gpu);
        // A list that outgrew its buffer lost entries: grow it and render the frame again (never a partial image).
        const size_t pairs = counts[NLBT_PAIR_COUNT_PAIRS], small_n = counts[NLBT_PAIR_COUNT_SMALL],
                     large_n = counts[NLBT_PAIR_COUNT_LARGE], tiles_n = counts[NLBT_PAIR_COUNT_TILES];
        if (pairs <= s.pair_cap && small_n <= s.small_cap && large_n <= s.large_cap && tiles_n <= s.tile_cap) break;
        s.tile_cap = std::max(s.tile_cap, tiles_n + tiles_n / 4);
        s.pair_cap = std::max(s.pair_cap, pairs);
        s.small_cap = std::max(s.small_cap, small_n + small_n / 4);
        s.large_cap = std::max(s.large_cap, large_n + large_n / 4);
        st.resubmits += 1;
    }
    st.pairs = counts[NLBT_PAIR_COUNT_PAIRS];
    st.quick = counts[NLBT_PAIR_COUNT_QUICK];
    st.small_hits = counts[NLBT_PAIR_COUNT_SMALL];
    st.large = counts[NLBT_PAIR_COUNT_LARGE];
    st.tiles = counts[NLBT_PAIR_COUNT_TILES];
    std::vector<uint32_t> fragments(batch.beams.size());
    if (!fragments.empty()) dev.read_buffer(*s.fragments, 0, fragments.size() * 4, fragments.data());
    st.bounding_px.assign(fragments.begin(), fragments.end());
    return st;
}

}  // namespace nlbt
