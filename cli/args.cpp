// Parsing and validation of nlbt's command-line arguments.
#include "args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace nlbt::cli {

namespace {
std::string format_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", x);
    return buf;
}
}  // namespace

std::optional<std::string> Args::get(const std::string& name) const {
    auto it = options.find(name);
    if (it == options.end()) return std::nullopt;
    return it->second;
}

Result<int> Args::get_int(const std::string& name, int fallback, int lo, int hi) const {
    auto v = get(name);
    if (!v) return fallback;
    char* end = nullptr;
    errno = 0;
    const long x = std::strtol(v->c_str(), &end, 10);
    if (v->empty() || *end != '\0' || errno == ERANGE || x < lo || x > hi)
        return Error::invalid(name + " " + *v + ": expected a whole number from " + std::to_string(lo) + " to " +
                              std::to_string(hi));
    return int(x);
}

Result<double> Args::get_double(const std::string& name, double fallback, double lo, double hi) const {
    auto v = get(name);
    if (!v) return fallback;
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(v->c_str(), &end);
    if (v->empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x) || x < lo || x > hi)
        return Error::invalid(name + " " + *v + ": expected a number from " + format_number(lo) + " to " +
                              format_number(hi));
    return x;
}

Result<Args> parse_args(const std::vector<std::string>& argv, const std::set<std::string>& value_options,
                        const std::set<std::string>& flag_options) {
    Args args;
    for (size_t i = 0; i < argv.size(); ++i) {
        const std::string& a = argv[i];
        if (a.size() > 2 && a.rfind("--", 0) == 0) {
            std::string name = a, value;
            const auto eq = a.find('=');
            const bool inline_value = eq != std::string::npos;
            if (inline_value) name = a.substr(0, eq), value = a.substr(eq + 1);
            if (flag_options.count(name)) {
                if (inline_value) return Error::invalid(name + " takes no value");
                args.flags.insert(name);
            } else if (value_options.count(name)) {
                if (!inline_value) {
                    if (i + 1 >= argv.size()) return Error::invalid(name + " needs a value");
                    value = argv[++i];
                }
                if (args.options.count(name)) return Error::invalid(name + " is given twice");
                args.options[name] = value;
            } else {
                return Error::invalid("unknown option " + name + " (see --help)");
            }
        } else {
            args.positional.push_back(a);
        }
    }
    return args;
}

}  // namespace nlbt::cli
