// From a schedule to the timeline's planned actions: locations resolved against the scene, each
// text's manner (manner.hpp), and speeds and default durations measured from the database's clips
// (db/content_speeds.hpp). This is the one place where the schedule stage meets the database's
// numbers; timeline.hpp itself only sees speeds and seconds.
#pragma once

#include <s2m/db/content_speeds.hpp>
#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>
#include <s2m/schedule/manner.hpp>
#include <s2m/schedule/timeline.hpp>

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace s2m::schedule {

/// What the database says about moving: its locomotion contents (slowest first), their speeds, and
/// how long a typical take of anything else lasts.
struct motion_vocabulary {
    std::vector<content_speed> speeds;
    std::vector<std::string> locomotion;   ///< contents whose frames mostly move, by median speed
    std::string walk;                      ///< the content walking to a place uses ("walk", or the slowest)
    double default_action_seconds = 5.0;   ///< median over non-locomotion contents of their median take

    /// A content travels when most of its frames move faster than content_speed_options::moving_speed.
    static motion_vocabulary from(std::vector<content_speed> speeds) {
        motion_vocabulary v;
        std::vector<const content_speed*> moving;
        std::vector<double> still_seconds;
        for (const auto& s : speeds) {
            if (s.moving_fraction > 0.5) moving.push_back(&s);
            else still_seconds.push_back(s.median_clip_seconds);
        }
        std::stable_sort(moving.begin(), moving.end(),
                         [](const content_speed* a, const content_speed* b) { return a->median < b->median; });
        for (const auto* s : moving) v.locomotion.push_back(s->content);
        for (const auto& c : v.locomotion)
            if (c == "walk") v.walk = c;
        if (v.walk.empty() && !v.locomotion.empty()) v.walk = v.locomotion.front();
        if (!still_seconds.empty()) {
            std::sort(still_seconds.begin(), still_seconds.end());
            v.default_action_seconds = still_seconds[still_seconds.size() / 2];
        }
        v.speeds = std::move(speeds);
        return v;
    }

    /// The speeds of a content at a quantile: typical = that quantile, range = its 5th to 95th percentile.
    move_speed speed_of(const std::string& content, double quantile) const {
        const content_speed* s = find_content(speeds, content);
        if (!s || s->moving_frames == 0) return {};
        return {s->at(quantile), s->p05, s->p95};
    }
};

struct planned_schedule {
    std::vector<planned_action> actions;
    std::vector<manner> manners;   ///< one per action
};

/// Resolves every action; an unknown location is an s2m::error naming `file` and the action's
/// JSON pointer, with the scene's names.
inline planned_schedule plan_actions(const action_schedule& sched, const scene& sc, const motion_vocabulary& vocab,
                                     const manner_classifier& manners, std::string_view file = "schedule") {
    planned_schedule out;
    for (std::size_t i = 0; i < sched.actions.size(); ++i) {
        const schedule_action& a = sched.actions[i];
        planned_action p;
        p.text = a.text;
        p.duration = a.duration;
        if (a.location) {
            const scene_location* loc = sc.find_location(*a.location);
            if (!loc) {
                std::string names;
                for (const auto& l : sc.locations) names += (names.empty() ? "" : ", ") + l.name;
                throw error::at_pointer(file, "/actions/" + std::to_string(i) + "/location",
                                        "unknown location '" + *a.location + "' (the scene has: " +
                                            (names.empty() ? "no locations" : names) + ")");
            }
            p.target = loc->position;
            p.location = loc->name;
        }
        manner m = manners.classify(a.text);
        p.locomotion = m.locomotion;
        if (m.locomotion) {
            p.speed = vocab.speed_of(m.content, m.speed_quantile);
            const content_speed* s = find_content(vocab.speeds, m.content);
            p.default_seconds = s && s->median_clip_seconds > 0 ? s->median_clip_seconds : vocab.default_action_seconds;
        } else {
            p.default_seconds = vocab.default_action_seconds;
        }
        out.actions.push_back(std::move(p));
        out.manners.push_back(std::move(m));
    }
    return out;
}

/// Timeline options whose walk (to a non-locomotion action's place) is the database's typical walk.
inline timeline_options walking_options(const motion_vocabulary& vocab) {
    timeline_options o;
    if (!vocab.walk.empty()) o.walk = vocab.speed_of(vocab.walk, 0.5);
    return o;
}

}  // namespace s2m::schedule
