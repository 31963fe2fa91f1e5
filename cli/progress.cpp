// Progress lines on stderr for the CLI's and the samples' long runs.
#include "progress.hpp"

#include <cstdio>

namespace nlbt::cli {

Progress::Progress(std::string prefix, std::string what, int total)
    : prefix_(std::move(prefix)), what_(std::move(what)), total_(total), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
    if (wrote_) std::fprintf(stderr, "\n");
}

double Progress::elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::step(int done) {
    const double elapsed = elapsed_s();
    const double remaining = done > 0 ? elapsed / done * (total_ - done) : 0.0;
    std::fprintf(stderr, "\r%s: %s %d of %d, %.1f s elapsed, %.1f s remaining   ", prefix_.c_str(), what_.c_str(), done,
                 total_, elapsed, remaining);
    std::fflush(stderr);
    wrote_ = true;
}

}  // namespace nlbt::cli
