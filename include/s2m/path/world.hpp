// What the path finder plans in: optional rectangular walls and convex obstacles.
//
// Every obstacle is a convex core (a point, a segment or a convex polygon) grown by a radius: a disc
// is a point grown by its radius, a box is a rectangle grown by 0. The planner grows each one further
// by the character's radius, which is the exact Minkowski sum with a disc (rounded corners), so one
// representation covers discs, boxes, polygons and capsules.
#pragma once

#include <s2m/path/geometry.hpp>

#include <optional>
#include <vector>

namespace s2m::path {

struct obstacle {
    std::vector<vec2> core;  ///< convex, counter-clockwise (see convex_hull)
    double radius = 0.0;

    static obstacle disc(vec2 center, double r) { return {{center}, r}; }
    /// `size` is the full extent along the box's own axes; a box point (u, v) is at
    /// center + (cos(yaw) u - sin(yaw) v, sin(yaw) u + cos(yaw) v).
    static obstacle box(vec2 center, vec2 size, double yaw_rad) {
        const double hx = 0.5 * size.x, hz = 0.5 * size.z;
        std::vector<vec2> c;
        for (vec2 p : {vec2{-hx, -hz}, vec2{hx, -hz}, vec2{hx, hz}, vec2{-hx, hz}}) c.push_back(center + rotated(p, yaw_rad));
        return {convex_hull(std::move(c)), 0.0};
    }
    /// Any points: their convex hull.
    static obstacle polygon(std::vector<vec2> points, double r = 0.0) { return {convex_hull(std::move(points)), r}; }
    static obstacle capsule(vec2 a, vec2 b, double r) { return {convex_hull({a, b}), r}; }

    /// Distance from p to the obstacle (0 inside).
    double distance_to(vec2 p) const noexcept {
        return std::max(0.0, convex_view{core}.distance_to(p) - radius);
    }
};

struct world {
    /// Walls: the character stays inside this rectangle. None: the plane is open.
    std::optional<aabb> bounds;
    std::vector<obstacle> obstacles;
};

}  // namespace s2m::path
