// In-betweening without a network, the baselines a transition network is measured against: frames
// [first, first + length) of a clip are replaced using the frames before as context and frame
// first + length as the target.
//
// - slerp: every joint's local rotation slerped from the last context frame to the target, local
//   translations (the root's path) linear (Harvey et al. 2020).
// - inertial: the slerp transition as the destination, with the context's motion carried into it:
//   the difference between the last context step's velocity and the slerp's decays with a critically
//   damped spring (half-life 0.1 s, as the matcher's inertialisation), and whatever offset is left
//   at the target is removed linearly over the gap so the target frame is met exactly. In-betweening
//   has no destination clip, so this is what inertialisation means here.
// - pmt: the transition network (blend/pmt_transition.hpp) from the network's context frames (10)
//   before the gap and the target; gaps up to its longest transition (70 frames), else an error.
#pragma once

#include <s2m/blend/inertialization.hpp>
#include <s2m/blend/pmt_transition.hpp>
#include <s2m/blend/slerp_transition.hpp>
#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>

#include <span>
#include <string>
#include <vector>

namespace s2m {

enum class inbetween_method { slerp, inertial };

namespace detail {
inline void check_gap(const clip& c, std::size_t first, std::size_t length, std::size_t context) {
    if (length == 0) throw error("--length", "must be at least 1");
    if (first < context)
        throw error("--start", "needs " + std::to_string(context) + " frame" + (context == 1 ? "" : "s") +
                                   " of context before it, found " + std::to_string(first));
    if (first + length >= c.frame_count())
        throw error("--length", "frames " + std::to_string(first) + ".." + std::to_string(first + length) +
                                    " need a target frame after them; the take has " + std::to_string(c.frame_count()) + " frames");
}
}  // namespace detail

/// Replaces frames [first, first + length) of `c` in place.
inline void inbetween(clip& c, std::size_t first, std::size_t length, inbetween_method method, double halflife = 0.1) {
    detail::check_gap(c, first, length, method == inbetween_method::inertial ? 2 : 1);
    const std::size_t J = c.joint_count;
    auto rot = [&](std::size_t f) { return std::span<quatd>(c.rotations).subspan(f * J, J); };
    auto tr = [&](std::size_t f) { return std::span<vec3d>(c.translations).subspan(f * J, J); };
    const std::size_t before = first - 1, target = first + length;
    slerp_transition(rot(before), tr(before), rot(target), tr(target), length, std::span<quatd>(c.rotations).subspan(first * J, length * J),
                     std::span<vec3d>(c.translations).subspan(first * J, length * J));
    if (method == inbetween_method::slerp) return;

    // Velocity offsets at the gap's start: the context's last step minus the slerp's first step.
    const double dt = c.frame_time;
    std::vector<vec3d> rx(J, vec3d::Zero()), rv(J), tx(J, vec3d::Zero()), tv(J);
    for (std::size_t j = 0; j < J; ++j) {
        const vec3d context_w = angular_velocity<double>(rot(before - 1)[j], rot(before)[j], dt);
        const vec3d slerp_w = angular_velocity<double>(rot(before)[j], rot(first)[j], dt);
        rv[j] = context_w - slerp_w;
        tv[j] = (tr(before)[j] - tr(before - 1)[j]) / dt - (tr(first)[j] - tr(before)[j]) / dt;
    }
    // Offsets per frame of the gap and at the target; what is left at the target fades linearly.
    std::vector<vec3d> ro((length + 1) * J), to((length + 1) * J);
    for (std::size_t k = 0; k <= length; ++k) {
        for (std::size_t j = 0; j < J; ++j) {
            decay_spring(rx[j], rv[j], halflife, dt);
            decay_spring(tx[j], tv[j], halflife, dt);
            ro[k * J + j] = rx[j];
            to[k * J + j] = tx[j];
        }
    }
    for (std::size_t k = 0; k < length; ++k) {
        const double w = double(k + 1) / double(length + 1);
        for (std::size_t j = 0; j < J; ++j) {
            const vec3d r = ro[k * J + j] - w * ro[length * J + j];
            rot(first + k)[j] = (quat_exp<double>(r) * rot(first + k)[j]).normalized();
            tr(first + k)[j] += to[k * J + j] - w * to[length * J + j];
        }
    }
}

/// Replaces frames [first, first + length) of `c` in place with the network's transition; `net` must
/// be bound to c's skeleton.
inline void inbetween(clip& c, std::size_t first, std::size_t length, pmt_transition& net) {
    detail::check_gap(c, first, length, net.context());
    if (length > net.max_length())
        throw error("--length", std::to_string(length) + " frames: the transition network makes at most " + std::to_string(net.max_length()) +
                                    " (its training window); use --method inertial or slerp, or replace the gap in parts");
    const std::size_t J = c.joint_count, begin = (first - net.context()) * J, frames = net.context() + length + 1;
    std::vector<quatd> rot(length * J);
    std::vector<vec3d> trans(length * J);
    net.generate(std::span<const quatd>(c.rotations).subspan(begin, frames * J), std::span<const vec3d>(c.translations).subspan(begin, frames * J),
                 length, rot, trans);
    std::copy(rot.begin(), rot.end(), c.rotations.begin() + std::ptrdiff_t(first * J));
    std::copy(trans.begin(), trans.end(), c.translations.begin() + std::ptrdiff_t(first * J));
}

}  // namespace s2m
