// Independent checks for path tests: obstacles described as plain shapes whose distances are
// computed here (not by the planner's geometry), clearance along a curve, seeded random shapes.
#pragma once

#include <s2m/path/planner.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace s2m::test {

using path::vec2;

struct shape {
    enum kind_t { disc, box, polygon } kind = disc;
    vec2 center;
    double radius = 0;        // disc
    vec2 size;                // box: full extent
    double yaw = 0;           // box, radians
    std::vector<vec2> points; // polygon: convex, any order

    static shape make_disc(vec2 c, double r) { return {disc, c, r, {}, 0, {}}; }
    static shape make_box(vec2 c, vec2 s, double yaw) { return {box, c, 0, s, yaw, {}}; }
    static shape make_polygon(std::vector<vec2> p) { return {polygon, {}, 0, {}, 0, std::move(p)}; }

    path::obstacle obstacle() const {
        switch (kind) {
        case disc: return path::obstacle::disc(center, radius);
        case box: return path::obstacle::box(center, size, yaw);
        case polygon: return path::obstacle::polygon(points);
        }
        return {};
    }

    /// Signed distance from p (negative inside), from the shape's own definition.
    double distance(vec2 p) const {
        switch (kind) {
        case disc: return std::hypot(p.x - center.x, p.z - center.z) - radius;
        case box: {
            const vec2 d = p - center;
            const double u = std::cos(yaw) * d.x + std::sin(yaw) * d.z;  // the inverse of the box frame
            const double v = -std::sin(yaw) * d.x + std::cos(yaw) * d.z;
            const double dx = std::abs(u) - 0.5 * size.x, dz = std::abs(v) - 0.5 * size.z;
            return std::hypot(std::max(dx, 0.0), std::max(dz, 0.0)) + std::min(std::max(dx, dz), 0.0);
        }
        case polygon: {  // convex: inside iff on the inner side of every hull edge
            double outside = std::numeric_limits<double>::infinity(), inside = -outside;
            const std::size_t n = points.size();
            vec2 centroid;
            for (vec2 q : points) centroid = centroid + (1.0 / double(n)) * q;
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = 0; j < n; ++j) {
                    if (i == j) continue;
                    const vec2 a = points[i], b = points[j];
                    const vec2 e = b - a;
                    const double len = std::hypot(e.x, e.z);
                    double side = (e.x * (centroid.z - a.z) - e.z * (centroid.x - a.x)) / len;
                    bool hull_edge = true;  // every other point on the centroid's side
                    for (vec2 q : points)
                        if ((e.x * (q.z - a.z) - e.z * (q.x - a.x)) * side < -1e-12) hull_edge = false;
                    if (!hull_edge) continue;
                    const double s = (e.x * (p.z - a.z) - e.z * (p.x - a.x)) / len * (side > 0 ? -1 : 1);
                    inside = std::max(inside, s);  // > 0 outside this edge
                    const double t = std::clamp(((p.x - a.x) * e.x + (p.z - a.z) * e.z) / (len * len), 0.0, 1.0);
                    outside = std::min(outside, std::hypot(p.x - a.x - t * e.x, p.z - a.z - t * e.z));
                }
            return inside > 0 ? outside : inside;
        }
        }
        return 0;
    }
};

struct scene_shapes {
    std::optional<path::aabb> bounds;
    std::vector<shape> shapes;

    path::world world() const {
        path::world w;
        w.bounds = bounds;
        for (const auto& s : shapes) w.obstacles.push_back(s.obstacle());
        return w;
    }
    /// Distance from p to the nearest obstacle or wall (negative inside one).
    double clearance(vec2 p) const {
        double d = std::numeric_limits<double>::infinity();
        for (const auto& s : shapes) d = std::min(d, s.distance(p));
        if (bounds)
            d = std::min({d, p.x - bounds->min.x, bounds->max.x - p.x, p.z - bounds->min.z, bounds->max.z - p.z});
        return d;
    }
};

/// Every 5 cm along the curve (and at its end), the clearance is at least the radius (1e-6 allowed).
inline void check_clearance(const scene_shapes& sc, const path::curve& c, double radius) {
    double worst = std::numeric_limits<double>::infinity();
    double at = 0;
    const double len = c.length();
    for (double s = 0;; s = std::min(s + 0.05, len)) {
        const double d = sc.clearance(c.sample(s).position);
        if (d < worst) worst = d, at = s;
        if (s >= len) break;
    }
    CAPTURE(at);
    CHECK(worst >= radius - 1e-6);
}

/// Uniform in [lo, hi) from a generator's raw 32 bits (the same numbers with every standard library).
inline double uniform(std::mt19937& rng, double lo, double hi) {
    return lo + (hi - lo) * (double(rng()) / 4294967296.0);
}

/// `count` boxes and discs of 0.5 to 2 m, plus (every third scene) a convex polygon.
inline scene_shapes random_shapes(std::mt19937& rng, path::aabb bounds, int count) {
    scene_shapes sc;
    sc.bounds = bounds;
    for (int i = 0; i < count; ++i) {
        const vec2 c{uniform(rng, bounds.min.x, bounds.max.x), uniform(rng, bounds.min.z, bounds.max.z)};
        const double kind = uniform(rng, 0, 3);
        if (kind < 1.4) sc.shapes.push_back(shape::make_disc(c, 0.5 * uniform(rng, 0.5, 2.0)));
        else if (kind < 2.8)
            sc.shapes.push_back(shape::make_box(c, {uniform(rng, 0.5, 2.0), uniform(rng, 0.5, 2.0)}, uniform(rng, 0, 3.2)));
        else {
            std::vector<vec2> p;
            for (int k = 0; k < 5; ++k) p.push_back(c + vec2{uniform(rng, -1, 1), uniform(rng, -1, 1)});
            sc.shapes.push_back(shape::make_polygon(std::move(p)));
        }
    }
    return sc;
}

/// A random point with at least `clear` clearance (there is one: the scenes are sparse enough).
inline vec2 random_free_point(std::mt19937& rng, const scene_shapes& sc, double clear) {
    for (;;) {
        const vec2 p{uniform(rng, sc.bounds->min.x, sc.bounds->max.x), uniform(rng, sc.bounds->min.z, sc.bounds->max.z)};
        if (sc.clearance(p) >= clear) return p;
    }
}

}  // namespace s2m::test
