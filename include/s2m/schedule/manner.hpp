// The manner of an action text, as far as the timeline needs it: does the character travel ("run to
// the trees", "walked back slowly", "we went over"), in which of the database's locomotion contents
// (walk, run, dash, ...), and at which part of that content's speeds ("slowly" -> the slower walks,
// "stroll" -> a leisurely walk, "hurried" -> the faster ones).
//
// All of it comes from WordNet (text/lexicon.hpp), with a handful of anchors, not word lists. The
// text's first word that can be a verb is its verb:
//   - travel: a verb travels when one of its first four senses that the lexicographers filed under
//     verb.motion has travel.v.01 ("change location; move, travel, proceed, go") among
//     its hypernyms (run, walk, stroll, jog, hurry, go, return...; dance, wave and bow do not);
//   - content: the locomotion content whose head verb's first sense (walk.v.01, run.v.01, dash.v.01)
//     is nearest above the verb's sense (stroll -> walk, jog -> run, sprint -> run); else walking;
//   - speed: the adjective clusters of slow.a.01 and fast.a.01 and of what they "also see"
//     (unhurried, gradual; hurried, sudden), heads and similar_to satellites (sluggish, leisurely,
//     quick, rapid...), judge the text's adjectives and, through their pertainyms, its adverbs
//     (slowly -> slow, quickly -> quick), in the text or, when it has none, in the verb's definition
//     (stroll: "walk leisurely and with no apparent aim"; dash: "run or move very quickly or
//     hastily"). Slow moves at quantile 0.2 of the content's speeds, fast at 0.8.
#pragma once

#include <s2m/text/lexicon.hpp>

#include <algorithm>
#include <cctype>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace s2m::schedule {

using pos = part_of_speech;
using relation = synset_relation;

struct manner {
    bool locomotion = false;
    std::string content;          ///< locomotion: the database content ("walk", "run", ...)
    double speed_quantile = 0.5;  ///< where in that content's speeds: 0.2 slow, 0.5 typical, 0.8 fast
    std::string verb;             ///< the verb lemma that decided it (empty when none)
    int pace = 0;                 ///< -1 slow, 0 neutral, +1 fast (the words' verdict)
};

struct manner_options {
    double slow_quantile = 0.2, fast_quantile = 0.8;
    int senses = 4;       ///< a verb's first senses that may make it travel (verb.motion ones)
    int max_depth = 6;    ///< hypernym steps searched
};

/// Lowercase ASCII words of a text (letters, digits, apostrophes and hyphens inside words).
inline std::vector<std::string> words_of(std::string_view text) {
    std::vector<std::string> out;
    std::string w;
    for (char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (std::isalnum(c) || ((ch == '\'' || ch == '-') && !w.empty())) {
            w += static_cast<char>(std::tolower(c));
        } else if (!w.empty()) {
            out.push_back(std::move(w));
            w.clear();
        }
    }
    if (!w.empty()) out.push_back(std::move(w));
    for (auto& x : out)
        while (!x.empty() && (x.back() == '\'' || x.back() == '-')) x.pop_back();
    return out;
}

class manner_classifier {
public:
    /// `locomotion_contents`: the database's contents that travel (e.g. walk, run, dash, walk-back);
    /// the first word of each name is its head verb. "walk" (or the first) is the default.
    manner_classifier(const lexicon& lex, std::span<const std::string> locomotion_contents, manner_options options = {})
        : lex_(&lex), options_(options) {
        travel_ = lex.synset_named("travel.v.01");
        for (auto [name, anchors] : {std::pair{"slow.a.01", &slow_}, std::pair{"fast.a.01", &fast_}}) {
            const auto anchor = lex.synset_named(name);
            if (!anchor) continue;
            anchors->push_back(*anchor);
            for (const auto& l : lex.links(*anchor, relation::also_see)) anchors->push_back(l.target);
        }
        for (const auto& c : locomotion_contents) {
            const std::string verb = c.substr(0, c.find('-'));
            if (verb != c) continue;  // walk-back, walk-left...: variants of their head's motion
            const auto s = lex.senses(verb, pos::verb);
            if (!s.empty()) heads_.push_back({c, s[0]});
        }
        for (const auto& c : locomotion_contents)
            if (c == "walk") default_ = c;
        if (default_.empty() && !locomotion_contents.empty()) default_ = locomotion_contents.front();
    }

