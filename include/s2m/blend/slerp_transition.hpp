// The simplest in-betweening: every joint's local rotation slerped from the last known frame to the
// target, translations (the root's path) interpolated linearly. The baseline every transition
// network is measured against (Harvey et al. 2020, Qin et al. 2022), and a blender that needs no
// weights.
#pragma once

#include <s2m/core/math.hpp>

#include <cstddef>
#include <span>

namespace s2m {

/// `before` and `after` are the last known and the target pose (local rotations and translations of
/// `joints` joints); writes `length` poses between them, frame-major, into the outputs.
inline void slerp_transition(std::span<const quatd> before_rot, std::span<const vec3d> before_trans,
                             std::span<const quatd> after_rot, std::span<const vec3d> after_trans, std::size_t length,
                             std::span<quatd> out_rot, std::span<vec3d> out_trans) noexcept {
    const std::size_t joints = before_rot.size();
    for (std::size_t k = 0; k < length; ++k) {
        const double t = double(k + 1) / double(length + 1);
        for (std::size_t j = 0; j < joints; ++j) {
            out_rot[k * joints + j] = before_rot[j].slerp(t, after_rot[j]).normalized();
            out_trans[k * joints + j] = before_trans[j] + t * (after_trans[j] - before_trans[j]);
        }
    }
}

}  // namespace s2m
