// Scene files (interfaces.md, "Scene"): bounds, the character's start, named locations and
// obstacles on the ground plane (x, z), in meters. Every malformed field is an s2m::error naming
// the JSON pointer (`scene.json: /obstacles/2/radius: must be a positive number`); a JSON syntax
// error names the line. Unknown fields are ignored; an unknown `shape` is an error.
//
// Extensions (optional): "units" may be "meters" (the default), "centimeters" or "millimeters"
// (converted to meters here); an obstacle may have a "name".
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/io/detail/json.hpp>
#include <s2m/io/file.hpp>
#include <s2m/path/world.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

struct scene_location {
    std::string name;
    std::vector<std::string> aliases;
    path::vec2 position;
};

struct scene_obstacle {
    enum class shape_kind { box, circle };
    shape_kind shape = shape_kind::box;
    std::string name;
    path::vec2 center;
    path::vec2 size;       ///< box: full extent along its own x and z axes
    double yaw_deg = 0.0;  ///< box
    double radius = 0.0;   ///< circle

    path::obstacle to_path() const {
        if (shape == shape_kind::circle) return path::obstacle::disc(center, radius);
        return path::obstacle::box(center, size, yaw_deg * (path::pi / 180.0));
    }
};

struct scene {
    std::string name;
    std::optional<path::aabb> bounds;  ///< walls; none: open ground
    path::vec2 start_position{0.0, 0.0};
    path::vec2 start_facing{0.0, 1.0};  ///< unit length
    std::vector<scene_location> locations;
    std::vector<scene_obstacle> obstacles;

    /// The location with this name or alias (ASCII case and surrounding spaces ignored), or null.
    const scene_location* find_location(std::string_view name_or_alias) const;

    /// The path finder's world: the bounds as walls, every obstacle.
    path::world to_world() const {
        path::world w;
        w.bounds = bounds;
        for (const auto& o : obstacles) w.obstacles.push_back(o.to_path());
        return w;
    }
};

namespace detail::scene_json {

/// Lower-case ASCII with surrounding white space removed and inner runs of it made one space.
inline std::string normalize_name(std::string_view s) {
    std::string out;
    bool space = false;
    for (char c : s) {
        if (std::isspace(static_cast<unsigned char>(c))) {
            space = !out.empty();
            continue;
        }
        if (space) out += ' ';
        space = false;
        out += char(std::tolower(static_cast<unsigned char>(c)));
    }
    return out;
}

}  // namespace detail::scene_json

