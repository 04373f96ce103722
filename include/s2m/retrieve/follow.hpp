// Trajectory following: motion matching over locomotion clips toward a trajectory_target, the
// paper's trajectory-following task (appendix B) and what `s2m follow` runs.
//
//   s2m::motion_matcher mm(db, options);
//   mm.set_candidates(s2m::locomotion_clips(db));
//   mm.start(frame, s2m::character_frame<double>{start, facing});
//   s2m::clip motion = s2m::follow(mm, target, seconds, &frames);
//
// Locomotion is chosen by speed through the features: the trajectory group holds the target's
// positions 1/3, 2/3 and 1 s ahead, so a slow target matches walking frames and a fast one running
// or dashing frames, and the choice changes when the target's speed does.
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/db/motion_database.hpp>
#include <s2m/retrieve/motion_matcher.hpp>

#include <array>
#include <cmath>
#include <functional>
#include <string_view>
#include <vector>

namespace s2m {

/// The Bandai contents that travel forward along a path (side steps and walking backwards face
/// away from the direction of travel, so they are left out).
inline constexpr std::array<std::string_view, 5> forward_locomotion_contents{"walk", "walk-turn-left", "walk-turn-right",
                                                                            "run", "dash"};

/// Clips whose content travels forward and for which `keep(clip)` holds (default: all).
inline std::vector<std::uint32_t> locomotion_clips(const motion_database& db,
                                                   const std::function<bool(const db_clip&)>& keep = {}) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t c = 0; c < db.clips.size(); ++c) {
        const auto& info = db.clips[c];
        bool forward = false;
        for (auto name : forward_locomotion_contents) forward |= info.labels.content == name;
        if (forward && (!keep || keep(info))) out.push_back(c);
    }
    return out;
}

/// Plays the matcher from its current state until `seconds` (frame 0 is the current pose), into a
/// clip of the database skeleton; `frames`, when given, receives what each frame was made of.
template <trajectory_target Target>
clip follow(motion_matcher& mm, const Target& target, double seconds, std::vector<matched_frame>* frames = nullptr) {
    const auto& db = mm.database();
    clip out;
    out.joint_count = db.joint_count();
    out.frame_time = mm.frame_time();
    out.name = "follow";
    const auto n = std::size_t(std::llround(seconds / mm.frame_time())) + 1;
    out.rotations.reserve(n * out.joint_count);
    out.translations.reserve(n * out.joint_count);
    if (frames) frames->clear(), frames->reserve(n);
    pose<double> p(db.joint_count());
    mm.current_pose(p);
    out.append(p);
    if (frames) frames->push_back(mm.current_info());
    for (std::size_t f = 1; f < n; ++f) {
        const auto& info = mm.advance(target, p);
        out.append(p);
        if (frames) frames->push_back(info);
    }
    return out;
}

}  // namespace s2m
