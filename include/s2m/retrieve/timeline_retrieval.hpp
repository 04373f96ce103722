// Text-based motion retrieval along a story's timeline (the paper's section 3.2 as a whole): each
// action's candidate clips by text, then auto-regressive motion matching toward the timeline's
// trajectory S(t). Locomotion follows the path; any other action plays in place at its location for
// its duration, after the walk that brings the character there.
//
//   const auto cands = s2m::plan_candidates(db, matcher, planned.actions);
//   s2m::retrieve_timeline(mm, tl, cands, [&](const s2m::pose<double>& p, const s2m::retrieved_frame& f) {...});
//
// Candidates per action:
//   - its move (a locomotion action, "ran over to the food cart"): the locomotion clips its text asks
//     for (locomotion.hpp: manner and style);
//   - its act (anything else, "danced happily"): the top-K1 clips by text with outliers removed
//     (candidates.hpp); a text with no acceptable clip ("ate a hot dog") is reported and the
//     character stands: the stillest frame of its walking clips (resting_frame), held;
//   - the walk to its place: walking clips in the styles of its act's candidates (a happy dance is
//     walked to happily), else in the normal style, else any walk.
// Frames come out one at a time (timeline_player, or a callback), so the caller can stream them.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/db/motion_database.hpp>
#include <s2m/retrieve/candidates.hpp>
#include <s2m/retrieve/follow.hpp>
#include <s2m/retrieve/locomotion.hpp>
#include <s2m/retrieve/motion_matcher.hpp>
#include <s2m/retrieve/text_match.hpp>
#include <s2m/schedule/timeline.hpp>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace s2m {

/// Which way a move's clips travel relative to the way the character faces.
enum class travel_direction { forward, backward, leftward, rightward };

/// The facing that makes a clip travelling `d` go along `tangent` (unit, ground x z). The character
/// frame's +X is its left (core/character_frame.hpp), so a leftward step faces the tangent turned right.
inline vec2d facing_for_travel(const vec2d& tangent, travel_direction d) noexcept {
    switch (d) {
    case travel_direction::backward: return -tangent;
    case travel_direction::leftward: return {-tangent.y(), tangent.x()};
    case travel_direction::rightward: return {tangent.y(), -tangent.x()};
    default: return tangent;
    }
}

struct action_candidates {
    std::vector<std::uint32_t> move;   ///< locomotion clips for the action's moving spans
    std::vector<std::uint32_t> move_preferred;   ///< of those, the ones the text named best
    /// `move` with walking turns, for a move that has none (a run) while the character faces away
    /// from its path; empty when `move` turns by itself.
    std::vector<std::uint32_t> move_turning;
    /// A move whose text asks for walking backwards or side steps travels that way (its clips are
    /// those contents, the target facing turned to suit).
    travel_direction travel = travel_direction::forward;
    std::vector<std::uint32_t> act;    ///< clips for its in-place span (non-locomotion actions)
    bool matched = true;               ///< false: no clip fits the text; the character stands
    float similarity = 0;              ///< best text similarity
    std::string warning;               ///< why not matched
    /// The text similarity of every clip in `move` and `act`, by clip index (for the report).
    std::vector<clip_similarity> scores;

    float similarity_of(std::uint32_t clip_index) const noexcept {
        const auto it = std::lower_bound(scores.begin(), scores.end(), std::size_t(clip_index),
                                         [](const clip_similarity& s, std::size_t c) { return s.clip < c; });
        return it != scores.end() && it->clip == clip_index ? it->similarity : 0.0f;
    }
};

struct retrieval_options {
    candidate_options candidates;
    locomotion_choice_options locomotion;
    /// Narrow a move's clips to those near its planned speed (locomotion.hpp). Off: measured on the
    /// default story, the few slow takes of the default database (straight, or turning at half a
    /// walk's speed) followed "walk slowly" worse (20 m off) than the normal walks at their own pace
    /// (0.7 m off on arrival).
    bool match_speed = false;
    /// Add walking turns to moves whose clips have none (runs, dashes): see plan_candidates.
    bool turns_for_moves = true;
};

