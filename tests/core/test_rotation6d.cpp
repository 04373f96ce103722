#include <s2m/core/euler.hpp>
#include <s2m/core/rotation6d.hpp>

#include <doctest/doctest.h>

#include <random>

using namespace s2m;

TEST_CASE("6D is the first two columns of the rotation matrix") {
    const mat3d m = euler_to_matrix(vec3d(0.2, -0.5, 1.0), *euler_order::parse("ZXY"));
    const vec6<double> r = matrix_to_6d(m);
    CHECK((r.head<3>() - m.col(0)).norm() == 0.0);
    CHECK((r.tail<3>() - m.col(1)).norm() == 0.0);
}

TEST_CASE("6D round-trips rotations and projects arbitrary 6-vectors onto rotations") {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < 200; ++i) {
        const quatd q = quatd(n(rng), n(rng), n(rng), n(rng)).normalized();
        const quatd back = quaternion_from_6d(quaternion_to_6d(q));
        CHECK(std::abs(std::abs(back.dot(q)) - 1) < 1e-12);

        vec6<double> noisy;
        for (int k = 0; k < 6; ++k) noisy[k] = n(rng);
        const mat3d m = matrix_from_6d(noisy);
        CHECK((m.transpose() * m - mat3d::Identity()).norm() < 1e-12);
        CHECK(m.determinant() == doctest::Approx(1.0).epsilon(1e-12));
        // Gram-Schmidt keeps the first column's direction.
        CHECK((m.col(0) - noisy.head<3>().normalized()).norm() < 1e-12);
    }
}

TEST_CASE("degenerate 6D input gives the identity, not NaN") {
    CHECK(matrix_from_6d(vec6<double>(vec6<double>::Zero())).isIdentity());
    vec6<double> collinear;
    collinear << 1, 0, 0, 2, 0, 0;
    CHECK(matrix_from_6d(collinear).isIdentity());
}
