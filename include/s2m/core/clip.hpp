// A clip: a take of motion on one skeleton, as local joint transforms per frame.
//
// Structure of arrays, frame-major: rotations[f * joint_count + j] is joint j's local rotation at
// frame f, translations[...] its local translation (meters). Joints whose translation is not
// animated carry their skeleton offset, so every frame is a complete pose and FK needs nothing else.
#pragma once

#include <s2m/core/math.hpp>
#include <s2m/core/skeleton.hpp>

#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace s2m {

/// What a clip shows. For Bandai takes: content "walk", style "happy", and a description text.
struct clip_labels {
    std::string content;
    std::string style;
    std::string text;
};

/// A view of one pose: local rotations and translations of every joint.
template <class T> struct pose_view {
    std::span<const quat<T>> rotations;
    std::span<const vec3<T>> translations;
    std::size_t joint_count() const noexcept { return rotations.size(); }
};

/// An owning pose (one frame), e.g. the rest pose or a workspace for blending.
template <class T> struct pose {
    std::vector<quat<T>> rotations;
    std::vector<vec3<T>> translations;

    pose() = default;
    explicit pose(std::size_t joints)
        : rotations(joints, quat<T>::Identity()), translations(joints, vec3<T>::Zero()) {}
    /// The skeleton's rest pose: identity rotations, offsets as translations.
    static pose rest(const skeleton& s) {
        pose p(s.size());
        for (std::size_t j = 0; j < s.size(); ++j) p.translations[j] = s.offsets[j].template cast<T>();
        return p;
    }
    operator pose_view<T>() const noexcept { return {rotations, translations}; }
};

/// Frames per second of a frame time; one written with few digits (0.0333333) snaps to the whole rate.
inline double fps_of_frame_time(double frame_time) noexcept {
    const double f = 1.0 / frame_time;
    const double r = std::round(f);
    return std::abs(f - r) <= 1e-4 * r ? r : f;
}

template <class T> struct basic_clip {
    std::string name;
    clip_labels labels;
    double frame_time = 1.0 / 30.0;   // seconds per frame, as the source gives it
    std::size_t joint_count = 0;
    std::vector<quat<T>> rotations;    // frame_count() * joint_count
    std::vector<vec3<T>> translations; // frame_count() * joint_count

    std::size_t frame_count() const noexcept { return joint_count ? rotations.size() / joint_count : 0; }

    double fps() const noexcept { return fps_of_frame_time(frame_time); }
    double duration() const noexcept { return double(frame_count()) * frame_time; }

    pose_view<T> frame(std::size_t f) const noexcept {
        return {std::span(rotations).subspan(f * joint_count, joint_count),
                std::span(translations).subspan(f * joint_count, joint_count)};
    }
    std::span<quat<T>> rotations_at(std::size_t f) noexcept {
        return std::span(rotations).subspan(f * joint_count, joint_count);
    }
    std::span<vec3<T>> translations_at(std::size_t f) noexcept {
        return std::span(translations).subspan(f * joint_count, joint_count);
    }

    void resize(std::size_t frames, std::size_t joints) {
        joint_count = joints;
        rotations.assign(frames * joints, quat<T>::Identity());
        translations.assign(frames * joints, vec3<T>::Zero());
    }
    void append(pose_view<T> p) {
        rotations.insert(rotations.end(), p.rotations.begin(), p.rotations.end());
        translations.insert(translations.end(), p.translations.begin(), p.translations.end());
    }
};

using clip = basic_clip<double>;

}  // namespace s2m
