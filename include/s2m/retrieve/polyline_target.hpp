// A trajectory_target from timed points (a `follow` trajectory file, an evaluation shape): the
// position is interpolated linearly in time and held after the last point; the facing is the
// direction of travel over a window of +-`facing_window` seconds (so a corner turns the character
// before it reaches it), held while the target stands still.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/io/trajectory.hpp>
#include <s2m/retrieve/motion_matcher.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace s2m {

class polyline_target {
public:
    polyline_target(std::vector<timed_point> points, vec2d start_facing = vec2d(0, 1), double facing_window = 0.25)
        : pts_(std::move(points)), window_(facing_window) {
        if (pts_.empty()) throw error("polyline_target", "no points");
        start_facing_ = start_facing.norm() > 0 ? start_facing.normalized() : vec2d(0, 1);
        // The facing of the first moment of travel, for the start and for standing still at first.
        for (double t = 0; t <= pts_.back().t + window_; t += 0.05) {
            const vec2d d = position(t + window_) - position(std::max(0.0, t - window_));
            if (d.norm() > 1e-3) {
                first_facing_ = d.normalized();
                break;
            }
        }
    }

    vec2d position(double t) const {
        if (t <= pts_.front().t) return {pts_.front().x, pts_.front().z};
        if (t >= pts_.back().t) return {pts_.back().x, pts_.back().z};
        const auto it = std::upper_bound(pts_.begin(), pts_.end(), t, [](double v, const timed_point& p) { return v < p.t; });
        const timed_point& b = *it;
        const timed_point& a = *(it - 1);
        const double u = (t - a.t) / (b.t - a.t);
        return {a.x + (b.x - a.x) * u, a.z + (b.z - a.z) * u};
    }

    /// The direction of travel around t; standing still, the direction of the last segment that
    /// moved before t (so a long stop costs one walk back over its points, not over its time).
    vec2d facing(double t) const {
        const vec2d d = position(t + window_) - position(std::max(0.0, t - window_));
        if (d.norm() > 1e-3) return d.normalized();
        const auto after = std::upper_bound(pts_.begin(), pts_.end(), t, [](double v, const timed_point& p) { return v < p.t; });
        for (auto k = std::size_t(std::min(after - pts_.begin(), std::ptrdiff_t(pts_.size()) - 1)); k >= 1; --k) {
            const vec2d seg(pts_[k].x - pts_[k - 1].x, pts_[k].z - pts_[k - 1].z);
            if (seg.norm() > 1e-6) return seg.normalized();
        }
        return first_facing_ ? *first_facing_ : start_facing_;
    }

    target_sample operator()(double t) const { return {position(t), facing(t)}; }

    double duration() const noexcept { return pts_.back().t; }
    /// The average speed over [t, t + span], m/s.
    double speed(double t, double span = 1.0) const { return (position(t + span) - position(t)).norm() / span; }

private:
    std::vector<timed_point> pts_;
    double window_;
    vec2d start_facing_;
    std::optional<vec2d> first_facing_;
};
static_assert(trajectory_target<polyline_target>);

}  // namespace s2m
