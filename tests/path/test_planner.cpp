// The path finder: shortest paths against analytic optima (one disc: tangent-arc-tangent; one box:
// the grown box with rounded corners), clearance along every returned path, walls, unreachable
// goals, points inside obstacles, and properties on random scenes (taut, symmetric, never longer
// than an independent grid search's path).
#include "path_checks.hpp"

#include <s2m/path/planner.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <queue>
#include <random>

using namespace s2m;
using path::vec2;
using test::scene_shapes;
using test::shape;

namespace {

/// Shortest length from s to g around one disc (center c, radius rho): straight when the segment
/// clears it, else tangent + arc + tangent.
double around_disc(vec2 s, vec2 g, vec2 c, double rho) {
    if (path::point_segment_distance(c, s, g) >= rho) return path::distance(s, g);
    const double l1 = path::distance(s, c), l2 = path::distance(g, c);
    const double phi = std::acos(std::clamp(path::dot(s - c, g - c) / (l1 * l2), -1.0, 1.0));
    const double arc = phi - std::acos(rho / l1) - std::acos(rho / l2);
    return std::sqrt(l1 * l1 - rho * rho) + std::sqrt(l2 * l2 - rho * rho) + rho * arc;
}

/// From p (left of the box, |p.z| < hz) over the top-left corner circle (center (-hx, hz), radius r)
/// to the top of that circle: tangent, then arc.
double to_top_left(vec2 p, double hx, double hz, double r) {
    const vec2 c{-hx, hz};
    const double d = path::distance(p, c);
    const double tangent_angle = path::angle_of(p - c) - std::acos(r / d);  // the upper tangent point
    double a = path::wrap_two_pi(tangent_angle) - path::pi / 2;
    REQUIRE(a >= 0);
    return std::sqrt(d * d - r * r) + r * a;
}

/// Shortest length from s (left) to g (right) around an axis-aligned box of half sizes hx, hz at the
/// origin grown by r: over the top or under the bottom, whichever is shorter.
double around_box(vec2 s, vec2 g, double hx, double hz, double r) {
    auto over = [&](vec2 a, vec2 b) { return to_top_left(a, hx, hz, r) + 2 * hx + to_top_left({-b.x, b.z}, hx, hz, r); };
    return std::min(over(s, g), over({s.x, -s.z}, {g.x, -g.z}));
}

path::query_result find(const scene_shapes& sc, double radius, vec2 a, vec2 b) {
    const path::planner p(sc.world(), radius);
    return p.find(a, b);
}

}  // namespace

TEST_CASE("one disc: tangent, arc, tangent, within 2% of the optimum (and in fact exact)") {
    std::mt19937 rng(1);
    for (int k = 0; k < 50; ++k) {
        const double R = test::uniform(rng, 0.2, 3.0), r = test::uniform(rng, 0.0, 0.6);
        const vec2 c{test::uniform(rng, -2, 2), test::uniform(rng, -2, 2)};
        const vec2 s = c + test::uniform(rng, R + r + 0.1, 10) * path::unit(test::uniform(rng, 0, 6.3));
        const vec2 g = c + test::uniform(rng, R + r + 0.1, 10) * path::unit(test::uniform(rng, 0, 6.3));
        scene_shapes sc;
        sc.shapes.push_back(shape::make_disc(c, R));
        const auto res = find(sc, r, s, g);
        REQUIRE(res.found());
        const double opt = around_disc(s, g, c, R + r);
        CAPTURE(k);
        CHECK(res.path.length() <= opt * 1.02);
        CHECK(res.path.length() == doctest::Approx(opt).epsilon(1e-5));
        CHECK(res.path.start() == s);
        CHECK(res.path.end() == g);
        test::check_clearance(sc, res.path, r);
    }
}

TEST_CASE("one box: the grown box with rounded corners, within 2% of the optimum") {
    std::mt19937 rng(2);
    for (int k = 0; k < 50; ++k) {
        const double hx = test::uniform(rng, 0.3, 2.0), hz = test::uniform(rng, 0.3, 2.0);
        const double r = test::uniform(rng, 0.05, 0.6);
        const vec2 s{-hx - r - test::uniform(rng, 0.5, 6), test::uniform(rng, -0.95, 0.95) * hz};
        const vec2 g{hx + r + test::uniform(rng, 0.5, 6), test::uniform(rng, -0.95, 0.95) * hz};
        const double opt = around_box(s, g, hx, hz, r);
        // The same configuration moved and turned: the box's yaw and both points.
        const double yaw = test::uniform(rng, -3.2, 3.2);
        const vec2 at{test::uniform(rng, -5, 5), test::uniform(rng, -5, 5)};
        scene_shapes sc;
        sc.shapes.push_back(shape::make_box(at, {2 * hx, 2 * hz}, yaw));
        const auto res = find(sc, r, at + path::rotated(s, yaw), at + path::rotated(g, yaw));
        REQUIRE(res.found());
        CAPTURE(k);
        CHECK(res.path.length() <= opt * 1.02);
        CHECK(res.path.length() == doctest::Approx(opt).epsilon(1e-5));
        test::check_clearance(sc, res.path, r);
    }
}

