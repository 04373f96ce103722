#include <s2m/retrieve/polyline_target.hpp>

#include <doctest/doctest.h>

using namespace s2m;

TEST_CASE("polyline target: positions interpolate in time, facing follows travel and holds at stops") {
    // East for 2 s, stop for 100 s, then north for 2 s.
    const polyline_target t({{0, 0, 0}, {2, 2, 0}, {102, 2, 0}, {104, 2, 2}});
    CHECK((t.position(1.0) - vec2d(1, 0)).norm() < 1e-12);
    CHECK((t.position(50.0) - vec2d(2, 0)).norm() < 1e-12);
    CHECK((t.position(200.0) - vec2d(2, 2)).norm() < 1e-12);   // held after the last point
    CHECK((t.facing(1.0) - vec2d(1, 0)).norm() < 1e-9);
    CHECK((t.facing(60.0) - vec2d(1, 0)).norm() < 1e-9);        // standing: the last direction travelled
    CHECK((t.facing(103.0) - vec2d(0, 1)).norm() < 1e-9);
    CHECK((t.facing(500.0) - vec2d(0, 1)).norm() < 1e-9);
    CHECK(t.speed(0.0) == doctest::Approx(1.0));
    // A target that never moves faces the given start facing.
    const polyline_target still({{0, 3, 4}}, vec2d(-1, 0));
    CHECK((still.facing(10.0) - vec2d(-1, 0)).norm() < 1e-12);
}
