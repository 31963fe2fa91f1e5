// Command-line parsing for the nlbt tool: positional arguments and --options, validated with clear messages.
#pragma once

#include "core/error.hpp"

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace nlbt::cli {

struct Args {
    std::vector<std::string> positional;
    std::map<std::string, std::string> options;  // "--width" → "256"
    std::set<std::string> flags;                 // "--json"

    bool has(const std::string& name) const { return options.count(name) || flags.count(name); }
    std::optional<std::string> get(const std::string& name) const;
    // An integer option in [lo, hi]; `fallback` when absent.
    Result<int> get_int(const std::string& name, int fallback, int lo, int hi) const;
    Result<double> get_double(const std::string& name, double fallback, double lo, double hi) const;
};

// `value_options` take a value; `flag_options` do not; anything else starting with "--" is an error.
Result<Args> parse_args(const std::vector<std::string>& argv, const std::set<std::string>& value_options,
                        const std::set<std::string>& flag_options);

}  // namespace nlbt::cli
