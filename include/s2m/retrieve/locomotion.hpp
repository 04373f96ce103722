// Which locomotion clips an action text asks for: the manners (contents) and styles of the clips
// it fits best. Used by `s2m follow --text` and for the moves of a story ("ran over to the food cart",
// "walked slowly back", and the walk that brings a character to a place, in the action's style).
//
// Of the forward-locomotion clips (follow.hpp), the top K1 by text similarity, and of those the
// ones within `keep_ratio` of the best, name the contents and styles wanted; every locomotion clip
// of a wanted content family and a wanted style is a candidate (at least `min_clips`: the ratio is
// relaxed until there are that many, so "walk slowly" gets the giant's slow walk and other slow ones). Walking brings its turning takes
// along ("walk along a turn" fits a plain "walk" less), so a bend can be followed in any style.
#pragma once

#include <s2m/db/motion_database.hpp>
#include <s2m/retrieve/follow.hpp>

#include <algorithm>
#include <span>
#include <string>
#include <vector>

namespace s2m {

struct locomotion_choice_options {
    std::size_t k1 = 16;
    float min_similarity = 0.1f;   ///< below: the text names no manner; every locomotion clip is kept
    float keep_ratio = 0.95f;
    /// Fewer candidate clips than this cannot steer (a style with two straight takes walks off its
    /// path): the ratio is lowered in steps of 0.05 until this many are candidates.
    std::size_t min_clips = 8;
    /// With a planned speed: clips of the chosen manners whose median speed is outside
    /// [speed / speed_band, speed * speed_band] are dropped, and clips of the same manners in other
    /// styles within the band are added until there are min_clips and every content of the manners
    /// has two (a slow walk gets slow takes, turning ones among them).
    float speed_band = 1.5f;
};

/// The median ground speed of each clip's moving frames, m/s (0 for a clip that stands): the Hips'
/// ground displacement over +-0.25 s, as db/content_speeds.hpp measures a content.
inline std::vector<float> clip_speeds(const motion_database& db) {
    std::vector<float> out(db.clips.size(), 0.0f);
    const std::size_t r = db.root.joint;
    std::size_t slot = db.translated_joints.size();
    for (std::size_t i = 0; i < db.translated_joints.size(); ++i)
        if (db.translated_joints[i] == r) slot = i;
    if (slot == db.translated_joints.size()) return out;
    const std::size_t t = db.translated_joints.size();
    std::vector<float> v;
    for (std::size_t c = 0; c < db.clips.size(); ++c) {
        const auto& info = db.clips[c];
        const auto half = std::uint32_t(std::lround(0.25 / info.frame_time));
        v.clear();
        for (std::uint32_t f = info.first_frame + half; f + half < info.end_frame(); ++f) {
            const vec3f a = db.translations[(f - half) * t + slot], b = db.translations[(f + half) * t + slot];
            const float speed = std::hypot(b.x() - a.x(), b.z() - a.z()) / float(2 * half * info.frame_time);
            if (speed > 0.3f) v.push_back(speed);
        }
        if (v.empty()) continue;
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
        out[c] = v[v.size() / 2];
    }
    return out;
}

struct locomotion_choice {
    std::vector<std::uint32_t> clips;
    /// The clips of the manners and styles the text named best (before the set was widened to
    /// min_clips): motion matching prefers them (motion_matcher::set_candidates).
    std::vector<std::uint32_t> preferred;
    bool matched = true;           ///< false: the text fitted no locomotion clip (all are kept)
    float best_similarity = 0;
};

/// `scores`: one text similarity per database clip (text_matcher::scores).
/// `speeds` (clip_speeds) and `speed` (m/s) are optional: without them the speed plays no part.
inline locomotion_choice choose_locomotion(const motion_database& db, std::span<const float> scores,
                                           const locomotion_choice_options& o = {}, std::span<const float> speeds = {},
                                           double speed = 0) {
    locomotion_choice out;
    const std::vector<std::uint32_t> all = locomotion_clips(db);
    std::vector<std::uint32_t> ranked = all;
    std::stable_sort(ranked.begin(), ranked.end(), [&](std::uint32_t a, std::uint32_t b) { return scores[a] > scores[b]; });
    out.best_similarity = ranked.empty() ? 0.0f : scores[ranked.front()];
    if (ranked.empty() || out.best_similarity < o.min_similarity) {
        out.matched = false;
        out.clips = all;
        return out;
    }
    auto family = [](const std::string& content) { return content.rfind("walk", 0) == 0 ? std::string("walk") : content; };
    auto contains = [](const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); };
    for (float ratio = o.keep_ratio;; ratio -= 0.05f) {
        std::size_t n = 1;
        while (n < std::min(ranked.size(), o.k1) && scores[ranked[n]] >= ratio * out.best_similarity) ++n;
        std::vector<std::string> families, styles;
        for (std::size_t i = 0; i < n; ++i) {
            const auto& l = db.clips[ranked[i]].labels;
            if (!contains(families, family(l.content))) families.push_back(family(l.content));
            if (!contains(styles, l.style)) styles.push_back(l.style);
        }
        out.clips.clear();
        for (auto c : all) {
            const auto& l = db.clips[c].labels;
            if (contains(families, family(l.content)) && contains(styles, l.style)) out.clips.push_back(c);
        }
        if (ratio == o.keep_ratio) out.preferred = out.clips;
        if (out.clips.size() >= o.min_clips || n >= std::min(ranked.size(), o.k1) || ratio <= 0.05f) {
            if (speeds.size() == db.clips.size() && speed > 0) {
                const auto fits = [&](std::uint32_t c) {
                    return speeds[c] >= float(speed) / o.speed_band && speeds[c] <= float(speed) * o.speed_band;
                };
                std::vector<std::uint32_t> kept;
                for (auto c : out.clips)
                    if (fits(c)) kept.push_back(c);
                // Same manners, other styles, best text match first: up to min_clips, and at least
                // two of every content of those manners (a walk needs its turning takes to follow a bend).
                auto add = [&](std::uint32_t c) {
                    if (std::find(kept.begin(), kept.end(), c) == kept.end()) kept.push_back(c);
                };
                for (auto c : ranked)
                    if (kept.size() < o.min_clips && fits(c) && contains(families, family(db.clips[c].labels.content))) add(c);
                for (auto c : all) {
                    const auto& content = db.clips[c].labels.content;
                    if (!fits(c) || !contains(families, family(content))) continue;
                    const auto have = std::count_if(kept.begin(), kept.end(), [&](std::uint32_t k) { return db.clips[k].labels.content == content; });
                    if (have < 2) add(c);
                }
                if (!kept.empty()) {
                    std::sort(kept.begin(), kept.end());
                    out.clips = std::move(kept);
                }
            }
            break;
        }
    }
    return out;
}

}  // namespace s2m
