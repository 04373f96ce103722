// Everything the pipeline decides before the first frame: the schedule of a story, its actions
// resolved on the scene, the timeline S(t) with its obstacle-free paths, and each action's candidate
// clips. All of it is O(actions), small next to the motion, so it is made up front; the motion
// itself streams (motion_stream.hpp).
//
//   s2m::story_planner planner(db, lex);                       // once per database
//   s2m::story_plan plan = planner.plan(schedule, scene, matcher, options);
#pragma once

#include <s2m/db/content_speeds.hpp>
#include <s2m/db/motion_database.hpp>
#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>
#include <s2m/path/planner.hpp>
#include <s2m/retrieve/motion_matcher.hpp>
#include <s2m/retrieve/timeline_retrieval.hpp>
#include <s2m/schedule/manner.hpp>
#include <s2m/schedule/plan.hpp>
#include <s2m/schedule/scheduler.hpp>
#include <s2m/schedule/timeline.hpp>
#include <s2m/text/lexicon.hpp>

#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

/// How transitions between retrieved clips are made.
enum class blend_method {
    none,       ///< cut straight to the new clip
    inertial,   ///< inertialisation (blend/inertialization.hpp), inside the matcher
    pmt,        ///< the Progressive Mask Transformer (needs trained weights and a blender)
    slerp       ///< cuts replaced by slerped rotations and a linear root (the in-betweening baseline)
};

inline std::string_view to_string(blend_method b) noexcept {
    switch (b) {
    case blend_method::none: return "none";
    case blend_method::inertial: return "inertial";
    case blend_method::pmt: return "pmt";
    default: return "slerp";
    }
}

struct pipeline_options {
    double radius = 0.3;            ///< the character's radius for path finding, m
    std::uint64_t seed = 0;         ///< the matcher's random choice among the top-K2
    blend_method blend = blend_method::inertial;
    retrieval_options retrieval;
    matching_options matching;      ///< its seed and inertialize are set from the fields above
};

/// Scores every clip of the database for an action text (retrieve/text_match.hpp's text_matcher).
template <class M>
concept clip_scorer = requires(const M& m, std::string_view text, std::span<float> out) { m.scores(text, out); };

/// Milliseconds per stage, for the report.
struct stage_timing {
    double schedule = 0, path = 0, candidates = 0;
};

struct story_plan {
    action_schedule schedule;
    schedule::planned_schedule planned;
    schedule::timeline timeline;
    std::vector<action_candidates> candidates;   ///< one per action
    std::vector<std::string> warnings;           ///< every fallback so far: scheduler, places, texts
    double frame_time = 1.0 / 30.0;
    std::size_t frame_count = 0;                 ///< round(duration / frame_time) + 1
    stage_timing timing;
};

/// What planning needs of a database, built once and shared by every story (batch mode).
class story_planner {
public:
    story_planner(const motion_database& db, const lexicon& lex)
        : db_(&db), vocab_(schedule::motion_vocabulary::from(measure_content_speeds(db))),
          manners_(lex, vocab_.locomotion) {
        if (db.clips.empty()) throw error("story planner", "the database has no clips");
        frame_time_ = db.clips.front().frame_time;
    }

    const motion_database& database() const noexcept { return *db_; }
    const schedule::motion_vocabulary& vocabulary() const noexcept { return vocab_; }

    /// A ready schedule on a scene. `file` names the schedule in errors (an unknown location is an
    /// s2m::error with its JSON pointer).
    template <clip_scorer Matcher>
    story_plan plan(action_schedule sched, const scene& sc, const Matcher& matcher, const pipeline_options& o = {},
                    std::string_view file = "schedule") const {
        using clock = std::chrono::steady_clock;
        story_plan out;
        const auto t0 = clock::now();
        out.schedule = std::move(sched);
        out.warnings = out.schedule.warnings;
        out.planned = schedule::plan_actions(out.schedule, sc, vocab_, manners_, file);
        const path::planner finder(sc.to_world(), o.radius);
        out.timeline = schedule::plan_timeline(out.planned.actions, finder, sc.start_position, sc.start_facing,
                                               schedule::walking_options(vocab_));
        for (const auto& w : out.timeline.warnings()) out.warnings.push_back(w);
        const auto t1 = clock::now();
        out.candidates = plan_candidates(*db_, matcher, out.planned.actions, o.retrieval);
        for (const auto& c : out.candidates)
            if (!c.warning.empty()) out.warnings.push_back(c.warning);
        const auto t2 = clock::now();
        out.frame_time = frame_time_;
        out.frame_count = out.candidates.empty() ? 0 : std::size_t(std::llround(out.timeline.duration() / frame_time_)) + 1;
        out.timing.path = ms(t1 - t0);
        out.timing.candidates = ms(t2 - t1);
        return out;
    }

    /// A story through a scheduler (schedule/scheduler.hpp's story_scheduler), then plan().
    template <class Scheduler, clip_scorer Matcher>
        requires schedule::story_scheduler<Scheduler>
    story_plan plan_story(std::string_view story, const scene& sc, const Scheduler& scheduler, const Matcher& matcher,
                          const pipeline_options& o = {}) const {
        const auto t0 = std::chrono::steady_clock::now();
        action_schedule sched = scheduler.schedule(story, sc);
        const double schedule_ms = ms(std::chrono::steady_clock::now() - t0);
        story_plan out = plan(std::move(sched), sc, matcher, o, "story schedule");
        out.timing.schedule = schedule_ms;
        return out;
    }

private:
    const motion_database* db_;
    schedule::motion_vocabulary vocab_;
    schedule::manner_classifier manners_;
    double frame_time_ = 1.0 / 30.0;

    template <class D> static double ms(D d) { return std::chrono::duration<double, std::milli>(d).count(); }
};

}  // namespace s2m
