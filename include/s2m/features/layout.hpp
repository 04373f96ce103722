// Matching features: what is measured per frame, grouped, each group with a weight.
//
// A layout is data (so that a database file describes its own features): groups of terms, each
// term a joint's position or velocity in the character frame (3 values), or the character frame's
// ground position or facing direction some frames ahead, in the current character frame (2 values).
// Meters and m/s throughout. The default layout is the paper's (after Holden et al. 2020):
//   lower body  Foot_L, Foot_R positions and velocities, Hips velocity             15
//   upper body  Head, Hand_L, Hand_R positions and velocities                       18
//   trajectory  ground position and facing direction at +10, +20, +30 frames       12
// The learned group (section 3.2's auto-encoder code, features/pose_window_encoder.hpp) is one
// `learned_code` term whose index is the code's size; a database built with an encoder appends it.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/core/skeleton.hpp>
#include <s2m/features/joint_roles.hpp>
#include <s2m/features/kinematics.hpp>

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace s2m {

enum class feature_term_kind : std::uint8_t {
    joint_position = 0,    // joint position in the character frame (3)
    joint_velocity = 1,    // joint velocity in the character frame (3)
    future_position = 2,   // ground position `frames` ahead, in the current character frame (2)
    future_direction = 3,  // facing direction `frames` ahead, in the current character frame (2)
    learned_code = 4,      // the learned encoder's code of the frame (`index` values: the code size)
};

struct feature_term {
    feature_term_kind kind = feature_term_kind::joint_position;
    std::uint32_t index = 0;  // the joint (joint terms) or the frame offset (future terms)

    constexpr std::size_t dimension() const noexcept {
        if (kind == feature_term_kind::learned_code) return index;
        return kind == feature_term_kind::joint_position || kind == feature_term_kind::joint_velocity ? 3 : 2;
    }
    friend bool operator==(const feature_term&, const feature_term&) = default;
};

struct feature_group {
    std::string name;
    std::vector<feature_term> terms;
    float weight = 1.0f;

    std::size_t dimension() const noexcept {
        std::size_t d = 0;
        for (const auto& t : terms) d += t.dimension();
        return d;
    }
    friend bool operator==(const feature_group&, const feature_group&) = default;
};

struct feature_layout {
    std::vector<feature_group> groups;

    std::size_t dimension() const noexcept {
        std::size_t d = 0;
        for (const auto& g : groups) d += g.dimension();
        return d;
    }
    /// First value of group g in a feature row.
    std::size_t offset(std::size_t g) const noexcept {
        std::size_t d = 0;
        for (std::size_t i = 0; i < g; ++i) d += groups[i].dimension();
        return d;
    }
    /// The group a value of a feature row belongs to.
    std::size_t group_of(std::size_t value) const noexcept {
        for (std::size_t g = 0, end = 0; g < groups.size(); ++g)
            if (value < (end += groups[g].dimension())) return g;
        return groups.size();
    }
    /// How many frames ahead the trajectory looks (clips need that many frames after a match).
    std::uint32_t horizon() const noexcept {
        std::uint32_t h = 0;
        for (const auto& g : groups)
            for (const auto& t : g.terms)
                if (t.kind == feature_term_kind::future_position || t.kind == feature_term_kind::future_direction)
                    h = std::max(h, t.index);
        return h;
    }
    /// The size of the learned code the layout reads (0: no learned term).
    std::size_t learned_code_size() const noexcept {
        for (const auto& g : groups)
            for (const auto& t : g.terms)
                if (t.kind == feature_term_kind::learned_code) return t.index;
        return 0;
    }
    friend bool operator==(const feature_layout&, const feature_layout&) = default;
};

/// The paper's layout. Joints are found by role (joint_roles.hpp: Foot_L, LeftFoot, LeftAnkle, ...);
/// a skeleton without one is an error naming the role.
inline feature_layout default_feature_layout(const skeleton& s, float lower = 1.0f, float upper = 1.0f,
                                             float trajectory = 1.0f) {
    auto j = [&](joint_role r) { return std::uint32_t(joint_for(s, r)); };
    using R = joint_role;
    using k = feature_term_kind;
    feature_layout l;
    l.groups.push_back({"lower_body",
                        {{k::joint_position, j(R::foot_left)}, {k::joint_position, j(R::foot_right)},
                         {k::joint_velocity, j(R::foot_left)}, {k::joint_velocity, j(R::foot_right)},
                         {k::joint_velocity, j(R::hips)}},
                        lower});
    l.groups.push_back({"upper_body",
                        {{k::joint_position, j(R::head)}, {k::joint_position, j(R::hand_left)},
                         {k::joint_position, j(R::hand_right)}, {k::joint_velocity, j(R::head)},
                         {k::joint_velocity, j(R::hand_left)}, {k::joint_velocity, j(R::hand_right)}},
                        upper});
    feature_group traj{"trajectory", {}, trajectory};
    for (std::uint32_t ahead : {10u, 20u, 30u}) traj.terms.push_back({k::future_position, ahead});
    for (std::uint32_t ahead : {10u, 20u, 30u}) traj.terms.push_back({k::future_direction, ahead});
    l.groups.push_back(std::move(traj));
    return l;
}

/// Anything that writes a fixed number of floats per frame of a clip's kinematics.
template <class E>
concept feature_extractor = requires(const E& e, const clip_kinematics& k, std::size_t frame, std::span<float> out) {
    { e.dimension() } -> std::convertible_to<std::size_t>;
    e.extract(k, frame, out);
};

/// Evaluates a layout: the raw (not normalised) features of one frame. `learned` holds the clip's
/// learned codes (frame-major, learned_code_size() per frame; pose_window_encoder::encode), read by
/// a learned_code term; without them such a term is zeros.
struct layout_extractor {
    const feature_layout* layout;
    std::span<const float> learned = {};

    std::size_t dimension() const noexcept { return layout->dimension(); }

    void extract(const clip_kinematics& k, std::size_t f, std::span<float> out) const noexcept {
        const auto& cf = k.frames[f];
        const std::size_t last = k.frame_count ? k.frame_count - 1 : 0;
        std::size_t o = 0;
        auto put3 = [&](const vec3d& v) {
            out[o++] = float(v.x()), out[o++] = float(v.y()), out[o++] = float(v.z());
        };
        auto put2 = [&](const vec2d& v) { out[o++] = float(v.x()), out[o++] = float(v.y()); };
        for (const auto& g : layout->groups) {
            for (const auto& t : g.terms) {
                switch (t.kind) {
                case feature_term_kind::joint_position: put3(cf.to_local(k.position(f, t.index))); break;
                case feature_term_kind::joint_velocity: put3(cf.local_direction(k.velocity(f, t.index))); break;
                case feature_term_kind::future_position:
                    // Beyond the clip's end the trajectory stops at its last frame.
                    put2(cf.ground_to_local(k.frames[std::min<std::size_t>(f + t.index, last)].position));
                    break;
                case feature_term_kind::future_direction:
                    put2(cf.ground_direction_to_local(k.frames[std::min<std::size_t>(f + t.index, last)].facing));
                    break;
                case feature_term_kind::learned_code: {
                    const bool have = learned.size() >= (f + 1) * t.index;
                    for (std::size_t i = 0; i < t.index; ++i) out[o++] = have ? learned[f * t.index + i] : 0.0f;
                    break;
                }
                }
            }
        }
    }
};
static_assert(feature_extractor<layout_extractor>);

}  // namespace s2m
