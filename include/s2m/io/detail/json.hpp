// JSON documents of the io layer (scene, schedule, ...): parsing with the error's line, and a reader
// whose every complaint names the JSON pointer of the bad value (`scene.json: /obstacles/2/radius:
// must be a positive number`).
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/path/geometry.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

namespace s2m::detail {

/// Parses `text`; a syntax error names `file` and the line.
inline nlohmann::json parse_json(std::string_view text, std::string_view file) {
    using nlohmann::json;
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
        const auto line = std::size_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(end), '\n')) + 1;
        std::string what = e.what();
        const auto colon = what.find(": ", what.find("column"));  // drop nlohmann's "[...] at line L, column C: "
        if (colon != std::string::npos) what = what.substr(colon + 2);
        throw error::at_line(file, line, "invalid JSON: " + what);
    } catch (const json::exception& e) {  // e.g. a number too large for a double
        std::string what = e.what();
        if (const auto b = what.find("] "); what.rfind("[json.", 0) == 0 && b != std::string::npos) what = what.substr(b + 2);
        throw error(std::string(file), "invalid JSON: " + what);
    }
}

struct json_reader {
    std::string_view file;
    double scale = 1.0;  // meters per file unit

    [[noreturn]] void fail(const std::string& ptr, std::string what) const {
        throw error::at_pointer(file, ptr, std::move(what));
    }
    const nlohmann::json& object(const nlohmann::json& j, const std::string& ptr) const {
        if (!j.is_object()) fail(ptr, "must be an object");
        return j;
    }
    const nlohmann::json* member(const nlohmann::json& j, const char* key) const {
        const auto it = j.find(key);
        return it == j.end() ? nullptr : &*it;
    }
    const nlohmann::json& required(const nlohmann::json& j, const std::string& ptr, const char* key) const {
        const auto* m = member(j, key);
        if (!m) fail(ptr + "/" + key, "missing");
        return *m;
    }
    double number(const nlohmann::json& j, const std::string& ptr) const {
        if (!j.is_number()) fail(ptr, "must be a number");
        const double v = j.get<double>();
        // Larger values would only overflow the geometry; no scene is a thousand kilometers wide.
        if (!std::isfinite(v) || std::abs(v) > 1e6) fail(ptr, "must be a number between -1e6 and 1e6");
        return v;
    }
    double positive(const nlohmann::json& j, const std::string& ptr) const {
        if (!j.is_number() || !(j.get<double>() > 0)) fail(ptr, "must be a positive number");
        return number(j, ptr);
    }
    double non_negative(const nlohmann::json& j, const std::string& ptr) const {
        if (!j.is_number() || !(j.get<double>() >= 0)) fail(ptr, "must be a number >= 0");
        return number(j, ptr);
    }
    std::string string(const nlohmann::json& j, const std::string& ptr) const {
        if (!j.is_string()) fail(ptr, "must be a string");
        return j.get<std::string>();
    }
    path::vec2 pair(const nlohmann::json& j, const std::string& ptr) const {
        if (!j.is_array() || j.size() != 2) fail(ptr, "must be an array of two numbers [x, z]");
        return {number(j[0], ptr + "/0"), number(j[1], ptr + "/1")};
    }
    path::vec2 point(const nlohmann::json& j, const std::string& ptr) const { return scale * pair(j, ptr); }
    path::vec2 extent(const nlohmann::json& j, const std::string& ptr) const {
        if (!j.is_array() || j.size() != 2) fail(ptr, "must be an array of two positive numbers [x, z]");
        return {scale * positive(j[0], ptr + "/0"), scale * positive(j[1], ptr + "/1")};
    }
};

}  // namespace s2m::detail
