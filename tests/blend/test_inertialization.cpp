#include <s2m/blend/inertialization.hpp>

#include <doctest/doctest.h>

#include <vector>

using namespace s2m;

TEST_CASE("inertialisation starts at the shown pose and fades to the new motion") {
    inertializer<double> in(1, 1);
    in.halflife = 0.1;
    const std::vector<quatd> shown{quatd(Eigen::AngleAxisd(0.8, vec3d::UnitY()))};
    const std::vector<quatd> next{quatd::Identity()};
    const std::vector<vec3d> zero3{vec3d::Zero()};
    const std::vector<vec3d> shown_pos{vec3d(0.2, 0, 0)}, next_pos{vec3d::Zero()};
    in.transition(shown, zero3, next, zero3, shown_pos, zero3, next_pos, zero3);

    std::vector<quatd> rot = next;
    std::vector<vec3d> pos = next_pos;
    in.apply(rot, pos);
    CHECK(rot[0].angularDistance(shown[0]) < 1e-9);
    CHECK((pos[0] - shown_pos[0]).norm() < 1e-12);

    double last = 0.8;
    for (int f = 0; f < 30; ++f) {
        in.update(1.0 / 30);
        rot = next;
        pos = next_pos;
        in.apply(rot, pos);
        const double a = rot[0].angularDistance(next[0]);
        CHECK(a <= last + 1e-12);  // a critically damped decay with no initial velocity never overshoots
        last = a;
    }
    CHECK(last < 0.8 * 0.01);            // after 1 s (10 half-lives) almost nothing is left
    CHECK(pos[0].norm() < 0.2 * 0.01);
}

TEST_CASE("quaternion log and exp are inverse") {
    const quatd q(Eigen::AngleAxisd(2.5, vec3d(1, 2, -1).normalized()));
    CHECK(quat_exp<double>(quat_log<double>(q)).angularDistance(q) < 1e-12);
    CHECK(quat_log<double>(quatd::Identity()).norm() < 1e-12);
    // The shorter way round: -q is the same rotation.
    CHECK((quat_log<double>(quatd(-q.coeffs())) - quat_log<double>(q)).norm() < 1e-12);
}
