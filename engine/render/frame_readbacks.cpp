#include "render/frame_readbacks.hpp"

namespace nlbt {

void FrameReadbacks::add(gpu::Readback readback, size_t bytes, Apply apply) {
    parts_.push_back({readback, bytes, std::move(apply), false});
}

bool FrameReadbacks::finish(gpu::Device& device, BeamFrameStats& stats, bool wait) {
    bool all = true;
    for (Part& p : parts_) {
        if (p.done) continue;
        std::vector<uint8_t> bytes(p.bytes, 0);
        if (p.readback && !device.take_readback(p.readback, bytes.data(), wait)) {
            all = false;
            continue;
        }
        p.apply(bytes, stats);
        p.done = true;
    }
    if (!all) return false;
    parts_.clear();
    stats.overdraw = stats.covered_px ? double(stats.fragments) / double(stats.covered_px) : 0.0;
    return true;
}

void FrameReadbacks::drop(gpu::Device& device) {
    for (const Part& p : parts_)
        if (!p.done && p.readback) device.drop_readback(p.readback);
    parts_.clear();
}

}  // namespace nlbt
