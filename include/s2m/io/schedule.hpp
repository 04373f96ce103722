// Schedule files (interfaces.md, "Schedule"): the paper's (text, location, duration) list.
//
//   {"actions": [{"text": "dance happily", "location": "modest buildings", "duration": 8.0},
//                {"text": "run", "location": "trees"}, {"text": "wave goodbye"}]}
//
// `location` names a scene location or alias (absent or null: where the character is); `duration` is
// seconds (absent or null: the system chooses). Extension: "sentence", the story text an action came
// from (schedulers fill it, the rule-based one cut to 400 bytes with "..." for a run-on sentence; it
// is carried along, never interpreted), and "unmatched": true when the
// scheduler found no motion of the database for the text (it is kept so later stages can report it). Every malformed field is an
// s2m::error naming the JSON pointer; a JSON syntax error names the line. Unknown fields are ignored.
#pragma once

#include <s2m/io/detail/json.hpp>
#include <s2m/io/file.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

struct schedule_action {
    std::string text;
    std::optional<std::string> location;
    std::optional<double> duration;  ///< seconds, > 0
    std::string sentence;            ///< where it came from in the story; may be empty
    bool unmatched = false;          ///< a scheduler found no motion of the database for it (eat)
};

struct action_schedule {
    std::vector<schedule_action> actions;
    std::vector<std::string> warnings;   ///< what the scheduler fell back on (not part of the file)
};

/// Parses and validates a schedule; `file` names it in errors.
inline action_schedule parse_schedule(std::string_view text, std::string_view file = "schedule.json") {
    using nlohmann::json;
    const json j = detail::parse_json(text, file);
    const detail::json_reader r{file};
    r.object(j, "");
    const json& actions = r.required(j, "", "actions");
    if (!actions.is_array()) r.fail("/actions", "must be an array");
    action_schedule s;
    for (std::size_t i = 0; i < actions.size(); ++i) {
        const std::string ptr = "/actions/" + std::to_string(i);
        const json& a = r.object(actions[i], ptr);
        schedule_action act;
        act.text = r.string(r.required(a, ptr, "text"), ptr + "/text");
        if (act.text.find_first_not_of(" \t\r\n") == std::string::npos) r.fail(ptr + "/text", "must not be empty");
        if (const auto* l = r.member(a, "location"); l && !l->is_null()) {
            act.location = r.string(*l, ptr + "/location");
            if (act.location->find_first_not_of(" \t\r\n") == std::string::npos)
                r.fail(ptr + "/location", "must not be empty (leave it out or null for 'where the character is')");
        }
        if (const auto* d = r.member(a, "duration"); d && !d->is_null()) {
            const double v = r.positive(*d, ptr + "/duration");
            // A day is far beyond any story; larger values are typos (milliseconds?) or overflow bait.
            if (v > 86400.0) r.fail(ptr + "/duration", "must be at most 86400 seconds");
            act.duration = v;
        }
        if (const auto* t = r.member(a, "sentence"); t && !t->is_null()) act.sentence = r.string(*t, ptr + "/sentence");
        if (const auto* u = r.member(a, "unmatched"); u && !u->is_null()) {
            if (!u->is_boolean()) r.fail(ptr + "/unmatched", "must be true or false");
            act.unmatched = u->get<bool>();
        }
        s.actions.push_back(std::move(act));
    }
    return s;
}

inline action_schedule read_schedule_file(const std::filesystem::path& file) {
    return parse_schedule(io::read_file(file), file.string());
}

/// The schedule as JSON (the spec's fields in its order; `sentence` when known).
inline nlohmann::ordered_json to_json(const action_schedule& s) {
    nlohmann::ordered_json out;
    out["actions"] = nlohmann::ordered_json::array();
    for (const auto& a : s.actions) {
        nlohmann::ordered_json j;
        j["text"] = a.text;
        if (a.location) j["location"] = *a.location;
        if (a.duration) j["duration"] = *a.duration;
        if (!a.sentence.empty()) j["sentence"] = a.sentence;
        if (a.unmatched) j["unmatched"] = true;
        out["actions"].push_back(std::move(j));
    }
    return out;
}

/// What `s2m schedule` prints: the schedule and its warnings, with one for every action that has no
/// motion in the database and one when the story gave no action at all.
inline nlohmann::ordered_json to_json_with_warnings(const action_schedule& s) {
    auto j = to_json(s);
    j["warnings"] = s.warnings;
    for (std::size_t i = 0; i < s.actions.size(); ++i)
        if (s.actions[i].unmatched)
            j["warnings"].push_back("action " + std::to_string(i) + " '" + s.actions[i].text +
                                    "': no motion of the database matches it");
    if (s.actions.empty()) j["warnings"].push_back("the story describes no action of the character");
    return j;
}

}  // namespace s2m
