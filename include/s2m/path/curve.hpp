// A planar curve of line segments and circular arcs, parameterised by arc length: what the path
// finder returns and what a timeline samples (position and unit tangent at distance s).
#pragma once

#include <s2m/path/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace s2m::path {

struct curve_sample {
    vec2 position;
    vec2 tangent;  ///< unit direction of travel; (0, 0) on a curve of zero length
};

class curve {
public:
    struct piece {
        bool is_arc = false;
        vec2 a, b;     ///< a line's ends, or an arc's first and last points
        path::arc arc; ///< when is_arc
        double length = 0.0;

        /// Unit direction of travel at the piece's first and last point.
        vec2 first_tangent() const noexcept { return tangent_at(is_arc ? arc.start : 0.0); }
        vec2 last_tangent() const noexcept { return tangent_at(is_arc ? arc.start + arc.sweep : 0.0); }

    private:
        vec2 tangent_at(double angle) const noexcept {
            if (!is_arc) return (b - a) * (1.0 / length);
            return (arc.sweep >= 0.0 ? 1.0 : -1.0) * perp(unit(angle));
        }
    };

    curve() = default;
    explicit curve(vec2 start) : start_(start) {}

    /// Pieces shorter than this are dropped: their direction would be rounding noise.
    static constexpr double min_piece = 1e-9;

    /// Appends a line from the current end to p.
    void line_to(vec2 p) {
        const vec2 e = end();
        const double len = distance(e, p);
        if (len < min_piece) return;
        push({false, e, p, {}, len});
    }
    /// Appends an arc that starts at the current end (the caller keeps it tangent-continuous); one
    /// that continues the last arc around the same circle extends it.
    void arc_to(const path::arc& c) {
        const double len = c.length();
        if (len < min_piece) return;
        if (!pieces_.empty() && pieces_.back().is_arc) {
            piece& p = pieces_.back();
            if (p.arc.center == c.center && p.arc.radius == c.radius && (p.arc.sweep > 0) == (c.sweep > 0)) {
                p.arc.sweep += c.sweep;
                p.b = p.arc.last();
                p.length += len;
                ends_.back() += len;
                return;
            }
        }
        push({true, c.first(), c.last(), c, len});
    }

    vec2 start() const noexcept { return start_; }
    vec2 end() const noexcept { return pieces_.empty() ? start_ : pieces_.back().b; }
    double length() const noexcept { return ends_.empty() ? 0.0 : ends_.back(); }
    const std::vector<piece>& pieces() const noexcept { return pieces_; }

    /// Position and tangent at arc length s, clamped to [0, length()]. O(log pieces).
    curve_sample sample(double s) const noexcept {
        if (pieces_.empty()) return {start_, {}};
        s = std::clamp(s, 0.0, length());
        const auto i = std::size_t(std::lower_bound(ends_.begin(), ends_.end(), s) - ends_.begin());
        const std::size_t k = std::min(i, pieces_.size() - 1);
        const piece& p = pieces_[k];
        const double local = s - (ends_[k] - p.length);
        if (!p.is_arc) {
            const vec2 d = (p.b - p.a) * (1.0 / p.length);
            return {p.a + local * d, d};
        }
        const double dir = p.arc.sweep >= 0.0 ? 1.0 : -1.0;
        const double a = p.arc.start + dir * local / p.arc.radius;
        return {p.arc.point_at_angle(a), dir * perp(unit(a))};
    }

    /// Points on the curve for drawing: every piece's ends, and along arcs at most `spacing` apart.
    std::vector<vec2> points(double spacing = 0.05) const {
        std::vector<vec2> out{start_};
        for (const piece& p : pieces_) {
            if (p.is_arc) {
                const int n = std::max(1, int(std::ceil(p.length / spacing)));
                for (int i = 1; i < n; ++i) out.push_back(p.arc.point_at_angle(p.arc.start + p.arc.sweep * i / n));
            }
            out.push_back(p.b);
        }
        return out;
    }

private:
    void push(const piece& p) {
        pieces_.push_back(p);
        ends_.push_back(length() + p.length);
    }

    vec2 start_;
    std::vector<piece> pieces_;
    std::vector<double> ends_;  // cumulative length at each piece's end
};

}  // namespace s2m::path
