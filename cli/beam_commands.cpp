// The beam-case and overdraw commands: cases built or read, run per bounding mode on a GPU backend, reported as JSON.
#include "beam_commands.hpp"

#include "args.hpp"
#include "beam_case_file.hpp"
#include "plot.hpp"

#include "backends.hpp"
#include "beam/beam_case.hpp"
#include "core/image.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace nlbt::cli {

namespace {

constexpr int kExitOk = 0;

int fail(const Error& e) {
    std::cerr << "nlbt: error: " << e.message << "\n";
    return e.kind == ErrorKind::InvalidInput ? 2 : 1;
}

const char* kBeamCaseHelp =
    "usage: nlbt beam-case CASE.json --backend vulkan|gl [--json]\n"
    "\n"
    "Renders one beam and its scene triangles once per bounding mode (paper: Table 2 as published; hou: the\n"
    "Hou et al. 2006 general case; tight: nlbt's clipped hull bound; full: the whole base triangle, exact) and\n"
    "prints per mode: covered_px (base pixels that some triangle's true projection covers = full's hits),\n"
    "bounding_px (fragments rasterized, counted on the GPU), missed_px (covered pixels whose hit differs from\n"
    "full's) and overdraw = bounding_px / covered_px.\n"
    "CASE.json: {\"resolution\": R, \"param\": \"C0\"|\"S3\"|\"bump\", \"delta_deg\": D, \"modes\": [...],\n"
    "            \"beam\": {\"base\": [[x,y,z]x3], \"dirs\": [[x,y,z]x3], \"normals\": [[x,y,z]x3]},\n"
    "            \"triangles\": [[[x,y,z],[x,y,z],[x,y,z]], ...]}\n"
    "Bump beams perturb each pixel's C0 direction by the smooth field of docs/BEAM_MATH.md, never by more than D.\n";

const char* kOverdrawHelp =
    "usage: nlbt overdraw --sweep size|distance|bump --backend vulkan|gl [--json] [--plot OUT.png] [--resolution R]\n"
    "\n"
    "Reproduces the paper's Fig. 5: one diverging beam (an equilateral base of edge 10 units, rays from a point\n"
    "5 units below its centre) and one scene triangle (equilateral, tilted 20 degrees, turned 30 degrees in its\n"
    "plane, centred on the beam's axis). size: edge 10..60 at distance 50; distance: 5..50 at edge 10. C0 is the\n"
    "main series; S3 beams with reflector normals tilted outwards by 2, 5, 10 and 20 degrees follow.\n"
    "bump: the same beam perturbed (the bump parameterization, §4.3.2) by up to delta = 0..60 degrees, the triangle "
    "of\n"
    "edge 10 at distance 50; every mode's overdraw and missed pixels against the exact `full` (the paper limits\n"
    "delta to 30 degrees).\n";

Result<std::unique_ptr<gpu::Device>> make_device(const Args& args) {
    auto backend = args.get("--backend");
    if (!backend) return Error::invalid("needs --backend vulkan|gl");
    auto type = gpu::parse_backend(*backend);
    if (!type) return type.error();
    gpu::DeviceOptions options;
    options.validation = args.has("--validation");
    options.on_message = [](gpu::MessageSeverity, const std::string& m) { std::cerr << "nlbt: driver: " << m << "\n"; };
    return gpu::create_device(*type, options);
}

BeamCase to_case(const BeamCaseSpec& spec) {
    BeamCase c;
    c.resolution = spec.resolution;
    c.param = spec.beam.kind.x;
    c.delta_deg = spec.delta_deg;
    c.modes.clear();
    for (uint32_t m : spec.modes)
        if (m != NLBT_BOUND_FULL) c.modes.push_back(m);
    for (size_t i = 0; i < 3; ++i) {
        c.base[i] = glm::vec3(spec.beam.base[i]);
        c.dirs[i] = glm::vec3(spec.beam.dirs[i]);
        c.normals[i] = glm::vec3(spec.beam.normals[i]);
    }
    for (const auto& t : spec.triangles) c.triangles.insert(c.triangles.end(), t.begin(), t.end());
    return c;
}

nlohmann::json mode_json(const BeamCaseResult& r, const BeamModeResult& m) {
    return {{"covered_px", r.covered_px},
            {"bounding_px", m.bounding_px},
            {"missed_px", m.missed_px},
            {"overdraw", m.overdraw}};
}

// Fixed parameters of the two sweeps: every projection stays inside the base, as in Fig. 5.
constexpr float kSizeSweepDistance = 50.0f;
constexpr float kDistanceSweepSize = 10.0f;

// The Fig. 5 configuration: a diverging beam and one triangle of edge `size` at `distance` above the base.
BeamCase sweep_case(float size, float distance, unsigned param, float tilt_deg, int resolution) {
    BeamCase c;
    c.resolution = resolution;
    c.param = param;
    c.modes = {NLBT_BOUND_PAPER, NLBT_BOUND_HOU, NLBT_BOUND_TIGHT};
    const float r = 10.0f / std::sqrt(3.0f);  // circumradius of the edge-10 base
    const glm::vec3 apex(0.0f, 0.0f, -5.0f);
    for (int i = 0; i < 3; ++i) {
        const float a = glm::radians(90.0f + 120.0f * float(i));
        c.base[size_t(i)] = glm::vec3(r * std::cos(a), r * std::sin(a), 0.0f);
        c.dirs[size_t(i)] = glm::normalize(c.base[size_t(i)] - apex);
        // S3: a convex reflector, normals leaning outwards by the tilt.
        const glm::vec3 out = glm::normalize(glm::vec3(c.base[size_t(i)].x, c.base[size_t(i)].y, 0.0f));
        const float t = glm::radians(tilt_deg);
        c.normals[size_t(i)] = glm::normalize(std::cos(t) * glm::vec3(0, 0, 1) + std::sin(t) * out);
    }
    const float rt = size / std::sqrt(3.0f);
    const float tilt = glm::radians(20.0f);
    for (int i = 0; i < 3; ++i) {
        const float a = glm::radians(30.0f + 120.0f * float(i));
        const glm::vec3 p(rt * std::cos(a), rt * std::sin(a), 0.0f);
        // Tilt about the x axis, then lift to the distance.
        c.triangles.push_back(glm::vec3(p.x, p.y * std::cos(tilt), distance + p.y * std::sin(tilt)));
    }
    return c;
}

}  // namespace

