// Scene files: every malformed field is an error naming the JSON pointer (each bad fixture carries
// the error it must give in "_expected_error"), syntax errors name the line, good files read as
// written (box frame, units, defaults), and the default scene fits the default story.
#include "../test_util.hpp"

#include <s2m/io/scene.hpp>
#include <s2m/path/planner.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace s2m;
using path::vec2;

namespace {

std::string error_of(const std::filesystem::path& file) {
    try {
        (void)read_scene_file(file);
    } catch (const s2m::error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST_CASE("every malformed scene fixture is an error naming the JSON pointer") {
    std::size_t checked = 0;
    for (const auto& file : test::files_with_extension(test::fixture("scene/bad"), ".json")) {
        const auto j = nlohmann::json::parse(io::read_file(file), nullptr, false);
        if (j.is_discarded() || !j.is_object() || !j.contains("_expected_error")) continue;  // the syntax cases below
        CAPTURE(file.filename().string());
        CHECK(error_of(file) == file.string() + ": " + j["_expected_error"].get<std::string>());
        ++checked;
    }
    CHECK(checked >= 50);
}

TEST_CASE("JSON syntax errors name the line, and a scene must be an object") {
    const auto bad = test::fixture("scene/bad");
    CHECK(error_of(bad / "syntax_double_comma.json") ==
          (bad / "syntax_double_comma.json").string() +
              ":5: invalid JSON: syntax error while parsing value - unexpected ','; expected '[', '{', or a literal");
    const std::string truncated = error_of(bad / "syntax_truncated.json");
    CHECK(truncated.rfind((bad / "syntax_truncated.json").string() + ":5: invalid JSON: ", 0) == 0);
    CHECK(error_of(bad / "syntax_empty.json").rfind((bad / "syntax_empty.json").string() + ":1: invalid JSON: ", 0) == 0);
    CHECK(error_of(bad / "root_array.json") == (bad / "root_array.json").string() + ": /: must be an object");
    const std::string overflow = error_of(bad / "number_overflow.json");
    CHECK(overflow.rfind((bad / "number_overflow.json").string() + ": invalid JSON: ", 0) == 0);
    CHECK(error_of("/nonexistent/scene.json").rfind("/nonexistent/scene.json: cannot open", 0) == 0);

    try {
        (void)parse_scene(R"({"obstacles": [{"shape": "circle", "center": [0, 0], "radius": -1}]})");
        FAIL("no error");
    } catch (const s2m::error& e) {
        CHECK(e.where() == "scene.json: /obstacles/0/radius");
        CHECK(e.message() == "must be a positive number");
    }
}

TEST_CASE("a good scene reads as written, and unknown fields are ignored") {
    const scene s = read_scene_file(test::fixture("scene/good/yard.json"));
    CHECK(s.name == "test yard");
    REQUIRE(s.bounds);
    CHECK(s.bounds->min == vec2{-10, -10});
    CHECK(s.bounds->max == vec2{10, 10});
    CHECK(s.start_position == vec2{0, 0});
    CHECK(s.start_facing == vec2{0, 1});
    REQUIRE(s.locations.size() == 3);
    CHECK(s.locations[0].name == "shed");
    CHECK(s.locations[0].aliases == std::vector<std::string>{"the shed", "hut"});
    CHECK(s.locations[0].position == vec2{5, 5});
    REQUIRE(s.obstacles.size() == 4);
    CHECK(s.obstacles[0].shape == scene_obstacle::shape_kind::box);
    CHECK(s.obstacles[0].size == vec2{3, 2});
    CHECK(s.obstacles[1].shape == scene_obstacle::shape_kind::circle);
    CHECK(s.obstacles[1].radius == 0.8);
    CHECK(s.obstacles[3].name == "cart");
    CHECK(s.obstacles[3].yaw_deg == 30);

    CHECK(s.find_location("Shed") == &s.locations[0]);
    CHECK(s.find_location("  HUT ") == &s.locations[0]);
    CHECK(s.find_location("the   shed") == &s.locations[0]);
    CHECK(s.find_location("well") == &s.locations[1]);
    CHECK(s.find_location("barn") == nullptr);

    const scene empty = read_scene_file(test::fixture("scene/good/minimal.json"));
    CHECK_FALSE(empty.bounds);
    CHECK(empty.start_position == vec2{0, 0});
    CHECK(empty.start_facing == vec2{0, 1});
    CHECK(empty.locations.empty());
    CHECK(empty.obstacles.empty());
}

TEST_CASE("box frame: size is the full extent, yaw turns (u, v) counter-clockwise, units convert to meters") {
    const scene s = read_scene_file(test::fixture("scene/good/centimeters.json"));
    CHECK(s.bounds->max == vec2{5, 5});
    CHECK(s.start_position == vec2{1, 0});
    CHECK(path::distance(s.start_facing, {0.6, 0.8}) < 1e-12);
    CHECK(s.obstacles[1].radius == doctest::Approx(0.4));

    const path::world w = s.to_world();
    REQUIRE(w.bounds);
    REQUIRE(w.obstacles.size() == 2);
    // Box at (2, 3), 1 x 0.5 m, yaw 90 degrees: its frame's (u, v) is at (2 - v, 3 + u).
    const auto& box = w.obstacles[0];
    for (const vec2 uv : {vec2{0.5, 0.25}, vec2{-0.5, 0.25}, vec2{0.5, -0.25}, vec2{-0.5, -0.25}}) {
        const vec2 corner{2 - uv.z, 3 + uv.x};
        CHECK(box.distance_to(corner) < 1e-12);
        CHECK(box.distance_to(corner + 0.01 * path::normalized(corner - vec2{2, 3})) > 0.005);
    }
    CHECK(box.distance_to({2, 3.49}) == 0.0);  // inside: it is 1 m long along z after the turn
    CHECK(box.distance_to({2.3, 3}) == doctest::Approx(0.05));
    CHECK(w.obstacles[1].distance_to({-1, 1}) == doctest::Approx(0.6));

    // The general formula, at another yaw.
    const scene t = parse_scene(R"({"obstacles": [{"shape": "box", "center": [1, -2], "size": [4, 2], "yaw_deg": 30}]})");
    const double a = 30 * path::pi / 180;
    const path::obstacle o = t.to_world().obstacles[0];
    for (const vec2 uv : {vec2{2, 1}, vec2{-2, 1}, vec2{2, -1}, vec2{-2, -1}}) {
        const vec2 p{1 + std::cos(a) * uv.x - std::sin(a) * uv.z, -2 + std::sin(a) * uv.x + std::cos(a) * uv.z};
        CHECK(o.distance_to(p) < 1e-12);
        CHECK(o.distance_to(p + 0.1 * path::normalized(p - vec2{1, -2})) > 0.05);
    }
}

TEST_CASE("the bounds are walls and a location against an obstacle resolves beside it") {
    const scene s = read_scene_file(test::fixture("scene/good/yard.json"));
    const path::planner p(s.to_world(), 0.3);
    // "gate" stands 0.2 m from the south wall: the path ends 0.3 m from it.
    const auto gate = p.find(s.start_position, s.find_location("gate")->position);
    REQUIRE(gate.found());
    CHECK(path::distance(gate.goal, {0, -9.7}) < 1e-5);
    // "well" is inside the circle at (-5, 5) (radius 0.8): moved out to 1.1 m from its center.
    const auto well = p.find(s.start_position, s.find_location("well")->position);
    REQUIRE(well.found());
    CHECK(path::distance(well.goal, {-5, 5}) == doctest::Approx(1.1).epsilon(1e-5));
}

TEST_CASE("the default scene: the default story's places, all reachable, and equal to data/default_scene.json") {
    const scene s = default_scene();
    const auto file = std::filesystem::path(S2M_FIXTURES_DIR) / ".." / ".." / "data" / "default_scene.json";
    CHECK(nlohmann::json::parse(default_scene_json) == nlohmann::json::parse(io::read_file(file)));
    (void)read_scene_file(file);

    CHECK(s.name == "residential quarter");
    for (const char* name : {"modest buildings", "trees", "food cart", "hot dog stand", "fountain", "bench", "dock",
                             "end of the dock", "playground", "bus stop"}) {
        CAPTURE(name);
        CHECK(s.find_location(name) != nullptr);
    }
    CHECK(s.find_location("hot dog stand") == s.find_location("food cart"));
    CHECK(s.obstacles.size() >= 10);

    const double r = 0.3;
    const path::world w = s.to_world();
    const path::planner p(w, r);
    CHECK(p.is_free(s.start_position));
    double worst = 1e9;
    for (const auto& from : s.locations)
        for (const auto& to : s.locations) {
            CAPTURE(from.name);
            CAPTURE(to.name);
            const auto res = p.find(from.position, to.position);
            REQUIRE(res.found());
            // Every location is free or within a meter of its free point (it stands next to an obstacle).
            CHECK(path::distance(res.goal, to.position) < 1.0);
            for (double d = 0; d < res.path.length(); d += 0.05)
                for (const auto& o : w.obstacles) worst = std::min(worst, o.distance_to(res.path.sample(d).position));
        }
    CHECK(worst >= r - 1e-6);
    // The story's route: start, modest buildings, trees, food cart, back to the buildings.
    double total = 0;
    vec2 at = s.start_position;
    for (const char* name : {"modest buildings", "trees", "food cart", "modest buildings"}) {
        const auto res = p.find(at, s.find_location(name)->position);
        REQUIRE(res.found());
        total += res.path.length();
        at = res.goal;
    }
    CHECK(total > 40);
    CHECK(total < 60);
}
