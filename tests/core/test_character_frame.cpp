#include <s2m/core/character_frame.hpp>
#include <s2m/core/euler.hpp>

#include <doctest/doctest.h>

#include <random>

using namespace s2m;

TEST_CASE("character frame: ground projection of the root and its +Z as facing") {
    // A Bandai-like Hips: facing where its +Z points; tilt about X must not change the facing.
    const quatd turn = axis_rotation(axis::y, pi_v<double> / 2);  // +Z -> +X
    const quatd tilt = axis_rotation(axis::x, 0.4);
    const auto f = make_character_frame<double>(vec3d(2, 0.9, -3), turn * tilt);
    CHECK(f.position.isApprox(vec2d(2, -3)));
    CHECK((f.facing - vec2d(1, 0)).norm() < 1e-12);
    CHECK(f.yaw() == doctest::Approx(pi_v<double> / 2));
    CHECK(f.rotation().isApprox(turn));
}

TEST_CASE("character frame: to_local and to_world are inverse, and facing maps to +Z") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-5, 5);
    for (int i = 0; i < 100; ++i) {
        const quatd r = axis_rotation(axis::y, u(rng)) * axis_rotation(axis::x, 0.1 * u(rng));
        const auto f = make_character_frame<double>(vec3d(u(rng), 1, u(rng)), r);
        const vec3d p(u(rng), u(rng), u(rng));
        CHECK((f.to_world(f.to_local(p)) - p).norm() < 1e-12);
        const vec3d fw(f.facing.x(), 0, f.facing.y());
        CHECK((f.local_direction(fw) - vec3d::UnitZ()).norm() < 1e-12);
        CHECK(f.to_local(f.origin()).norm() < 1e-12);
        // The frame agrees with its quaternion.
        CHECK((f.world_direction(p) - f.rotation() * p).norm() < 1e-12);
    }
}

TEST_CASE("character frame: a vertical forward axis falls back to the given facing") {
    const quatd r = axis_rotation(axis::x, -pi_v<double> / 2);  // +Z -> +Y (straight up)
    const auto f = make_character_frame<double>(vec3d::Zero(), r, vec3d::UnitZ(), vec2d(0, -1));
    CHECK((f.facing - vec2d(0, -1)).norm() < 1e-12);
}
