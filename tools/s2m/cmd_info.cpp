// s2m info FILE: a JSON summary of a BVH take (joints, frames, fps). Databases come with the
// database issue (`s2m info --db FILE`).
#include "commands.hpp"

#include <s2m/io/bvh.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>

namespace s2m::cli {

registered add_info(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", "print a JSON summary of a BVH take (joints, frames, fps)");
    struct options {
        std::string file;
        std::string unit;
    };
    auto o = std::make_shared<options>();
    cmd->add_option("file", o->file, "a BVH file")->required();
    add_unit_option(*cmd, o->unit);
    return {cmd, [o]() {
        const std::filesystem::path path(o->file);
        if (path.extension() != ".bvh" && path.extension() != ".BVH")
            throw s2m::error(o->file, "unsupported file type (expected .bvh)");
        bvh::read_options ro;
        ro.meters_per_unit = parse_unit(o->unit);
        const bvh::document d = bvh::read_file(path, ro);
        nlohmann::json j;
        j["file"] = o->file;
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
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }};
}

}  // namespace s2m::cli
