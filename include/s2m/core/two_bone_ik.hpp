// Analytic two-bone IK (hip-knee-ankle, shoulder-elbow-wrist): turns the two joints so that the
// chain's end reaches a target, keeping the plane the chain bends in. Global rotations in, global
// rotations out; the caller converts to local ones. No allocation.
//
//   1. The knee angle is set so that |ankle - hip| becomes the target distance (clamped to reach).
//   2. The hip turns in the bend plane so that the hip-knee-ankle triangle keeps its shape.
//   3. The hip swings the whole chain onto the hip-target line.
#pragma once

#include <s2m/core/math.hpp>

#include <algorithm>
#include <cmath>

namespace s2m {

template <class T> struct two_bone_chain {
    vec3<T> a, b, c;   ///< root (hip), middle (knee), end (ankle) positions
    quat<T> ra, rb;    ///< global rotations of the root and the middle joint
};

/// Rotations of the root and middle joint (global) that put the end at `target` (or as near as the
/// bones reach). `bend_hint` picks the bend direction when the chain is straight (say, forward).
template <class T>
void solve_two_bone_ik(two_bone_chain<T>& ch, const vec3<T>& target, const vec3<T>& bend_hint = vec3<T>::UnitZ()) {
    const T eps = T(1e-4);
    const vec3<T> a = ch.a, b = ch.b, c = ch.c;
    const T lab = (b - a).norm(), lbc = (c - b).norm();
    if (lab < eps || lbc < eps) return;
    const T lat = std::clamp((target - a).norm(), T(0.01) * (lab + lbc), (lab + lbc) * T(0.9999));
    auto angle = [](const vec3<T>& u, const vec3<T>& v) {
        return std::acos(std::clamp(u.normalized().dot(v.normalized()), T(-1), T(1)));
    };
    const T knee0 = angle(a - b, c - b), hip0 = angle(c - a, b - a);
    const T knee1 = std::acos(std::clamp((lab * lab + lbc * lbc - lat * lat) / (T(2) * lab * lbc), T(-1), T(1)));
    const T hip1 = std::acos(std::clamp((lab * lab + lat * lat - lbc * lbc) / (T(2) * lab * lat), T(-1), T(1)));
    // The bend plane's normal: from the chain, or the hint when the chain is straight.
    vec3<T> n = (c - a).cross(b - a);
    if (n.norm() < eps) n = (c - a).cross(bend_hint);
    if (n.norm() < eps) return;
    n.normalize();
    // With n = (c - a) x (b - a), turning b->c by +angle about n opens the knee; the hip turns the
    // other way so the knee stays on its side.
    const quat<T> qk(Eigen::AngleAxis<T>(knee1 - knee0, n));
    const quat<T> qh(Eigen::AngleAxis<T>(hip1 - hip0, n));
    const vec3<T> c1 = b + qk * (c - b);
    const vec3<T> c2 = a + qh * (c1 - a);
    const quat<T> qs = quat<T>::FromTwoVectors(c2 - a, target - a);
    ch.ra = (qs * qh * ch.ra).normalized();
    ch.rb = (qs * qh * qk * ch.rb).normalized();
    ch.b = a + qs * qh * (b - a);
    ch.c = a + qs * (c2 - a);
}

}  // namespace s2m
