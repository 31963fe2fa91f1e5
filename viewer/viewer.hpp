// `nlbt view`: an interactive window onto a scene, beam traced every frame through the public API.
#pragma once

#include <string>
#include <vector>

namespace nlbt::viewer {

// The command's entry point (arguments after `view`); returns the process's exit code.
int cmd_view(const std::vector<std::string>& args);

}  // namespace nlbt::viewer