    manner classify(std::string_view text) const {
        manner m;
        const auto words = words_of(text);
        // The first word that can be a verb decides (an action text leads with its verb; a later
        // word is more often a noun: "eat a hot dog", where dog.v.01 would chase).
        std::optional<synset_id> sense;
        for (const auto& w : words) {
            if (!lex_->is_verb(w)) continue;
            sense = travelling_sense(w);
            if (sense)
                if (const auto l = lex_->lemmas(w, pos::verb); !l.empty()) m.verb = l.front();
            break;
        }
        if (!sense) return m;
        m.locomotion = true;
        m.content = default_;
        // The nearest head above the sense; or, one step weaker, a head right below it (hurry, whose
        // sense is run's parent, runs). Ties go to the first content given (pass the slower first).
        double best = options_.max_depth + 1;
        for (const auto& a : lex_->hypernym_closure(*sense, options_.max_depth))
            for (const auto& h : heads_)
                if (h.sense == a.synset && a.depth < best) {
                    best = a.depth;
                    m.content = h.content;
                }
        for (const auto& h : heads_)
            for (const auto& l : lex_->links(h.sense, relation::hypernym))
                if (l.target == *sense && 1.5 < best) {
                    best = 1.5;
                    m.content = h.content;
                }
        int pace = 0;
        for (const auto& w : words) pace += pace_of_word(w);
        // The verb's own manner (stroll: "walk leisurely and with no apparent aim"), unless it is the
        // content's head itself, whose definition only says how it differs from the others ("run:
        // move fast by using one's feet").
        const bool head = best == 0;
        if (pace == 0 && !head)
            for (const auto& w : words_of(lex_->definition(*sense))) pace += pace_of_word(w);
        m.pace = pace > 0 ? 1 : pace < 0 ? -1 : 0;
        m.speed_quantile = m.pace > 0 ? options_.fast_quantile : m.pace < 0 ? options_.slow_quantile : 0.5;
        return m;
    }

    /// -1 for a slow word ("slowly", "leisurely"), +1 for a fast one ("quickly", "briskly"), else 0.
    int pace_of_word(std::string_view w) const {
        // An adverb through what it pertains to (slowly -> slow), once; then the word as an adjective.
        if (lex_->is_adverb(w))
            for (const auto& adj : lex_->pertainyms(w, pos::adverb))
                if (const int v = pace_of_adjective(adj)) return v;
        return pace_of_adjective(w);
    }

private:
    struct head_verb {
        std::string content;
        synset_id sense;
    };

    std::optional<synset_id> travelling_sense(std::string_view w) const {
        if (!travel_) return std::nullopt;
        const auto senses = lex_->synsets(w, pos::verb);
        const auto n = std::min<std::size_t>(senses.size(), std::size_t(std::max(options_.senses, 1)));
        for (std::size_t i = 0; i < n; ++i) {
            // Only senses the lexicographers filed under motion: greet.v.01 reaches travel.v.01 through
            // address and approach, but greeting is communication.
            if (lex_->lexname(senses[i]) != "verb.motion") continue;
            for (const auto& a : lex_->hypernym_closure(senses[i], options_.max_depth))
                if (a.synset == *travel_) return senses[i];
        }
        return std::nullopt;
    }

    int pace_of_synset(synset_id s) const {
        auto is = [&](const std::vector<synset_id>& anchors) {
            for (synset_id a : anchors) {
                if (s == a) return true;
                for (const auto& l : lex_->links(s, relation::similar_to))
                    if (l.target == a) return true;
            }
            return false;
        };
        if (is(slow_)) return -1;
        if (is(fast_)) return 1;
        return 0;
    }
    int pace_of_adjective(std::string_view adj) const {
        for (synset_id s : lex_->synsets(adj, pos::adjective))
            if (const int v = pace_of_synset(s)) return v;
        return 0;
    }
    const lexicon* lex_;
    manner_options options_;
    std::optional<synset_id> travel_;
    std::vector<synset_id> slow_, fast_;   // slow.a.01 / fast.a.01 and what they "also see"
    std::vector<head_verb> heads_;
    std::string default_;
};

}  // namespace s2m::schedule