/// Parses and validates a scene; `file` names it in errors.
inline scene parse_scene(std::string_view text, std::string_view file = "scene.json") {
    using nlohmann::json;
    const json j = detail::parse_json(text, file);
    detail::json_reader r{file};
    r.object(j, "");
    scene s;
    if (const auto* u = r.member(j, "units")) {
        const std::string units = r.string(*u, "/units");
        if (units == "meters" || units == "m") r.scale = 1.0;
        else if (units == "centimeters" || units == "cm") r.scale = 0.01;
        else if (units == "millimeters" || units == "mm") r.scale = 0.001;
        else r.fail("/units", "unknown unit '" + units + "' (expected meters, centimeters or millimeters)");
    }
    if (const auto* n = r.member(j, "name")) s.name = r.string(*n, "/name");

    if (const auto* b = r.member(j, "bounds")) {
        r.object(*b, "/bounds");
        const path::vec2 lo = r.point(r.required(*b, "/bounds", "min"), "/bounds/min");
        const path::vec2 hi = r.point(r.required(*b, "/bounds", "max"), "/bounds/max");
        if (!(hi.x > lo.x && hi.z > lo.z)) r.fail("/bounds/max", "must be greater than /bounds/min in x and in z");
        s.bounds = path::aabb{lo, hi};
    }
    auto check_inside = [&](path::vec2 p, const std::string& ptr) {
        if (s.bounds && !s.bounds->contains(p)) r.fail(ptr, "lies outside the bounds");
    };

    if (const auto* st = r.member(j, "start")) {
        r.object(*st, "/start");
        if (const auto* p = r.member(*st, "position")) {
            s.start_position = r.point(*p, "/start/position");
            check_inside(s.start_position, "/start/position");
        }
        if (const auto* f = r.member(*st, "facing")) {
            const path::vec2 d = r.pair(*f, "/start/facing");
            if (path::norm(d) == 0.0) r.fail("/start/facing", "must not be zero");
            s.start_facing = path::normalized(d);
        }
    }

    if (const auto* locs = r.member(j, "locations")) {
        if (!locs->is_array()) r.fail("/locations", "must be an array");
        std::vector<std::pair<std::string, std::string>> seen;  // normalized name, its pointer
        auto claim = [&](const std::string& name, const std::string& ptr) {
            const std::string key = detail::scene_json::normalize_name(name);
            if (key.empty()) r.fail(ptr, "must not be empty");
            for (const auto& [k, where] : seen)
                if (k == key) r.fail(ptr, "'" + name + "' is already used at " + where);
            seen.emplace_back(key, ptr);
        };
        for (std::size_t i = 0; i < locs->size(); ++i) {
            const std::string ptr = "/locations/" + std::to_string(i);
            const json& l = r.object((*locs)[i], ptr);
            scene_location loc;
            loc.name = r.string(r.required(l, ptr, "name"), ptr + "/name");
            claim(loc.name, ptr + "/name");
            if (const auto* a = r.member(l, "aliases")) {
                if (!a->is_array()) r.fail(ptr + "/aliases", "must be an array of strings");
                for (std::size_t k = 0; k < a->size(); ++k) {
                    const std::string ap = ptr + "/aliases/" + std::to_string(k);
                    loc.aliases.push_back(r.string((*a)[k], ap));
                    claim(loc.aliases.back(), ap);
                }
            }
            loc.position = r.point(r.required(l, ptr, "position"), ptr + "/position");
            check_inside(loc.position, ptr + "/position");
            s.locations.push_back(std::move(loc));
        }
    }

    if (const auto* obs = r.member(j, "obstacles")) {
        if (!obs->is_array()) r.fail("/obstacles", "must be an array");
        for (std::size_t i = 0; i < obs->size(); ++i) {
            const std::string ptr = "/obstacles/" + std::to_string(i);
            const json& o = r.object((*obs)[i], ptr);
            scene_obstacle ob;
            const std::string shape = r.string(r.required(o, ptr, "shape"), ptr + "/shape");
            if (shape == "box") ob.shape = scene_obstacle::shape_kind::box;
            else if (shape == "circle") ob.shape = scene_obstacle::shape_kind::circle;
            else r.fail(ptr + "/shape", "unknown shape '" + shape + "' (expected box or circle)");
            if (const auto* n = r.member(o, "name")) ob.name = r.string(*n, ptr + "/name");
            ob.center = r.point(r.required(o, ptr, "center"), ptr + "/center");
            if (ob.shape == scene_obstacle::shape_kind::box) {
                ob.size = r.extent(r.required(o, ptr, "size"), ptr + "/size");
                if (const auto* y = r.member(o, "yaw_deg")) ob.yaw_deg = r.number(*y, ptr + "/yaw_deg");
            } else {
                ob.radius = r.scale * r.positive(r.required(o, ptr, "radius"), ptr + "/radius");
            }
            s.obstacles.push_back(std::move(ob));
        }
    }
    return s;
}

inline scene read_scene_file(const std::filesystem::path& file) {
    return parse_scene(io::read_file(file), file.string());
}

inline const scene_location* scene::find_location(std::string_view name_or_alias) const {
    const std::string key = detail::scene_json::normalize_name(name_or_alias);
    for (const auto& l : locations) {
        if (detail::scene_json::normalize_name(l.name) == key) return &l;
        for (const auto& a : l.aliases)
            if (detail::scene_json::normalize_name(a) == key) return &l;
    }
    return nullptr;
}

