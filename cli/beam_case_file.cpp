// Reads and validates beam-case JSON: every error names the file and the JSON path that is wrong.
#include "beam_case_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace nlbt::cli {

namespace {

using nlohmann::json;

constexpr int kMaxResolution = 4096;
constexpr size_t kMaxTriangles = 1000000;
constexpr float kMaxDeltaDeg = 30.0f;  // the paper's cap on the perturbation angle (§4.3.2)

struct Reader {
    std::string source;
    Error error(const std::string& path, const std::string& what) const {
        return Error::invalid(source + ": " + path + ": " + what);
    }
    Result<glm::vec3> vec3(const json& j, const std::string& path) const {
        if (!j.is_array() || j.size() != 3) return error(path, "expected 3 finite numbers");
        glm::vec3 v(0.0f);
        for (int i = 0; i < 3; ++i) {
            if (!j[size_t(i)].is_number()) return error(path, "expected 3 finite numbers");
            v[i] = j[size_t(i)].get<float>();
            if (!std::isfinite(v[i])) return error(path, "expected 3 finite numbers");
        }
        return v;
    }
    Result<std::array<glm::vec3, 3>> triple(const json& j, const std::string& path) const {
        if (!j.is_array() || j.size() != 3) return error(path, "expected 3 points [[x,y,z],[x,y,z],[x,y,z]]");
        std::array<glm::vec3, 3> out;
        for (size_t i = 0; i < 3; ++i) {
            auto v = vec3(j[i], path + "[" + std::to_string(i) + "]");
            if (!v) return v.error();
            out[i] = *v;
        }
        return out;
    }
};

}  // namespace

const std::vector<BoundMode>& bound_modes() {
    static const std::vector<BoundMode> modes = {
        {"paper", NLBT_BOUND_PAPER}, {"hou", NLBT_BOUND_HOU}, {"tight", NLBT_BOUND_TIGHT}, {"full", NLBT_BOUND_FULL}};
    return modes;
}

Result<uint32_t> parse_bound_mode(const std::string& name) {
    for (const BoundMode& m : bound_modes())
        if (name == m.name) return m.code;
    return Error::invalid("unknown bounding mode '" + name + "' (expected paper, hou, tight or full)");
}

const char* bound_mode_name(uint32_t code) {
    for (const BoundMode& m : bound_modes())
        if (m.code == code) return m.name;
    return "unknown";
}