TEST_CASE("walls: the path stays the radius inside the bounds") {
    scene_shapes sc;
    sc.bounds = path::aabb{{-5, -1}, {5, 1}};
    sc.shapes.push_back(shape::make_box({0, -0.6}, {1, 1.2}, 0));  // leaves a 1 m gap above it
    const auto res = find(sc, 0.3, {-4, 0}, {4, 0});
    REQUIRE(res.found());
    test::check_clearance(sc, res.path, 0.3);
    // Up to z = 0.3 (the box's top 0 grown by 0.3) and along it: two ramps, the flat top and corner arcs.
    CHECK(res.path.length() > 8.0);
    CHECK(res.path.length() < 8.3);
    for (const auto& p : res.path.points()) CHECK(p.z <= 0.7 + 1e-9);

    // The 1 m gap is narrower than this character: unreachable.
    const auto blocked = find(sc, 0.55, {-4, 0}, {4, 0});
    CHECK(blocked.status == path::status::unreachable);
}

TEST_CASE("unreachable goals: enclosed, behind a wall of obstacles, or through a gap too narrow") {
    SUBCASE("a ring of discs around the goal") {
        scene_shapes sc;
        for (int k = 0; k < 12; ++k) sc.shapes.push_back(shape::make_disc(3.0 * path::unit(k * path::pi / 6), 0.9));
        CHECK(find(sc, 0.3, {-8, 1}, {0, 0}).status == path::status::unreachable);
        CHECK(find(sc, 0.3, {0, 0.5}, {0, 0}).found());  // inside the ring, both
    }
    SUBCASE("a row of boxes from wall to wall") {
        scene_shapes sc;
        sc.bounds = path::aabb{{-10, -10}, {10, 10}};
        for (int k = 0; k < 5; ++k) sc.shapes.push_back(shape::make_box({-8.0 + 4 * k, 0}, {4.0, 1.0}, 0));
        CHECK(find(sc, 0.3, {0, -5}, {0, 5}).status == path::status::unreachable);
        CHECK(find(sc, 0.3, {-5, 5}, {5, 5}).found());
    }
    SUBCASE("a gap: 0.5 m between two boxes") {
        scene_shapes sc;
        sc.bounds = path::aabb{{-10, -10}, {10, 10}};
        sc.shapes.push_back(shape::make_box({-5.25, 0}, {10, 1}, 0));
        sc.shapes.push_back(shape::make_box({5.25, 0}, {10, 1}, 0));
        CHECK(find(sc, 0.3, {0, -5}, {0, 5}).status == path::status::unreachable);
        const auto thin = find(sc, 0.2, {0, -5}, {0, 5});
        REQUIRE(thin.found());
        CHECK(thin.path.length() == doctest::Approx(10.0).epsilon(1e-6));
        test::check_clearance(sc, thin.path, 0.2);
    }
}

TEST_CASE("inside or against an obstacle: the nearest free point") {
    scene_shapes sc;
    sc.bounds = path::aabb{{-10, -10}, {10, 10}};
    sc.shapes.push_back(shape::make_disc({0, 0}, 1.0));
    sc.shapes.push_back(shape::make_box({5, 0}, {2, 4}, 0));
    sc.shapes.push_back(shape::make_disc({-5, 0}, 1.0));
    sc.shapes.push_back(shape::make_disc({-5, 1.5}, 1.0));  // overlaps the one below
    const double r = 0.3;
    const path::planner p(sc.world(), r);

    SUBCASE("inside a disc: out along the radius") {
        const auto res = p.find({-8, 0}, {0.2, 0.1});
        REQUIRE(res.found());
        CHECK(res.goal_moved());
        const vec2 want = 1.3 * path::normalized(vec2{0.2, 0.1});
        CHECK(path::distance(res.goal, want) < 1e-5);
        test::check_clearance(sc, res.path, r);
    }
    SUBCASE("inside a box: out through the nearest face") {
        const auto res = p.find({5.8, 1.0}, {0, 5});
        REQUIRE(res.found());
        CHECK(res.start_moved());
        CHECK(path::distance(res.start, {6.3, 1.0}) < 1e-5);
        test::check_clearance(sc, res.path, r);
    }
    SUBCASE("against a box (closer than the radius): moved the rest of the way") {
        const auto res = p.find({6.1, -1.0}, {0, 5});
        REQUIRE(res.found());
        CHECK(path::distance(res.start, {6.3, -1.0}) < 1e-5);
    }
    SUBCASE("in the overlap of two discs: the nearest point free of both") {
        const auto res = p.find({-5.6, 0.75}, {0, 5});
        REQUIRE(res.found());
        // The grown circles (radius 1.3 around (-5, 0) and (-5, 1.5)) cross at z = 0.75.
        const vec2 want{-5 - std::sqrt(1.3 * 1.3 - 0.75 * 0.75), 0.75};
        CHECK(path::distance(res.start, want) < 1e-5);
        test::check_clearance(sc, res.path, r);
    }
    SUBCASE("outside the walls: into the bounds") {
        const auto res = p.find({-12, 3}, {0, 5});
        REQUIRE(res.found());
        CHECK(path::distance(res.start, {-9.7, 3}) < 1e-5);
        test::check_clearance(sc, res.path, r);
    }
    SUBCASE("a free point stays where it is") {
        const auto res = p.find({0, 5}, {0, -5});
        REQUIRE(res.found());
        CHECK_FALSE(res.start_moved());
        CHECK_FALSE(res.goal_moved());
        CHECK(p.is_free({0, 5}));
        CHECK_FALSE(p.is_free({0, 1.2}));
        CHECK(p.nearest_free({0, 5}) == vec2{0, 5});
    }
}