/// The built-in default scene: a copy of data/default_scene.json (a test keeps the two equal), so
/// that the program and the WebAssembly module need no data files.
inline constexpr std::string_view default_scene_json = R"json({
  "name": "residential quarter",
  "description": "The default scene, after Figure 1 of Story-to-Motion: a quiet residential quarter with modest buildings, trees and a food cart, plus a few more places a story might name. Meters on the ground plane; +z is north, the way the character starts facing.",
  "units": "meters",
  "bounds": {"min": [-25, -25], "max": [25, 25]},
  "start": {"position": [0, 0], "facing": [0, 1]},
  "locations": [
    {"name": "modest buildings", "aliases": ["buildings", "houses", "homes"], "position": [-3, 10.5]},
    {"name": "trees", "aliases": ["tree", "grove"], "position": [12.7, 3.9]},
    {"name": "food cart", "aliases": ["hot dog stand", "hot dog cart", "cart"], "position": [10, -4]},
    {"name": "fountain", "position": [-9, -4.8]},
    {"name": "bench", "aliases": ["park bench"], "position": [-1.5, -8.2]},
    {"name": "lake", "aliases": ["pond", "shore"], "position": [-4, -16.8]},
    {"name": "dock", "aliases": ["end of the dock", "pier", "jetty"], "position": [3, -24]},
    {"name": "playground", "aliases": ["swings", "slide"], "position": [-17, 4.8]},
    {"name": "bus stop", "aliases": ["bus shelter"], "position": [21, -8]}
  ],
  "obstacles": [
    {"shape": "box", "center": [-13, 15], "size": [8, 6], "yaw_deg": 0, "name": "building"},
    {"shape": "box", "center": [-3, 15.5], "size": [7, 5], "yaw_deg": 0, "name": "building"},
    {"shape": "box", "center": [6.5, 15], "size": [6, 6], "yaw_deg": 0, "name": "building"},
    {"shape": "box", "center": [17, 14], "size": [7, 5], "yaw_deg": -15, "name": "building"},
    {"shape": "circle", "center": [10.5, 5.5], "radius": 0.6, "name": "tree"},
    {"shape": "circle", "center": [13.5, 6], "radius": 0.7, "name": "tree"},
    {"shape": "circle", "center": [11.5, 2], "radius": 0.5, "name": "tree"},
    {"shape": "circle", "center": [14.5, 2.5], "radius": 0.6, "name": "tree"},
    {"shape": "circle", "center": [16.5, 5], "radius": 0.6, "name": "tree"},
    {"shape": "box", "center": [11, -4], "size": [1.2, 2.4], "yaw_deg": 0, "name": "food cart"},
    {"shape": "circle", "center": [-9, -7], "radius": 2, "name": "fountain"},
    {"shape": "box", "center": [-1.5, -9], "size": [2, 0.6], "yaw_deg": 0, "name": "bench"},
    {"shape": "box", "center": [-4.5, -21.5], "size": [13, 7], "yaw_deg": 0, "name": "lake, west of the dock"},
    {"shape": "box", "center": [9.5, -21.5], "size": [11, 7], "yaw_deg": 0, "name": "lake, east of the dock"},
    {"shape": "box", "center": [-19, 3], "size": [4, 1.2], "yaw_deg": 0, "name": "swing set"},
    {"shape": "box", "center": [-15, 6.5], "size": [1, 3], "yaw_deg": 30, "name": "slide"},
    {"shape": "box", "center": [22.5, -8], "size": [1.5, 4], "yaw_deg": 0, "name": "bus shelter"}
  ]
}
)json";

inline scene default_scene() { return parse_scene(default_scene_json, "default scene"); }

}  // namespace s2m
