#include <s2m/blend/inertialization.hpp>

#include <doctest/doctest.h>

#include <algorithm>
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

TEST_CASE("inertialisation toward_offset never lets an offset grow, full keeps the velocity") {
    // A joint 0.5 rad from the new pose and still swinging away from it at 6 rad/s (and 2 rad/s
    // sideways): with the whole velocity offset the output swings on past the shown pose before
    // coming back; toward_offset drops what moves away, so the offset only shrinks.
    const std::vector<quatd> shown{quatd(Eigen::AngleAxisd(0.5, vec3d::UnitY()))};
    const std::vector<quatd> next{quatd::Identity()};
    const std::vector<vec3d> shown_vel{vec3d(2, 6, 0)}, zero3{vec3d::Zero()};
    double peak_full = 0, peak_toward = 0;
    for (const auto mode : {inertial_velocity::full, inertial_velocity::toward_offset}) {
        inertializer<double> in(1, 1);
        in.rotation_velocity = mode;
        in.transition(shown, shown_vel, next, zero3, zero3, zero3, zero3, zero3);
        double last = 0.5, peak = 0.5;
        bool shrinks = true;
        for (int f = 0; f < 30; ++f) {
            in.update(1.0 / 30);
            std::vector<quatd> rot = next;
            std::vector<vec3d> pos = zero3;
            in.apply(rot, pos);
            const double a = rot[0].angularDistance(next[0]);
            shrinks = shrinks && a <= last + 1e-12;
            peak = std::max(peak, a);
            last = a;
        }
        if (mode == inertial_velocity::full) {
            CHECK_FALSE(shrinks);
            peak_full = peak;
        } else {
            CHECK(shrinks);
            peak_toward = peak;
        }
        CHECK(last < 0.05);
    }
    CHECK(peak_full > 0.55);   // swings on past the shown 0.5 rad (0.59 here)
    CHECK(peak_toward == doctest::Approx(0.5));
    // Moving toward the new pose already: toward_offset keeps that part of the velocity.
    const vec3d x(0, 0.5, 0);
    CHECK((initial_velocity_offset<double>(x, vec3d(1, -3, 0), inertial_velocity::toward_offset) - vec3d(0, -3, 0)).norm() < 1e-12);
    CHECK(initial_velocity_offset<double>(x, vec3d(1, 3, 0), inertial_velocity::toward_offset).norm() < 1e-12);
    CHECK(initial_velocity_offset<double>(vec3d::Zero(), vec3d(1, 3, 0), inertial_velocity::toward_offset).norm() < 1e-12);
    CHECK((initial_velocity_offset<double>(x, vec3d(1, 3, 0), inertial_velocity::full) - vec3d(1, 3, 0)).norm() < 1e-12);
}

TEST_CASE("inertialisation apply_after previews update, and a slowed rotation fades later") {
    const std::vector<quatd> shown{quatd(Eigen::AngleAxisd(0.6, vec3d::UnitX())), quatd(Eigen::AngleAxisd(0.6, vec3d::UnitX()))};
    const std::vector<quatd> next{quatd::Identity(), quatd::Identity()};
    const std::vector<vec3d> zero2{vec3d::Zero(), vec3d::Zero()}, zero1{vec3d::Zero()};
    const std::vector<vec3d> shown_pos{vec3d(0, 0.1, 0)};
    inertializer<double> in(2, 1);
    in.transition(shown, zero2, next, zero2, shown_pos, zero1, zero1, zero1);
    const std::vector<unsigned char> slowed{0, 1};
    const double dt = 1.0 / 30;

    std::vector<quatd> preview = next;
    std::vector<vec3d> preview_pos = zero1;
    in.apply_after(dt, dt / 4, slowed, preview, preview_pos);
    CHECK(in.largest_rotation_offset() == doctest::Approx(0.6));   // the state did not move

    in.update(dt, dt / 4, slowed);
    std::vector<quatd> rot = next;
    std::vector<vec3d> pos = zero1;
    in.apply(rot, pos);
    for (std::size_t i = 0; i < 2; ++i) CHECK(rot[i].angularDistance(preview[i]) < 1e-12);
    CHECK((pos[0] - preview_pos[0]).norm() < 1e-12);
    // The slowed rotation kept more of its offset; the vector offset faded at the full rate.
    CHECK(rot[1].angularDistance(next[1]) > rot[0].angularDistance(next[0]) + 1e-3);
    inertializer<double> plain(2, 1);
    plain.transition(shown, zero2, next, zero2, shown_pos, zero1, zero1, zero1);
    plain.update(dt);
    std::vector<quatd> rot2 = next;
    std::vector<vec3d> pos2 = zero1;
    plain.apply(rot2, pos2);
    CHECK(rot2[0].angularDistance(rot[0]) < 1e-12);
    CHECK((pos2[0] - pos[0]).norm() < 1e-12);
    CHECK(in.largest_vector_offset() == doctest::Approx(pos[0].norm()));
}

TEST_CASE("quaternion log and exp are inverse") {
    const quatd q(Eigen::AngleAxisd(2.5, vec3d(1, 2, -1).normalized()));
    CHECK(quat_exp<double>(quat_log<double>(q)).angularDistance(q) < 1e-12);
    CHECK(quat_log<double>(quatd::Identity()).norm() < 1e-12);
    // The shorter way round: -q is the same rotation.
    CHECK((quat_log<double>(quatd(-q.coeffs())) - quat_log<double>(q)).norm() < 1e-12);
}