namespace detail {
/// Walking clips (the "walk" family) of the given styles; if none, of the normal style; if none, all.
inline std::vector<std::uint32_t> walks_in_styles(const motion_database& db, const std::vector<std::string>& styles) {
    const auto walks = locomotion_clips(db, [](const db_clip& c) { return c.labels.content.rfind("walk", 0) == 0; });
    for (const std::vector<std::string>& want : {styles, std::vector<std::string>{"normal"}}) {
        std::vector<std::uint32_t> out;
        for (auto c : walks)
            if (std::find(want.begin(), want.end(), db.clips[c].labels.style) != want.end()) out.push_back(c);
        if (!out.empty()) return out;
    }
    return walks.empty() ? locomotion_clips(db) : walks;
}
/// Walking backwards and side steps: when the text's best clip is one of those contents (and better
/// than every forward-locomotion clip), the move's candidates are that content's clips, the ones
/// within 0.95 of the best preferred, and the character travels that way.
inline bool sideways_or_backward(const motion_database& db, std::span<const float> scores, action_candidates& c) {
    static constexpr std::pair<std::string_view, travel_direction> kinds[] = {
        {"walk-back", travel_direction::backward}, {"walk-left", travel_direction::leftward}, {"walk-right", travel_direction::rightward}};
    float best_forward = 0, best = 0;
    std::size_t best_clip = db.clips.size();
    for (auto k : locomotion_clips(db)) best_forward = std::max(best_forward, scores[k]);
    for (std::size_t k = 0; k < db.clips.size(); ++k)
        for (const auto& [content, dir] : kinds)
            if (db.clips[k].labels.content == content && scores[k] > best) best = scores[k], best_clip = k;
    if (best_clip == db.clips.size() || best <= best_forward) return false;
    const std::string& content = db.clips[best_clip].labels.content;
    for (const auto& [name, dir] : kinds)
        if (content == name) c.travel = dir;
    for (std::uint32_t k = 0; k < db.clips.size(); ++k) {
        if (db.clips[k].labels.content != content) continue;
        c.move.push_back(k);
        if (scores[k] >= 0.95f * best) c.move_preferred.push_back(k);
    }
    c.similarity = best;
    return true;
}
}  // namespace detail

template <class Matcher>
std::vector<action_candidates> plan_candidates(const motion_database& db, const Matcher& matcher,
                                               std::span<const schedule::planned_action> actions,
                                               const retrieval_options& o = {}) {
    std::vector<action_candidates> out;
    std::vector<float> scores(db.clips.size());
    const std::vector<float> speeds = o.match_speed ? clip_speeds(db) : std::vector<float>{};
    for (const auto& a : actions) {
        action_candidates c;
        matcher.scores(a.text, scores);
        if (a.locomotion && detail::sideways_or_backward(db, scores, c)) {
            // handled: c.move, c.travel set
        } else if (a.locomotion) {
            const auto choice = o.match_speed ? choose_locomotion(db, scores, o.locomotion, speeds, a.speed.typical)
                                              : choose_locomotion(db, scores, o.locomotion);
            c.move = choice.clips;
            c.move_preferred = choice.preferred.empty() ? choice.clips : choice.preferred;
            c.similarity = choice.best_similarity;
            // Runs and dashes have no turning takes: a run that starts facing away from its path
            // runs off (measured: 20 m off on a story set's "then I run to the cafe" after a dance).
            // move_turning adds walking turns; the player uses it while the character faces away
            // from where the path goes (timeline_player).
            if (o.turns_for_moves) {
                const bool turns = std::any_of(c.move.begin(), c.move.end(), [&](std::uint32_t k) {
                    return db.clips[k].labels.content.rfind("walk-turn", 0) == 0;
                });
                if (!turns) {
                    std::vector<std::string> styles;
                    for (auto k : c.move_preferred) styles.push_back(db.clips[k].labels.style);
                    c.move_turning = c.move;
                    for (auto k : detail::walks_in_styles(db, styles))
                        if (db.clips[k].labels.content.rfind("walk-turn", 0) == 0) c.move_turning.push_back(k);
                }
            }
        } else {
            const auto set = select_candidates(db, top_k(scores, o.candidates.k1), o.candidates);
            c.similarity = set.similarity.empty() ? 0.0f : set.similarity.front();
            std::vector<std::string> styles;
            if (set.matched) {
                c.act = set.clips;
                for (auto k : set.clips) {
                    const auto& s = db.clips[k].labels.style;
                    if (std::find(styles.begin(), styles.end(), s) == styles.end()) styles.push_back(s);
                }
            } else {
                c.matched = false;
                c.warning = "no motion matches '" + a.text + "' (" + set.warning + "): standing instead";
                c.similarity = scores.empty() ? 0.0f : *std::max_element(scores.begin(), scores.end());
            }
            c.move = detail::walks_in_styles(db, styles);
            if (!set.matched) c.act = c.move;
        }
        for (const auto* list : {&c.move, &c.act, &c.move_turning})
            for (auto k : *list) c.scores.push_back({k, scores[k]});
        std::sort(c.scores.begin(), c.scores.end(), [](const clip_similarity& x, const clip_similarity& y) { return x.clip < y.clip; });
        c.scores.erase(std::unique(c.scores.begin(), c.scores.end(),
                                   [](const clip_similarity& x, const clip_similarity& y) { return x.clip == y.clip; }),
                       c.scores.end());
        out.push_back(std::move(c));
    }
    return out;
}

/// What an output frame of a timeline was made of.
struct retrieved_frame {
    matched_frame match;
    std::size_t action = 0;
    bool moving = false;
};

