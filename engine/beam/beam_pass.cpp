// The beam pass: buffers of one batch, the three pipelines (fan, fan + colour, bound prepass), one draw per beam.
#include "beam/beam_pass.hpp"
#include "core/clock.hpp"

#include "shared/beam_bounds.glsl"
#include "shared/bindings.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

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

glsl::BeamPairPoly pack(const glsl::BeamBound& r) {
    return glsl::beam_pair_poly(r.poly, r.table2_case, r.planes, r.flags);
}

glm::vec2 pixel_of(const glsl::BeamRegion& r, glm::vec2 w) {
    return w.x * glm::vec2(r.p12.x, r.p12.y) + w.y * glm::vec2(r.p12.z, r.p12.w) +
           (1.0f - w.x - w.y) * glm::vec2(r.p3.x, r.p3.y);
}

// One pair's bound on the CPU: tight's quick hexagon where it is small (BeamDraw::quick), else beam_bound.
glsl::BeamBound cpu_bound(const glsl::BeamInfo& b, const glsl::BeamRegion& region, const glm::vec4* q, unsigned mode,
                          bool quick) {
    const glm::vec3 q1(q[0]), q2(q[1]), q3(q[2]);
    if (quick && mode == NLBT_BOUND_TIGHT) {
        const glsl::BeamQuick k = glsl::beam_bound_quick(b, q1, q2, q3);
        if (k.state == NLBT_QUICK_EMPTY) return glsl::beam_bound_of(glsl::beam_poly_empty(), NLBT_CASE_EMPTY, 0, 0);
        if (k.state == NLBT_QUICK_BOUNDED) {
            // beam_poly_box takes ω3's bounds as bounds of −ω1 − ω2.
            const glsl::BeamPoly hex =
                glsl::beam_poly_box(glm::vec3(k.lo.x, k.lo.y, k.lo.z - 1.0f), glm::vec3(k.hi.x, k.hi.y, k.hi.z - 1.0f));
            if (hex.count < 3) return glsl::beam_bound_of(glsl::beam_poly_empty(), NLBT_CASE_EMPTY, 0, 0);
            glm::vec2 lo(INFINITY), hi(-INFINITY);
            for (int c = 0; c < hex.count; ++c) {
                const glm::vec2 px = pixel_of(region, hex.v[c]);
                lo = glm::min(lo, px);
                hi = glm::max(hi, px);
            }
            if (hi.x - lo.x <= BeamDraw::kQuickBoxPx && hi.y - lo.y <= BeamDraw::kQuickBoxPx)
                return glsl::beam_bound_of(hex, NLBT_CASE_GENERAL, 1, 0);
        }
    }
    return glsl::beam_bound(b, q1, q2, q3, mode);
}

