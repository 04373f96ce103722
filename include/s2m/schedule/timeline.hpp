// The timeline S(t): where the character is, which way it faces and which action it performs at every
// time (the paper's section 3.1). Built from planned actions (text, locomotion or not, target point,
// duration, the speeds of its manner) and a path planner; knows nothing of texts or databases.
//
// Per action, in order:
//   - locomotion with a target ("run to the trees"): move along the shortest path there. With a
//     duration the speed is length / duration, clamped to the manner's [min, max] (a warning says so);
//     without, the manner's typical speed;
//   - locomotion without a target ("walk for ten seconds"): move straight ahead (around what is in the
//     way) for the duration, or the default, at the typical speed;
//   - any other action with a target ("dance at the trees"): walk there first (walking fills that time,
//     as the paper says), then hold in place for the duration (or the default);
//   - any other action without a target: hold in place.
// While moving the character faces along the path; holding, it keeps the facing it arrived with. An
// unreachable target is a warning, and the action plays where the character stands.
#pragma once

#include <s2m/path/planner.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace s2m::schedule {

/// Speeds of a manner of moving, m/s: what the database's clips of it reach.
struct move_speed {
    double typical = 1.0;
    double min = 0.5;
    double max = 1.5;
};

struct planned_action {
    std::string text;                     ///< for messages
    bool locomotion = false;
    std::optional<path::vec2> target;     ///< resolved location; none = where the character is
    std::string location;                 ///< its name, for messages
    std::optional<double> duration;       ///< seconds; none = `default_seconds`
    move_speed speed;                     ///< locomotion: the manner's speeds
    double default_seconds = 3.0;
};

struct timeline_options {
    move_speed walk;                  ///< the walk that brings a non-locomotion action to its place
    double arrive_distance = 0.05;    ///< m: a target nearer than this is reached already
};

/// One stretch of the timeline: a move along a curve, or a hold in place.
struct timeline_span {
    std::size_t action = 0;
    bool moving = false;
    bool filler = false;       ///< the walk to a non-locomotion action's place
    double t0 = 0, t1 = 0;     ///< seconds, [t0, t1)
    double speed = 0;          ///< m/s while moving
    path::curve curve;         ///< moving: the path, arc-length parameterised
    path::vec2 position;       ///< holding: where
    path::vec2 facing{0, 1};   ///< holding: which way
};

/// Per action: when it starts, when it arrives (end of its move or filler walk) and when it ends.
struct timeline_action {
    std::size_t index = 0;
    bool locomotion = false;
    double t_begin = 0, t_arrive = 0, t_end = 0;
    path::vec2 position_begin, position_end;
    std::optional<path::vec2> target;   ///< where it went (the nearest free point to the location)
    double speed = 0;                   ///< the move's speed (locomotion) or the filler walk's
    double path_length = 0;
    bool reached = true;                ///< false when the target was unreachable
};

struct timeline_sample {
    path::vec2 position;
    path::vec2 facing{0, 1};
    std::size_t action = 0;
    bool moving = false;
    bool filler = false;
    double speed = 0;
};

class timeline {
public:
    double duration() const noexcept { return spans_.empty() ? 0.0 : spans_.back().t1; }
    const std::vector<timeline_span>& spans() const noexcept { return spans_; }
    const std::vector<timeline_action>& actions() const noexcept { return actions_; }
    const std::vector<std::string>& warnings() const noexcept { return warnings_; }

    /// S(t), t clamped to [0, duration()].
    timeline_sample at(double t) const noexcept {
        timeline_sample s;
        s.position = start_;
        s.facing = start_facing_;
        if (spans_.empty()) return s;
        t = std::clamp(t, 0.0, duration());
        // The span holding t: the last one starting at or before it (spans tile [0, duration]).
        auto it = std::upper_bound(spans_.begin(), spans_.end(), t,
                                   [](double v, const timeline_span& sp) { return v < sp.t0; });
        const timeline_span& sp = *(it == spans_.begin() ? it : it - 1);
        s.action = sp.action;
        s.moving = sp.moving;
        s.filler = sp.filler;
        if (!sp.moving) {
            s.position = sp.position;
            s.facing = sp.facing;
            return s;
        }
        s.speed = sp.speed;
        const auto c = sp.curve.sample((t - sp.t0) * sp.speed);
        s.position = c.position;
        if (path::norm(c.tangent) > 0) s.facing = c.tangent;
        return s;
    }

    /// The sampled trajectory: one (x, z) per output frame, frame i at time i / fps, for
    /// round(duration * fps) frames (the report's planned_trajectory).
    std::vector<path::vec2> sampled(double fps) const {
        const auto n = static_cast<std::size_t>(std::lround(duration() * fps));
        std::vector<path::vec2> out(n);
        for (std::size_t i = 0; i < n; ++i) out[i] = at(double(i) / fps).position;
        return out;
    }

    path::vec2 start() const noexcept { return start_; }

private:
    friend timeline plan_timeline(std::span<const planned_action>, const path::planner&, path::vec2, path::vec2,
                                  const timeline_options&);
    path::vec2 start_, start_facing_{0, 1};
    std::vector<timeline_span> spans_;
    std::vector<timeline_action> actions_;
    std::vector<std::string> warnings_;
};

