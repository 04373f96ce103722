// Forward kinematics: local joint transforms -> global rotations and positions.
// One pass in joint order (parents first); caller-owned outputs, no allocation.
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/core/skeleton.hpp>

#include <cassert>
#include <span>
#include <vector>

namespace s2m {

/// Global rotation and position of every joint for one pose. `global_rotations` may be empty when
/// only positions are wanted (a scratch rotation per joint is still needed: pass it).
template <class T>
void forward_kinematics(std::span<const int> parents, pose_view<T> local, std::span<quat<T>> global_rotations,
                        std::span<vec3<T>> global_positions) noexcept {
    const std::size_t n = parents.size();
    assert(local.rotations.size() == n && local.translations.size() == n);
    assert(global_rotations.size() == n && global_positions.size() == n);
    for (std::size_t j = 0; j < n; ++j) {
        const int p = parents[j];
        if (p < 0) {
            global_rotations[j] = local.rotations[j];
            global_positions[j] = local.translations[j];
        } else {
            global_rotations[j] = global_rotations[std::size_t(p)] * local.rotations[j];
            global_positions[j] = global_positions[std::size_t(p)] +
                                  global_rotations[std::size_t(p)] * local.translations[j];
        }
    }
}

template <class T>
void forward_kinematics(const skeleton& s, pose_view<T> local, std::span<quat<T>> global_rotations,
                        std::span<vec3<T>> global_positions) noexcept {
    forward_kinematics<T>(std::span<const int>(s.parents), local, global_rotations, global_positions);
}

/// Global positions of every joint at every frame, frame-major (frame_count * joint_count).
template <class T>
std::vector<vec3<T>> global_positions(const skeleton& s, const basic_clip<T>& c) {
    std::vector<vec3<T>> out(c.frame_count() * c.joint_count);
    std::vector<quat<T>> rot(c.joint_count);
    for (std::size_t f = 0; f < c.frame_count(); ++f)
        forward_kinematics<T>(s, c.frame(f), rot, std::span(out).subspan(f * c.joint_count, c.joint_count));
    return out;
}

/// Global positions of the end sites (joints without one are skipped), for one pose's FK result.
template <class T>
void end_site_positions(const skeleton& s, std::span<const quat<T>> global_rotations,
                        std::span<const vec3<T>> global_positions, std::vector<vec3<T>>& out) {
    out.clear();
    for (std::size_t j = 0; j < s.size(); ++j)
        if (s.end_sites[j])
            out.push_back(global_positions[j] + global_rotations[j] * s.end_sites[j]->template cast<T>());
}

}  // namespace s2m