Result<BeamCaseSpec> parse_beam_case(const std::string& text, const std::string& source) {
    const Reader r{source};
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) return Error::invalid(source + ": not valid JSON");
    if (!j.is_object()) return Error::invalid(source + ": expected a JSON object");
    static const std::set<std::string> known = {"resolution", "param", "delta_deg", "modes", "beam", "triangles"};
    for (const auto& [key, value] : j.items())
        if (!known.count(key))
            return r.error(key, "unknown key (expected resolution, param, delta_deg, modes, beam, triangles)");

    BeamCaseSpec spec;
    if (j.contains("resolution")) {
        const json& v = j["resolution"];
        if (!v.is_number_integer() || v.get<long long>() < 8 || v.get<long long>() > kMaxResolution)
            return r.error("resolution", "expected a whole number from 8 to " + std::to_string(kMaxResolution));
        spec.resolution = v.get<int>();
    }
    if (j.contains("param")) {
        if (!j["param"].is_string()) return r.error("param", "expected \"C0\", \"S3\" or \"bump\"");
        spec.param = j["param"].get<std::string>();
    }
    uint32_t kind = NLBT_BEAM_C0;
    if (spec.param == "C0" || spec.param == "c0")
        kind = NLBT_BEAM_C0, spec.param = "C0";
    else if (spec.param == "S3" || spec.param == "s3")
        kind = NLBT_BEAM_S3, spec.param = "S3";
    else if (spec.param == "bump")
        kind = NLBT_BEAM_BUMP;
    else
        return r.error("param", "'" + spec.param + "' is not C0, S3 or bump");
    if (j.contains("delta_deg")) {
        const json& v = j["delta_deg"];
        if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0 || v.get<double>() > kMaxDeltaDeg)
            return r.error("delta_deg", "expected a number of degrees from 0 to 30");
        spec.delta_deg = v.get<float>();
    }
    if (kind == NLBT_BEAM_BUMP && !j.contains("delta_deg")) return r.error("delta_deg", "a bump beam needs delta_deg");
    if (j.contains("modes")) {
        const json& v = j["modes"];
        if (!v.is_array() || v.empty()) return r.error("modes", "expected a non-empty list of paper, hou, tight, full");
        for (size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_string()) return r.error("modes[" + std::to_string(i) + "]", "expected a mode name");
            auto m = parse_bound_mode(v[i].get<std::string>());
            if (!m) return r.error("modes[" + std::to_string(i) + "]", m.error().message);
            spec.modes.push_back(*m);
        }
    } else {
        for (const BoundMode& m : bound_modes()) spec.modes.push_back(m.code);
    }

    if (!j.contains("beam") || !j["beam"].is_object())
        return r.error("beam", "missing (an object with base, dirs, normals)");
    const json& beam = j["beam"];
    for (const auto& [key, value] : beam.items())
        if (key != "base" && key != "dirs" && key != "normals") return r.error("beam." + key, "unknown key");
    if (!beam.contains("base")) return r.error("beam.base", "missing");
    if (!beam.contains("dirs")) return r.error("beam.dirs", "missing");
    auto base = r.triple(beam["base"], "beam.base");
    if (!base) return base.error();
    auto dirs = r.triple(beam["dirs"], "beam.dirs");
    if (!dirs) return dirs.error();
    const glm::vec3 n = glm::cross((*base)[1] - (*base)[0], (*base)[2] - (*base)[0]);
    const float scale = glm::max(glm::length((*base)[1] - (*base)[0]), glm::length((*base)[2] - (*base)[0]));
    if (!(glm::length(n) > 1e-6f * scale * scale)) return r.error("beam.base", "the base triangle has no area");
    for (int i = 0; i < 3; ++i)
        if (!(glm::length((*dirs)[size_t(i)]) > 0.0f))
            return r.error("beam.dirs[" + std::to_string(i) + "]", "a direction must not be zero");
    std::array<glm::vec3, 3> normals;
    if (beam.contains("normals")) {
        auto nn = r.triple(beam["normals"], "beam.normals");
        if (!nn) return nn.error();
        normals = *nn;
        for (int i = 0; i < 3; ++i)
            if (!(glm::length(normals[size_t(i)]) > 0.0f))
                return r.error("beam.normals[" + std::to_string(i) + "]", "a normal must not be zero");
    } else if (kind == NLBT_BEAM_S3) {
        return r.error("beam.normals", "an S3 beam needs the reflector's vertex normals");
    } else {
        normals.fill(glm::normalize(n));
    }
    for (size_t i = 0; i < 3; ++i) {
        spec.beam.base[i] = glm::vec4((*base)[i], 1.0f);
        spec.beam.dirs[i] = glm::vec4((*dirs)[i], 0.0f);
        spec.beam.normals[i] = glm::vec4(glm::normalize(normals[i]), 0.0f);
    }
    // Bump field: δ, and a fixed frequency and phase (docs/BEAM_MATH.md §1).
    spec.beam.bump = glm::vec4(glm::radians(spec.delta_deg), 3.0f, 0.37f, 0.0f);
    spec.beam.kind = glm::uvec4(kind, 0u, 0u, 0u);

    if (!j.contains("triangles") || !j["triangles"].is_array())
        return r.error("triangles", "missing (a list of triangles)");
    const json& tris = j["triangles"];
    if (tris.size() > kMaxTriangles) return r.error("triangles", "more than " + std::to_string(kMaxTriangles));
    for (size_t i = 0; i < tris.size(); ++i) {
        auto t = r.triple(tris[i], "triangles[" + std::to_string(i) + "]");
        if (!t) return t.error();
        spec.triangles.push_back(*t);
    }
    return spec;
}

Result<BeamCaseSpec> load_beam_case(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return Error::invalid(path + ": cannot read the file");
    std::stringstream ss;
    ss << f.rdbuf();
    if (f.bad()) return Error::invalid(path + ": cannot read the file");
    return parse_beam_case(ss.str(), path);
}

}  // namespace nlbt::cli
