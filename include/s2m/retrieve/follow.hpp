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
#include <limits>
#include <span>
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

/// A frame of `clips` to start from when none is given: the one whose trajectory moves least over
/// the layout's horizon (standing still), away from its clip's end; ties to the lower frame.
inline std::uint32_t resting_frame(const motion_database& db, std::span<const std::uint32_t> clips) {
    std::size_t at = 0;   // the future_position term furthest ahead
    std::uint32_t furthest = 0;
    bool found = false;
    for (std::size_t g = 0, o = 0; g < db.layout.groups.size(); ++g)
        for (const auto& t : db.layout.groups[g].terms) {
            if (t.kind == feature_term_kind::future_position && t.index >= furthest) at = o, furthest = t.index, found = true;
            o += t.dimension();
        }
    std::uint32_t best = clips.empty() ? 0 : db.clips[clips.front()].first_frame;
    if (!found) return best;
    double best_d = std::numeric_limits<double>::infinity();
    const auto& nz = db.normalizer;
    for (auto c : clips) {
        const auto& info = db.clips[c];
        const std::uint32_t end = info.frame_count > furthest + 1 ? info.end_frame() - furthest - 1 : info.first_frame;
        for (std::uint32_t f = info.first_frame; f < end; ++f) {
            const auto row = db.normalized_row(f);
            const double x = row[at] / nz.scale[at] + nz.mean[at], z = row[at + 1] / nz.scale[at + 1] + nz.mean[at + 1];
            const double d = x * x + z * z;
            if (d < best_d) best_d = d, best = f;
        }
    }
    return best;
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
