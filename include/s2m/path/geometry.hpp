// Plane geometry for the path finder: points on the ground plane (x, z), segments, circular arcs,
// and distances between them and convex polygons. Generic: knows nothing of scenes or stories.
//
// Orientation: cross(a, b) = a.x b.z - a.z b.x > 0 means b is counter-clockwise (CCW) of a, the sense
// in which an angle a turns (cos a, sin a) in the (x, z) plane.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace s2m::path {

inline constexpr double pi = 3.141592653589793238462643383279502884;
inline constexpr double two_pi = 2.0 * pi;

struct vec2 {
    double x = 0.0;
    double z = 0.0;
    friend constexpr bool operator==(vec2, vec2) = default;
};

constexpr vec2 operator+(vec2 a, vec2 b) noexcept { return {a.x + b.x, a.z + b.z}; }
constexpr vec2 operator-(vec2 a, vec2 b) noexcept { return {a.x - b.x, a.z - b.z}; }
constexpr vec2 operator-(vec2 a) noexcept { return {-a.x, -a.z}; }
constexpr vec2 operator*(double s, vec2 a) noexcept { return {s * a.x, s * a.z}; }
constexpr vec2 operator*(vec2 a, double s) noexcept { return {s * a.x, s * a.z}; }
constexpr double dot(vec2 a, vec2 b) noexcept { return a.x * b.x + a.z * b.z; }
constexpr double cross(vec2 a, vec2 b) noexcept { return a.x * b.z - a.z * b.x; }
/// `a` turned by +90 degrees (CCW).
constexpr vec2 perp(vec2 a) noexcept { return {-a.z, a.x}; }
constexpr double norm2(vec2 a) noexcept { return dot(a, a); }
inline double norm(vec2 a) noexcept { return std::sqrt(dot(a, a)); }
inline double distance(vec2 a, vec2 b) noexcept { return norm(b - a); }
inline vec2 normalized(vec2 a) noexcept {
    const double n = norm(a);
    return n > 0.0 ? vec2{a.x / n, a.z / n} : vec2{};
}
inline vec2 unit(double angle) noexcept { return {std::cos(angle), std::sin(angle)}; }
inline double angle_of(vec2 a) noexcept { return std::atan2(a.z, a.x); }
/// `a` turned by `angle` radians CCW.
inline vec2 rotated(vec2 a, double angle) noexcept {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * a.x - s * a.z, s * a.x + c * a.z};
}
/// An angle in [0, 2 pi).
inline double wrap_two_pi(double a) noexcept {
    a = std::fmod(a, two_pi);
    if (a < 0.0) a += two_pi;
    return a >= two_pi ? 0.0 : a;
}

struct aabb {
    vec2 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    vec2 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    void add(vec2 p) noexcept {
        min = {std::min(min.x, p.x), std::min(min.z, p.z)};
        max = {std::max(max.x, p.x), std::max(max.z, p.z)};
    }
    void add(const aabb& b) noexcept {
        add(b.min);
        add(b.max);
    }
    bool empty() const noexcept { return !(min.x <= max.x && min.z <= max.z); }
    aabb grown(double d) const noexcept { return {{min.x - d, min.z - d}, {max.x + d, max.z + d}}; }
    bool contains(vec2 p, double tol = 0.0) const noexcept {
        return p.x >= min.x - tol && p.x <= max.x + tol && p.z >= min.z - tol && p.z <= max.z + tol;
    }
    bool overlaps(const aabb& b) const noexcept {
        return min.x <= b.max.x && b.min.x <= max.x && min.z <= b.max.z && b.min.z <= max.z;
    }
};

inline double point_segment_distance(vec2 p, vec2 a, vec2 b) noexcept {
    const vec2 ab = b - a;
    const double len2 = norm2(ab);
    const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return distance(p, a + t * ab);
}

/// Whether closed segments ab and cd share a point.
inline bool segments_intersect(vec2 a, vec2 b, vec2 c, vec2 d) noexcept {
    const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
    const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
    // Touching or collinear cases: an endpoint on the other segment.
    auto on = [](vec2 p, vec2 q, vec2 r, double o) {  // r on pq, given cross(q - p, r - p) == o
        return o == 0.0 && std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.z, q.z) <= r.z &&
               r.z <= std::max(p.z, q.z);
    };
    return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

inline double segment_segment_distance(vec2 a, vec2 b, vec2 c, vec2 d) noexcept {
    if (segments_intersect(a, b, c, d)) return 0.0;
    return std::min(std::min(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                    std::min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)));
}