int cmd_beam_case(const std::vector<std::string>& argv) {
    auto parsed = parse_args(argv, {"--backend"}, {"--help", "--json", "--validation"});
    if (!parsed) return fail(parsed.error());
    const Args& args = *parsed;
    if (args.has("--help")) {
        std::cout << kBeamCaseHelp;
        return kExitOk;
    }
    if (args.positional.size() != 1) return fail(Error::invalid("beam-case needs exactly one CASE.json (see --help)"));
    if (!args.get("--backend")) return fail(Error::invalid("beam-case needs --backend vulkan|gl"));
    if (auto b = gpu::parse_backend(*args.get("--backend")); !b) return fail(b.error());
    auto spec = load_beam_case(args.positional[0]);
    if (!spec) return fail(spec.error());
    auto device = make_device(args);
    if (!device) return fail(device.error());
    auto result = run_beam_case(**device, to_case(*spec));
    if (!result) return fail(result.error());

    nlohmann::json modes = nlohmann::json::object();
    for (uint32_t m : spec->modes)
        if (const BeamModeResult* r = result->find(m)) modes[bound_mode_name(m)] = mode_json(*result, *r);
    if (args.has("--json")) {
        std::cout << nlohmann::json{{"modes", modes}}.dump() << "\n";
    } else {
        std::printf("%-6s %12s %12s %10s %9s\n", "mode", "covered_px", "bounding_px", "missed_px", "overdraw");
        for (const auto& [name, m] : modes.items())
            std::printf("%-6s %12llu %12llu %10llu %9.3f\n", name.c_str(), m["covered_px"].get<unsigned long long>(),
                        m["bounding_px"].get<unsigned long long>(), m["missed_px"].get<unsigned long long>(),
                        m["overdraw"].get<double>());
    }
    return kExitOk;
}