/// The timeline's trajectory as a trajectory_target; on a move that travels backwards or sideways
/// (action_candidates::travel) the facing is turned to suit.
struct timeline_target {
    const schedule::timeline* tl;
    std::span<const action_candidates> cands = {};
    target_sample operator()(double t) const {
        const auto s = tl->at(t);
        vec2d facing(s.facing.x, s.facing.z);
        if (s.moving && !cands.empty()) facing = facing_for_travel(facing, cands[std::min(s.action, cands.size() - 1)].travel);
        return {vec2d(s.position.x, s.position.z), facing};
    }
};

/// Plays a timeline frame by frame (pull style, so that a caller can stream, pause between frames
/// and interleave other work, as the browser must): frame 0 is the first pose, then one frame per
/// next() until frame_count(). The matcher, timeline and candidates must outlive the player.
class timeline_player {
public:
    timeline_player(motion_matcher& mm, const schedule::timeline& tl, std::span<const action_candidates> cands)
        : mm_(&mm), tl_(&tl), cands_(cands), target_{&tl, cands},
          n_(cands.empty() ? 0 : std::size_t(std::llround(tl.duration() / mm.frame_time())) + 1) {}

    /// round(duration * fps) + 1 frames (none without candidates).
    std::size_t frame_count() const noexcept { return n_; }
    /// Frames made so far.
    std::size_t position() const noexcept { return f_; }
    bool done() const noexcept { return f_ >= n_; }

    /// Makes the next frame: its world pose (local rotations) into `out`, what it was made of returned.
    retrieved_frame next(pose<double>& out) {
        if (done()) throw error("timeline_player", "next() after the last frame");
        if (f_ == 0) return first(out);
        const auto s = tl_->at(double(f_) * mm_->frame_time());
        const auto& want = set_for(s);
        if (&want != current_) {
            current_ = &want;
            mm_->set_candidates(want, preferred_for(s));
            if (standing(s)) mm_->hold(resting_frame(mm_->database(), want));
        }
        const auto& info = mm_->advance(target_, out);
        ++f_;
        return {info, s.action, s.moving};
    }

private:
    motion_matcher* mm_;
    const schedule::timeline* tl_;
    std::span<const action_candidates> cands_;
    timeline_target target_;
    std::size_t n_ = 0, f_ = 0;
    const std::vector<std::uint32_t>* current_ = nullptr;
    bool turning_ = false;

    const action_candidates& of(const schedule::timeline_sample& s) const { return cands_[std::min(s.action, cands_.size() - 1)]; }
    const std::vector<std::uint32_t>& set_for(const schedule::timeline_sample& s) {
        const auto& c = of(s);
        if (!(s.moving || c.act.empty())) return c.act;
        if (c.move_turning.empty() || !s.moving) return c.move;
        // Facing away from where the path goes half a second ahead: turn on walking turns first
        // (with hysteresis, so the set does not flicker at the threshold).
        const auto ahead = tl_->at(double(f_) * mm_->frame_time() + 0.5).position;
        const vec2d to(ahead.x - mm_->character().position.x(), ahead.z - mm_->character().position.y());
        const double len = to.norm();
        if (len > 0.2) {
            const double cos_angle = to.dot(mm_->character().facing) / (len * mm_->character().facing.norm());
            if (cos_angle < 0.5) turning_ = true;          // more than 60 degrees away
            else if (cos_angle > 0.94) turning_ = false;   // within 20 degrees
        }
        return turning_ ? c.move_turning : c.move;
    }
    std::span<const std::uint32_t> preferred_for(const schedule::timeline_sample& s) const {
        const auto& c = of(s);
        if (s.moving || c.act.empty()) return c.move_preferred;
        return {};
    }
    // An in-place action with no motion stands: the stillest frame of its walking clips, held.
    bool standing(const schedule::timeline_sample& s) const { return !s.moving && !of(s).matched; }

    retrieved_frame first(pose<double>& out) {
        const auto s = tl_->at(0.0);
        current_ = &set_for(s);
        mm_->set_candidates(*current_, preferred_for(s));
        if (standing(s)) mm_->hold(resting_frame(mm_->database(), *current_));
        const target_sample t0 = target_(0.0);
        mm_->start(resting_frame(mm_->database(), *current_), character_frame<double>{t0.position, t0.facing});
        if (out.rotations.size() != mm_->database().joint_count()) out = pose<double>(mm_->database().joint_count());
        mm_->current_pose(out);
        ++f_;
        return {mm_->current_info(), s.action, s.moving};
    }
};

/// Plays the timeline from its start: round(duration * fps) + 1 frames, each handed to
/// `on_frame(const pose<double>&, const retrieved_frame&)` (world pose, local rotations).
template <class OnFrame>
void retrieve_timeline(motion_matcher& mm, const schedule::timeline& tl, std::span<const action_candidates> cands,
                       OnFrame&& on_frame) {
    timeline_player player(mm, tl, cands);
    pose<double> p(mm.database().joint_count());
    while (!player.done()) {
        const retrieved_frame f = player.next(p);
        on_frame(static_cast<const pose<double>&>(p), f);
    }
}

}  // namespace s2m
