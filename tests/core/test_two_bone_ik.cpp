#include <s2m/core/two_bone_ik.hpp>

#include <doctest/doctest.h>

using namespace s2m;

namespace {
two_bone_chain<double> leg() {
    // Hip at 1 m, knee slightly forward, ankle under the hip: a bent leg, thigh and shin 0.453 m.
    return {{0, 1, 0}, {0, 0.55, 0.05}, {0, 0.1, 0}, quatd::Identity(), quatd::Identity()};
}
// The end where the rotations put it: the chain's rest shape turned by ra and rb.
vec3d end_by_rotations(const two_bone_chain<double>& rest, const two_bone_chain<double>& solved) {
    const vec3d b = solved.a + solved.ra * (rest.b - rest.a);
    return b + solved.rb * (rest.c - rest.b);
}
}  // namespace

TEST_CASE("two-bone IK reaches a reachable target and keeps the bones' lengths") {
    const auto rest = leg();
    for (const vec3d& target : {vec3d(0.1, 0.2, 0.2), vec3d(0, 0.5, 0.3), vec3d(-0.2, 0.3, -0.1)}) {
        auto ch = rest;
        solve_two_bone_ik(ch, target);
        CHECK((ch.c - target).norm() < 1e-9);
        CHECK((end_by_rotations(rest, ch) - target).norm() < 1e-9);
        CHECK((ch.b - ch.a).norm() == doctest::Approx((rest.b - rest.a).norm()));
        CHECK((ch.c - ch.b).norm() == doctest::Approx((rest.c - rest.b).norm()));
        CHECK(ch.b.z() > 0);  // the knee still bends forward
    }
}

TEST_CASE("two-bone IK stretches toward an unreachable target without flipping") {
    const auto rest = leg();
    auto ch = rest;
    const vec3d target(0.3, -0.5, 0.1);
    solve_two_bone_ik(ch, target);
    const vec3d dir = (target - ch.a).normalized();
    CHECK((ch.c - ch.a).normalized().dot(dir) > 0.9999);
    CHECK((end_by_rotations(rest, ch) - ch.c).norm() < 1e-9);
}
