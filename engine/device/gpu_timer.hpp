// GPU time per stage from timestamp queries: spans of recorded work, summed per stage once the GPU is done.
//
// A stage that submits several command lists (the beam pass's chunks) times each list as one span; the stage's
// time is the sum of its spans, so it counts GPU execution only — not the CPU's recording, uploads or waiting.
// Comparing it with the stage's wall time measures what the CPU adds. Needs DeviceFeatures::timestamps.
#pragma once

#include "device/device.hpp"

#include <memory>
#include <vector>

namespace nlbt::gpu {

class GpuTimer {
public:
    // Null when the device has no timestamps. `stages`: how many stage indices spans may name.
    static std::unique_ptr<GpuTimer> create(Device& device, uint32_t stages, uint32_t max_spans = 1024);

    // Forgets the spans of the previous frame.
    void begin_frame();
    // Outside render passes: the start and the end of a span of `stage`, recorded into `cmd`. Spans beyond
    // max_spans a frame are not timed (overflowed() says so).
    void begin(CommandList& cmd, uint32_t stage);
    void end(CommandList& cmd);
    // Once the frame's lists have been recorded: the spans' timestamps on their way back without a wait (2 uint64 per
    // span), and what turns them into milliseconds per stage once they are here (the frame's spans, kept apart from
    // later frames').
    struct Later {
        Readback readback = 0;
        uint32_t values = 0;
        std::vector<uint32_t> span_stage;
        uint32_t stages = 0;
        std::vector<double> stage_ms(const uint64_t* timestamps) const;
    };
    Later read_later(Device& device);
    bool overflowed() const { return overflowed_; }

private:
    GpuTimer(std::unique_ptr<QueryPool> pool, uint32_t stages, uint32_t max_spans);

    std::unique_ptr<QueryPool> pool_;
    uint32_t stages_, max_spans_;
    std::vector<uint32_t> span_stage_;  // per span begun this frame
    bool open_ = false, overflowed_ = false;
};

// Where a pass records its spans: nowhere (no timer), or into `timer` for `stage`.
struct TimerStage {
    GpuTimer* timer = nullptr;
    uint32_t stage = 0;
    void begin(CommandList& cmd) const {
        if (timer) timer->begin(cmd, stage);
    }
    void end(CommandList& cmd) const {
        if (timer) timer->end(cmd);
    }
};

}  // namespace nlbt::gpu
