// The curve type (arc-length parameterisation, what a timeline samples) and the plane geometry
// the planner's collision tests rest on.
#include "path_checks.hpp"

#include <s2m/path/curve.hpp>
#include <s2m/path/geometry.hpp>
#include <s2m/path/random_world.hpp>
#include <s2m/path/world.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <random>

using namespace s2m;
using path::vec2;

TEST_CASE("curve: position and tangent by arc length over lines and arcs") {
    // (0, 0) east to (2, 0), a quarter turn left around (2, 1), north to (3, 3).
    path::curve c({0, 0});
    c.line_to({2, 0});
    c.arc_to({{2, 1}, 1.0, -path::pi / 2, path::pi / 2});
    c.line_to({3, 3});
    REQUIRE(c.pieces().size() == 3);
    const double quarter = path::pi / 2;
    CHECK(c.length() == doctest::Approx(2 + quarter + 2));
    CHECK(c.start() == vec2{0, 0});
    CHECK(c.end() == vec2{3, 3});

    auto near = [](vec2 a, vec2 b) { return path::distance(a, b) < 1e-12; };
    CHECK(near(c.sample(1).position, {1, 0}));
    CHECK(near(c.sample(1).tangent, {1, 0}));
    CHECK(near(c.sample(2 + quarter / 2).position, vec2{2, 1} + path::unit(-path::pi / 4)));
    CHECK(near(c.sample(2 + quarter / 2).tangent, path::unit(path::pi / 4)));
    CHECK(near(c.sample(2 + quarter + 1).position, {3, 2}));
    CHECK(near(c.sample(2 + quarter + 1).tangent, {0, 1}));
    CHECK(near(c.sample(-5).position, {0, 0}));        // clamped
    CHECK(near(c.sample(100).position, {3, 3}));

    // Unit speed: positions ds apart in s are ds apart in the plane (up to the arc's curvature).
    for (double s = 0; s + 1e-3 <= c.length(); s += 0.01) {
        const auto a = c.sample(s), b = c.sample(s + 1e-3);
        CHECK(path::distance(a.position, b.position) == doctest::Approx(1e-3).epsilon(1e-6));
        CHECK(path::norm(a.tangent) == doctest::Approx(1.0));
    }
    // Tangent-continuous where pieces meet.
    for (std::size_t k = 0; k + 1 < c.pieces().size(); ++k)
        CHECK(near(c.pieces()[k].last_tangent(), c.pieces()[k + 1].first_tangent()));

    // Drawing points: on the curve, piece ends included, at most the spacing apart along arcs.
    const auto pts = c.points(0.05);
    CHECK(pts.front() == vec2{0, 0});
    CHECK(pts.back() == vec2{3, 3});
    CHECK(pts.size() == 2 + std::size_t(std::ceil(quarter / 0.05)) + 1);
    for (std::size_t k = 1; k + 1 < pts.size(); ++k)
        if (pts[k].x > 2 && pts[k].z < 1) CHECK(path::distance(pts[k], {2, 1}) == doctest::Approx(1.0));
}

TEST_CASE("curve: consecutive arcs on one circle merge, tiny pieces are dropped") {
    path::curve c({1, 0});
    c.arc_to({{0, 0}, 1.0, 0, 0.5});
    c.arc_to({{0, 0}, 1.0, 0.5, 0.25});
    c.line_to(c.end() + vec2{1e-12, 0});
    CHECK(c.pieces().size() == 1);
    CHECK(c.length() == doctest::Approx(0.75));
    CHECK(path::distance(c.sample(0.6).position, path::unit(0.6)) < 1e-12);

    const path::curve point({4, 5});
    CHECK(point.length() == 0);
    CHECK(point.sample(1).position == vec2{4, 5});
    CHECK(point.sample(1).tangent == vec2{0, 0});
}

