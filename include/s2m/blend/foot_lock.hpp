// Foot locking: while a foot touches the floor its toes stay where they landed, whatever a transition
// or a root correction does to the body; two-bone IK bends the leg to keep them there. When the
// contact ends, the remaining offset fades out with a spring, so the foot lifts off smoothly.
//
//   s2m::foot_locker lock(skel, s2m::foot_lock_legs::for_skeleton(skel));
//   every frame: lock.apply(world_pose, {left_contact, right_contact}, dt);
//
// The toes' horizontal position is what is locked (their height follows the animation, so a heel
// still lifts); the ankle target is the locked toe minus the animated ankle-to-toe offset, and the
// foot keeps its animated global rotation. The lock holds after the contact ends until the toes
// have risen above `lift_height`, and only then fades, in the air. A lock further than `max_stretch` from the animated toe
// is released (the body has moved on, as in a fast turn). Allocation only in the constructor.
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/core/forward_kinematics.hpp>
#include <s2m/core/skeleton.hpp>
#include <s2m/core/two_bone_ik.hpp>
#include <s2m/blend/inertialization.hpp>
#include <s2m/features/joint_roles.hpp>

#include <array>
#include <vector>

namespace s2m {

struct foot_lock_leg {
    std::size_t hip = 0, knee = 0, ankle = 0, toes = 0;
};

struct foot_lock_legs {
    std::array<foot_lock_leg, 2> legs{};   // L, R

    /// Ankle and toes by role; knee and hip are the ankle's parent and grandparent.
    static foot_lock_legs for_skeleton(const skeleton& s) {
        foot_lock_legs out;
        const joint_role ankles[2] = {joint_role::foot_left, joint_role::foot_right};
        const joint_role toes[2] = {joint_role::toes_left, joint_role::toes_right};
        for (int i = 0; i < 2; ++i) {
            auto& l = out.legs[std::size_t(i)];
            l.ankle = joint_for(s, ankles[i]);
            l.toes = joint_for(s, toes[i]);
            const int knee = s.parents[l.ankle];
            if (knee < 0 || s.parents[std::size_t(knee)] < 0)
                throw error("foot_lock", "the ankle '" + s.names[l.ankle] + "' has no knee and hip above it");
            l.knee = std::size_t(knee);
            l.hip = std::size_t(s.parents[l.knee]);
        }
        return out;
    }
};

class foot_locker {
public:
    double max_stretch = 0.25;   ///< m: release a lock this far from the animated toes
    double halflife = 0.05;      ///< s: how fast a released lock's offset fades
    double lift_height = 0.06;   ///< m: a lock is released once the animated toes rise above this
    double floor_height = 0.05;  ///< m: toes lower than this are in contact (the spec's skating height)

    foot_locker(const skeleton& s, foot_lock_legs legs)
        : skel_(&s), legs_(legs), rot_(s.size()), pos_(s.size()) {}

    void reset() noexcept {
        for (auto& st : state_) st = {};
    }

    /// Adjusts the legs of `p` (local rotations, the root placed in the world) in place.
    void apply(pose<double>& p, std::array<bool, 2> contact, double dt) {
        forward_kinematics<double>(*skel_, pose_view<double>(p), rot_, pos_);
        for (std::size_t side = 0; side < 2; ++side) {
            const foot_lock_leg& l = legs_.legs[side];
            leg_state& st = state_[side];
            const vec3d toe = pos_[l.toes];
            // A lock holds from the contact until the toes have lifted (they may still be low, and
            // fast, just after the contact ends: fading the offset then would slide them on the floor).
            // Toes this low are on the floor whatever the animation's contact says (a transition can
            // hold down a foot that its new clip lifts).
            if (contact[side] || toe.y() < floor_height || (st.locked && toe.y() < lift_height)) {
                if (!st.locked) {
                    // Land where the (offset) foot is now, so that a fading offset does not jump.
                    st.lock = vec2d(toe.x() + st.offset.x(), toe.z() + st.offset.z());
                    st.locked = true;
                }
                const vec3d want(st.lock.x(), toe.y(), st.lock.y());
                if ((want - toe).norm() > max_stretch) {
                    st.locked = false;
                } else {
                    st.offset = want - toe;
                    st.velocity.setZero();
                }
            } else {
                st.locked = false;
            }
            if (!st.locked) decay_spring(st.offset, st.velocity, halflife, dt);
            if (st.offset.squaredNorm() < 1e-10) continue;
            solve_leg(p, l, st.offset);
        }
    }

private:
    struct leg_state {
        bool locked = false;
        vec2d lock = vec2d::Zero();
        vec3d offset = vec3d::Zero(), velocity = vec3d::Zero();
    };

    void solve_leg(pose<double>& p, const foot_lock_leg& l, const vec3d& offset) {
        const quatd foot = rot_[l.ankle];
        two_bone_chain<double> ch{pos_[l.hip], pos_[l.knee], pos_[l.ankle], rot_[l.hip], rot_[l.knee]};
        // Bend toward where the knee points now.
        const vec3d hint = (pos_[l.knee] - 0.5 * (pos_[l.hip] + pos_[l.ankle]));
        solve_two_bone_ik<double>(ch, vec3d(pos_[l.ankle] + offset), hint);
        const int parent = skel_->parents[l.hip];
        const quatd parent_rot = parent < 0 ? quatd::Identity() : rot_[std::size_t(parent)];
        p.rotations[l.hip] = (parent_rot.conjugate() * ch.ra).normalized();
        p.rotations[l.knee] = (ch.ra.conjugate() * ch.rb).normalized();
        p.rotations[l.ankle] = (ch.rb.conjugate() * foot).normalized();
    }

    const skeleton* skel_;
    foot_lock_legs legs_;
    std::array<leg_state, 2> state_{};
    std::vector<quatd> rot_;
    std::vector<vec3d> pos_;
};

}  // namespace s2m
