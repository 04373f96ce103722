// The continuous 6D rotation representation (Zhou et al. 2019, "On the continuity of rotation
// representations in neural networks"): the first two columns of the rotation matrix.
// Layout: [R00, R10, R20, R01, R11, R21]. Networks output arbitrary 6-vectors; from_6d maps any
// non-degenerate one back to the nearest-by-Gram-Schmidt rotation.
#pragma once

#include <s2m/core/math.hpp>

#include <span>

namespace s2m {

template <class T> using vec6 = Eigen::Matrix<T, 6, 1>;

template <class T> vec6<T> matrix_to_6d(const mat3<T>& m) {
    vec6<T> r;
    r << m.col(0), m.col(1);
    return r;
}

/// Gram-Schmidt: b1 = normalize(a1), b2 = normalize(a2 - (b1.a2) b1), b3 = b1 x b2.
/// A degenerate input (a zero or collinear column) gives the identity rather than NaNs.
template <class T> mat3<T> matrix_from_6d(const vec6<T>& r) {
    const vec3<T> a1 = r.template head<3>();
    const vec3<T> a2 = r.template tail<3>();
    const T eps = std::numeric_limits<T>::epsilon() * T(16);
    const T n1 = a1.norm();
    if (!(n1 > eps)) return mat3<T>::Identity();
    const vec3<T> b1 = a1 / n1;
    vec3<T> b2 = a2 - b1.dot(a2) * b1;
    const T n2 = b2.norm();
    if (!(n2 > eps)) return mat3<T>::Identity();
    b2 /= n2;
    mat3<T> m;
    m << b1, b2, b1.cross(b2);
    return m;
}

template <class T> vec6<T> quaternion_to_6d(const quat<T>& q) {
    return matrix_to_6d<T>(q.normalized().toRotationMatrix());
}
template <class T> quat<T> quaternion_from_6d(const vec6<T>& r) {
    return quat<T>(matrix_from_6d<T>(r)).normalized();
}

}  // namespace s2m
