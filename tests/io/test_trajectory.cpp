#include <s2m/io/trajectory.hpp>

#include <doctest/doctest.h>

#include <string>

using namespace s2m;

TEST_CASE("trajectory: points are read as [t, x, z]") {
    const auto t = parse_trajectory(R"({"points": [[0, 0, 0], [1.5, 2, -1], [3, 2, 1]], "note": "ignored"})", "t.json");
    REQUIRE(t.points.size() == 3);
    CHECK(t.points[1].t == 1.5);
    CHECK(t.points[1].x == 2);
    CHECK(t.points[1].z == -1);
    CHECK(t.duration() == 3);
}

TEST_CASE("trajectory: bad input names the JSON pointer") {
    const std::pair<const char*, const char*> cases[] = {
        {R"([])", "t.json: /: must be an object"},
        {R"({})", "t.json: /points: missing"},
        {R"({"points": []})", "t.json: /points: must be a non-empty array"},
        {R"({"points": [[0, 1]]})", "t.json: /points/0: must be an array of three numbers"},
        {R"({"points": [[0, 0, 0], [0, 1, 1]]})", "t.json: /points/1/0: t must increase (0 after 0)"},
        {R"({"points": [[-1, 0, 0]]})", "t.json: /points/0/0: must be a number >= 0"},
        {R"({"points": [[0, "a", 0]]})", "t.json: /points/0/1: must be a number"},
        {R"({"points": [[0, 0, 1e9]]})", "t.json: /points/0/2: must be a number between"},
        {R"({"points": [[0, 0, 0],)", "t.json:1: invalid JSON"},
    };
    for (const auto& c : cases) {
        const char* text = c.first;   // not a structured binding: clang 14 cannot capture one in a lambda
        const char* want = c.second;
        CAPTURE(text);
        CHECK_THROWS_WITH_AS(parse_trajectory(text, "t.json"), doctest::Contains(want), s2m::error);
    }
}