/// A circular arc: from angle `start` around `center`, sweeping `sweep` radians (> 0: CCW).
struct arc {
    vec2 center;
    double radius = 0.0;
    double start = 0.0;
    double sweep = 0.0;

    vec2 point_at_angle(double a) const noexcept { return center + radius * unit(a); }
    vec2 first() const noexcept { return point_at_angle(start); }
    vec2 last() const noexcept { return point_at_angle(start + sweep); }
    double length() const noexcept { return radius * std::abs(sweep); }
    /// Whether the direction at angle `a` from the center lies within the arc's sweep.
    bool covers(double a) const noexcept {
        const double d = sweep >= 0.0 ? wrap_two_pi(a - start) : wrap_two_pi(start - a);
        return d <= std::abs(sweep) + 1e-12 || d >= two_pi - 1e-12;
    }
    aabb bounds() const noexcept {
        aabb b;
        b.add(first());
        b.add(last());
        for (int k = 0; k < 4; ++k)
            if (covers(k * (pi / 2))) b.add(point_at_angle(k * (pi / 2)));
        return b;
    }
};

inline double point_arc_distance(vec2 p, const arc& c) noexcept {
    const vec2 d = p - c.center;
    const double n = norm(d);
    if (n == 0.0) return c.radius;
    if (c.covers(angle_of(d))) return std::abs(n - c.radius);
    return std::min(distance(p, c.first()), distance(p, c.last()));
}

inline double segment_arc_distance(vec2 a, vec2 b, const arc& c) noexcept {
    double best = std::min(point_arc_distance(a, c), point_arc_distance(b, c));
    best = std::min(best, std::min(point_segment_distance(c.first(), a, b), point_segment_distance(c.last(), a, b)));
    const vec2 ab = b - a;
    const double len2 = norm2(ab);
    if (len2 == 0.0) return best;
    // Interior critical points: the foot of the center on the line, and the line's crossings of the circle.
    const double t = dot(c.center - a, ab) / len2;
    const vec2 foot = a + t * ab;
    const vec2 cf = foot - c.center;
    const double h = norm(cf);
    if (h >= c.radius) {
        if (t >= 0.0 && t <= 1.0 && h > 0.0 && c.covers(angle_of(cf))) best = std::min(best, h - c.radius);
    } else {
        const double half = std::sqrt(c.radius * c.radius - h * h) / std::sqrt(len2);
        for (double u : {t - half, t + half})
            if (u >= 0.0 && u <= 1.0 && c.covers(angle_of(a + u * ab - c.center))) return 0.0;
    }
    return best;
}

/// A convex polygon given counter-clockwise (one vertex: a point; two: a segment).
struct convex_view {
    std::span<const vec2> v;

    bool contains(vec2 p) const noexcept {
        if (v.size() < 3) return false;
        for (std::size_t i = 0, n = v.size(); i < n; ++i)
            if (cross(v[(i + 1) % n] - v[i], p - v[i]) < 0.0) return false;
        return true;
    }
    double distance_to(vec2 p) const noexcept {
        if (v.size() == 1) return distance(p, v[0]);
        if (contains(p)) return 0.0;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0, n = v.size(); i < n; ++i) best = std::min(best, point_segment_distance(p, v[i], v[(i + 1) % n]));
        return best;
    }
    double distance_to(vec2 a, vec2 b) const noexcept {
        if (v.size() == 1) return point_segment_distance(v[0], a, b);
        if (contains(a) || contains(b)) return 0.0;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0, n = v.size(); i < n; ++i) best = std::min(best, segment_segment_distance(a, b, v[i], v[(i + 1) % n]));
        return best;
    }
    double distance_to(const arc& c) const noexcept {
        if (v.size() == 1) return point_arc_distance(v[0], c);
        if (contains(c.first()) || contains(c.last())) return 0.0;
        // With both ends outside, an arc that enters the polygon crosses an edge.
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0, n = v.size(); i < n; ++i) best = std::min(best, segment_arc_distance(v[i], v[(i + 1) % n], c));
        return best;
    }
};

/// The convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
inline std::vector<vec2> convex_hull(std::vector<vec2> p) {
    std::sort(p.begin(), p.end(), [](vec2 a, vec2 b) { return a.x < b.x || (a.x == b.x && a.z < b.z); });
    p.erase(std::unique(p.begin(), p.end()), p.end());
    if (p.size() < 3) return p;
    std::vector<vec2> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
        h[k++] = p[i];
    }
    h.resize(k - 1);
    return h;
}

}  // namespace s2m::path
