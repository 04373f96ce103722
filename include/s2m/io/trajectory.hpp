// The trajectory file of `s2m follow` (../shared/spec/interfaces.md, "Trajectory"):
// {"points": [[t, x, z], ...]}: seconds and meters, t increasing. Errors name the file and the JSON
// pointer: `walk.json: /points/3/0: t must increase (3.5 after 4)`.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/io/detail/json.hpp>
#include <s2m/io/file.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

struct timed_point {
    double t = 0, x = 0, z = 0;
};

struct trajectory_file {
    std::vector<timed_point> points;   ///< at least one, t >= 0 and strictly increasing
    double duration() const noexcept { return points.empty() ? 0.0 : points.back().t; }
};

namespace detail {
inline std::string number_text(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}
}  // namespace detail

inline trajectory_file parse_trajectory(std::string_view text, std::string_view file = "trajectory") {
    const nlohmann::json j = detail::parse_json(text, file);
    const detail::json_reader r{file};
    r.object(j, "");
    const auto& pts = r.required(j, "", "points");
    if (!pts.is_array() || pts.empty()) r.fail("/points", "must be a non-empty array of [t, x, z]");
    if (pts.size() > 10'000'000) r.fail("/points", "more than 10 million points");
    trajectory_file out;
    out.points.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const std::string ptr = "/points/" + std::to_string(i);
        const auto& p = pts[i];
        if (!p.is_array() || p.size() != 3) r.fail(ptr, "must be an array of three numbers [t, x, z]");
        timed_point q{r.non_negative(p[0], ptr + "/0"), r.number(p[1], ptr + "/1"), r.number(p[2], ptr + "/2")};
        if (!out.points.empty() && !(q.t > out.points.back().t))
            r.fail(ptr + "/0", "t must increase (" + detail::number_text(q.t) + " after " + detail::number_text(out.points.back().t) + ")");
        out.points.push_back(q);
    }
    return out;
}

inline trajectory_file load_trajectory(const std::filesystem::path& path) {
    return parse_trajectory(io::read_file(path), path.string());
}

}  // namespace s2m
