// CPU bounds for the beam pass: shared beam_bound code per pair on all cores, enclosing triangles, compaction.
#include "beam/cpu_bounds.hpp"

#include "shared/beam_bounds.glsl"
#include "shared/pair_pass.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace nlbt {

namespace {

glsl::BeamPairPoly pack(const glsl::BeamBound& r) {
    return glsl::beam_pair_poly(r.poly, r.table2_case, r.planes, r.flags);
}

glm::vec2 pixel_of(const glsl::BeamRegion& r, glm::vec2 w) {
    return w.x * glm::vec2(r.p12.x, r.p12.y) + w.y * glm::vec2(r.p12.z, r.p12.w) +
           (1.0f - w.x - w.y) * glm::vec2(r.p3.x, r.p3.y);
}

// One pair's bound on the CPU: tight's quick hexagon where it is small (BeamDraw::quick), else beam_bound.
// `used` counts what decided: [0] the quick bound found no ray can hit, [1] its hexagon, [2] beam_bound.
glsl::BeamBound cpu_bound(const glsl::BeamInfo& b, const glsl::BeamRegion& region, const glm::vec4* q, unsigned mode,
                          bool quick, size_t used[3]) {
    const glm::vec3 q1(q[0]), q2(q[1]), q3(q[2]);
    if (quick && mode == NLBT_BOUND_TIGHT) {
        const glsl::BeamQuick k = glsl::beam_bound_quick(b, q1, q2, q3);
        if (k.state == NLBT_QUICK_EMPTY) {
            ++used[0];
            return glsl::beam_bound_of(glsl::beam_poly_empty(), NLBT_CASE_EMPTY, 0, 0);
        }
        if (k.state == NLBT_QUICK_BOUNDED) {
            // beam_poly_box takes ω3's bounds as bounds of −ω1 − ω2.
            const glsl::BeamPoly hex =
                glsl::beam_poly_box(glm::vec3(k.lo.x, k.lo.y, k.lo.z - 1.0f), glm::vec3(k.hi.x, k.hi.y, k.hi.z - 1.0f));
            if (hex.count < 3) {
                ++used[0];
                return glsl::beam_bound_of(glsl::beam_poly_empty(), NLBT_CASE_EMPTY, 0, 0);
            }
            glm::vec2 lo(INFINITY), hi(-INFINITY);
            for (int c = 0; c < hex.count; ++c) {
                const glm::vec2 px = pixel_of(region, hex.v[c]);
                lo = glm::min(lo, px);
                hi = glm::max(hi, px);
            }
            const float limit = b.info.x == NLBT_BEAM_S3 ? BeamDraw::kQuickBoxPxS3 : BeamDraw::kQuickBoxPx;
            if (hi.x - lo.x <= limit && hi.y - lo.y <= limit) {
                ++used[1];
                return glsl::beam_bound_of(hex, NLBT_CASE_GENERAL, 1, 0);
            }
        }
    }
    ++used[2];
    if (quick) {
        // Pixels per unit of base barycentric area in this region.
        const glm::vec2 c1 = glm::vec2(region.p12.x, region.p12.y) - glm::vec2(region.p3.x, region.p3.y);
        const glm::vec2 c2 = glm::vec2(region.p12.z, region.p12.w) - glm::vec2(region.p3.x, region.p3.y);
        const float px_per_area = std::abs(c1.x * c2.y - c1.y * c2.x);
        return glsl::beam_bound_refined(b, q1, q2, q3, mode, BeamDraw::kRefineMinPx / std::max(px_per_area, 1e-30f));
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

// A block of one draw's pairs, and what its thread made of it.
struct WorkItem {
    size_t draw = 0;
    uint32_t begin = 0, end = 0;                   // pairs of the draw
    std::vector<glm::vec4> triangles;              // compacted, CpuBounds::kTriangleVec4s per kept pair
    std::vector<glm::uvec4> boxes[kPassVariants];  // job.small_box_px: the compute raster's boxes, per variant
};

}  // namespace

std::array<glm::vec2, 3> beam_enclosing_triangle(const glsl::BeamPoly& poly, const glsl::BeamRegion& region,
                                                 float margin_px, glm::vec4* box) {
    if (box) *box = glm::vec4(0.0f);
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
    if (box) *box = glm::vec4(lo, hi);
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

int beam_enclosing_polygon(const glsl::BeamPoly& poly, const glsl::BeamRegion& region, float margin_px,
                           std::array<glm::vec2, 4>& corners) {
    if (poly.count < 3) return 0;
    const glsl::BeamPoly few = glsl::beam_poly_reduce(poly, 4);
    const int n = few.count;
    if (n < 3 || n > 4) return 0;
    glm::vec2 c[4];
    for (int k = 0; k < n; ++k) c[k] = pixel_of(region, few.v[k]);
    float area2 = 0.0f;
    for (int k = 0; k < n; ++k) area2 += c[k].x * c[(k + 1) % n].y - c[(k + 1) % n].x * c[k].y;
    if (!(std::abs(area2) > 0.0f)) return 0;
    if (area2 < 0.0f) std::reverse(c + 1, c + n);  // counter-clockwise in pixels
    // Edge k runs c[k] → c[k + 1]; its outward unit normal and the line n·x = o moved out by the margin.
    glm::vec2 nrm[4];
    float o[4];
    const float m = std::max(margin_px, 0.0f);
    for (int k = 0; k < n; ++k) {
        const glm::vec2 e = c[(k + 1) % n] - c[k];
        const float len = glm::length(e);
        if (!(len > 0.0f)) return 0;
        nrm[k] = glm::vec2(e.y, -e.x) / len;
        o[k] = glm::dot(nrm[k], c[k]) + m;
    }
    for (int k = 0; k < n; ++k) {
        const glm::vec2 a = nrm[(k + n - 1) % n], b = nrm[k];
        const float det = a.x * b.y - a.y * b.x;
        if (!(det > 0.05f)) return 0;  // a flat corner (or a rounding's reflex one)
        const float oa = o[(k + n - 1) % n], ob = o[k];
        corners[size_t(k)] = glm::vec2(oa * b.y - ob * a.y, a.x * ob - b.x * oa) / det;
    }
    return n;
}

uint64_t triangle_pixel_count(const std::array<glm::vec2, 3>& t, uint32_t width, uint32_t height) {
    const glm::dvec2 a(t[0]), b(t[1]), c(t[2]);
    const double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (area2 == 0.0 || width == 0 || height == 0) return 0;
    const double orient = area2 > 0.0 ? 1.0 : -1.0;
    const double ymin = std::min({a.y, b.y, c.y}), ymax = std::max({a.y, b.y, c.y});
    const int j0 = std::max(0, int(std::ceil(ymin - 0.5))), j1 = std::min(int(height) - 1, int(std::floor(ymax - 0.5)));
    const glm::dvec2 corner[3] = {a, b, c};
    uint64_t count = 0;
    for (int j = j0; j <= j1; ++j) {
        const double y = j + 0.5;
        double lo = 0.5, hi = double(width) - 0.5;  // centres of the row's first and last pixel
        for (int e = 0; e < 3; ++e) {
            const glm::dvec2 p = corner[e], q = corner[(e + 1) % 3];
            // Inside: orient · ((q − p) × (x − p, y − p)) ≥ 0, linear in x.
            const double k = -orient * (q.y - p.y), d = orient * ((q.x - p.x) * (y - p.y) + (q.y - p.y) * p.x);
            if (k > 0.0)
                lo = std::max(lo, -d / k);
            else if (k < 0.0)
                hi = std::min(hi, -d / k);
            else if (d < 0.0)
                hi = -1.0;
        }
        if (hi < lo) continue;
        const int i0 = std::max(0, int(std::ceil(lo - 0.5))), i1 = std::min(int(width) - 1, int(std::floor(hi - 0.5)));
        if (i1 >= i0) count += uint64_t(i1 - i0 + 1);
    }
    return count;
}

CpuBounds compute_cpu_bounds(const BeamBatch& batch, const CpuBoundJob& job) {
    CpuBounds out;
    const size_t draw_begin = std::min(job.first_draw, batch.draws.size());
    const size_t draw_end = draw_begin + std::min(job.draws, batch.draws.size() - draw_begin);
    // Per draw of the range: its first pair within the range.
    std::vector<size_t> first_pair(batch.draws.size() + 1, 0);
    for (size_t d = draw_begin; d < draw_end; ++d) first_pair[d + 1] = first_pair[d] + batch.draws[d].count;
    const size_t pairs = first_pair[draw_end];
    if (job.polygons) out.polygons.resize(pairs);
    // Blocks of at most kBlock pairs, never across draws: a tight pair costs ~100 times an empty one, so an even
    // split of the pairs left one core idle for seconds at the paper scale.
    constexpr uint32_t kBlock = 2048;
    std::vector<WorkItem> items;
    for (size_t d = draw_begin; d < draw_end; ++d)
        for (uint32_t k = 0; k < batch.draws[d].count; k += kBlock)
            items.push_back({d, k, std::min(batch.draws[d].count, k + kBlock), {}});
    struct ThreadState {
        std::vector<uint64_t> pixels;
        size_t used[3] = {0, 0, 0};
        size_t boxed = 0;
    };
    const size_t threads = pairs < 256 ? 1 : std::max(1u, std::thread::hardware_concurrency());
    std::vector<ThreadState> state(threads);
    for (ThreadState& t : state) t.pixels.assign(job.count_pixels ? batch.beams.size() : 0, 0);
    std::atomic<size_t> next{0};
    auto work = [&](ThreadState* ts) {
        for (size_t i = next++; i < items.size(); i = next++) {
            WorkItem& item = items[i];
            const BeamBatch::Draw& r = batch.draws[item.draw];
            const glsl::BeamRegion& region = batch.regions[r.beam];
            const glsl::BeamInfo& beam = batch.beams[r.beam];
            // Boxes for the compute raster: `tight` only (a box tests every pixel of the polygon's box, which would
            // hide a bound that misses pixels, as the paper's may with bumps), not under the shrink hook.
            const bool boxes = job.small_box_px > 0 && job.mode == NLBT_BOUND_TIGHT && job.shrink == 1.0f;
            std::vector<glm::uvec4>& kind_boxes = item.boxes[pass_variant(beam)];
            const uint32_t side_bits = r.sides == BeamBatch::Draw::Sides::CounterClockwise ? NLBT_PAIR_TRIANGLE_CCW_ONLY
                                       : r.sides == BeamBatch::Draw::Sides::Clockwise      ? NLBT_PAIR_TRIANGLE_CW_ONLY
                                                                                           : 0u;
            for (uint32_t k = item.begin; k < item.end; ++k) {
                const uint32_t tri = r.first + k;
                const glsl::BeamBound bound =
                    cpu_bound(beam, region, &batch.triangles[3 * size_t(tri)], job.mode, job.quick, ts->used);
                if (job.polygons) out.polygons[first_pair[item.draw] + k] = pack(bound);
                if (!job.triangles || bound.poly.count < 3) continue;
                glm::vec4 box;
                const glsl::BeamPoly poly = shrunk(bound.poly, job.shrink);
                const auto t = beam_enclosing_triangle(poly, region, job.margin_px, &box);
                if (boxes) {
                    // The pixels whose centres lie in the polygon's grown box (the triangle's fragment stage tests no
                    // others: it discards outside the box).
                    const glm::ivec2 p0 = glm::max(glm::ivec2(glm::ceil(glm::vec2(box) - 0.5f)), glm::ivec2(0));
                    const glm::ivec2 p1 = glm::min(glm::ivec2(glm::floor(glm::vec2(box.z, box.w) - 0.5f)),
                                                   glm::ivec2(int(job.width) - 1, int(job.height) - 1));
                    const glm::ivec2 n = p1 - p0 + 1;
                    if (n.x <= int(job.small_box_px) && n.y <= int(job.small_box_px)) {
                        if (n.x <= 0 || n.y <= 0) continue;  // no pixel centre inside
                        constexpr int kTile = int(NLBT_PAIR_SMALL_BOX);
                        for (int y = 0; y < n.y; y += kTile)
                            for (int x = 0; x < n.x; x += kTile) {
                                const glm::ivec2 o = p0 + glm::ivec2(x, y), e = glm::min(n - glm::ivec2(x, y), kTile);
                                kind_boxes.emplace_back(r.beam, tri | side_bits, uint32_t(o.x) | (uint32_t(o.y) << 16),
                                                        uint32_t(e.x) | (uint32_t(e.y) << 8));
                            }
                        ++ts->boxed;
                        if (job.count_pixels) ts->pixels[r.beam] += uint64_t(n.x) * uint64_t(n.y);
                        continue;
                    }
                }
                // The polygon itself where it has four corners or fewer (else brought down to four): one or two
                // triangles, where that rasterizes less than the enclosing triangle.
                std::array<glm::vec2, 4> q;
                const int n = beam_enclosing_polygon(poly, region, job.margin_px, q);
                const auto area = [](glm::vec2 a, glm::vec2 b, glm::vec2 c) {
                    return std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
                };
                const float own = n == 4   ? area(q[0], q[1], q[2]) + area(q[0], q[2], q[3])
                                  : n == 3 ? area(q[0], q[1], q[2])
                                           : INFINITY;
                const bool tighter = own < area(t[0], t[1], t[2]);
                const std::array<glm::vec2, 3> parts[2] = {tighter ? std::array<glm::vec2, 3>{q[0], q[1], q[2]} : t,
                                                           {q[0], q[2], q[3]}};
                for (int k = 0; k < (tighter && n == 4 ? 2 : 1); ++k) {
                    item.triangles.emplace_back(parts[k][0], parts[k][1]);
                    item.triangles.emplace_back(parts[k][2], glm::uintBitsToFloat(tri), 0.0f);
                    item.triangles.push_back(box);
                    if (job.count_pixels) ts->pixels[r.beam] += triangle_pixel_count(parts[k], job.width, job.height);
                }
            }
        }
    };
    std::vector<std::thread> pool;
    for (size_t t = 1; t < threads; ++t) pool.emplace_back(work, &state[t]);
    work(&state[0]);
    for (std::thread& th : pool) th.join();

    for (const ThreadState& t : state) {
        out.quick_empty += t.used[0];
        out.quick += t.used[1];
        out.boxed += t.boxed;
    }
    if (job.count_pixels) {
        out.pixels.assign(batch.beams.size(), 0);
        for (const ThreadState& t : state)
            for (size_t b = 0; b < t.pixels.size(); ++b) out.pixels[b] += t.pixels[b];
    }
    if (job.triangles) {
        out.draw_first.assign(batch.draws.size(), 0);
        out.draw_count.assign(batch.draws.size(), 0);
        size_t total = 0;
        for (const WorkItem& item : items) total += item.triangles.size();
        out.triangles.reserve(total);
        for (uint32_t kind = 0; kind < kPassVariants; ++kind) {
            out.box_first[kind] = uint32_t(out.boxes.size());
            for (const WorkItem& item : items)
                out.boxes.insert(out.boxes.end(), item.boxes[kind].begin(), item.boxes[kind].end());
            out.box_count[kind] = uint32_t(out.boxes.size()) - out.box_first[kind];
        }
        size_t item = 0;
        for (size_t d = draw_begin; d < draw_end; ++d) {
            out.draw_first[d] = uint32_t(out.triangles.size() / CpuBounds::kTriangleVec4s);
            for (; item < items.size() && items[item].draw == d; ++item)
                out.triangles.insert(out.triangles.end(), items[item].triangles.begin(), items[item].triangles.end());
            out.draw_count[d] = uint32_t(out.triangles.size() / CpuBounds::kTriangleVec4s) - out.draw_first[d];
        }
    }
    return out;
}

}  // namespace nlbt
