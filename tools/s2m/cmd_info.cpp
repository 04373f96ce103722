// s2m info FILE | --db FILE: a JSON summary of a BVH take (joints, frames, fps) or of a motion
// database (clips, frames, fps, contents, styles, features).
#include "commands.hpp"

#include <s2m/db/database_file.hpp>
#include <s2m/io/bvh.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <map>

namespace s2m::cli {

namespace {

nlohmann::json bvh_summary(const std::string& file, const std::string& unit) {
    bvh::read_options ro;
    ro.meters_per_unit = parse_unit(unit);
    const bvh::document d = bvh::read_file(file, ro);
    nlohmann::json j;
    j["file"] = file;
    j["format"] = "bvh";
    j["joints"] = d.skel.size();
    j["joint_names"] = d.skel.names;
    j["frames"] = d.motion.frame_count();
    j["fps"] = d.motion.fps();
    j["frame_time"] = d.motion.frame_time;
    j["duration_s"] = d.motion.duration();
    j["channels"] = d.channel_count();
    j["end_sites"] = std::count_if(d.skel.end_sites.begin(), d.skel.end_sites.end(),
                                   [](const auto& e) { return e.has_value(); });
    j["meters_per_unit"] = d.meters_per_unit;
    j["unit_guessed"] = ro.meters_per_unit == 0.0;
    return j;
}

nlohmann::json database_summary(const std::string& file) {
    const motion_database db = load_database_file(file);
    nlohmann::json j;
    j["file"] = file;
    j["format"] = "s2mdb";
    j["clips"] = db.clips.size();
    j["frames"] = db.frame_count();
    std::map<std::string, std::size_t> contents, styles;
    std::map<double, std::size_t> rates;
    double seconds = 0;
    for (const auto& c : db.clips) {
        ++contents[c.labels.content];
        ++styles[c.labels.style];
        ++rates[c.fps()];
        seconds += c.frame_count * c.frame_time;
    }
    j["fps"] = rates.size() == 1 ? nlohmann::json(rates.begin()->first) : nlohmann::json(nullptr);
    for (const auto& [fps, n] : rates) {
        char key[32];
        std::snprintf(key, sizeof key, "%g", fps);
        j["clips_per_fps"][key] = n;
    }
    j["duration_s"] = seconds;
    j["contents"] = contents;
    j["styles"] = styles;
    j["joints"] = db.joint_count();
    j["joint_names"] = db.skel.names;
    j["feature_dimension"] = db.feature_dimension();
    for (const auto& g : db.layout.groups)
        j["feature_groups"].push_back({{"name", g.name}, {"dimension", g.dimension()}, {"weight", g.weight}});
    j["provenance"] = db.provenance;
    return j;
}

}  // namespace

registered add_info(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", "print a JSON summary of a BVH take or (--db) of a motion database");
    struct options {
        std::string file, db, unit;
    };
    auto o = std::make_shared<options>();
    cmd->add_option("file", o->file, "a BVH file (or a database file)");
    cmd->add_option("--db", o->db, "a motion database file (.s2mdb)");
    add_unit_option(*cmd, o->unit);
    return {cmd, [o]() {
        if (o->file.empty() == o->db.empty()) throw s2m::error("usage", "give one FILE or --db FILE (see 's2m info --help')");
        nlohmann::json j;
        if (!o->db.empty()) {
            j = database_summary(o->db);
        } else {
            const auto ext = std::filesystem::path(o->file).extension();
            if (ext == ".s2mdb") j = database_summary(o->file);
            else if (ext == ".bvh" || ext == ".BVH") j = bvh_summary(o->file, o->unit);
            else throw s2m::error(o->file, "unsupported file type (expected .bvh or .s2mdb)");
        }
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }};
}

}  // namespace s2m::cli
