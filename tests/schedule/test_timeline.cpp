// The timeline S(t): moves at their manner's speed along the shortest path, durations setting (and
// clamped to) the speed, walking filling the way to a non-locomotion action's place, holds keeping
// the arrival facing, unreachable targets, and the sampled trajectory.
#include <s2m/schedule/timeline.hpp>

#include <doctest/doctest.h>

#include <cmath>

using namespace s2m;
using path::vec2;
using schedule::planned_action;

namespace {

planned_action locomotion(std::optional<vec2> target, std::optional<double> duration = {},
                          schedule::move_speed speed = {2.0, 1.2, 3.6}) {
    planned_action a;
    a.text = "run";
    a.locomotion = true;
    a.target = target;
    a.location = target ? "there" : "";
    a.duration = duration;
    a.speed = speed;
    return a;
}

planned_action in_place(std::optional<vec2> target, std::optional<double> duration = {}, double default_seconds = 4.0) {
    planned_action a;
    a.text = "dance";
    a.target = target;
    a.location = target ? "there" : "";
    a.duration = duration;
    a.default_seconds = default_seconds;
    return a;
}

const path::planner& open_ground() {
    static const path::planner p(path::world{}, 0.3);
    return p;
}

}  // namespace

TEST_CASE("a move goes at its manner's typical speed along the path, facing along it") {
    const planned_action acts[] = {locomotion(vec2{0, 10})};
    const auto tl = schedule::plan_timeline(acts, open_ground(), {0, 0}, {0, 1});
    CHECK(tl.warnings().empty());
    CHECK(tl.duration() == doctest::Approx(5.0));   // 10 m at 2 m/s
    const auto mid = tl.at(2.5);
    CHECK(mid.position.z == doctest::Approx(5.0));
    CHECK(mid.position.x == doctest::Approx(0.0));
    CHECK(mid.facing.z == doctest::Approx(1.0));
    CHECK(mid.moving);
    CHECK(mid.speed == doctest::Approx(2.0));
    CHECK(tl.at(99).position.z == doctest::Approx(10.0));   // clamped to the end
    REQUIRE(tl.actions().size() == 1);
    CHECK(tl.actions()[0].path_length == doctest::Approx(10.0));
    CHECK(tl.actions()[0].t_arrive == doctest::Approx(5.0));
}

TEST_CASE("a duration sets the speed, clamped to the manner's range with a warning") {
    {
        const planned_action acts[] = {locomotion(vec2{10, 0}, 4.0)};   // 2.5 m/s: inside [1.2, 3.6]
        const auto tl = schedule::plan_timeline(acts, open_ground(), {0, 0}, {0, 1});
        CHECK(tl.warnings().empty());
        CHECK(tl.duration() == doctest::Approx(4.0));
        CHECK(tl.at(1.0).facing.x == doctest::Approx(1.0));
    }
    {
        const planned_action acts[] = {locomotion(vec2{10, 0}, 60.0)};   // 0.17 m/s: too slow for a run
        const auto tl = schedule::plan_timeline(acts, open_ground(), {0, 0}, {0, 1});
        REQUIRE(tl.warnings().size() == 1);
        CHECK(tl.warnings()[0].find("moving at 1.20 m/s") != std::string::npos);
        CHECK(tl.duration() == doctest::Approx(10.0 / 1.2));
    }
    {
        const planned_action acts[] = {locomotion(vec2{10, 0}, 1.0)};   // 10 m/s: too fast
        const auto tl = schedule::plan_timeline(acts, open_ground(), {0, 0}, {0, 1});
        REQUIRE(tl.warnings().size() == 1);
        CHECK(tl.duration() == doctest::Approx(10.0 / 3.6));
    }
}