namespace detail {
inline std::string fmt(double v, int digits = 2) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}
/// Concatenation by appending (GCC 12 warns falsely, -Wrestrict, on long chains of operator+).
template <class... Parts> std::string cat(const Parts&... parts) {
    std::string out;
    (out.append(parts), ...);
    return out;
}
inline std::string point(path::vec2 p) { return cat("(", fmt(p.x), ", ", fmt(p.z), ")"); }
}  // namespace detail

/// Lays the actions out in time from `start`, facing `facing` (unit), on the planner's scene.
inline timeline plan_timeline(std::span<const planned_action> actions, const path::planner& planner, path::vec2 start,
                              path::vec2 facing, const timeline_options& options = {}) {
    timeline tl;
    tl.start_ = start;
    tl.start_facing_ = path::norm(facing) > 0 ? path::normalized(facing) : path::vec2{0, 1};
    path::planner::workspace ws;
    path::vec2 here = start, face = tl.start_facing_;
    if (const auto free = planner.nearest_free(here); free && *free != here) {
        tl.warnings_.push_back(detail::cat("the start ", detail::point(here),
                                           " is not free: starting at the nearest free point ", detail::point(*free)));
        here = *free;
    }
    double t = 0.0;

    auto name = [&](std::size_t i) {
        const auto& a = actions[i];
        return detail::cat("action ", std::to_string(i), " '", a.text, "'",
                           a.location.empty() ? std::string() : detail::cat(" at '", a.location, "'"));
    };
    auto move = [&](std::size_t i, path::curve&& c, double speed, bool filler) {
        const double len = c.length();
        if (len <= 0.0 || speed <= 0.0) return;
        timeline_span sp;
        sp.action = i;
        sp.moving = true;
        sp.filler = filler;
        sp.t0 = t;
        sp.t1 = t + len / speed;
        sp.speed = speed;
        const auto end = c.sample(len);
        here = end.position;
        if (path::norm(end.tangent) > 0) face = end.tangent;
        sp.curve = std::move(c);
        t = sp.t1;
        tl.spans_.push_back(std::move(sp));
    };
    auto hold = [&](std::size_t i, double seconds) {
        if (seconds <= 0.0) return;
        timeline_span sp;
        sp.action = i;
        sp.t0 = t;
        sp.t1 = t + seconds;
        sp.position = here;
        sp.facing = face;
        t = sp.t1;
        tl.spans_.push_back(std::move(sp));
    };
    /// The path to `goal`, or none (with a warning) when it cannot be reached.
    auto route = [&](std::size_t i, path::vec2 goal) -> std::optional<path::query_result> {
        auto r = planner.find(here, goal, ws);
        if (!r.found()) {
            tl.warnings_.push_back(detail::cat(name(i), ": ", detail::point(goal), " is ", path::to_string(r.status),
                                               " from ", detail::point(here), ": the action plays where the character is"));
            return std::nullopt;
        }
        return r;
    };

    for (std::size_t i = 0; i < actions.size(); ++i) {
        const planned_action& a = actions[i];
        timeline_action info;
        info.index = i;
        info.locomotion = a.locomotion;
        info.t_begin = t;
        info.position_begin = here;
        const double seconds = a.duration.value_or(a.default_seconds);
        if (a.locomotion) {
            const move_speed sp = a.speed;
            std::optional<path::query_result> r;
            if (a.target) {
                r = route(i, *a.target);
            } else {
                // No place to go: straight ahead for the duration, around whatever is in the way.
                r = route(i, here + face * (seconds * sp.typical));
            }
            if (r) {
                info.target = r->goal;
                const double len = r->path.length();
                info.path_length = len;
                double speed = sp.typical;
                if (a.target && a.duration && len > options.arrive_distance) {
                    const double wanted = len / *a.duration;
                    speed = std::clamp(wanted, sp.min, sp.max);
                    if (speed != wanted)
                        tl.warnings_.push_back(detail::cat(
                            name(i), ": ", detail::fmt(len, 1), " m in ", detail::fmt(*a.duration, 1), " s needs ",
                            detail::fmt(wanted), " m/s, outside the ", detail::fmt(sp.min), "-", detail::fmt(sp.max),
                            " m/s of its clips: moving at ", detail::fmt(speed), " m/s (", detail::fmt(len / speed, 1),
                            " s)"));
                }
                info.speed = speed;
                if (len > options.arrive_distance) move(i, std::move(r->path), speed, false);
                else if (a.target) tl.warnings_.push_back(detail::cat(name(i), ": already there, nothing to move"));
            } else {
                info.reached = false;
                hold(i, seconds);
            }
            info.t_arrive = t;
        } else {
            if (a.target) {
                if (auto r = route(i, *a.target)) {
                    info.target = r->goal;
                    info.path_length = r->path.length();
                    info.speed = options.walk.typical;
                    if (r->path.length() > options.arrive_distance)
                        move(i, std::move(r->path), options.walk.typical, true);
                } else {
                    info.reached = false;
                }
            }
            info.t_arrive = t;
            hold(i, seconds);
        }
        info.t_end = t;
        info.position_end = here;
        tl.actions_.push_back(info);
    }
    return tl;
}

}  // namespace s2m::schedule
