// `nlbt bench`: frame times of a glTF scene or of a built-in scene; scenes with mirrors time every bounding mode.
#pragma once

#include <string>
#include <vector>

namespace nlbt::cli {

int cmd_bench(const std::vector<std::string>& argv);

}  // namespace nlbt::cli
