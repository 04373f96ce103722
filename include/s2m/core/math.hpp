// Vocabulary types for the core: thin aliases over Eigen, templated on the scalar.
// File I/O and forward kinematics run in double; runtime paths may instantiate with float.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace s2m {

template <class T> using vec2 = Eigen::Matrix<T, 2, 1>;
template <class T> using vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using mat3 = Eigen::Matrix<T, 3, 3>;
template <class T> using quat = Eigen::Quaternion<T>;

using vec2d = vec2<double>;
using vec3d = vec3<double>;
using mat3d = mat3<double>;
using quatd = quat<double>;
using vec2f = vec2<float>;
using vec3f = vec3<float>;
using quatf = quat<float>;

template <class T> inline constexpr T pi_v = T(3.141592653589793238462643383279502884L);

template <class T> constexpr T degrees_to_radians(T deg) noexcept { return deg * (pi_v<T> / T(180)); }
template <class T> constexpr T radians_to_degrees(T rad) noexcept { return rad * (T(180) / pi_v<T>); }

}  // namespace s2m
