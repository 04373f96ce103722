// The scheduler stage's interface: anything that turns a story, on a scene, into a schedule (the
// paper's (text, location, duration) list). The rule-based scheduler is the embedded default; an LLM
// scheduler or a user's own plugs in the same way, and the pipeline only sees this concept.
#pragma once

#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>

#include <concepts>
#include <string_view>

namespace s2m::schedule {

/// `s.schedule(story, scene)` gives the actions in the order they happen; each action's location (if
/// any) names a location of the scene; `sentence` says where in the story it came from.
template <class S>
concept story_scheduler = requires(const S& s, std::string_view story, const scene& sc) {
    { s.schedule(story, sc) } -> std::convertible_to<action_schedule>;
};

}  // namespace s2m::schedule