// The test hook of BeamDraw::shrink, as the fan's vertex stage applies it.
glsl::BeamPoly shrunk(glsl::BeamPoly poly, float factor) {
    if (factor == 1.0f || poly.count < 3) return poly;
    glm::vec2 mean(0.0f);
    for (int k = 0; k < poly.count; ++k) mean += poly.v[k];
    mean /= float(poly.count);
    for (int k = 0; k < poly.count; ++k) poly.v[k] = mean + factor * (poly.v[k] - mean);
    return poly;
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

std::array<glm::vec2, 3> beam_enclosing_triangle(const glsl::BeamPoly& poly, const glsl::BeamRegion& region,
                                                 float margin_px) {
    if (poly.count < 3) return {glm::vec2(0.0f), glm::vec2(0.0f), glm::vec2(0.0f)};
    glm::vec2 px[NLBT_BEAM_POLY_WORK];
    glm::vec2 lo(INFINITY), hi(-INFINITY);
    for (int c = 0; c < poly.count; ++c) {
        px[c] = pixel_of(region, poly.v[c]);
        lo = glm::min(lo, px[c]);
        hi = glm::max(hi, px[c]);
    }
    const float m = std::max(margin_px, 0.0f);
    lo -= m;
    hi += m;
    // Legs along two sides of the grown box, so every corner lies ≥ m inside them; the hypotenuse
    // x'/w + y'/h = s, moved out until every corner lies ≥ m inside it too.
    const float w = std::max(hi.x - lo.x, 1e-3f), h = std::max(hi.y - lo.y, 1e-3f);
    const float hyp = std::sqrt(1.0f / (w * w) + 1.0f / (h * h));
    std::array<glm::vec2, 3> best{};
    float best_s = INFINITY;
    for (int k = 0; k < 4; ++k) {
        const glm::vec2 sign(k & 1 ? -1.0f : 1.0f, k & 2 ? -1.0f : 1.0f);
        const glm::vec2 o(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y);
        float s = 0.0f;
        for (int c = 0; c < poly.count; ++c)
            s = std::max(s, sign.x * (px[c].x - o.x) / w + sign.y * (px[c].y - o.y) / h);
        s += m * hyp;
        if (s < best_s) {
            best_s = s;
            best = {o, o + glm::vec2(sign.x * s * w, 0.0f), o + glm::vec2(0.0f, sign.y * s * h)};
        }
    }
    return best;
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
    auto hits = named(
        device.create_texture({width, height, gpu::Format::RGBA32Uint,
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
    std::unique_ptr<gpu::Shader> shaders[9];    // by ShaderId
    std::unique_ptr<gpu::Pipeline> fans[2][2];  // [inline bound][colour target]
    std::unique_ptr<gpu::Pipeline> triangle_fans[2];  // CpuTriangle, [colour target]
    std::unique_ptr<gpu::Pipeline> prepass;
    bool prepass_tried = false;
    std::string prepass_error;

    BeamBatch batch;
    std::vector<uint32_t> pair_offset;  // per draw: its first pair within its chunk
    struct Chunk {                       // draws that share one submission and one polygon buffer
        size_t first_draw = 0, draws = 0;
        size_t first_pair = 0, pairs = 0;  // first_pair: in the whole batch
    };
    std::vector<Chunk> chunks;
    size_t pairs = 0;
    size_t max_pairs = BeamPass::kMaxPairsPerSubmission;
    std::unique_ptr<gpu::Buffer> beams, regions, triangles, ids, polys, counters;

    enum ShaderId { FanVert, FanInlineVert, HitFrag, ColorFrag, BoundVert, BoundFrag, TriangleVert, TriangleHitFrag,
                    TriangleColorFrag };
    Result<gpu::Shader*> shader(ShaderId id);
    gpu::GraphicsPipelineDesc base_desc() const;
    Result<gpu::Pipeline*> fan(bool inline_bound, bool color, bool triangles = false);
    Status ensure_prepass();
    Status make_buffer(std::unique_ptr<gpu::Buffer>& out, const void* data, size_t bytes, const char* name);
    void bind_all(gpu::CommandList& cmd) const;
};

Result<gpu::Shader*> BeamPass::Impl::shader(ShaderId id) {
    static const char* names[] = {"passes/beam.vert",       "passes/beam_inline.vert", "passes/beam.frag",
                                  "passes/beam_color.frag", "passes/beam_bound.vert",  "passes/beam_bound.frag",
                                  "passes/beam_tri.vert",   "passes/beam_tri.frag",    "passes/beam_tri_color.frag"};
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

gpu::GraphicsPipelineDesc BeamPass::Impl::base_desc() const {
    gpu::GraphicsPipelineDesc desc;
    desc.bindings = {{NLBT_SLOT_BEAMS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_REGIONS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_TRIANGLES, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_TRIANGLE_IDS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_POLYS, gpu::BindingType::StorageBuffer},
                     {NLBT_SLOT_BEAM_COUNTERS, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = sizeof(glsl::BeamPush);
    desc.cull = gpu::CullMode::None;  // region maps may flip the polygon's winding
    desc.color_formats = {gpu::Format::RGBA32Uint};
    return desc;
}

Result<gpu::Pipeline*> BeamPass::Impl::fan(bool inline_bound, bool color, bool triangles) {
    std::unique_ptr<gpu::Pipeline>& slot = triangles ? triangle_fans[color] : fans[inline_bound][color];
    if (!slot) {
        auto v = shader(triangles ? TriangleVert : inline_bound ? FanInlineVert : FanVert);
        if (!v) return v.error();
        auto f = shader(triangles ? (color ? TriangleColorFrag : TriangleHitFrag) : (color ? ColorFrag : HitFrag));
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
        desc.debug_name = std::string("beam pass") + (triangles ? ", enclosing triangles" : "") +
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
}

BeamPass::BeamPass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BeamPass::~BeamPass() = default;

Result<std::unique_ptr<BeamPass>> BeamPass::create(gpu::Device& device) {
    auto impl = std::make_unique<Impl>();
    impl->device = &device;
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
            return Error::invalid("beam pass: draws that cull or exclude triangles need the pair pipeline (PairPipeline)");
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
            stored.draws.push_back({r.beam, r.first + done, count});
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
    auto fan = s.fan(st.source == BoundSource::PerVertex, targets.color != nullptr, triangles);
    if (!fan) return fan.error();
    if (!targets.hits || !targets.depth) return Error::invalid("beam pass: targets have no hit or depth texture");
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
    const bool keep_polygons = st.source == BoundSource::Cpu ||
                               (draw.read_polygons && (st.source == BoundSource::GpuPrepass || triangles));
    if (keep_polygons) st.polygons.resize(s.pairs);
    std::vector<glm::vec2> triangle_px(triangles ? 3 * s.pairs : 0);
    if (cpu) {
        const auto tb = Clock::now();
        // Draws split over the cores; each pair's polygon has its fixed place, so the result does not depend
        // on the thread count.
        std::vector<size_t> first_pair(batch.draws.size() + 1, 0);
        for (size_t d = 0; d < batch.draws.size(); ++d) first_pair[d + 1] = first_pair[d] + batch.draws[d].count;
        auto work = [&](size_t begin, size_t end) {
            for (size_t d = begin; d < end; ++d) {
                const BeamBatch::Draw& r = batch.draws[d];
                const glsl::BeamRegion& region = batch.regions[r.beam];
                for (uint32_t k = 0; k < r.count; ++k) {
                    const size_t pair = first_pair[d] + k;
                    const glsl::BeamBound bound = cpu_bound(batch.beams[r.beam], region,
                                                            &batch.triangles[3 * size_t(r.first + k)], draw.mode, draw.quick);
                    if (keep_polygons) st.polygons[pair] = pack(bound);
                    if (triangles) {
                        const auto t = beam_enclosing_triangle(shrunk(bound.poly, draw.shrink), region, draw.margin_px);
                        std::copy(t.begin(), t.end(), triangle_px.begin() + std::ptrdiff_t(3 * pair));
                    }
                }
            }
        };
        const size_t threads = s.pairs < 256 ? 1 : std::max(1u, std::thread::hardware_concurrency());
        std::vector<std::thread> pool;
        size_t begin = 0;
        for (size_t t = 1; t <= threads; ++t) {
            // Cut at draw boundaries near equal shares of the pairs.
            size_t end = begin;
            while (end < batch.draws.size() && (t == threads || first_pair[end] < s.pairs * t / threads)) ++end;
            if (t == threads) end = batch.draws.size();
            if (end > begin) {
                if (t == threads)
                    work(begin, end);
                else
                    pool.emplace_back(work, begin, end);
            }
            begin = end;
        }
        for (std::thread& th : pool) th.join();
        st.bound_ms = ms_since(tb);
    }
    auto push_for = [&](size_t d) {
        glsl::BeamPush push{};
        const BeamBatch::Draw r = batch.draws[d];
        push.draw = glm::uvec4(r.beam, r.first, r.count, draw.mode);
        const uint32_t source = st.source == BoundSource::PerVertex ? NLBT_BEAM_SOURCE_INLINE : NLBT_BEAM_SOURCE_BUFFER;
        push.select = glm::uvec4(r.beam, source, s.pair_offset[d], draw.rasterize ? 0u : NLBT_BEAM_DRAW_NO_RASTER);
        push.raster = glm::vec4(draw.margin_px, draw.shrink, 2.0f / w, 2.0f / h);
        return push;
    };
    // An empty batch still clears the targets.
    const std::vector<Impl::Chunk> no_work{{0, 0, 0, 0}};
    const std::vector<Impl::Chunk>& chunks = s.chunks.empty() ? no_work : s.chunks;
    for (size_t c = 0; c < chunks.size(); ++c) {
        const Impl::Chunk& chunk = chunks[c];
        if (st.source == BoundSource::Cpu && chunk.pairs > 0)
            s.device->write_buffer(*s.polys, 0, &st.polygons[chunk.first_pair], chunk.pairs * sizeof(glsl::BeamPairPoly));
        if (triangles && chunk.pairs > 0)
            s.device->write_buffer(*s.polys, 0, &triangle_px[3 * chunk.first_pair], 3 * chunk.pairs * sizeof(glm::vec2));
        auto cmd = s.device->create_command_list();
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
                const glsl::BeamPush push = push_for(d);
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
        cmd->bind_pipeline(**fan);
        s.bind_all(*cmd);
        for (size_t d = chunk.first_draw; d < chunk.first_draw + chunk.draws; ++d) {
            if (batch.draws[d].count == 0) continue;
            const glsl::BeamPush push = push_for(d);
            cmd->push_constants(&push, sizeof(push));
            cmd->draw(batch.draws[d].count * (triangles ? 3u : NLBT_BEAM_FAN_VERTICES));
        }
        cmd->end_render_pass();
        s.device->wait(s.device->submit(*cmd));
        if (keep_polygons && st.source == BoundSource::GpuPrepass && chunk.pairs > 0) {
            const auto tc = Clock::now();
            s.device->read_buffer(*s.polys, 0, chunk.pairs * sizeof(glsl::BeamPairPoly), &st.polygons[chunk.first_pair]);
            st.counters_ms += ms_since(tc);
        }
    }
    st.render_ms = ms_since(t0) - st.counters_ms;

    const auto tc = Clock::now();
    std::vector<uint32_t> counts(counter_words, 0u);
    if (!counts.empty()) s.device->read_buffer(*s.counters, 0, counts.size() * sizeof(uint32_t), counts.data());
    st.bounding_px.assign(batch.beams.size(), 0);
    for (size_t b = 0; b < batch.beams.size(); ++b)
        for (uint32_t slot = 0; slot < NLBT_COUNTER_SLOTS; ++slot)
            st.bounding_px[b] += counts[(b * NLBT_COUNTER_SLOTS + slot) * NLBT_COUNTER_STRIDE];
    st.counters_ms += ms_since(tc);
    return st;
}

std::vector<glm::uvec4> BeamPass::read_hits(const BeamTargets& targets, gpu::Rect rect) const {
    if (rect.width == 0) rect = {0, 0, targets.width(), targets.height()};
    std::vector<glm::uvec4> out(size_t(rect.width) * rect.height);
    impl_->device->read_texture(*targets.hits, rect, out.data());
    return out;
}

}  // namespace nlbt
