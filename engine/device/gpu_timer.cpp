#include "device/gpu_timer.hpp"

#include <cassert>

namespace nlbt::gpu {

std::unique_ptr<GpuTimer> GpuTimer::create(Device& device, uint32_t stages, uint32_t max_spans) {
    if (!device.info().features.timestamps || stages == 0 || max_spans == 0) return nullptr;
    auto pool = device.create_query_pool({QueryType::Timestamp, 2 * max_spans});
    if (!pool) return nullptr;
    return std::unique_ptr<GpuTimer>(new GpuTimer(std::move(pool).value(), stages, max_spans));
}

GpuTimer::GpuTimer(std::unique_ptr<QueryPool> pool, uint32_t stages, uint32_t max_spans)
    : pool_(std::move(pool)), stages_(stages), max_spans_(max_spans) {}

void GpuTimer::begin_frame() {
    span_stage_.clear();
    open_ = false;
    overflowed_ = false;
}

void GpuTimer::begin(CommandList& cmd, uint32_t stage) {
    assert(!open_ && stage < stages_);
    if (span_stage_.size() >= max_spans_) {
        overflowed_ = true;
        return;
    }
    const uint32_t first = 2 * uint32_t(span_stage_.size());
    cmd.reset_queries(*pool_, first, 2);
    cmd.write_timestamp(*pool_, first);
    span_stage_.push_back(stage);
    open_ = true;
}

void GpuTimer::end(CommandList& cmd) {
    if (!open_) return;  // not timed (overflow)
    cmd.write_timestamp(*pool_, 2 * uint32_t(span_stage_.size()) - 1);
    open_ = false;
}

GpuTimer::Later GpuTimer::read_later(Device& device) {
    assert(!open_);
    Later later;
    later.stages = stages_;
    later.span_stage = span_stage_;
    later.values = 2 * uint32_t(span_stage_.size());
    if (later.values) later.readback = device.read_queries_later(*pool_, 0, later.values);
    return later;
}

std::vector<double> GpuTimer::Later::stage_ms(const uint64_t* t) const {
    std::vector<double> ms(stages, 0.0);
    for (size_t s = 0; s < span_stage.size(); ++s)
        if (t[2 * s + 1] >= t[2 * s]) ms[span_stage[s]] += double(t[2 * s + 1] - t[2 * s]) * 1e-6;
    return ms;
}

}  // namespace nlbt::gpu
