// Progress of a long run on stderr: "frame k of N, elapsed, remaining", rewritten in place on one line.
#pragma once

#include <chrono>
#include <string>

namespace nlbt::cli {

class Progress {
public:
    // `prefix` starts every line ("nlbt", "mirror_teapot"); `what` names the unit ("frame").
    Progress(std::string prefix, std::string what, int total);
    ~Progress();  // ends the line if step() wrote one
    // Unit `done` (1-based) of the total is finished: reprints the line with the time left at the mean rate so far.
    void step(int done);
    double elapsed_s() const;

private:
    std::string prefix_, what_;
    int total_ = 0;
    bool wrote_ = false;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace nlbt::cli