int cmd_overdraw(const std::vector<std::string>& argv) {
    auto parsed =
        parse_args(argv, {"--backend", "--sweep", "--plot", "--resolution"}, {"--help", "--json", "--validation"});
    if (!parsed) return fail(parsed.error());
    const Args& args = *parsed;
    if (args.has("--help")) {
        std::cout << kOverdrawHelp;
        return kExitOk;
    }
    if (!args.positional.empty()) return fail(Error::invalid("overdraw takes no file (see --help)"));
    const std::string sweep = args.get("--sweep").value_or("");
    if (sweep != "size" && sweep != "distance" && sweep != "bump")
        return fail(Error::invalid("overdraw needs --sweep size|distance|bump"));
    if (!args.get("--backend")) return fail(Error::invalid("overdraw needs --backend vulkan|gl"));
    if (auto b = gpu::parse_backend(*args.get("--backend")); !b) return fail(b.error());
    auto resolution = args.get_int("--resolution", 1024, 64, 2048);
    if (!resolution) return fail(resolution.error());
    auto device = make_device(args);
    if (!device) return fail(device.error());

    const bool bump = sweep == "bump";
    std::vector<float> xs;
    if (bump) {
        xs = {0.0f, 5.0f, 10.0f, 20.0f, 30.0f, 45.0f, 60.0f};
    } else {
        for (float x = sweep == "size" ? 10.0f : 5.0f; x <= (sweep == "size" ? 60.0f : 50.0f) + 1e-3f;
             x += sweep == "size" ? 5.0f : 4.5f)
            xs.push_back(x);
    }
    struct Series {
        std::string name;
        unsigned param;
        float tilt;
    };
    const std::vector<Series> series = bump ? std::vector<Series>{{"bump", NLBT_BEAM_BUMP, 0.0f}}
                                            : std::vector<Series>{{"C0", NLBT_BEAM_C0, 0.0f},
                                                                  {"S3_2deg", NLBT_BEAM_S3, 2.0f},
                                                                  {"S3_5deg", NLBT_BEAM_S3, 5.0f},
                                                                  {"S3_10deg", NLBT_BEAM_S3, 10.0f},
                                                                  {"S3_20deg", NLBT_BEAM_S3, 20.0f}};
    std::vector<BeamCase> cases;
    for (const Series& s : series)
        for (float x : xs) {
            if (bump) {
                BeamCase c = sweep_case(kDistanceSweepSize, kSizeSweepDistance, s.param, 0.0f, *resolution);
                c.delta_deg = x;
                cases.push_back(c);
            } else {
                cases.push_back(sweep == "size" ? sweep_case(x, kSizeSweepDistance, s.param, s.tilt, *resolution)
                                                : sweep_case(kDistanceSweepSize, x, s.param, s.tilt, *resolution));
            }
        }
    auto results = run_beam_cases(**device, cases);
    if (!results) return fail(results.error());

    nlohmann::json out;
    out["sweep"] = sweep;
    out["unit"] =
        bump ? "delta, the largest deviation of a perturbed ray from the C0 ray, in degrees; triangle edge 10 at "
               "distance 50"
        : sweep == "size" ? "triangle edge, in units where the base triangle's edge is 10; at distance 50"
                          : "distance above the base, in units where the base triangle's edge is 10; triangle edge 10";
    out["param"] = bump ? "bump" : "C0";
    out["resolution"] = *resolution;
    out["series"] = nlohmann::json::object();
    PlotSpec plot;
    plot.title = "OVERDRAW, " +
                 std::string(bump              ? "BUMP"
                             : sweep == "size" ? "SIZE"
                                               : "DISTANCE") +
                 " SWEEP (" + args.get("--backend").value() + ")";
    plot.x_label = bump ? "DELTA (DEGREES)" : sweep == "size" ? "TRIANGLE SIZE" : "DISTANCE";
    plot.y_label = "OVERDRAW";
    const uint8_t colors[3][3] = {{200, 40, 40}, {40, 90, 200}, {30, 150, 60}};
    for (size_t si = 0; si < series.size(); ++si) {
        nlohmann::json points = nlohmann::json::array();
        PlotSeries lines[3];
        for (size_t xi = 0; xi < xs.size(); ++xi) {
            const BeamCaseResult& r = (*results)[si * xs.size() + xi];
            nlohmann::json p;
            p["x"] = xs[xi];
            p["covered_px"] = r.covered_px;
            int k = 0;
            for (unsigned m : {NLBT_BOUND_PAPER, NLBT_BOUND_HOU, NLBT_BOUND_TIGHT}) {
                const BeamModeResult* mr = r.find(m);
                p[bound_mode_name(m)] = {{"overdraw", mr ? mr->overdraw : 0.0}, {"missed_px", mr ? mr->missed_px : 0}};
                lines[k].x.push_back(xs[xi]);
                lines[k].y.push_back(mr ? mr->overdraw : 0.0);
                ++k;
            }
            points.push_back(p);
        }
        if (si == 0)
            out["points"] = points;
        else
            out["series"][series[si].name] = points;
        if (si == 0 || series[si].name == "S3_10deg") {
            const char* names[3] = {"PAPER", "HOU", "TIGHT"};
            for (int k = 0; k < 3; ++k) {
                lines[k].name = std::string(names[k]) + (bump ? " BUMP" : si == 0 ? " C0" : " S3 10");
                std::copy(colors[k], colors[k] + 3, lines[k].rgb);
                lines[k].dashed = si != 0;
                plot.series.push_back(lines[k]);
            }
        }
    }
    if (!bump) out["series"]["S3"] = out["series"]["S3_10deg"];
    if (auto path = args.get("--plot")) {
        if (auto st = write_png(*path, draw_plot(plot)); !st) return fail(st.error());
    }
    std::cout << out.dump(args.has("--json") ? -1 : 2) << "\n";
    return kExitOk;
}

}  // namespace nlbt::cli