TEST_CASE("geometry: distances between points, segments, arcs and convex polygons") {
    const std::vector<vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const path::convex_view sq{square};
    CHECK(sq.contains({0.5, 0.5}));
    CHECK_FALSE(sq.contains({1.5, 0.5}));
    CHECK(sq.distance_to(vec2{2, 0.5}) == doctest::Approx(1.0));
    CHECK(sq.distance_to(vec2{2, 2}) == doctest::Approx(std::sqrt(2.0)));
    CHECK(sq.distance_to(vec2{-1, 3}, vec2{3, 3}) == doctest::Approx(2.0));
    CHECK(sq.distance_to(vec2{-1, 0.5}, vec2{3, 0.5}) == 0.0);  // crossing
    // A quarter arc of radius 1 around (3, 0.5) facing the square: nearest at (2, 0.5).
    CHECK(sq.distance_to(path::arc{{3, 0.5}, 1.0, path::pi * 0.75, path::pi * 0.5}) == doctest::Approx(1.0));
    // The same circle's arc facing away: nearest at its ends.
    const path::arc away{{3, 0.5}, 1.0, -path::pi / 4, path::pi / 2};
    CHECK(sq.distance_to(away) == doctest::Approx(path::distance({1, 1}, away.last())).epsilon(1e-9));

    // Against brute force on random cases.
    std::mt19937 rng(7);
    for (int k = 0; k < 300; ++k) {
        std::vector<vec2> pts;
        for (int i = 0; i < 6; ++i) pts.push_back({test::uniform(rng, -1, 1), test::uniform(rng, -1, 1)});
        const auto hull = path::convex_hull(pts);
        const path::convex_view poly{hull};
        const path::arc a{{test::uniform(rng, -3, 3), test::uniform(rng, -3, 3)}, test::uniform(rng, 0.1, 2),
                          test::uniform(rng, -4, 4), test::uniform(rng, -6.2, 6.2)};
        const vec2 s0{test::uniform(rng, -3, 3), test::uniform(rng, -3, 3)}, s1{test::uniform(rng, -3, 3), test::uniform(rng, -3, 3)};
        double arc_min = 1e9, seg_min = 1e9;
        for (int i = 0; i <= 4000; ++i) {
            arc_min = std::min(arc_min, poly.distance_to(a.point_at_angle(a.start + a.sweep * i / 4000)));
            seg_min = std::min(seg_min, poly.distance_to(s0 + (i / 4000.0) * (s1 - s0)));
        }
        CAPTURE(k);
        CHECK(poly.distance_to(a) == doctest::Approx(arc_min).epsilon(1e-3).scale(1));
        CHECK(poly.distance_to(a) <= arc_min + 1e-12);
        CHECK(poly.distance_to(s0, s1) == doctest::Approx(seg_min).epsilon(1e-3).scale(1));
        CHECK(path::segment_arc_distance(s0, s1, a) <= path::point_arc_distance(s0, a) + 1e-12);
    }
}

TEST_CASE("geometry: convex hull, boxes in their frame, random worlds are reproducible") {
    const auto h = path::convex_hull({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 0}, {0, 0}});
    REQUIRE(h.size() == 4);  // the collinear (1, 0), the inner (1, 1) and the repeat are gone
    for (std::size_t i = 0; i < h.size(); ++i) CHECK(path::cross(h[(i + 1) % 4] - h[i], h[(i + 2) % 4] - h[i]) > 0);

    const auto box = path::obstacle::box({1, 2}, {4, 2}, path::pi / 2);  // 4 m along z once turned
    CHECK(box.distance_to({1, 3.99}) == 0.0);
    CHECK(box.distance_to({2.5, 2}) == doctest::Approx(0.5));
    CHECK(path::obstacle::disc({0, 0}, 1).distance_to({3, 4}) == doctest::Approx(4.0));

    std::mt19937 a(0), b(0);
    const auto wa = path::random_world(a), wb = path::random_world(b);
    REQUIRE(wa.obstacles.size() == 200);
    for (std::size_t i = 0; i < wa.obstacles.size(); ++i) CHECK(wa.obstacles[i].core == wb.obstacles[i].core);
}
