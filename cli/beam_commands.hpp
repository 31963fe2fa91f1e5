// `nlbt beam-case` and `nlbt overdraw`: the nonlinear rasterizer measured on the GPU (conservativeness, overdraw).
#pragma once

#include <string>
#include <vector>

namespace nlbt::cli {

int cmd_beam_case(const std::vector<std::string>& argv);
int cmd_overdraw(const std::vector<std::string>& argv);

}  // namespace nlbt::cli