TEST_CASE("a non-locomotion action walks to its place, then holds for its duration facing the way it came") {
    schedule::timeline_options o;
    o.walk = {1.0, 0.5, 1.5};
    const planned_action acts[] = {in_place(vec2{6, 0}, 3.0), in_place(std::nullopt)};
    const auto tl = schedule::plan_timeline(acts, open_ground(), {0, 0}, {0, 1}, o);
    CHECK(tl.warnings().empty());
    REQUIRE(tl.actions().size() == 2);
    CHECK(tl.actions()[0].t_arrive == doctest::Approx(6.0));   // 6 m of walking at 1 m/s
    CHECK(tl.actions()[0].t_end == doctest::Approx(9.0));
    CHECK(tl.actions()[1].t_begin == doctest::Approx(9.0));
    CHECK(tl.actions()[1].t_end == doctest::Approx(13.0));     // the default 4 s
    CHECK(tl.duration() == doctest::Approx(13.0));
    const auto walking = tl.at(3.0);
    CHECK(walking.filler);
    CHECK(walking.action == 0);
    const auto dancing = tl.at(7.0);
    CHECK_FALSE(dancing.moving);
    CHECK(dancing.position.x == doctest::Approx(6.0));
    CHECK(dancing.facing.x == doctest::Approx(1.0));
    CHECK(tl.at(10.0).action == 1);
    CHECK(tl.at(10.0).position.x == doctest::Approx(6.0));
}

TEST_CASE("around an obstacle the timeline follows the path finder's curve and keeps the clearance") {
    path::world w;
    w.obstacles.push_back(path::obstacle::disc({0, 5}, 1.0));
    const path::planner p(w, 0.3);
    const planned_action acts[] = {locomotion(vec2{0, 10})};
    const auto tl = schedule::plan_timeline(acts, p, {0, 0}, {0, 1});
    CHECK(tl.actions()[0].path_length > 10.0);
    for (double t = 0; t <= tl.duration(); t += 0.01)
        CHECK(path::distance(tl.at(t).position, {0, 5}) >= 1.3 - 1e-6);
}

TEST_CASE("an unreachable target is a warning and the action plays where the character is") {
    path::world w;
    w.bounds = path::aabb{{-10, -10}, {10, 10}};
    // A closed ring of boxes around (5, 5).
    w.obstacles.push_back(path::obstacle::box({5, 8}, {8, 1}, 0));
    w.obstacles.push_back(path::obstacle::box({5, 2}, {8, 1}, 0));
    w.obstacles.push_back(path::obstacle::box({1.5, 5}, {1, 7}, 0));
    w.obstacles.push_back(path::obstacle::box({8.5, 5}, {1, 7}, 0));
    const path::planner p(w, 0.3);
    const planned_action acts[] = {in_place(vec2{5, 5}, 2.0), locomotion(vec2{5, 5})};
    const auto tl = schedule::plan_timeline(acts, p, {-5, -5}, {0, 1});
    REQUIRE(tl.warnings().size() == 2);
    CHECK(tl.warnings()[0].find("unreachable") != std::string::npos);
    CHECK_FALSE(tl.actions()[0].reached);
    CHECK(tl.at(1.0).position.x == doctest::Approx(-5.0));
    CHECK(tl.duration() == doctest::Approx(2.0 + 3.0));   // the locomotion holds its default time
}

TEST_CASE("locomotion without a target goes straight ahead for its duration") {
    const planned_action acts[] = {locomotion(std::nullopt, 3.0, {1.0, 0.5, 1.5})};
    const auto tl = schedule::plan_timeline(acts, open_ground(), {1, 1}, {1, 0});
    CHECK(tl.duration() == doctest::Approx(3.0));
    CHECK(tl.at(3.0).position.x == doctest::Approx(4.0));
    CHECK(tl.at(3.0).position.z == doctest::Approx(1.0));
}

TEST_CASE("the sampled trajectory has one point per frame, frame i at time i / fps") {
    const planned_action acts[] = {locomotion(vec2{0, 10})};
    const auto tl = schedule::plan_timeline(acts, open_ground(), {0, 0}, {0, 1});
    const auto pts = tl.sampled(30.0);
    CHECK(pts.size() == 150);
    CHECK(pts[0].z == doctest::Approx(0.0));
    CHECK(pts[30].z == doctest::Approx(2.0));
    CHECK(schedule::plan_timeline({}, open_ground(), {0, 0}, {0, 1}).sampled(30).empty());
}
