// Quaternion helpers that Eigen does not provide: sign continuity along a sequence (q and -q are
// the same rotation; interpolation and learning need neighbours on the same hemisphere).
#pragma once

#include <s2m/core/math.hpp>

#include <span>

namespace s2m {

/// q or -q, whichever is closer to `reference` (non-negative dot product).
template <class T> quat<T> same_hemisphere(const quat<T>& q, const quat<T>& reference) {
    return q.dot(reference) < T(0) ? quat<T>(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

/// Make a frame-major sequence of per-joint rotations continuous in sign, in place:
/// frame f's rotation of joint j is flipped to agree with frame f-1's.
template <class T> void make_sign_continuous(std::span<quat<T>> rotations, std::size_t joint_count) {
    for (std::size_t i = joint_count; i < rotations.size(); ++i)
        rotations[i] = same_hemisphere(rotations[i], rotations[i - joint_count]);
}

}  // namespace s2m
