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
#include <vector>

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
    std::size_t joint_jump_frame = 0;   ///< where: the later of the two frames
    std::size_t joint_jump_joint = 0;   ///< and which joint
    std::size_t frames = 0;
};

/// Thresholds of the spec, at 30 fps; the skating distance scales with the frame time.
struct quality_thresholds {
    double float_height = 0.05;      ///< the lowest foot joint may be this high without floating
    double contact_height = 0.05;    ///< a Toes joint below this (this and the previous frame) is in contact
    double skate_distance = 0.025;   ///< horizontal motion per 1/30 s that counts as sliding
};

/// The measures accumulated frame by frame, for motion that streams: memory is one frame's
/// foot positions, whatever the length.
class quality_accumulator {
public:
    quality_accumulator(const quality_joints& j, double frame_time, const quality_thresholds& th = {})
        : j_(j), th_(th), skate_(th.skate_distance * frame_time * 30.0) {}

    /// One frame's global positions (joint_count of them, meters), and where its Hips should be
    /// (nullptr: no desired path; the trajectory error stays 0).
    template <class T> void add(std::span<const vec3<T>> frame, const vec2<T>* desired = nullptr) {
        if (desired) {
            const vec3<T>& h = frame[j_.hips];
            traj_ += std::hypot(double(h.x() - desired->x()), double(h.z() - desired->y()));
            has_desired_ = true;
        }
        double low = double(frame[j_.feet[0]].y());
        for (std::size_t k : {j_.feet[1], j_.toes[0], j_.toes[1]}) low = std::min(low, double(frame[k].y()));
        phys_ += std::max(low - th_.float_height, 0.0) + std::max(-low, 0.0);
        if (frames_ > 0) {
            for (std::size_t side = 0; side < 2; ++side) {
                const vec3d& a = toes_[side];
                const vec3d b = frame[j_.toes[side]].template cast<double>();
                if (a.y() < th_.contact_height && b.y() < th_.contact_height) {
                    ++contact_[side];
                    if (std::hypot(b.x() - a.x(), b.z() - a.z()) > skate_) ++slid_[side];
                }
            }
            if (previous_.size() == frame.size())
                for (std::size_t joint = 0; joint < frame.size(); ++joint) {
                    const double d = (frame[joint].template cast<double>() - previous_[joint]).norm();
                    if (d > jump_) jump_ = d, jump_frame_ = frames_, jump_joint_ = joint;
                }
        }
        if (previous_.size() != frame.size()) previous_.resize(frame.size());
        for (std::size_t joint = 0; joint < frame.size(); ++joint) previous_[joint] = frame[joint].template cast<double>();
        for (std::size_t side = 0; side < 2; ++side) toes_[side] = frame[j_.toes[side]].template cast<double>();
        ++frames_;
    }

    motion_quality result() const {
        motion_quality q;
        q.frames = frames_;
        if (frames_ == 0) return q;
        q.trajectory_error = has_desired_ ? traj_ / double(frames_) : 0.0;
        q.physics_error = phys_ / double(frames_);
        // Averaged over both feet; a foot that never touched counts as not sliding.
        double ratio = 0;
        for (std::size_t side = 0; side < 2; ++side)
            ratio += contact_[side] ? double(slid_[side]) / double(contact_[side]) : 0.0;
        q.foot_skating = ratio / 2.0;
        q.joint_jump = jump_;
        q.joint_jump_frame = jump_frame_;
        q.joint_jump_joint = jump_joint_;
        return q;
    }

private:
    quality_joints j_;
    quality_thresholds th_;
    double skate_;
    double traj_ = 0, phys_ = 0, jump_ = 0;
    bool has_desired_ = false;
    std::size_t frames_ = 0, jump_frame_ = 0, jump_joint_ = 0;
    std::array<std::size_t, 2> contact_{}, slid_{};
    std::array<vec3d, 2> toes_{vec3d::Zero(), vec3d::Zero()};
    std::vector<vec3d> previous_;   // the previous frame's positions (joint jump)
};

/// `desired`: one (x, z) per frame (the last one repeats if it is shorter), or empty (trajectory error 0).
template <class T>
motion_quality measure_quality(std::span<const vec3<T>> positions, std::size_t joint_count, double frame_time,
                               const quality_joints& j, std::span<const vec2<T>> desired = {},
                               const quality_thresholds& th = {}) {
    if (joint_count == 0) return {};
    quality_accumulator acc(j, frame_time, th);
    const std::size_t n = positions.size() / joint_count;
    for (std::size_t f = 0; f < n; ++f)
        acc.add(positions.subspan(f * joint_count, joint_count),
                desired.empty() ? nullptr : &desired[std::min(f, desired.size() - 1)]);
    return acc.result();
}

}  // namespace s2m
