// How fast, and for how long, the database's clips of each content move: what a timeline needs to
// give a move the speed of its manner ("run" at a running speed the takes actually reach, "walk
// slowly" at the slower part of the walking speeds) and an action without a duration the length of
// a typical take. Measured, not assumed: from the character frame's ground trajectory of every frame.
//
// Speed of a frame: the ground distance the character frame covers over a window of +-0.25 s around
// it, divided by the window's time (a gait cycle's sway averages out; starts and stops still show).
// Per content the quantiles are over the *moving* frames (speed above `moving_speed`), so that a
// walking take's standing start does not pull the walking speeds down.
#pragma once

#include <s2m/db/motion_database.hpp>
#include <s2m/features/kinematics.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace s2m {

struct content_speed {
    std::string content;
    std::size_t clips = 0;
    std::size_t moving_frames = 0;     ///< frames faster than moving_speed
    double moving_fraction = 0.0;      ///< of all the content's frames
    /// Quantiles of the moving frames' speeds, m/s (all 0 when nothing moves).
    double p05 = 0, p25 = 0, median = 0, p75 = 0, p95 = 0;
    double median_clip_seconds = 0.0;  ///< the typical take's length

    /// The speed at quantile q in [0, 1] (piecewise linear through the stored quantiles).
    double at(double q) const noexcept {
        const double qs[] = {0.05, 0.25, 0.5, 0.75, 0.95};
        const double vs[] = {p05, p25, median, p75, p95};
        if (q <= qs[0]) return vs[0];
        for (int i = 1; i < 5; ++i)
            if (q <= qs[i]) return vs[i - 1] + (vs[i] - vs[i - 1]) * (q - qs[i - 1]) / (qs[i] - qs[i - 1]);
        return vs[4];
    }
};

struct content_speed_options {
    double window_seconds = 0.5;   ///< the speed's averaging window, centred
    double moving_speed = 0.3;     ///< m/s: slower frames count as standing
};

/// Per content (sorted by name): speeds and durations of the database's clips.
inline std::vector<content_speed> measure_content_speeds(const motion_database& db,
                                                         content_speed_options options = {}) {
    struct acc {
        std::vector<double> speeds, seconds;
        std::size_t frames = 0;
    };
    std::map<std::string, acc> by;
    clip_kinematics k;
    pose<double> p(db.joint_count());
    for (const auto& c : db.clips) {
        k.compute(db.skel, c.frame_count, c.frame_time, db.root, [&](std::size_t f) {
            db.pose_at(c.first_frame + f, p);
            return pose_view<double>(p);
        });
        acc& a = by[c.labels.content];
        a.seconds.push_back(c.frame_count * c.frame_time);
        a.frames += c.frame_count;
        const auto half = static_cast<std::ptrdiff_t>(std::lround(0.5 * options.window_seconds / c.frame_time));
        const auto n = static_cast<std::ptrdiff_t>(c.frame_count);
        for (std::ptrdiff_t f = 0; f < n; ++f) {
            const std::ptrdiff_t a0 = std::max<std::ptrdiff_t>(0, f - half), a1 = std::min(n - 1, f + half);
            if (a1 <= a0) continue;
            const double dist = (k.frames[std::size_t(a1)].position - k.frames[std::size_t(a0)].position).norm();
            const double v = dist / (double(a1 - a0) * c.frame_time);
            if (v > options.moving_speed) a.speeds.push_back(v);
        }
    }
    auto quantile = [](std::vector<double>& v, double q) {
        if (v.empty()) return 0.0;
        const double pos = q * double(v.size() - 1);
        const auto i = std::size_t(pos);
        const double t = pos - double(i);
        return i + 1 < v.size() ? v[i] * (1 - t) + v[i + 1] * t : v[i];
    };
    std::vector<content_speed> out;
    for (auto& [name, a] : by) {
        std::sort(a.speeds.begin(), a.speeds.end());
        std::sort(a.seconds.begin(), a.seconds.end());
        content_speed s;
        s.content = name;
        s.clips = a.seconds.size();
        s.moving_frames = a.speeds.size();
        s.moving_fraction = a.frames ? double(a.speeds.size()) / double(a.frames) : 0.0;
        s.p05 = quantile(a.speeds, 0.05);
        s.p25 = quantile(a.speeds, 0.25);
        s.median = quantile(a.speeds, 0.5);
        s.p75 = quantile(a.speeds, 0.75);
        s.p95 = quantile(a.speeds, 0.95);
        s.median_clip_seconds = quantile(a.seconds, 0.5);
        out.push_back(std::move(s));
    }
    return out;
}

/// The entry of `content`, or null.
inline const content_speed* find_content(const std::vector<content_speed>& speeds, const std::string& content) {
    for (const auto& s : speeds)
        if (s.content == content) return &s;
    return nullptr;
}

}  // namespace s2m
