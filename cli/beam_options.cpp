// Parsing of the beam renderer's command-line options and the mirror-teapot presets.
#include "beam_options.hpp"

#include "beam_case_file.hpp"
#include "scene/environment_map.hpp"

#include <cstdio>
#include <filesystem>

namespace nlbt::cli {

const std::set<std::string>& beam_option_names() {
    static const std::set<std::string> names = {
        "--param",     "--bounding",   "--bt-triangles",     "--bt-error", "--bt-max",
        "--atlas",     "--max-beams",  "--raster",           "--lod",      "--lod-error",
        "--max-depth", "--bump-split", "--bump-split-error", "--shadows",  "--caustics",
        "--lookup",    "--small-raster"};
    return names;
}

const char* const kBeamOptionsHelp =
    "  --param c0|s3      beam parameterization of curved mirrors (default s3)\n"
    "  --bounding MODE    beam bounding triangles: paper (Table 2), hou (Hou et al. 2006), tight, full\n"
    "                     (default tight, the fastest conservative one)\n"
    "  --bt-triangles N|auto\n"
    "                     BT (beam-tracing) triangles per mirror mesh, at least 1; auto (the default): the\n"
    "                     fewest whose reflection error meets --bt-error, at most --bt-max\n"
    "  --bt-error DEG     auto BT meshes: 95 % of a mirror reflects within DEG degrees of its fine surface's\n"
    "                     mirror direction (default 2)\n"
    "  --bt-max N         auto BT meshes: at most N triangles per mirror mesh (default 2048)\n"
    "  --atlas SIZE       texels of each tree level's square atlas (default 1024); too small for the\n"
    "                     beams is an error that names the size needed\n"
    "  --max-depth N      levels of the beam tree, 1..8: 1 is one bounce, 2 shows a mirror in a mirror (default 2)\n"
    "  --max-beams N      the beam budget per tree level: a level needing more beams is an error (default 16384)\n"
    "  --lookup matched|paper\n"
    "                     how a mirror point reads its beam's picture: where the beam's ray sees what the exact\n"
    "                     reflected or refracted ray sees (default), or at the point's own place on its BT\n"
    "                     triangle, as the paper\n"
    "  --placeholders     mirrors beyond the last level in magenta instead of their base colour (debugging)\n"
    "  --fresnel          refractors also reflect, by Schlick's Fresnel term (two beams per refractor BT\n"
    "                     triangle; the Embree reference alike); default: pure refractors\n"
    "  --shadows on|off   shadows of the first directional light (a 2048-texel shadow map; the Embree reference's\n"
    "                     shadow rays alike); default off\n"
    "  --caustics on|off  light through refractors: beams from the first directional light through them, their\n"
    "                     photons gathered on what lies behind (caustics, shadows cast through the water; the\n"
    "                     Embree reference's photons alike); needs --shadows on; default off\n"
    "  --raster hardware|pair\n"
    "                     how beams are rasterized: fan polygons through the hardware rasterizer (default),\n"
    "                     or the GPU-driven pair pipeline (culling, bounds and small projections in compute)\n"
    "  --small-raster compute|triangles\n"
    "                     software devices' hardware path: pairs whose bound spans a few pixels rasterized in\n"
    "                     compute (default), or each as one triangle through the rasterizer\n"
    "  --lod on|off       geometry LOD per (beam, object) from the object's box projected on the beam (default off,\n"
    "                     as the paper's timings)\n"
    "  --lod-error PX     with --lod on: the largest geometric error of a chosen level, in atlas texels (default 1)\n"
    "  --bump-split on|off\n"
    "                     bump-mapped mirrors: cut beams into sub-beams fitted to the normal map (default on),\n"
    "                     or bound each beam by one perturbation angle over its BT triangle, as the paper (off)\n"
    "  --bump-split-error DEG\n"
    "                     with --bump-split on: the largest perturbation a sub-beam aims for (default 1.75)\n";

Result<Parameterization> parse_parameterization(const std::string& name) {
    if (name == "c0" || name == "C0") return Parameterization::C0;
    if (name == "s3" || name == "S3") return Parameterization::S3;
    return Error::invalid("--param " + name + ": unknown parameterization (expected c0 or s3)");
}

const char* parameterization_name(Parameterization p) {
    switch (p) {
        case Parameterization::C0: return "c0";
        case Parameterization::S3: return "s3";
        case Parameterization::Bump: return "bump";
    }
    return "unknown";
}

Result<BeamOptions> parse_beam_options(const Args& args, const BeamOptions& defaults) {
    BeamOptions o = defaults;
    if (auto p = args.get("--param")) {
        auto param = parse_parameterization(*p);
        if (!param) return param.error();
        o.parameterization = *param;
    }
    if (auto b = args.get("--bounding")) {
        auto mode = parse_bound_mode(*b);
        if (!mode) return Error::invalid("--bounding " + *b + ": " + mode.error().message);
        o.bounding = Bounds(*mode);
    }
    // Wide ranges here; validate() owns the real limits and says why a value cannot work.
    if (args.get("--bt-triangles") == std::optional<std::string>("auto")) {
        o.bt_triangles.reset();
    } else if (args.has("--bt-triangles")) {
        auto bt = args.get_int("--bt-triangles", 0, -1000000000, 1000000000);
        if (!bt) return Error::invalid(bt.error().message + " (or auto)");
        o.bt_triangles = *bt;
    }
    auto bt_error = args.get_double("--bt-error", o.bt_error_degrees, -1e9, 1e9);
    if (!bt_error) return bt_error.error();
    o.bt_error_degrees = float(*bt_error);
    auto bt_max = args.get_int("--bt-max", o.bt_max_triangles, -1000000000, 1000000000);
    if (!bt_max) return bt_max.error();
    o.bt_max_triangles = *bt_max;
    auto atlas = args.get_int("--atlas", o.atlas_size, -1000000000, 1000000000);
    if (!atlas) return atlas.error();
    o.atlas_size = *atlas;
    auto depth = args.get_int("--max-depth", o.max_depth, -1000000000, 1000000000);
    if (!depth) return depth.error();
    o.max_depth = *depth;
    if (args.has("--placeholders")) o.placeholders = true;
    if (args.has("--fresnel")) o.fresnel = true;
    auto max_beams = args.get_int("--max-beams", int(o.max_beams), 1, 1 << 24);
    if (!max_beams) return max_beams.error();
    o.max_beams = size_t(*max_beams);
    if (auto r = args.get("--raster")) {
        if (*r == "hardware") {
            o.raster = BeamOptions::Raster::Hardware;
        } else if (*r == "pair") {
            o.raster = BeamOptions::Raster::PairPipeline;
        } else {
            return Error::invalid("--raster " + *r + ": unknown rasterizer (expected hardware or pair)");
        }
    }
    if (auto r = args.get("--small-raster")) {
        if (*r != "compute" && *r != "triangles")
            return Error::invalid("--small-raster " + *r + ": expected compute or triangles");
        o.compute_small = *r == "compute";
    }
    if (auto l = args.get("--lookup")) {
        if (*l != "matched" && *l != "paper") return Error::invalid("--lookup " + *l + ": expected matched or paper");
        o.ray_matched = *l == "matched";
    }
    if (auto sh = args.get("--shadows")) {
        if (*sh != "on" && *sh != "off") return Error::invalid("--shadows " + *sh + ": expected on or off");
        o.shadows = *sh == "on";
    }
    if (auto c = args.get("--caustics")) {
        if (*c != "on" && *c != "off") return Error::invalid("--caustics " + *c + ": expected on or off");
        o.caustics = *c == "on";
    }
    if (auto l = args.get("--lod")) {
        if (*l != "on" && *l != "off") return Error::invalid("--lod " + *l + ": expected on or off");
        o.lod = *l == "on";
    }
    auto lod_error = args.get_double("--lod-error", o.lod_error_px, -1e30, 1e30);
    if (!lod_error) return lod_error.error();
    o.lod_error_px = float(*lod_error);
    if (args.get("--lod-error") && !o.lod) return Error::invalid("--lod-error: only with --lod on");
    if (auto b = args.get("--bump-split")) {
        if (*b != "on" && *b != "off") return Error::invalid("--bump-split " + *b + ": expected on or off");
        o.bump_split = *b == "on";
    }
    auto split_error = args.get_double("--bump-split-error", o.bump_split_degrees, -1e30, 1e30);
    if (!split_error) return split_error.error();
    o.bump_split_degrees = float(*split_error);
    if (auto st = validate(o); !st) return with_flag_names(st.error());
    return o;
}

const char* const kEnvironmentHelp =
    "  --environment black|sky|FILE\n"
    "                     what rays that leave the scene see, in every renderer: black, a procedural sky, or\n"
    "                     an equirectangular image (.hdr linear; .png, .jpg sRGB; top row the zenith)\n";

Result<EnvironmentChoice> parse_environment(const Args& args, Environment fallback) {
    EnvironmentChoice choice;
    choice.kind = fallback;
    const auto e = args.get("--environment");
    if (!e) return choice;
    if (*e == "black") {
        choice.kind = Environment::Black;
    } else if (*e == "sky") {
        choice.kind = Environment::Sky;
    } else {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(*e, ec))
            return Error::invalid("--environment " + *e + ": no such file (expected black, sky or an image file)");
        auto map = load_environment_map(*e);
        if (!map) return Error::invalid("--environment " + map.error().message);
        choice.kind = Environment::Map;
        choice.map = std::move(map).value();
    }
    return choice;
}

