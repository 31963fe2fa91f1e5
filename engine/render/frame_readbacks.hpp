// Statistics of a frame that only the GPU knows (fragment counters, query counts, timestamps) on their way back
// through deferred readbacks (Device::read_*_later): applied to the frame's BeamFrameStats once they have arrived,
// frames later, without a wait — or at once, with one, where the caller reads the picture back anyway.
#pragma once

#include <nlbt/stats.hpp>
#include "device/device.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace nlbt {

class FrameReadbacks {
public:
    using Apply = std::function<void(const std::vector<uint8_t>& bytes, BeamFrameStats& stats)>;

    // `readback` 0 (the device could not record it) applies zeros.
    void add(gpu::Readback readback, size_t bytes, Apply apply);
    // Applies every part that has arrived; true once all have, and then the figures derived from them (overdraw)
    // are set. `wait`: blocks for the rest.
    bool finish(gpu::Device& device, BeamFrameStats& stats, bool wait);
    // Forgets the parts not taken (their readbacks are dropped).
    void drop(gpu::Device& device);
    bool empty() const { return parts_.empty(); }

private:
    struct Part {
        gpu::Readback readback = 0;
        size_t bytes = 0;
        Apply apply;
        bool done = false;
    };
    std::vector<Part> parts_;
};

}  // namespace nlbt
