// Foot contacts from foot height and speed: a joint is in contact when it is low and (nearly)
// still. Four bits per frame, Foot_L, Toes_L, Foot_R, Toes_R, as the transition network uses.
//
// Thresholds, from the Bandai takes (data README: standing Toes 4.2-4.6 cm, Foot 12 cm up): a Toes
// joint under 8 cm or a Foot joint under 15 cm, moving under 0.4 m/s, touches the floor.
#pragma once

#include <s2m/core/skeleton.hpp>
#include <s2m/features/joint_roles.hpp>
#include <s2m/features/kinematics.hpp>

#include <array>
#include <cstdint>
#include <span>

namespace s2m {

struct contact_rule {
    std::array<std::size_t, 4> joints{};                   // Foot_L, Toes_L, Foot_R, Toes_R
    std::array<double, 4> max_height{0.15, 0.08, 0.15, 0.08};  // meters above the floor
    double max_speed = 0.4;                                 // m/s

    /// The feet and toes found by role (joint_roles.hpp), with the default thresholds.
    static contact_rule for_skeleton(const skeleton& s) {
        contact_rule r;
        r.joints = {joint_for(s, joint_role::foot_left), joint_for(s, joint_role::toes_left),
                    joint_for(s, joint_role::foot_right), joint_for(s, joint_role::toes_right)};
        return r;
    }
};

/// Bit i of out[f] is set when joint rule.joints[i] touches the floor at frame f.
inline void detect_contacts(const clip_kinematics& k, const contact_rule& rule, std::span<std::uint8_t> out) noexcept {
    for (std::size_t f = 0; f < k.frame_count; ++f) {
        std::uint8_t bits = 0;
        for (std::size_t i = 0; i < 4; ++i) {
            const std::size_t j = rule.joints[i];
            if (k.position(f, j).y() < rule.max_height[i] && k.velocity(f, j).norm() < rule.max_speed)
                bits = std::uint8_t(bits | (1u << i));
        }
        out[f] = bits;
    }
}

}  // namespace s2m
