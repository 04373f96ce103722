#include <s2m/core/euler.hpp>

#include <doctest/doctest.h>

#include <random>

using namespace s2m;

namespace {
double matrix_distance(const mat3d& a, const mat3d& b) { return (a - b).cwiseAbs().maxCoeff(); }
mat3d rot(axis a, double deg) { return axis_rotation(a, degrees_to_radians(deg)).toRotationMatrix(); }
}  // namespace

TEST_CASE("euler_order parses and names every valid order, rejects the rest") {
    for (const auto& o : all_euler_orders) {
        CHECK(o.valid());
        const auto p = euler_order::parse(o.name());
        REQUIRE(p);
        CHECK(*p == o);
    }
    CHECK(euler_order::parse("zxy")->name() == "ZXY");
    CHECK(euler_order::parse("ZXZ")->is_tait_bryan() == false);
    CHECK(euler_order::parse("ZXY")->is_tait_bryan());
    CHECK_FALSE(euler_order::parse("XXY"));
    CHECK_FALSE(euler_order::parse("XYY"));
    CHECK_FALSE(euler_order::parse("XY"));
    CHECK_FALSE(euler_order::parse("XYZW"));
    CHECK_FALSE(euler_order::parse("ABC"));
}

TEST_CASE("euler_to_matrix composes intrinsic rotations in the listed order (BVH's convention)") {
    // ZXY with (a, b, c) is Rz(a) * Rx(b) * Ry(c).
    const vec3d deg(10, 20, 30);
    const mat3d expected = rot(axis::z, 10) * rot(axis::x, 20) * rot(axis::y, 30);
    const vec3d rad = deg * (pi_v<double> / 180);
    CHECK(matrix_distance(euler_to_matrix(rad, *euler_order::parse("ZXY")), expected) < 1e-14);
    // A right-handed quarter turn about Z takes +X to +Y.
    const vec3d x_turned = rot(axis::z, 90) * vec3d::UnitX();
    CHECK((x_turned - vec3d::UnitY()).norm() < 1e-14);
}

TEST_CASE("matrix_to_euler inverts euler_to_matrix in all 12 orders, within principal ranges") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-pi_v<double>, pi_v<double>);
    for (const auto& o : all_euler_orders) {
        CAPTURE(o.name());
        for (int i = 0; i < 500; ++i) {
            const vec3d a(u(rng), u(rng), u(rng));
            const mat3d m = euler_to_matrix(a, o);
            const vec3d e = matrix_to_euler(m, o);
            CHECK(matrix_distance(euler_to_matrix(e, o), m) < 1e-12);
            if (o.is_tait_bryan()) {
                CHECK(std::abs(e[1]) <= pi_v<double> / 2 + 1e-12);
            } else {
                CHECK(e[1] >= -1e-12);
                CHECK(e[1] <= pi_v<double> + 1e-12);
            }
            for (int k = 0; k < 3; ++k) CHECK(std::abs(e[k]) <= pi_v<double> + 1e-12);
        }
    }
}

TEST_CASE("matrix_to_euler is exact at gimbal lock") {
    for (const auto& o : all_euler_orders) {
        CAPTURE(o.name());
        const double middles[] = {o.is_tait_bryan() ? pi_v<double> / 2 : 0.0,
                                  o.is_tait_bryan() ? -pi_v<double> / 2 : pi_v<double>};
        for (double mid : middles) {
            const vec3d a(0.3, mid, -1.1);
            const mat3d m = euler_to_matrix(a, o);
            CHECK(matrix_distance(euler_to_matrix(matrix_to_euler(m, o), o), m) < 1e-9);
        }
    }
}

TEST_CASE("matrix_to_euler_near keeps a curve continuous through wrap-around and flips") {
    const euler_order o = *euler_order::parse("ZXY");
    vec3d prev = vec3d::Zero();
    for (int step = 0; step <= 200; ++step) {
        // A turn about Y past 720 degrees with a wobble about the other axes.
        const double t = step * 0.08;
        const vec3d truth(0.4 * std::sin(t), 0.3 * std::cos(0.7 * t), t);
        const mat3d m = euler_to_matrix(truth, o);
        const vec3d e = matrix_to_euler_near(m, o, prev);
        CHECK(matrix_distance(euler_to_matrix(e, o), m) < 1e-12);
        if (step > 0) CHECK((e - prev).cwiseAbs().maxCoeff() < 0.2);
        prev = e;
    }
    CHECK(prev[2] > 4 * pi_v<double>);  // unwrapped, not folded back into (-pi, pi]
}

TEST_CASE("euler conversions work in float") {
    const euler_order o = *euler_order::parse("XYZ");
    const vec3<float> a(0.1f, -0.2f, 0.3f);
    const vec3<float> e = quaternion_to_euler(euler_to_quaternion(a, o), o);
    CHECK((e - a).cwiseAbs().maxCoeff() < 1e-5f);
}
