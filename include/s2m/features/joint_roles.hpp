// Joint roles: the joints features and contacts need (hips, head, hands, feet, toes), found by
// the names common skeletons give them, so that the defaults work on the Bandai skeleton
// (Foot_L), CMU's (LeftAnkle, lhand), Mixamo-like ones (LeftFoot, LeftToeBase) and others.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/core/skeleton.hpp>

#include <array>
#include <span>
#include <optional>
#include <string>
#include <string_view>

namespace s2m {

enum class joint_role { hips, head, hand_left, hand_right, foot_left, foot_right, toes_left, toes_right };

namespace detail {
inline bool iequal(std::string_view a, std::string_view b) noexcept {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = char(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = char(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}
}  // namespace detail

/// Names tried for a role, in order of preference (compared case-insensitively).
inline std::span<const std::string_view> joint_role_names(joint_role r) {
    using sv = std::string_view;
    static constexpr sv hips[] = {"Hips", "Pelvis", "Hip", "mixamorig:Hips"};
    static constexpr sv head[] = {"Head", "mixamorig:Head"};
    static constexpr sv hand_l[] = {"Hand_L", "LeftHand", "lhand", "L_Hand", "Hand.L", "LeftWrist", "l_wrist", "mixamorig:LeftHand"};
    static constexpr sv hand_r[] = {"Hand_R", "RightHand", "rhand", "R_Hand", "Hand.R", "RightWrist", "r_wrist", "mixamorig:RightHand"};
    static constexpr sv foot_l[] = {"Foot_L", "LeftFoot", "LeftAnkle", "L_Foot", "lfoot", "Foot.L", "l_ankle", "mixamorig:LeftFoot"};
    static constexpr sv foot_r[] = {"Foot_R", "RightFoot", "RightAnkle", "R_Foot", "rfoot", "Foot.R", "r_ankle", "mixamorig:RightFoot"};
    static constexpr sv toes_l[] = {"Toes_L", "LeftToe", "LeftToeBase", "LeftToes", "L_Toe", "ltoes", "Toes.L", "mixamorig:LeftToeBase"};
    static constexpr sv toes_r[] = {"Toes_R", "RightToe", "RightToeBase", "RightToes", "R_Toe", "rtoes", "Toes.R", "mixamorig:RightToeBase"};
    switch (r) {
    case joint_role::hips: return hips;
    case joint_role::head: return head;
    case joint_role::hand_left: return hand_l;
    case joint_role::hand_right: return hand_r;
    case joint_role::foot_left: return foot_l;
    case joint_role::foot_right: return foot_r;
    case joint_role::toes_left: return toes_l;
    case joint_role::toes_right: return toes_r;
    }
    return {};
}

inline std::optional<std::size_t> find_joint(const skeleton& s, joint_role r) {
    for (std::string_view name : joint_role_names(r))
        for (std::size_t j = 0; j < s.size(); ++j)
            if (detail::iequal(s.names[j], name)) return j;
    return std::nullopt;
}

/// Like find_joint, but a missing role is an error that lists the names tried.
inline std::size_t joint_for(const skeleton& s, joint_role r) {
    if (auto j = find_joint(s, r)) return *j;
    std::string tried;
    for (std::string_view name : joint_role_names(r)) tried += (tried.empty() ? "" : ", ") + std::string(name);
    throw error("skeleton", "no joint for the role '" + std::string(joint_role_names(r).front()) + "' (tried " + tried + ")");
}

}  // namespace s2m