Error with_flag_names(Error error) {
    // BeamOptions' fields as the library's messages name them, and the options that set them here.
    static const std::pair<const char*, const char*> kFlags[] = {
        {"bt_triangles", "--bt-triangles"}, {"bt_error_degrees", "--bt-error"},
        {"bt_max_triangles", "--bt-max"},   {"atlas_size", "--atlas"},
        {"max_beams", "--max-beams"},       {"max_depth", "--max-depth"},
        {"bounding", "--bounding"},         {"lod_error_px", "--lod-error"},
        {"parameterization", "--param"},    {"bump_split_degrees", "--bump-split-error"},
    };
    std::string& m = error.message;
    for (const auto& [field, flag] : kFlags) {
        const std::string f = field;
        // The field opens the message or one of its clauses ("...: max_beams 10: ...").
        for (size_t at = 0; (at = m.find(f, at)) != std::string::npos;) {
            const bool starts = at == 0 || (at >= 2 && m.compare(at - 2, 2, ": ") == 0);
            const size_t end = at + f.size();
            const bool ends = end == m.size() || m[end] == ' ' || m[end] == ':';
            if (starts && ends) {
                m.replace(at, f.size(), flag);
                at += std::string(flag).size();
            } else {
                at = end;
            }
        }
    }
    return error;
}

