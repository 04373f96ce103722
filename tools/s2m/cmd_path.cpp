// s2m path [--scene FILE] [--from X,Z] --to X,Z [--radius M] [--spacing M]: the shortest smooth path
// between two points of a scene that keeps the character's radius from every obstacle and wall.
// Prints {"length": m, "points": [[x, z], ...], "from": [x, z], "to": [x, z], "warnings": [...]}:
// points lie on the curve (segment ends, and at most --spacing apart along arcs), length is its arc
// length, from/to are where it starts and ends (the nearest free points when the asked points are
// inside an obstacle or outside the walls, with a warning saying so).
#include "commands.hpp"

#include <s2m/io/scene.hpp>
#include <s2m/path/planner.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace s2m::cli {

namespace {

std::string text(path::vec2 p) {
    char b[64];
    std::snprintf(b, sizeof b, "(%g, %g)", p.x, p.z);
    return b;
}

struct place {
    path::vec2 p;
    std::string label;  // for messages: "(x, z)" or "'name' (x, z)"
};

/// "X,Z" in meters, or the name (or alias) of a scene location.
place parse_point(const std::string& option, const std::string& arg, const scene& sc) {
    const auto comma = arg.find(',');
    path::vec2 p;
    if (comma != std::string::npos && parse_number(std::string_view(arg).substr(0, comma), p.x) &&
        parse_number(std::string_view(arg).substr(comma + 1), p.z))
        return {p, text(p)};
    if (const auto* loc = sc.find_location(arg)) return {loc->position, "'" + loc->name + "' " + text(loc->position)};
    throw s2m::error(option, "expected X,Z (meters) or a location of the scene, found '" + arg + "'");
}

double round6(double v) { return std::round(v * 1e6) / 1e6; }  // micrometers: enough for any drawing
nlohmann::ordered_json xz(path::vec2 p) { return nlohmann::ordered_json::array({round6(p.x), round6(p.z)}); }
}  // namespace

registered add_path(CLI::App& app) {
    auto* cmd = app.add_subcommand("path", "print the shortest smooth obstacle-free path between two points (JSON)");
    struct options {
        std::string scene, from, to, radius = "0.3", spacing = "0.05";
    };
    auto o = std::make_shared<options>();
    cmd->add_option("--scene", o->scene, "scene file (JSON); default: the built-in default scene");
    cmd->add_option("--from", o->from, "start: X,Z in meters, or a location's name; default: the scene's start");
    cmd->add_option("--to", o->to, "goal: X,Z in meters, or a location's name")->required();
    cmd->add_option("--radius", o->radius, "the character's radius in meters, kept from obstacles and walls")
        ->default_val("0.3");
    cmd->add_option("--spacing", o->spacing, "largest distance between printed points along arcs, in meters")
        ->default_val("0.05");
    return {cmd, [o]() {
        double radius = 0, spacing = 0;
        if (!parse_number(o->radius, radius) || radius < 0 || radius > 1e3)
            throw s2m::error("--radius", "expected a number of meters from 0 to 1000, found '" + o->radius + "'");
        if (!parse_number(o->spacing, spacing) || spacing < 1e-3 || spacing > 1e3)
            throw s2m::error("--spacing", "expected a number of meters from 0.001 to 1000, found '" + o->spacing + "'");
        const scene sc = o->scene.empty() ? default_scene() : read_scene_file(o->scene);
        const place from = o->from.empty() ? place{sc.start_position, "the start " + text(sc.start_position)}
                                           : parse_point("--from", o->from, sc);
        const place to = parse_point("--to", o->to, sc);

        const path::planner planner(sc.to_world(), radius);
        const path::query_result r = planner.find(from.p, to.p);
        if (r.status == path::status::no_free_space)
            throw s2m::error(o->scene.empty() ? "default scene" : o->scene,
                             "no free space for a character of radius " + o->radius + " m");
        if (r.status == path::status::unreachable)
            throw s2m::error("--to", "the goal " + to.label + " cannot be reached from " + from.label +
                                         " by a character of radius " + o->radius + " m");
        nlohmann::ordered_json j;  // "length" and "points" first, as the spec shows them
        j["length"] = round6(r.path.length());
        j["points"] = nlohmann::ordered_json::array();
        for (const path::vec2 p : r.path.points(spacing)) j["points"].push_back(xz(p));
        j["from"] = xz(r.start);
        j["to"] = xz(r.goal);
        j["warnings"] = nlohmann::ordered_json::array();
        if (r.start_moved())
            j["warnings"].push_back("--from " + text(r.from) + " is not free: the path starts at the nearest free point " +
                                    text(r.start));
        if (r.goal_moved())
            j["warnings"].push_back("--to " + text(r.to) + " is not free: the path ends at the nearest free point " +
                                    text(r.goal));
        std::printf("%s\n", j.dump().c_str());
        return 0;
    }};
}

}  // namespace s2m::cli