TEST_CASE("degenerate queries: start at the goal, no free space, open ground") {
    scene_shapes sc;
    sc.shapes.push_back(shape::make_disc({0, 0}, 1.0));
    const auto same = find(sc, 0.3, {3, 3}, {3, 3});
    REQUIRE(same.found());
    CHECK(same.path.length() == 0.0);
    CHECK(same.path.sample(0).position == vec2{3, 3});
    CHECK(same.path.points().size() == 1);

    const auto open = find(sc, 0.3, {3, 3}, {5, 1});
    REQUIRE(open.found());
    CHECK(open.path.length() == doctest::Approx(std::sqrt(8.0)));

    scene_shapes tiny;
    tiny.bounds = path::aabb{{0, 0}, {0.5, 0.5}};
    CHECK(find(tiny, 0.3, {0.1, 0.1}, {0.4, 0.4}).status == path::status::no_free_space);
}

TEST_CASE("convex polygons and capsules are obstacles too") {
    scene_shapes sc;
    sc.shapes.push_back(shape::make_polygon({{-1, -1}, {1.5, 0}, {0, 2}}));
    const auto res = find(sc, 0.25, {-4, 0.3}, {4, 0.6});
    REQUIRE(res.found());
    test::check_clearance(sc, res.path, 0.25);

    path::world w;
    w.obstacles.push_back(path::obstacle::capsule({0, -2}, {0, 2}, 0.5));
    const path::planner p(w, 0.3);
    const auto c = p.find({-3, 0}, {3, 0});
    REQUIRE(c.found());
    // Over an end cap, the disc of radius 0.8 at (0, 2): tangents from both points (at distance
    // sqrt(13) from its center) and the arc between them over the top.
    const double l = std::sqrt(13.0), rho = 0.8;
    const double over_top = 2 * path::pi - 2 * std::atan(1.5);  // the angle (-3, -2) to (3, -2) over the top
    const double opt = 2 * std::sqrt(l * l - rho * rho) + rho * (over_top - 2 * std::acos(rho / l));
    CHECK(c.path.length() == doctest::Approx(opt).epsilon(1e-5));
}

TEST_CASE("random scenes: clear, smooth, taut and the same both ways") {
    for (std::uint32_t seed = 0; seed < 12; ++seed) {
        std::mt19937 rng(seed);
        const auto sc = test::random_shapes(rng, {{-10, -10}, {10, 10}}, 40);
        const double r = test::uniform(rng, 0.1, 0.5);
        const path::planner p(sc.world(), r);
        path::planner::workspace ws;
        for (int q = 0; q < 8; ++q) {
            // Any points, free or not: the planner moves them to free ones.
            const vec2 a{test::uniform(rng, -11, 11), test::uniform(rng, -11, 11)};
            const vec2 b{test::uniform(rng, -11, 11), test::uniform(rng, -11, 11)};
            const auto res = p.find(a, b, ws);
            CAPTURE(seed);
            CAPTURE(q);
            if (!res.found()) {
                CHECK(res.status == path::status::unreachable);
                continue;
            }
            test::check_clearance(sc, res.path, r);
            CHECK(res.path.start() == res.start);
            CHECK(path::distance(res.path.end(), res.goal) < 1e-6);
            CHECK(sc.clearance(res.start) >= r - 1e-6);
            CHECK(sc.clearance(res.goal) >= r - 1e-6);

            // Smooth: the direction is continuous where pieces meet.
            const auto& pieces = res.path.pieces();
            for (std::size_t k = 0; k + 1 < pieces.size(); ++k)
                CHECK(path::distance(pieces[k].last_tangent(), pieces[k + 1].first_tangent()) < 1e-6);

            // Taut: wherever the chord between two points of the path is clear, the path between them
            // is that chord (a shortest path's pieces are shortest paths).
            const double len = res.path.length();
            for (int k = 0; k < 30 && len > 0; ++k) {
                double s0 = test::uniform(rng, 0, len), s1 = test::uniform(rng, 0, len);
                if (s0 > s1) std::swap(s0, s1);
                const vec2 x = res.path.sample(s0).position, y = res.path.sample(s1).position;
                const double chord = path::distance(x, y);
                bool clear = true;
                for (double u = 0; u <= chord && clear; u += 0.01)
                    clear = sc.clearance(x + (u / std::max(chord, 1e-12)) * (y - x)) >= r + 1e-3;
                if (clear) CHECK(s1 - s0 <= chord + 1e-6);
            }

            const auto back = p.find(res.goal, res.start, ws);
            REQUIRE(back.found());
            CHECK(back.path.length() == doctest::Approx(len).epsilon(1e-9));
        }
    }
}

