// Wall-clock timing of the stages every pass and tool reports (milliseconds, steady clock).
#pragma once

#include <chrono>

namespace nlbt {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace nlbt
