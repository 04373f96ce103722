// The kinematics of a whole clip, computed once: global joint positions and rotations and the
// character frame of every frame. Feature extractors and contact detection read from it.
#pragma once

#include <s2m/core/character_frame.hpp>
#include <s2m/core/clip.hpp>
#include <s2m/core/forward_kinematics.hpp>
#include <s2m/core/skeleton.hpp>

#include <span>
#include <vector>

namespace s2m {

/// Which joint defines the character frame and which of its local axes points forward.
/// For the Bandai skeleton: the Hips and +Z (data README).
struct character_root {
    std::size_t joint = 0;
    vec3d forward_axis = vec3d::UnitZ();
};

struct clip_kinematics {
    std::size_t joint_count = 0;
    std::size_t frame_count = 0;
    double frame_time = 1.0 / 30.0;
    std::vector<vec3d> positions;                   // frame-major, global, meters
    std::vector<quatd> rotations;                   // frame-major, global
    std::vector<character_frame<double>> frames;    // one per frame

    const vec3d& position(std::size_t f, std::size_t j) const noexcept { return positions[f * joint_count + j]; }
    const quatd& rotation(std::size_t f, std::size_t j) const noexcept { return rotations[f * joint_count + j]; }

    /// Backward-difference velocity of a joint (forward difference at frame 0), world frame, m/s.
    vec3d velocity(std::size_t f, std::size_t j) const noexcept {
        if (frame_count < 2) return vec3d::Zero();
        const std::size_t a = f == 0 ? 0 : f - 1, b = f == 0 ? 1 : f;
        return (position(b, j) - position(a, j)) / frame_time;
    }

    void compute(const skeleton& s, const clip& c, const character_root& root) {
        compute(s, c.frame_count(), c.frame_time, root, [&](std::size_t f) { return c.frame(f); });
    }

    /// From any source of poses: `pose_of(f)` returns a pose_view<double> of frame f.
    template <class PoseOf>
    void compute(const skeleton& s, std::size_t n_frames, double dt, const character_root& root, PoseOf&& pose_of) {
        joint_count = s.size();
        frame_count = n_frames;
        frame_time = dt;
        positions.resize(frame_count * joint_count);
        rotations.resize(frame_count * joint_count);
        frames.resize(frame_count);
        vec2d facing(0, 1);
        for (std::size_t f = 0; f < frame_count; ++f) {
            auto r = std::span(rotations).subspan(f * joint_count, joint_count);
            auto p = std::span(positions).subspan(f * joint_count, joint_count);
            forward_kinematics<double>(s, pose_of(f), r, p);
            frames[f] = make_character_frame<double>(p[root.joint], r[root.joint], root.forward_axis, facing);
            facing = frames[f].facing;
        }
    }
};

}  // namespace s2m
