// Beam cases on the GPU: batches of (beam, triangles) cases in one atlas, every mode's image against full's.
#include "beam/beam_case.hpp"
#include "core/clock.hpp"

#include "shared/beam_bounds.glsl"
#include "shared/beam_prepare.glsl"
#include "shared/beam_ray.glsl"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace nlbt {

namespace {

constexpr int kGuard = 1;
constexpr int kMaxResolution = 1024;

bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Status validate(const BeamCase& c, size_t index) {
    const std::string where = "beam case " + std::to_string(index) + ": ";
    if (c.resolution < 4 || c.resolution > kMaxResolution)
        return Error::invalid(where + "resolution " + std::to_string(c.resolution) + " is outside 4.." +
                              std::to_string(kMaxResolution));
    if (c.param != NLBT_BEAM_C0 && c.param != NLBT_BEAM_S3 && c.param != NLBT_BEAM_BUMP)
        return Error::invalid(where + "unknown parameterization " + std::to_string(c.param));
    if (!(c.delta_deg >= 0.0f && c.delta_deg <= 60.0f))
        return Error::invalid(where + "bump angle " + std::to_string(c.delta_deg) + " degrees is outside 0..60");
    if (!std::isfinite(c.bump_frequency) || !std::isfinite(c.bump_phase))
        return Error::invalid(where + "bump frequency and phase must be finite");
    for (unsigned m : c.modes)
        if (m > NLBT_BOUND_TIGHT) return Error::invalid(where + "unknown bounding mode " + std::to_string(m));
    for (int i = 0; i < 3; ++i) {
        if (!finite(c.base[i]) || !finite(c.dirs[i]) || !finite(c.normals[i]))
            return Error::invalid(where + "vertex " + std::to_string(i + 1) + " of the beam is not finite");
        if (glm::length(c.dirs[i]) <= 0.0f)
            return Error::invalid(where + "ray direction " + std::to_string(i + 1) + " has zero length");
        if (c.param == NLBT_BEAM_S3 && glm::length(c.normals[i]) <= 0.0f)
            return Error::invalid(where + "S3 normal " + std::to_string(i + 1) + " has zero length");
    }
    if (c.triangles.size() % 3 != 0)
        return Error::invalid(where + std::to_string(c.triangles.size()) + " triangle corners are not whole triangles");
    for (size_t i = 0; i < c.triangles.size(); ++i)
        if (!finite(c.triangles[i]))
            return Error::invalid(where + "scene triangle " + std::to_string(i / 3) + " has a non-finite corner");
    return ok();
}

// Pixels whose centres the fragment stage gives to this region (its ownership test, on the CPU).
uint64_t owned_pixels(const glsl::BeamRegion& r) {
    const glm::vec2 a(r.p12.x, r.p12.y), b(r.p12.z, r.p12.w), c(r.p3.x, r.p3.y);
    const glm::vec2 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
    uint64_t n = 0;
    for (int y = int(std::floor(lo.y)); y <= int(std::ceil(hi.y)); ++y)
        for (int x = int(std::floor(lo.x)); x <= int(std::ceil(hi.x)); ++x) {
            const glm::vec3 w = glsl::beam_omega_2d(glm::vec2(float(x) + 0.5f, float(y) + 0.5f), a, b, c);
            if (w.x >= 0.0f && w.y >= 0.0f && w.z >= 0.0f) ++n;
        }
    return n;
}

struct Chunk {
    size_t first = 0, count = 0;
};

// The cells of one atlas: cases go two to a square cell (atlas.hpp), cells sized for the largest resolution.
Result<AtlasLayout> layout_for(size_t count, int resolution, uint32_t* width, uint32_t* height) {
    const int cell = resolution + 4 * kGuard + 1;
    const size_t cells = (count + 1) / 2;
    const size_t cols = size_t(std::ceil(std::sqrt(double(cells)))), rows = (cells + cols - 1) / cols;
    AtlasOptions o;
    o.width = int(cols) * cell;
    o.height = int(rows) * cell;
    o.guard_texels = kGuard;
    auto layout = layout_atlas(count, o);
    if (!layout) return layout.error();
    if (layout->leg != resolution)
        return Error::runtime("beam cases: atlas layout gave legs of " + std::to_string(layout->leg) + ", not " +
                              std::to_string(resolution));
    *width = uint32_t(o.width);
    *height = uint32_t(o.height);
    return layout;
}

}  // namespace

glsl::Beam BeamCase::beam() const {
    glsl::Beam b{};
    for (int i = 0; i < 3; ++i) {
        b.base[i] = glm::vec4(base[i], 0.0f);
        b.dirs[i] = glm::vec4(dirs[i], 0.0f);
        b.normals[i] = glm::vec4(normals[i], 0.0f);
    }
    const float delta = param == NLBT_BEAM_BUMP ? glm::radians(delta_deg) : 0.0f;
    b.bump = glm::vec4(delta, bump_frequency, bump_phase, 0.0f);
    b.kind = glm::uvec4(param, 0u, 0u, 0u);
    return b;
}

