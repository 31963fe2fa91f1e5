// Runs one of the project's programs as a user would, capturing its exit code and its output (stdout + stderr).
#pragma once

#include "test_support.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace nlbt::test {

struct ProgramRun {
    int exit_code = -1;
    std::string output;  // stdout then stderr
    int lines() const {
        int n = 0;
        for (char c : output) n += c == '\n';
        return n;
    }
};

// `log` names the capture file in the artifact folder (one per test executable: ctest may run them in parallel).
inline ProgramRun run_program(const std::string& exe, const std::string& args, const std::string& log) {
    const std::string path = artifact_dir() + "/" + log;
    const std::string cmd = exe + " " + args + " > " + path + " 2>&1";
    const int status = std::system(cmd.c_str());
    ProgramRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    r.output = ss.str();
    return r;
}

}  // namespace nlbt::test
