#include <s2m/metrics/quality.hpp>

#include <doctest/doctest.h>

#include <vector>

using namespace s2m;

namespace {
// Five joints: hips, foot L, foot R, toes L, toes R.
constexpr std::size_t J = 5;
const quality_joints joints{0, {1, 2}, {3, 4}};
void put(std::vector<vec3d>& p, std::size_t f, vec3d hips, double foot_y, double toe_y, double toe_dx = 0) {
    p.resize((f + 1) * J);
    p[f * J + 0] = hips;
    p[f * J + 1] = {0, foot_y, 0};
    p[f * J + 2] = {0.2, foot_y, 0};
    p[f * J + 3] = {toe_dx, toe_y, 0.1};
    p[f * J + 4] = {0.2, toe_y, 0.1};
}
}  // namespace

TEST_CASE("quality: trajectory error is the hips' ground distance from the desired path") {
    std::vector<vec3d> p;
    std::vector<vec2d> want;
    for (std::size_t f = 0; f < 4; ++f) {
        put(p, f, {double(f), 0.9, 0.0}, 0.1, 0.04);
        want.push_back({double(f), 0.3});  // 0.3 m off in z; the height does not count
    }
    const auto q = measure_quality<double>(p, J, 1.0 / 30, joints, want);
    CHECK(q.trajectory_error == doctest::Approx(0.3));
    CHECK(q.frames == 4);
}

TEST_CASE("quality: physics error counts floating and penetration of the lowest foot joint") {
    std::vector<vec3d> p;
    put(p, 0, {0, 0.9, 0}, 0.12, 0.08);    // lowest 0.08: floats 0.03
    put(p, 1, {0, 0.9, 0}, 0.12, -0.02);   // penetrates 0.02
    put(p, 2, {0, 0.9, 0}, 0.12, 0.03);    // on the floor
    const auto q = measure_quality<double>(p, J, 1.0 / 30, joints);
    CHECK(q.physics_error == doctest::Approx((0.03 + 0.02 + 0.0) / 3));
}

TEST_CASE("quality: a low toe that moves more than 2.5 cm in a frame slides, averaged over both feet") {
    std::vector<vec3d> p;
    put(p, 0, {0, 0.9, 0}, 0.1, 0.03, 0.0);
    put(p, 1, {0, 0.9, 0}, 0.1, 0.03, 0.03);   // left toe slid 3 cm
    put(p, 2, {0, 0.9, 0}, 0.1, 0.03, 0.045);  // 1.5 cm: not sliding at 30 fps
    const auto q = measure_quality<double>(p, J, 1.0 / 30, joints);
    CHECK(q.foot_skating == doctest::Approx((1.0 / 2 + 0.0) / 2));
    CHECK(q.joint_jump == doctest::Approx(0.03));
    // At 60 fps the threshold halves to 1.25 cm: the 1.5 cm step is then a slide too.
    const auto q60 = measure_quality<double>(p, J, 1.0 / 60, joints);
    CHECK(q60.foot_skating == doctest::Approx((2.0 / 2 + 0.0) / 2));
}
