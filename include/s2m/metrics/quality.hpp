// The quality measures every table of the project reports (../shared/spec/interfaces.md, "Quality
// measures"): trajectory error, physics error (float + penetration), foot skating ratio and the
// largest joint jump, from global joint positions in meters with the floor at y = 0.
//
//   s2m::quality_joints j = s2m::quality_joints::for_skeleton(skel);
//   s2m::motion_quality q = s2m::measure_quality(positions, skel.size(), frame_time, j, desired);
//
// Positions are frame-major (frame_count * joint_count), as global_positions() returns them.
#pragma once

#include <s2m/core/math.hpp>
#include <s2m/core/skeleton.hpp>
#include <s2m/features/joint_roles.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>

namespace s2m {

/// The joints the measures read: the Hips (trajectory), Foot and Toes of both sides (physics) and
/// the Toes (skating).
struct quality_joints {
    std::size_t hips = 0;
    std::array<std::size_t, 2> feet{};  // L, R
    std::array<std::size_t, 2> toes{};  // L, R

    static quality_joints for_skeleton(const skeleton& s) {
        quality_joints j;
        j.hips = joint_for(s, joint_role::hips);
        j.feet = {joint_for(s, joint_role::foot_left), joint_for(s, joint_role::foot_right)};
        j.toes = {joint_for(s, joint_role::toes_left), joint_for(s, joint_role::toes_right)};
        return j;
    }
};

struct motion_quality {
    double trajectory_error = 0;  ///< mean |hips ground projection - desired|, m (0 without a desired path)
    double physics_error = 0;     ///< mean float + penetration of the lowest foot joint, m
    double foot_skating = 0;      ///< fraction of Toes-contact frames that slid, averaged over both feet
    double joint_jump = 0;        ///< largest distance a joint moves between two frames, m
    std::size_t frames = 0;
};

/// Thresholds of the spec, at 30 fps; the skating distance scales with the frame time.
struct quality_thresholds {
    double float_height = 0.05;      ///< the lowest foot joint may be this high without floating
    double contact_height = 0.05;    ///< a Toes joint below this (this and the previous frame) is in contact
    double skate_distance = 0.025;   ///< horizontal motion per 1/30 s that counts as sliding
};

/// `desired`: one (x, z) per frame, or empty (trajectory error 0).
template <class T>
motion_quality measure_quality(std::span<const vec3<T>> positions, std::size_t joint_count, double frame_time,
                               const quality_joints& j, std::span<const vec2<T>> desired = {},
                               const quality_thresholds& th = {}) {
    motion_quality q;
    if (joint_count == 0) return q;
    const std::size_t n = positions.size() / joint_count;
    q.frames = n;
    if (n == 0) return q;
    auto at = [&](std::size_t f, std::size_t joint) -> const vec3<T>& { return positions[f * joint_count + joint]; };
    double traj = 0, phys = 0;
    std::array<std::size_t, 2> contact{}, slid{};
    const double skate = th.skate_distance * frame_time * 30.0;
    for (std::size_t f = 0; f < n; ++f) {
        if (!desired.empty()) {
            const vec3<T>& h = at(f, j.hips);
            const vec2<T>& d = desired[std::min(f, desired.size() - 1)];
            traj += std::hypot(double(h.x() - d.x()), double(h.z() - d.y()));
        }
        double low = double(at(f, j.feet[0]).y());
        for (std::size_t k : {j.feet[1], j.toes[0], j.toes[1]}) low = std::min(low, double(at(f, k).y()));
        phys += std::max(low - th.float_height, 0.0) + std::max(-low, 0.0);
        if (f == 0) continue;
        for (std::size_t side = 0; side < 2; ++side) {
            const vec3<T>& a = at(f - 1, j.toes[side]);
            const vec3<T>& b = at(f, j.toes[side]);
            if (double(a.y()) < th.contact_height && double(b.y()) < th.contact_height) {
                ++contact[side];
                if (std::hypot(double(b.x() - a.x()), double(b.z() - a.z())) > skate) ++slid[side];
            }
        }
        for (std::size_t joint = 0; joint < joint_count; ++joint)
            q.joint_jump = std::max(q.joint_jump, double((at(f, joint) - at(f - 1, joint)).norm()));
    }
    q.trajectory_error = desired.empty() ? 0.0 : traj / double(n);
    q.physics_error = phys / double(n);
    // Averaged over both feet; a foot that never touched counts as not sliding.
    double ratio = 0;
    for (std::size_t side = 0; side < 2; ++side)
        ratio += contact[side] ? double(slid[side]) / double(contact[side]) : 0.0;
    q.foot_skating = ratio / 2.0;
    return q;
}

}  // namespace s2m