namespace {

/// Shortest path length on a 16-connected grid of cells whose centers keep the radius plus a margin
/// (so every grid move keeps the radius): a path that exists, found without the planner.
double grid_length(const scene_shapes& sc, double r, double h, vec2 a, vec2 b) {
    const path::aabb bb = *sc.bounds;
    const int nx = int((bb.max.x - bb.min.x) / h), nz = int((bb.max.z - bb.min.z) / h);
    auto center = [&](int x, int z) { return vec2{bb.min.x + (x + 0.5) * h, bb.min.z + (z + 0.5) * h}; };
    std::vector<char> free(std::size_t(nx * nz));
    for (int z = 0; z < nz; ++z)
        for (int x = 0; x < nx; ++x) free[std::size_t(z * nx + x)] = sc.clearance(center(x, z)) >= r + 1.2 * h;
    auto cell = [&](vec2 p) { return int((p.z - bb.min.z) / h) * nx + int((p.x - bb.min.x) / h); };
    const int from = cell(a), to = cell(b);
    REQUIRE(free[std::size_t(from)]);
    REQUIRE(free[std::size_t(to)]);
    std::vector<double> dist(free.size(), 1e300);
    using item = std::pair<double, int>;
    std::priority_queue<item, std::vector<item>, std::greater<>> open;
    dist[std::size_t(from)] = 0;
    open.push({0, from});
    const int moves[16][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1},
                              {2, 1}, {2, -1}, {-2, 1}, {-2, -1}, {1, 2}, {1, -2}, {-1, 2}, {-1, -2}};
    while (!open.empty()) {
        const auto [d, c] = open.top();
        open.pop();
        if (d > dist[std::size_t(c)]) continue;
        if (c == to) break;
        const int x = c % nx, z = c / nx;
        for (const auto& m : moves) {
            const int x2 = x + m[0], z2 = z + m[1];
            if (x2 < 0 || z2 < 0 || x2 >= nx || z2 >= nz || !free[std::size_t(z2 * nx + x2)]) continue;
            const double nd = d + h * std::hypot(m[0], m[1]);
            if (nd < dist[std::size_t(z2 * nx + x2)]) {
                dist[std::size_t(z2 * nx + x2)] = nd;
                open.push({nd, z2 * nx + x2});
            }
        }
    }
    const double d = dist[std::size_t(to)];
    if (d >= 1e300) return d;
    return d + path::distance(a, center(from % nx, from / nx)) + path::distance(b, center(to % nx, to / nx));
}

}  // namespace

TEST_CASE("random scenes: never longer than a path found on a fine grid") {
    for (std::uint32_t seed = 100; seed < 108; ++seed) {
        std::mt19937 rng(seed);
        const auto sc = test::random_shapes(rng, {{-4, -4}, {4, 4}}, 7);
        const double r = 0.3, h = 0.04;
        const path::planner p(sc.world(), r);
        for (int q = 0; q < 3; ++q) {
            const vec2 a = test::random_free_point(rng, sc, r + 3 * h), b = test::random_free_point(rng, sc, r + 3 * h);
            const double grid = grid_length(sc, r, h, a, b);
            const auto res = p.find(a, b);
            CAPTURE(seed);
            CAPTURE(q);
            if (grid >= 1e300) continue;  // the grid's margin may close a gap the planner passes
            REQUIRE(res.found());
            CHECK(res.path.length() <= grid + 1e-9);
            // And not by much: a 16-connected grid is within about 3% of the shortest length.
            CHECK(res.path.length() >= grid / 1.06 - 0.2);
        }
    }
}
