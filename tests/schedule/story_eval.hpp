// Scores a scheduler on the story set of tests/fixtures/stories/ (written before the rules were
// tuned): expected actions found in order (a longest common subsequence over "same action": the same
// verb lemma, or for travelling verbs the same locomotion content), and, of those, the ones whose
// location is right, where a missing location means the place the character is at (the last place
// it went to).
#pragma once

#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>
#include <s2m/schedule/manner.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace s2m::test {

struct story_case {
    std::string id, story;
    std::vector<schedule_action> expected;
};

inline std::vector<story_case> load_stories(const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<story_case> out;
    for (const auto& f : files) {
        std::ifstream in(f);
        const auto j = nlohmann::json::parse(in);
        story_case c;
        c.id = j.at("id").get<std::string>();
        c.story = j.at("story").get<std::string>();
        for (const auto& a : j.at("expected")) {
            schedule_action x;
            x.text = a.at("text").get<std::string>();
            if (!a.at("location").is_null()) x.location = a.at("location").get<std::string>();
            if (!a.at("duration").is_null()) x.duration = a.at("duration").get<double>();
            c.expected.push_back(std::move(x));
        }
        out.push_back(std::move(c));
    }
    return out;
}

struct story_score {
    std::size_t expected = 0, found = 0, located = 0, produced = 0, timed = 0, durations = 0;
    std::vector<std::string> diffs;   ///< what went wrong: missed, extra and misplaced actions
};

/// What an action is, for comparing: the travelling content, or the verb's lemma.
inline std::string action_key(const schedule_action& a, const lexicon& lex, const schedule::manner_classifier& manners) {
    const auto m = manners.classify(a.text);
    if (m.locomotion) return "travel:" + m.content;
    auto w = schedule::words_of(a.text);
    // "side-step": the lexicon's verb is "sidestep" (the scheduler reads it the same way).
    for (auto& x : w)
        if (x.find('-') != std::string::npos && !lex.is_verb(x) && !lex.is_noun(x)) {
            std::string joined;
            for (char ch : x)
                if (ch != '-') joined += ch;
            if (lex.is_verb(joined)) x = joined;
        }
    for (const auto& x : w)
        if (lex.is_verb(x)) {
            const auto l = lex.lemmas(x, part_of_speech::verb);
            return l.empty() ? x : l.front();
        }
    return w.empty() ? std::string() : w.front();
}

/// The effective places: each action's location, or the place the character last went to.
inline std::vector<std::string> places(const std::vector<schedule_action>& acts) {
    std::vector<std::string> out;
    std::string here = "(start)";
    for (const auto& a : acts) {
        if (a.location) here = *a.location;
        out.push_back(here);
    }
    return out;
}

inline story_score score(const std::vector<schedule_action>& got, const std::vector<schedule_action>& want,
                         const lexicon& lex, const schedule::manner_classifier& manners) {
    story_score s;
    s.expected = want.size();
    s.produced = got.size();
    std::vector<std::string> g, w;
    for (const auto& a : got) g.push_back(action_key(a, lex, manners));
    for (const auto& a : want) w.push_back(action_key(a, lex, manners));
    const auto gp = places(got), wp = places(want);
    // LCS, then walk it back counting located matches and durations.
    std::vector<std::vector<int>> L(g.size() + 1, std::vector<int>(w.size() + 1, 0));
    for (std::size_t i = g.size(); i-- > 0;)
        for (std::size_t j = w.size(); j-- > 0;)
            L[i][j] = g[i] == w[j] ? L[i + 1][j + 1] + 1 : std::max(L[i + 1][j], L[i][j + 1]);
    auto where = [](const std::string& p) { return p == "(start)" ? std::string("where it started") : p; };
    std::size_t i = 0, j = 0;
    for (; i < g.size() && j < w.size();) {
        if (g[i] == w[j]) {
            ++s.found;
            s.located += gp[i] == wp[j];
            if (gp[i] != wp[j])
                s.diffs.push_back("misplaced: '" + got[i].text + "' at " + where(gp[i]) + ", expected '" + want[j].text +
                                  "' at " + where(wp[j]));
            if (want[j].duration) {
                ++s.durations;
                s.timed += got[i].duration && std::abs(*got[i].duration - *want[j].duration) < 1e-6;
            }
            ++i;
            ++j;
        } else if (L[i + 1][j] >= L[i][j + 1]) {
            s.diffs.push_back("extra: '" + got[i].text + "' at " + where(gp[i]));
            ++i;
        } else {
            s.diffs.push_back("missed: '" + want[j].text + "' at " + where(wp[j]));
            ++j;
        }
    }
    for (; i < g.size(); ++i) s.diffs.push_back("extra: '" + got[i].text + "' at " + where(gp[i]));
    for (; j < w.size(); ++j) s.diffs.push_back("missed: '" + want[j].text + "' at " + where(wp[j]));
    return s;
}

}  // namespace s2m::test
