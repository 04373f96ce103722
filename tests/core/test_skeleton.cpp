#include <s2m/core/skeleton.hpp>

#include <doctest/doctest.h>

using namespace s2m;

TEST_CASE("skeleton: add, find, index_of, same_hierarchy") {
    skeleton s;
    CHECK(s.empty());
    const auto hips = s.add_joint("Hips", -1, vec3d(0, 1, 0));
    const auto spine = s.add_joint("Spine", int(hips), vec3d(0, 0.1, 0));
    CHECK(s.size() == 2);
    CHECK(s.find("Spine") == spine);
    CHECK_FALSE(s.find("Head"));
    CHECK(s.index_of("Hips") == hips);
    CHECK_THROWS_WITH_AS(s.index_of("Head"), "skeleton: no joint named 'Head'", s2m::error);
    CHECK_NOTHROW(s.validate());

    skeleton t = s;
    t.offsets[0] = vec3d(5, 5, 5);
    CHECK(s.same_hierarchy(t));
    t.parents[1] = -1;
    CHECK_FALSE(s.same_hierarchy(t));
}

TEST_CASE("skeleton::validate rejects parents after their children and ragged arrays") {
    skeleton s;
    s.add_joint("A", -1, vec3d::Zero());
    s.add_joint("B", 0, vec3d::Zero());
    s.parents[0] = 1;
    CHECK_THROWS_AS(s.validate(), s2m::error);
    s.parents[0] = -1;
    s.offsets.pop_back();
    CHECK_THROWS_AS(s.validate(), s2m::error);
}