std::vector<std::string> bt_mesh_notes(const Scene& scene, std::span<const BtMeshInfo> meshes,
                                       const BeamOptions& options) {
    std::vector<std::string> notes;
    const auto degrees = [](float d) {
        char text[32];
        std::snprintf(text, sizeof text, "%.1f", double(d));
        return std::string(text);
    };
    for (const BtMeshInfo& m : meshes) {
        if (!m.chosen || m.bound_met) continue;
        const std::string& name = scene.meshes.at(size_t(m.mesh)).name;
        notes.push_back("mirror mesh '" + name + "' primitive " + std::to_string(m.primitive) + ": " +
                        std::to_string(m.bt_triangles) + " BT triangles (--bt-max " +
                        std::to_string(options.bt_max_triangles) + ") reflect within " + degrees(m.error_degrees) +
                        " degrees, not the " + degrees(options.bt_error_degrees) +
                        " asked (--bt-error); a larger --bt-max follows the surface closer, at more beams");
    }
    return notes;
}

Result<TeapotPreset> teapot_preset(const std::string& scale) {
    TeapotPreset preset;
    if (scale == "small") return preset;
    if (scale == "paper") {
        preset.paper = true;
        preset.width = 1280;
        preset.height = 1024;
        // About half of the BT triangles face the eye: 2000 give the paper's ~940 beams.
        preset.beam.bt_triangles = 2000;
        preset.beam.atlas_size = 2048;
        return preset;
    }
    return Error::invalid("--scale " + scale + ": unknown scale (expected small or paper)");
}

}  // namespace nlbt::cli