BeamCase BeamCase::from_beam(const glsl::Beam& beam, int resolution) {
    BeamCase c;
    c.resolution = resolution;
    c.param = beam.kind.x;
    c.delta_deg = glm::degrees(beam.bump.x);
    c.bump_frequency = beam.bump.y;
    c.bump_phase = beam.bump.z;
    for (int i = 0; i < 3; ++i) {
        c.base[i] = glm::vec3(beam.base[i]);
        c.dirs[i] = glm::vec3(beam.dirs[i]);
        c.normals[i] = glm::vec3(beam.normals[i]);
    }
    return c;
}

const BeamModeResult* BeamCaseResult::find(unsigned mode) const {
    for (const BeamModeResult& m : modes)
        if (m.mode == mode) return &m;
    return nullptr;
}

Result<std::vector<BeamCaseResult>> run_beam_cases(BeamPass& pass, const std::vector<BeamCase>& cases,
                                                   const BeamSweepOptions& options, BeamSweepStats* stats) {
    BeamSweepStats local;
    BeamSweepStats& st = stats ? *stats : local;
    st = BeamSweepStats{};
    st.cases = cases.size();
    int resolution = 4;
    bool used[4] = {false, false, true, false};  // full: the reference
    for (size_t i = 0; i < cases.size(); ++i) {
        NLBT_TRY(validate(cases[i], i));
        resolution = std::max(resolution, cases[i].resolution);
        for (unsigned m : cases[i].modes) used[m] = true;
    }
    const int cell = resolution + 4 * kGuard + 1;
    const uint32_t side = std::max<uint32_t>(options.max_atlas, uint32_t(cell));
    const size_t per_atlas = 2 * size_t(side / cell) * size_t(side / cell);
    BeamDraw draw;
    draw.source = pass.supports(options.source) ? options.source : BoundSource::PerVertex;
    draw.margin_px = options.margin_px;
    draw.quick = options.quick;
    draw.compute_small = options.compute_small;
    st.source = draw.source;

    std::vector<BeamCaseResult> results(cases.size());
    for (size_t first = 0; first < cases.size(); first += per_atlas) {
        const size_t count = std::min(per_atlas, cases.size() - first);
        auto t0 = Clock::now();
        uint32_t width = 0, height = 0;
        auto layout = layout_for(count, resolution, &width, &height);
        if (!layout) return layout.error();
        BeamBatch batch;
        std::vector<uint32_t> case_of;  // per scene triangle of the batch: its case, relative to `first`
        for (size_t k = 0; k < count; ++k) {
            const BeamCase& c = cases[first + k];
            const AtlasRegion& a = layout->regions[k];
            // A case below the atlas resolution keeps its region's right angle and shortens the legs.
            const float scale = float(c.resolution) / float(layout->leg);
            const glm::vec2 o = a.corner[0];
            batch.regions.push_back(beam_region(o, o + (a.corner[1] - o) * scale, o + (a.corner[2] - o) * scale));
            batch.beams.push_back(glsl::beam_prepare(c.beam()));
            const uint32_t tri0 = uint32_t(batch.triangle_ids.size());
            batch.draws.push_back({uint32_t(k), tri0, uint32_t(c.triangles.size() / 3)});
            for (size_t t = 0; t < c.triangles.size(); ++t) batch.triangles.emplace_back(c.triangles[t], 1.0f);
            for (size_t t = 0; t < c.triangles.size() / 3; ++t) {
                batch.triangle_ids.push_back(uint32_t(batch.triangle_ids.size()));
                case_of.push_back(uint32_t(k));
            }
            BeamCaseResult& r = results[first + k];
            r.region_px = owned_pixels(batch.regions.back());
            r.beam_flags = batch.beams.back().info.y;
        }
        NLBT_TRY(pass.upload(batch));
        auto targets = BeamTargets::create(pass.device(), width, height, false);
        if (!targets) return targets.error();
        st.prepare_ms += ms_since(t0);
        st.pairs += pass.pair_count();
        st.batches += 1;
        if (st.batches == 1) st.atlas_width = width, st.atlas_height = height;

        std::vector<glm::uvec4> reference;
        for (unsigned mode : {unsigned(NLBT_BOUND_FULL), unsigned(NLBT_BOUND_PAPER), unsigned(NLBT_BOUND_HOU),
                              unsigned(NLBT_BOUND_TIGHT)}) {
            if (!used[mode]) continue;
            draw.mode = mode;
            draw.shrink = mode == NLBT_BOUND_FULL ? 1.0f : options.shrink;
            auto rendered = pass.render(draw, *targets);
            if (!rendered) return rendered.error();
            st.render_ms[mode] += rendered->render_ms;
            st.compute_pairs += rendered->compute_pairs;
            t0 = Clock::now();
            std::vector<glm::uvec4> hits = pass.read_hits(*targets);
            st.readback_ms += ms_since(t0) + rendered->counters_ms;

            t0 = Clock::now();
            std::vector<BeamModeResult> modes(count);
            for (size_t k = 0; k < count; ++k) {
                modes[k].mode = mode;
                modes[k].bounding_px = rendered->bounding_px[k];
                st.bounding_px[mode] += rendered->bounding_px[k];
            }
            for (size_t i = 0; i < hits.size(); ++i) {
                const glm::uvec4 h = hits[i];
                const glm::uvec4 f = mode == NLBT_BOUND_FULL ? h : reference[i];
                if (h.x == 0u && f.x == 0u) continue;
                const uint32_t id = (f.x != 0u ? f.x : h.x) - 1u;
                if (id >= case_of.size())
                    return Error::runtime("beam cases: the hit target holds triangle id " + std::to_string(id) +
                                          " of " + std::to_string(case_of.size()) + " (" + bound_mode_name(mode) +
                                          " mode): the device wrote garbage");
                const uint32_t k = case_of[id];
                if (h.x != 0u) modes[k].hit_px += 1;
                if (h != f) modes[k].missed_px += 1;
            }
            st.compare_ms += ms_since(t0);
            if (options.table2) {
                t0 = Clock::now();
                for (size_t k = 0; k < count; ++k) {
                    const BeamBatch::Draw range = batch.draws[k];  // one draw per beam, pairs in triangle order
                    for (uint32_t p = 0; p < range.count; ++p) {
                        uint32_t c = 0;
                        if (!rendered->polygons.empty()) {
                            c = rendered->polygons[range.first + p].info.y;
                        } else {
                            const glm::vec4* q = &batch.triangles[3 * size_t(range.first + p)];
                            c = uint32_t(glsl::beam_bound(batch.beams[k], glm::vec3(q[0]), glm::vec3(q[1]),
                                                          glm::vec3(q[2]), mode)
                                             .table2_case);
                        }
                        modes[k].table2_cases[std::min<uint32_t>(c, 5u)] += 1;
                    }
                }
                if (rendered->polygons.empty()) st.table2_ms += ms_since(t0);
            }
            if (mode == NLBT_BOUND_FULL) reference = std::move(hits);
            for (size_t k = 0; k < count; ++k) {
                BeamCaseResult& r = results[first + k];
                if (mode == NLBT_BOUND_FULL) r.covered_px = modes[k].hit_px;
                modes[k].overdraw = r.covered_px > 0 ? double(modes[k].bounding_px) / double(r.covered_px) : 0.0;
                const std::vector<unsigned>& wanted = cases[first + k].modes;
                if (mode == NLBT_BOUND_FULL || std::find(wanted.begin(), wanted.end(), mode) != wanted.end())
                    r.modes.push_back(modes[k]);
            }
        }
    }
    // BeamCase::modes order, then full unless asked for.
    for (size_t i = 0; i < cases.size(); ++i) {
        std::vector<BeamModeResult> ordered;
        for (unsigned m : cases[i].modes)
            if (const BeamModeResult* r = results[i].find(m)) ordered.push_back(*r);
        if (std::find(cases[i].modes.begin(), cases[i].modes.end(), unsigned(NLBT_BOUND_FULL)) == cases[i].modes.end())
            ordered.push_back(*results[i].find(NLBT_BOUND_FULL));
        results[i].modes = std::move(ordered);
    }
    return results;
}

Result<std::vector<BeamCaseResult>> run_beam_cases(gpu::Device& device, const std::vector<BeamCase>& cases,
                                                   const BeamSweepOptions& options, BeamSweepStats* stats) {
    auto pass = BeamPass::create(device);
    if (!pass) return pass.error();
    return run_beam_cases(**pass, cases, options, stats);
}

Result<BeamCaseResult> run_beam_case(BeamPass& pass, const BeamCase& c, const BeamSweepOptions& options) {
    auto r = run_beam_cases(pass, std::vector<BeamCase>{c}, options);
    if (!r) return r.error();
    return std::move(r->front());
}

Result<BeamCaseResult> run_beam_case(gpu::Device& device, const BeamCase& c, const BeamSweepOptions& options) {
    auto r = run_beam_cases(device, std::vector<BeamCase>{c}, options);
    if (!r) return r.error();
    return std::move(r->front());
}

}  // namespace nlbt
