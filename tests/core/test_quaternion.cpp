#include <s2m/core/quaternion.hpp>

#include <doctest/doctest.h>

#include <vector>

using namespace s2m;

TEST_CASE("same_hemisphere picks the sign closer to the reference") {
    const quatd q(Eigen::AngleAxisd(0.5, vec3d::UnitY()));
    const quatd neg(-q.w(), -q.x(), -q.y(), -q.z());
    CHECK(same_hemisphere(neg, q).isApprox(q));
    CHECK(same_hemisphere(q, q).isApprox(q));
}

TEST_CASE("make_sign_continuous aligns each joint's rotation with its previous frame") {
    const std::size_t joints = 2;
    std::vector<quatd> r;
    for (int f = 0; f < 10; ++f) {
        for (std::size_t j = 0; j < joints; ++j) {
            quatd q(Eigen::AngleAxisd(0.3 * f + double(j), vec3d::UnitX()));
            if (f % 3 == 1) q.coeffs() *= -1;
            r.push_back(q);
        }
    }
    make_sign_continuous<double>(r, joints);
    for (std::size_t i = joints; i < r.size(); ++i) CHECK(r[i].dot(r[i - joints]) >= 0);
}
