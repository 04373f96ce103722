// The rule-based scheduler, the embedded default: story text -> (text, location, duration) actions,
// offline, from the WordNet lexicon and the scene's names. No word lists of verbs: what a clause's verb
// means comes from WordNet's lexicographer files (verb.motion, verb.contact, verb.communication,
// verb.consumption, ... are things a character does; verb.perception, verb.emotion, verb.cognition,
// verb.stative, verb.weather and verb.change describe the world or a mind, unless the character does
// them for a stated time: "waits there for five minutes", "I read for 2 minutes"), and who does it from
// the subject (a pronoun, a name, or a noun under person.n.01: "the children" act, "the sun" does not;
// once the character's gender is known, the other pronoun is someone else).
// The few closed-class words English grammar has (pronouns, connectives, number words, auxiliaries
// that only lead to the real verb: decide to, start, continue) are listed: they are grammar, not
// vocabulary.
//
// Per sentence: clauses at commas, semicolons and connectives (and, then, but, before, after, as,
// while, when, where); a clause that only elaborates (", moving to the beat", "as we danced") adds
// nothing, and so does a relative clause (", which is overflowing"); "before X, Y" and "Y after X" put
// X where it happens. Per clause: the first verb that is an action ("made our way to", the way
// construction, is a walk), the manner (-ly adverbs: slowly, happily; "like an old man"), what the
// retrieval needs of the object ("wave goodbye", "with both hands"), the location (a scene name or
// alias, longest first; "there", "it", "where" refer to the last place named; "runs to her", "over to
// them": where that person was said to be; "Our warm-up starts next to the fountain": where the
// character's activity is), the duration ("for ten seconds", "for 2 minutes"; "for a while" 10 s,
// "briefly" 2 s). An action whose verb is far from every motion of the vocabulary (eat, sit, drink) is
// kept and marked unmatched.
#pragma once

#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>
#include <s2m/schedule/manner.hpp>
#include <s2m/schedule/scheduler.hpp>
#include <s2m/text/lexicon.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace s2m::schedule {

struct rule_scheduler_options {
    double a_while_seconds = 10.0;   ///< "for a while", "for some time"
    double briefly_seconds = 2.0;    ///< "briefly", "for a moment"
    int vocabulary_distance = 2;     ///< hypernym steps within which a verb counts as a known motion
};

class rule_scheduler {
public:
    /// `vocabulary`: phrases of the motions the database has (its contents' descriptions); their verbs
    /// decide which actions are matched.
    rule_scheduler(const lexicon& lex, std::span<const std::string> vocabulary, rule_scheduler_options options = {})
        : lex_(&lex), options_(options), travel_(lex, {}) {
        for (const auto& phrase : vocabulary)
            for (const auto& w : words(phrase))
                if (lex.is_verb(w.lower)) {
                    const auto s = lex.synsets(w.lower, part_of_speech::verb);
                    for (std::size_t i = 0; i < std::min<std::size_t>(2, s.size()); ++i) vocab_.push_back(s[i]);
                }
        person_ = lex.synset_named("person.n.01");
        body_part_ = lex.synset_named("body_part.n.01");
        male_ = lex.synset_named("male.n.02");
        female_ = lex.synset_named("female.n.02");
    }

    action_schedule schedule(std::string_view story, const scene& sc) const {
        action_schedule out;
        std::optional<std::string> last_place;     // the last place named, for "there", "it", "where"
        std::optional<std::string> pending_place;  // where the character was said to be, for its next action
        std::vector<std::string> been;             // the places the character went to, in order
        people_places people;                      // where other people were said to be ("she" at the swings)
        character_t protagonist;                   // the first character named ("anna", "the old man"), or "i"/"we"
        bool subject_is_character = false;
        const auto all = sentences(story);
        // A story told in the first person is about "I" or "we"; everyone named is someone else.
        for (const auto& st : all)
            for (const auto& tk : st.tokens)
                if (protagonist.name.empty() && (tk.lower == "i" || tk.lower == "we")) protagonist.name = tk.lower;
        for (const auto& sentence : all) {
            std::vector<planned> acts;
            const auto clauses = split_clauses(sentence.tokens);
            std::optional<std::string> frame_place;   // "Far away at the swings, ...": where the next subject is
            for (std::size_t ci = 0; ci < clauses.size(); ++ci) {
                const clause& c = clauses[ci];
                // ", which is overflowing with rainwater", ", who was playing on the swings": a relative
                // clause describes what came before it; it is no action and does not change who acts,
                // but it places a person it describes.
                if (!c.tokens.empty() && is_any(c.tokens[0].lower, {"which", "who", "whom", "whose"})) {
                    if (c.tokens[0].lower != "which" && ci > 0)
                        if (const auto at = find_place(c.tokens, sc, std::nullopt))
                            for (const auto& k : last_person_keys(clauses[ci - 1].tokens)) people[k] = *at;
                    continue;
                }
                if (c.after_a_while) {
                    schedule_action* before = !acts.empty() ? &acts.back().action
                                              : !out.actions.empty() ? &out.actions.back() : nullptr;
                    if (before && !before->duration) before->duration = options_.a_while_seconds;
                }
                const auto place = find_place(c.tokens, sc, last_place, &people);
                const bool to_person = place && !find_place(c.tokens, sc, last_place).has_value();   // "runs to her"
                const verb_reading v = read_verb(c.tokens, is_any(c.connector, {"after", "before", "once", "until"}));
                const bool gerund_lead = !c.tokens.empty() && ends_with(c.tokens[0].lower, "ing");
                const bool has_subject = v.at && subject_before(c.tokens, *v.at);
                const bool subordinate = is_any(c.connector, {"as", "while", "when", "before", "after", "until", "once"});
                bool character = subject_is_character;
                if (has_subject) character = subject_is_character = is_character(c.tokens, *v.at, protagonist);
                else if (subordinate && !gerund_lead) character = false;   // "after work": no clause at all
                else if (ci == 0 && gerund_lead && clauses.size() > 1)   // "Before heading out, she waved"
                    character = subject_is_character_next(clauses, protagonist);
                if (place) last_place = place;
                if (character) learn_gender(c.tokens, v.at ? *v.at + 1 : 0, protagonist);
                // Someone else is placed: "When his friends called him from the playground", "Far away
                // at the swings, she hears him" (a place that opened the sentence is that subject's).
                if (has_subject) {
                    if (!character) {
                        const auto at = place && place_preposition(c.tokens, sc, *place) != "to" ? place : frame_place;
                        if (at)
                            for (const auto& k : person_keys(c.tokens, *v.at)) people[k] = *at;
                        if (frame_place && pending_place == frame_place) pending_place.reset();
                    }
                    frame_place.reset();
                }

                // A verb of state or mind with the character as subject and a length of time ("waits
                // there for five minutes", "I read for 2 minutes") is something it does for that time.
                const bool timed_state = v.at && !v.lemma.empty() && find_duration(c.tokens).has_value();
                bool acts_now = v.at && (v.action || timed_state) && character && !negated(c.tokens, *v.at);
                // ", moving to the beat of our songs" elaborates; "Picking up a stick, he swung it"
                // (a sentence that opens with it) is the first of two actions.
                const bool opening = ci == 0 && c.connector.empty() && clauses.size() > 1;
                if (v.at && gerund_lead && !has_subject && !(c.connector == "after" || c.connector == "before")) {
                    acts_now = opening && v.action && subject_is_character_next(clauses, protagonist);
                }
                // "In the shade of the grove, ...": where what follows happens.
                if (!v.at && place && ci == 0 && c.connector.empty()) pending_place = frame_place = place;
                // Background ("as we danced", "when I arrived"): no action, but where it puts the
                // character counts. Unless what it goes along with is someone else's doing ("While we
                // walk slowly along the shore, she tells me ..."): then it is the character's action.
                if (is_any(c.connector, {"as", "while", "when"}) &&
                    !(acts_now && c.connector != "when" && other_subject_next(clauses, ci, protagonist))) {
                    if (character && place) pending_place = place;
                    acts_now = false;
                }
                if (!acts_now) {
                    // "Sam stands by the fountain": the character is there for what comes next.
                    if (character && place && v.at && v.positional) pending_place = place;
                    // "Our warm-up starts next to the fountain": where the character's activity is.
                    if (has_subject && !character && place && activity_of_character(c.tokens, *v.at, protagonist))
                        pending_place = place;
                    // "and then around the pond for two minutes": the last action again, elsewhere.
                    // "side-stepped to the left, then to the right": the same step to the other side.
                    const std::string side = side_of(c.tokens);
                    if (!v.at && !acts.empty() && is_any(c.connector, {"and", "then"}) &&
                        (place || find_duration(c.tokens) || !side.empty())) {
                        planned again = acts.back();
                        again.action.text = again.base_text + side;
                        again.action.location = place;
                        again.action.duration = find_duration(c.tokens);
                        acts.push_back(std::move(again));
                    }
                    continue;
                }
                planned p;
                p.base_text = v.way ? way_text(c.tokens, *v.at) : action_text(c.tokens, *v.at, v.words);
                p.action.text = p.base_text + side_of(c.tokens);
                // A place after "to" is where a move goes, but only the target of anything else
                // ("pointed the way to the bus stop", "waved to the vendor at the cart").
                const bool travels = travel_.classify(p.action.text).locomotion;
                const bool toward = place && (to_person || place_preposition(c.tokens, sc, *place) == "to");
                if (place && (travels || !toward)) p.action.location = *place;
                // "and run back": to where the character was before it came here.
                const bool back = std::any_of(c.tokens.begin() + std::ptrdiff_t(*v.at), c.tokens.end(),
                                              [](const token& x) { return x.lower == "back"; });
                // "back to that spot": the return decides, not the last place named.
                const bool named = place && find_place(c.tokens, sc, std::nullopt, &people).has_value();
                if (!named && travels && back && been.size() >= 2) p.action.location = been[been.size() - 2];
                else if (!p.action.location && c.connector == "where" && last_place) p.action.location = *last_place;
                else if (!p.action.location && pending_place) p.action.location = *pending_place;
                pending_place.reset();
                if (p.action.location && (been.empty() || been.back() != *p.action.location)) been.push_back(*p.action.location);
                p.action.duration = find_duration(c.tokens);
                p.action.sentence = excerpt(sentence.text);
                // The way construction moves by its text's verb ("walk"), not by "make".
                p.action.unmatched = !known_motion(v.way ? p.base_text.substr(0, p.base_text.find(' ')) : v.lemma);
                p.order = c.connector == "before" ? 1 : (c.connector == "after" && ci > 0) ? -1 : 0;
                acts.push_back(std::move(p));
            }
            // "Before X, Y": X after the rest; "Y after X": X before the rest.
            std::stable_sort(acts.begin(), acts.end(), [](const planned& x, const planned& y) { return x.order < y.order; });
            for (auto& x : acts) out.actions.push_back(std::move(x.action));
        }
        return out;
    }

private:
    struct token {
        std::string text, lower;
        bool punct = false;
        bool capital = false;
    };
    struct sentence_t {
        std::string text;
        std::vector<token> tokens;
    };
    struct clause {
        std::string connector;   // the connective that opened it ("and", "then", "where", ...), or ""
        std::vector<token> tokens;
        bool after_a_while = false;   // opened by "after a while": what came before lasted a while
    };
    struct planned {
        schedule_action action;
        std::string base_text;   // the text without the side it goes to, for "then to the right"
        int order = 0;
    };
    /// Who the story is about: the first character named ("anna", "man" for "the old man"), "i" or
    /// "we", or "she" for a pronoun before any name; its gender once known ('m', 'f'), from its noun
    /// (man), the pronoun that first refers to it, or a possessive in its own clause ("his sister").
    struct character_t {
        std::string name;
        char gender = 0;
        bool plural = false;
    };
    /// Where other people were last said to be, by the object pronoun that refers to them.
    using people_places = std::map<std::string, std::string, std::less<>>;

    /// The sentence an action came from, as the schedule reports it: whole up to 400 bytes; a longer
    /// one (a story without full stops) is cut at a word before that, with "...", so that n actions of
    /// one run-on sentence cost O(n) and not n copies of the sentence.
    static std::string excerpt(const std::string& text) {
        constexpr std::size_t limit = 400;
        if (text.size() <= limit) return text;
        std::size_t cut = text.rfind(' ', limit);
        if (cut == std::string::npos || cut < limit / 2) {
            cut = limit;
            while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
        }
        return text.substr(0, cut) + "...";
    }

    static bool ends_with(std::string_view s, std::string_view e) {
        return s.size() > e.size() && s.substr(s.size() - e.size()) == e;
    }
    static bool is_any(std::string_view w, std::initializer_list<std::string_view> set) {
        return std::find(set.begin(), set.end(), w) != set.end();
    }

    /// Tokens; a hyphenated word WordNet knows only without the hyphen ("side-step") loses it.
    std::vector<token> tokens_of(std::string_view text) const {
        auto t = words(text);
        for (auto& w : t)
            if (w.lower.find('-') != std::string::npos && !lex_->is_verb(w.lower) && !lex_->is_noun(w.lower)) {
                std::string joined;
                for (char ch : w.lower)
                    if (ch != '-') joined += ch;
                if (lex_->is_verb(joined)) w.lower = joined;
            }
        return t;
    }

    static std::vector<token> words(std::string_view text) {
        std::vector<token> out;
        std::size_t i = 0;
        while (i < text.size()) {
            const auto c = static_cast<unsigned char>(text[i]);
            if (std::isalnum(c)) {
                std::size_t j = i;
                while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '\'' ||
                                           (text[j] == '-' && j + 1 < text.size() &&
                                            std::isalpha(static_cast<unsigned char>(text[j + 1])))))
                    ++j;
                token t;
                t.text = std::string(text.substr(i, j - i));
                if (t.text.size() > 2 && t.text.substr(t.text.size() - 2) == "'s") t.text.resize(t.text.size() - 2);
                t.lower = t.text;
                for (auto& ch : t.lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
                t.capital = std::isupper(c) != 0;
                out.push_back(std::move(t));
                i = j;
            } else {
                if (c == ',' || c == ';' || c == ':' || c == '.' || c == '!' || c == '?')
                    out.push_back({std::string(1, char(c)), std::string(1, char(c)), true, false});
                ++i;
            }
        }
        return out;
    }

    std::vector<sentence_t> sentences(std::string_view story) const {
        std::vector<sentence_t> out;
        std::size_t begin = 0;
        for (std::size_t i = 0; i <= story.size(); ++i) {
            const bool end = i == story.size() || story[i] == '.' || story[i] == '!' || story[i] == '?' ||
                             (story[i] == '\n' && i + 1 < story.size() && story[i + 1] == '\n');
            if (!end) continue;
            std::string_view s = story.substr(begin, i - begin);
            while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
            while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
            if (!s.empty()) {
                sentence_t st;
                st.text = std::string(s) + (i < story.size() && story[i] != '\n' ? std::string(1, story[i]) : "");
                st.tokens = tokens_of(s);
                if (!st.tokens.empty()) out.push_back(std::move(st));
            }
            begin = i + 1;
        }
        return out;
    }

    static std::vector<clause> split_clauses(const std::vector<token>& tokens) {
        std::vector<clause> out(1);
        for (std::size_t i = 0; i < tokens.size(); ++i) {
            const token& t = tokens[i];
            // "after a while" / "after some time": a time phrase, not a clause of its own.
            if (t.lower == "after" && i + 2 < tokens.size() &&
                ((tokens[i + 1].lower == "a" && tokens[i + 2].lower == "while") ||
                 (tokens[i + 1].lower == "some" && tokens[i + 2].lower == "time"))) {
                if (!out.back().tokens.empty()) out.emplace_back();
                out.back().after_a_while = true;
                i += 2;
                continue;
            }
            // "for a while" and "a minute and a half" are lengths of time, not the connectives.
            const bool connective = is_any(t.lower, {"and", "then", "but", "before", "after", "as", "while", "when", "where",
                                                     "once", "until", "afterwards", "later", "finally", "so"}) &&
                                    !(t.lower == "while" && i > 0 && tokens[i - 1].lower == "a") &&
                                    !(t.lower == "and" && i + 2 < tokens.size() && tokens[i + 1].lower == "a" &&
                                      tokens[i + 2].lower == "half");
            if (t.punct || connective) {
                if (!out.back().tokens.empty()) out.emplace_back();
                // The strongest connective of a run ("and then", ", where") names the clause.
                if (connective && (out.back().connector.empty() || !is_any(t.lower, {"and", "then"})))
                    out.back().connector = t.lower;
                continue;
            }
            out.back().tokens.push_back(t);
        }
        if (out.back().tokens.empty()) out.pop_back();
        return out;
    }

    /// What a clause's verb says: where it is, how many words it has ("give up", "call out"),
    /// whether it is something a character does, and whether it only says where one is (stand, sit).
    struct verb_reading {
        std::optional<std::size_t> at;
        std::size_t words = 1;
        bool action = false;
        bool positional = false;
        bool way = false;   ///< "made our way to", "found his way back": the way construction, a move
        std::string lemma;
    };

    static bool closed_class(std::string_view w) {
        return is_any(w, {"i", "we", "he", "she", "they", "you", "it", "the", "a", "an", "our", "my", "his", "her",
                          "their", "to", "by", "of", "in", "on", "at", "for", "with", "from", "over", "back", "up",
                          "down", "around", "there", "here", "then", "also", "all", "both", "some", "so", "that",
                          "this", "two", "three", "them", "us", "together", "very", "just", "still", "not", "far",
                          "away", "out", "off", "one", "old", "young", "little", "big", "first", "next", "soon"});
    }

    /// The clause's verb: the first word that is a verb, past the light verbs that lead to another
    /// (decide to, start, continue, try to). A copula without a progressive ("was tired"), a perfect
    /// ("had promised") or a verb whose first senses all describe the world or a mind is no action.
    /// In a clause of order ("only after she had gone down the slide") a perfect is the action itself.
    verb_reading read_verb(const std::vector<token>& t, bool perfect_acts = false) const {
        verb_reading r;
        std::optional<std::size_t> light;   // a light verb, used when no other verb follows ("we stopped")
        for (std::size_t i = 0; i < t.size(); ++i) {
            const std::string& w = t[i].lower;
            if (closed_class(w)) continue;
            if (ends_with(w, "ly") && lex_->is_adverb(w)) continue;
            if (!lex_->is_verb(w)) continue;
            if (t[i].capital && i == 0 && lex_->is_noun(w) && !lex_->is_verb(w)) continue;
            if (lex_->is_noun(w) && after_determiner(t, i)) continue;   // "the water", "the old man", "our day"
            // "After lunch he made his way": a subject pronoun starts the clause whose verb follows it.
            if (i + 1 < t.size() && is_any(t[i + 1].lower, {"i", "we", "he", "she", "they"})) continue;
            // "this kind of weather": right after a preposition a word is a noun, not the clause's verb.
            if (i > 0 && lex_->is_noun(w) && !ends_with(w, "ing") &&
                is_any(t[i - 1].lower, {"of", "in", "on", "at", "from", "with", "into", "onto", "under", "near", "about",
                                        "across", "through", "behind", "beside"}))
                continue;
            const auto lemma = lex_->lemmas(w, part_of_speech::verb);
            const std::string base = lemma.empty() ? w : lemma.front();
            // The way construction: a verb, a possessive, "way" and a path ("made our way to the
            // playground", "found her way back") says the subject moved along it.
            if (i + 3 < t.size() && possessive(t[i + 1].lower) && t[i + 2].lower == "way") {
                std::size_t k = i + 3;
                while (k < t.size() && ends_with(t[k].lower, "ly") && lex_->is_adverb(t[k].lower)) ++k;
                if (k < t.size() && is_any(t[k].lower, {"to", "toward", "towards", "into", "onto", "back", "home", "across",
                                                        "through", "along", "down", "up", "over", "past", "out", "around"})) {
                    r.at = i;
                    r.lemma = base;
                    r.action = r.way = true;
                    return r;
                }
            }
            if (base == "be") {
                // "was running": the action is the -ing word; "was tired": a state.
                std::size_t k = i + 1;
                while (k < t.size() && ((ends_with(t[k].lower, "ly") && lex_->is_adverb(t[k].lower)) || closed_class(t[k].lower)))
                    ++k;
                if (k < t.size() && ends_with(t[k].lower, "ing") && lex_->is_verb(t[k].lower)) {
                    i = k - 1;
                    continue;
                }
                r.at = i;
                return r;
            }
            if (base == "have") {   // "had promised", "had lunch": background or a state
                std::size_t k = i + 1;
                while (k < t.size() && ends_with(t[k].lower, "ly") && lex_->is_adverb(t[k].lower)) ++k;
                if (perfect_acts && k < t.size() && lex_->is_verb(t[k].lower) && !closed_class(t[k].lower)) {
                    i = k - 1;
                    continue;
                }
                r.at = i;
                return r;
            }
            // "went on to the flower stall", "came back to the bench": going somewhere is a walk there.
            if (is_any(base, {"go", "come", "head", "return"}) && heads_to_place(t, i)) return as_walk(reading_at(t, i, base));
            if (is_any(base, {"do", "decide", "start", "begin", "continue", "try", "want", "seem", "keep", "get", "let",
                              "make", "like", "love", "need", "plan", "manage", "finish", "stop", "go", "learn", "hope"})) {
                if (!light) light = i;
                continue;
            }
            verb_reading v = reading_at(t, i, base);
            // A verb that is no motion the database has but heads somewhere ("stormed over to the
            // crane"): the character walks there.
            if (heads_to_place(t, i) && (!v.action || (!known_motion(v.lemma) && !travel_.classify(v.lemma).locomotion)))
                return as_walk(std::move(v));
            return v;
        }
        if (light) {
            const auto lemma = lex_->lemmas(t[*light].lower, part_of_speech::verb);
            return reading_at(t, *light, lemma.empty() ? t[*light].lower : lemma.front());
        }
        return r;
    }

    static bool negated(const std::vector<token>& t, std::size_t verb) {
        for (std::size_t i = 0; i <= verb + 1 && i < t.size(); ++i)
            if (is_any(t[i].lower, {"not", "never", "n't", "cannot", "didn't", "don't", "doesn't", "couldn't", "won't"}))
                return true;
        return false;
    }

    /// Whether the clause after an opening gerund has the character as its subject.
    bool subject_is_character_next(const std::vector<clause>& clauses, character_t protagonist) const {
        if (clauses.size() < 2) return false;
        const auto v = read_verb(clauses[1].tokens);
        return v.at && subject_before(clauses[1].tokens, *v.at) && is_character(clauses[1].tokens, *v.at, protagonist);
    }

    /// Whether the clause after clauses[ci] has a subject of its own that is someone else.
    bool other_subject_next(const std::vector<clause>& clauses, std::size_t ci, character_t protagonist) const {
        if (ci + 1 >= clauses.size()) return false;
        const auto& t = clauses[ci + 1].tokens;
        const auto v = read_verb(t);
        return v.at && subject_before(t, *v.at) && !is_character(t, *v.at, protagonist) && !person_keys(t, *v.at).empty();
    }

    /// The preposition right before the mention of `place` (its name or an alias) in the clause, or "".
    std::string place_preposition(const std::vector<token>& t, const scene& sc, const std::string& place) const {
        const scene_location* loc = sc.find_location(place);
        if (!loc) return {};
        std::vector<std::string> names{loc->name};
        names.insert(names.end(), loc->aliases.begin(), loc->aliases.end());
        for (std::size_t i = 0; i < t.size(); ++i)
            for (const auto& n : names) {
                const auto nw = words(n);
                if (nw.empty() || i + nw.size() > t.size()) continue;
                bool same = true;
                for (std::size_t k = 0; k < nw.size() && same; ++k) {
                    const auto a = lex_->lemmas(t[i + k].lower, part_of_speech::noun);
                    const auto b = lex_->lemmas(nw[k].lower, part_of_speech::noun);
                    same = (a.empty() ? t[i + k].lower : a.front()) == (b.empty() ? nw[k].lower : b.front());
                }
                if (!same) continue;
                std::size_t j = i;
                while (j > 0 && (determiner(t[j - 1].lower) || lex_->is_adjective(t[j - 1].lower))) --j;
                return j > 0 ? t[j - 1].lower : std::string();
            }
        return {};
    }

    /// Whether t[i] follows a determiner, perhaps across adjectives ("the old man").
    bool after_determiner(const std::vector<token>& t, std::size_t i) const {
        std::size_t j = i;
        while (j > 0 && !determiner(t[j - 1].lower) && lex_->is_adjective(t[j - 1].lower) && !lex_->is_verb(t[j - 1].lower)) --j;
        return j > 0 && determiner(t[j - 1].lower);
    }

    static bool possessive(std::string_view w) { return is_any(w, {"my", "our", "his", "her", "their", "your", "its"}); }

    static bool determiner(std::string_view w) {
        return is_any(w, {"the", "a", "an", "my", "our", "his", "her", "their", "your", "this", "that", "its", "some"});
    }

    verb_reading reading_at(const std::vector<token>& t, std::size_t i, const std::string& base) const {
        verb_reading r;
        r.at = i;
        r.lemma = base;
        // A two-word verb of WordNet ("give_up", "call_out", "stand_up"), unless the particle only
        // points the way ("ran over to the cart").
        std::vector<synset_id> senses;
        if (i + 1 < t.size() && is_any(t[i + 1].lower, {"up", "down", "out", "off", "away", "back", "over", "around", "about", "along", "on", "in"}) &&
            !(i + 2 < t.size() && is_any(t[i + 2].lower, {"to", "toward", "towards", "into", "onto"}))) {
            const std::string phrasal = base + "_" + t[i + 1].lower;
            const auto ps = lex_->senses(phrasal, part_of_speech::verb);
            if (!ps.empty()) {
                senses.assign(ps.begin(), ps.end());
                r.words = 2;
                r.lemma = phrasal;
            }
        }
        if (senses.empty()) senses = lex_->synsets(t[i].lower, part_of_speech::verb);
        if (senses.empty()) return r;
        // An action when its most frequent sense is one, or one of the next two is a motion (jog:
        // ramble_on is stative, but jog.v.03 moves).
        auto world = [&](synset_id sid) {
            return is_any(lex_->lexname(sid), {"verb.perception", "verb.emotion", "verb.cognition", "verb.stative",
                                               "verb.weather", "verb.change"});
        };
        r.action = !world(senses[0]);
        for (std::size_t k = 1; k < std::min<std::size_t>(3, senses.size()); ++k)
            r.action = r.action || lex_->lexname(senses[k]) == "verb.motion";
        for (std::size_t k = 0; k < std::min<std::size_t>(3, senses.size()); ++k)
            r.positional = r.positional || is_any(lex_->lexname(senses[k]), {"verb.stative", "verb.contact"});
        return r;
    }

    /// The verb at `i` is followed by a way to a place: an optional particle, then to / toward(s) /
    /// into / across, then a determiner ("over to the cargo crane", "on to the flower stall").
    static bool heads_to_place(const std::vector<token>& t, std::size_t i) {
        std::size_t k = i + 1;
        while (k < t.size() && k <= i + 2 && is_any(t[k].lower, {"on", "over", "back", "off", "away", "out", "straight", "down", "up", "right"}))
            ++k;
        if (k + 1 >= t.size() || !is_any(t[k].lower, {"to", "toward", "towards", "into", "across"})) return false;
        return is_any(t[k + 1].lower, {"the", "a", "an", "his", "her", "their", "our", "my", "your", "its"});
    }
    static verb_reading as_walk(verb_reading v) {
        v.lemma = "walk";
        v.words = 1;
        v.action = true;
        v.positional = false;
        return v;
    }

    static bool subject_before(const std::vector<token>& t, std::size_t verb) {
        for (std::size_t i = 0; i < verb; ++i)
            if (!ends_with(t[i].lower, "ly") && !is_any(t[i].lower, {"there", "here", "then", "at", "in", "on", "by"}))
                return true;
        return false;
    }

    /// A name: capitalised and not a common word of time, weather or state ("Evening came softly").
    bool is_name(const token& t) const {
        if (!t.capital || closed_class(t.lower) || determiner(t.lower)) return false;
        const auto senses = lex_->synsets(t.lower, part_of_speech::noun);
        if (senses.empty()) return !lex_->is_verb(t.lower) && !lex_->is_adjective(t.lower) && !lex_->is_adverb(t.lower);
        return !is_any(lex_->lexname(senses[0]), {"noun.time", "noun.phenomenon", "noun.state", "noun.event",
                                                   "noun.feeling", "noun.attribute", "noun.process", "noun.act"});
    }

    bool is_person(const std::string& w) const {
        if (!person_) return false;
        for (synset_id s : lex_->synsets(w, part_of_speech::noun)) {
            for (const auto& a : lex_->hypernym_closure(s, 12))
                if (a.synset == *person_) return true;
            break;   // the most frequent sense
        }
        return false;
    }

    static bool first_person(const character_t& who) { return who.name == "i" || who.name == "we"; }
    /// A character that "he" or "she" can refer to: third person, one.
    static bool third_singular(const character_t& who) { return !who.name.empty() && !first_person(who) && !who.plural; }

    /// 'm' or 'f' for a person noun whose first sense is a male or female person (man, boy, girl).
    char gender_of(const std::string& w) const {
        for (synset_id s : lex_->synsets(w, part_of_speech::noun)) {
            for (const auto& a : lex_->hypernym_closure(s, 12)) {
                if (male_ && a.synset == *male_) return 'm';
                if (female_ && a.synset == *female_) return 'f';
            }
            break;   // the most frequent sense
        }
        return 0;
    }

    /// A plural noun: its base form is another word ("children" -> child, "friends" -> friend).
    bool plural_noun(const std::string& w) const {
        const auto l = lex_->lemmas(w, part_of_speech::noun);
        return !l.empty() && l.front() != w;
    }

    /// Whether the subject before `verb` is the character. The first one named (a name, a person noun,
    /// or I / we) is the protagonist; pronouns refer to it (he or she, once its gender is known); other
    /// people are not it.
    bool is_character(const std::vector<token>& t, std::size_t verb, character_t& who) const {
        for (std::size_t i = 0; i < verb; ++i) {
            const std::string& w = t[i].lower;
            if (is_any(w, {"there", "here", "then"})) continue;
            if (is_any(w, {"i", "we"})) {
                if (who.name.empty()) who.name = w;
                return true;
            }
            if (is_any(w, {"he", "she", "they", "them"})) {
                if (who.name.empty()) who.name = "she";   // a third person, not named yet
                if (who.name == "i") return false;
                if (!is_any(w, {"he", "she"}) || !third_singular(who)) return true;
                // "Sam ... calls out to his sister. Far away at the swings, she hears him": the other
                // pronoun is someone else.
                const char g = w == "he" ? 'm' : 'f';
                if (!who.gender) who.gender = g;
                return who.gender == g;
            }
            if (is_any(w, {"it", "this", "that"})) return false;
            if (is_name(t[i]) || is_person(w)) {
                if (who.name == "we") return true;   // "the children" are among us
                if (who.name.empty() || who.name == "she") {   // the first name is the pronoun's
                    who.name = w;
                    who.plural = plural_noun(w);
                    if (!who.gender) who.gender = gender_of(w);
                    return true;
                }
                return who.name == w;
            }
        }
        return false;
    }

    /// The character's gender from a possessive in its own clause, before a person or a body part:
    /// "Sam ... calls out to his sister", "she shook the water from her hair".
    void learn_gender(const std::vector<token>& t, std::size_t from, character_t& who) const {
        if (!third_singular(who) || who.gender) return;
        for (std::size_t k = from; k + 1 < t.size(); ++k) {
            if (!is_any(t[k].lower, {"his", "her"})) continue;
            std::size_t m = k + 1;
            while (m + 1 < t.size() && lex_->is_adjective(t[m].lower) && !lex_->is_noun(t[m].lower)) ++m;
            if (is_person(t[m].lower) || body_part(t[m].lower)) {
                who.gender = t[k].lower == "his" ? 'm' : 'f';
                return;
            }
        }
    }

    /// The object pronouns that refer to the person t[i] names ("she" -> her, "his friends" -> them, a
    /// name or a person noun of no known gender -> her and him); empty when it names no person.
    std::vector<std::string> keys_of(const std::vector<token>& t, std::size_t i) const {
        const std::string& w = t[i].lower;
        if (is_any(w, {"he", "him"})) return {"him"};
        if (is_any(w, {"she", "her"})) return {"her"};
        if (is_any(w, {"they", "them"})) return {"them"};
        if (closed_class(w) || determiner(w)) return {};
        if (is_person(w)) {
            if (plural_noun(w)) return {"them"};
            const char g = gender_of(w);
            if (g) return {g == 'm' ? "him" : "her"};
            return {"her", "him"};
        }
        if (is_name(t[i])) return {"her", "him"};
        return {};
    }

    /// The person who is the subject before `verb`.
    std::vector<std::string> person_keys(const std::vector<token>& t, std::size_t verb) const {
        for (std::size_t i = 0; i < verb; ++i) {
            if (is_any(t[i].lower, {"i", "we", "it", "this", "that"})) return {};
            if (auto k = keys_of(t, i); !k.empty()) return k;
        }
        return {};
    }

    /// The last person a clause names ("waved to his granddaughter"), for a relative clause after it.
    std::vector<std::string> last_person_keys(const std::vector<token>& t) const {
        for (std::size_t i = t.size(); i-- > 0;) {
            if (is_any(t[i].lower, {"i", "we", "me", "us", "it"})) return {};
            if (auto k = keys_of(t, i); !k.empty()) return k;
        }
        return {};
    }

    /// Whether the subject before `verb` is something the character does or spends ("Our warm-up",
    /// "my walk", "his day"): an act, an event or a time, the character's by its possessive.
    bool activity_of_character(const std::vector<token>& t, std::size_t verb, const character_t& who) const {
        if (verb < 2 || who.name.empty()) return false;
        for (std::size_t i = 0; i + 1 < verb; ++i) {
            const std::string& w = t[i].lower;
            const bool mine = first_person(who) ? is_any(w, {"my", "our"})
                              : who.plural      ? w == "their"
                              : (w == "his" && who.gender != 'f') || (w == "her" && who.gender != 'm');
            if (!mine) continue;
            const std::string& head = t[verb - 1].lower;
            if (is_person(head)) return false;
            const auto senses = lex_->synsets(head, part_of_speech::noun);
            return !senses.empty() && is_any(lex_->lexname(senses[0]), {"noun.act", "noun.event", "noun.time"});
        }
        return false;
    }

    bool known_motion(const std::string& verb) const {
        for (synset_id s : lex_->synsets(verb, part_of_speech::verb)) {
            for (synset_id v : vocab_)
                if (const auto d = lex_->hypernym_distance(s, v, options_.vocabulary_distance);
                    d && *d <= options_.vocabulary_distance)
                    return true;
            break;   // the verb's most frequent sense only
        }
        return false;
    }

    std::string action_text(const std::vector<token>& t, std::size_t verb, std::size_t verb_words) const {
        const auto lemma = lex_->lemmas(t[verb].lower, part_of_speech::verb);
        std::string text = lemma.empty() ? t[verb].lower : lemma.front();
        if (verb_words == 2) text += ' ' + t[verb + 1].lower;   // "call out", "stand up"
        // A body part it moves: "raised his right hand" -> "raise the right hand", "both hands".
        if (std::size_t k = verb + verb_words; k < t.size() &&
            is_any(t[k].lower, {"his", "her", "my", "their", "our", "the", "one", "both", "a"})) {
            std::string part = is_any(t[k].lower, {"one", "both"}) ? t[k].lower : "the";
            std::size_t m = k + 1;
            if (m < t.size() && is_any(t[m].lower, {"left", "right"})) part += ' ' + t[m++].lower;
            // "walk her back home": "back" before a path is where she goes, not a body part.
            const bool path = m + 1 < t.size() && lex_->is_adverb(t[m].lower) &&
                              is_any(t[m + 1].lower, {"home", "to", "toward", "towards", "into", "across", "along"});
            if (m < t.size() && body_part(t[m].lower) && !path) return text + ' ' + part + ' ' + t[m].lower + manner_words(t);
        }
        // What follows the verb directly, up to a preposition, article or pronoun: "goodbye".
        std::size_t i = verb + verb_words;
        for (; i < t.size(); ++i) {
            const std::string& w = t[i].lower;
            if (is_any(w, {"to", "at", "toward", "towards", "into", "in", "on", "over", "around", "back", "the", "a",
                           "an", "our", "his", "her", "their", "my", "him", "them", "us", "me", "for", "with", "from",
                           "there", "here", "by", "it", "across", "along", "through", "past", "up", "down"}))
                break;
            if (ends_with(w, "ly")) continue;   // manner, added below
            if (w == "like") break;             // a comparison, added below
            if (closed_class(w) && !is_any(w, {"out", "off", "away", "back"})) break;
            text += ' ' + w;
        }
        text += manner_words(t);
        // "like an old man", "like two tired old men", "over to the fountain like a giant": a manner
        // by comparison, up to the next preposition.
        for (std::size_t k = verb + verb_words; k + 1 < t.size(); ++k) {
            if (t[k].lower != "like") continue;
            std::string phrase = " like";
            bool noun = false;
            for (std::size_t m = k + 1; m < t.size() && m < k + 6; ++m) {
                if (is_any(t[m].lower, {"to", "toward", "towards", "into", "at", "for", "with", "from", "over", "across",
                                        "along", "through", "past", "there", "here", "and"}))
                    break;
                phrase += ' ' + t[m].lower;
                noun = noun || lex_->is_noun(t[m].lower);
            }
            if (noun) text += phrase;
            break;
        }
        // "with both hands", "with one hand", "with his left hand"
        for (std::size_t k = verb + 1; k + 1 < t.size(); ++k) {
            if (t[k].lower != "with") continue;
            std::string phrase = "with";
            std::size_t m = k + 1;
            for (; m < t.size() && m < k + 4; ++m) {
                phrase += ' ' + t[m].lower;
                if (t[m].lower == "hand" || t[m].lower == "hands") break;
            }
            if (m < t.size() && (t[m].lower == "hand" || t[m].lower == "hands")) text += ' ' + phrase;
        }
        return text;
    }

    /// "made our way to the playground", "found his way back slowly": a walk, or the verb itself when it
    /// travels ("hurried her way to").
    std::string way_text(const std::vector<token>& t, std::size_t verb) const {
        const auto lemma = lex_->lemmas(t[verb].lower, part_of_speech::verb);
        std::string text = lemma.empty() ? t[verb].lower : lemma.front();
        if (!travel_.classify(text).locomotion) text = "walk";
        return text + manner_words(t);
    }

    /// The side a move goes to ("to the left", "to the right"), with a leading space, or "".
    static std::string side_of(const std::vector<token>& t) {
        for (std::size_t i = 0; i + 2 < t.size(); ++i)
            if (t[i].lower == "to" && t[i + 1].lower == "the" && is_any(t[i + 2].lower, {"left", "right"}))
                return ' ' + t[i + 2].lower;
        return {};
    }

    /// The clause's manner adverbs ("slowly", "happily"), each with a leading space.
    std::string manner_words(const std::vector<token>& t) const {
        std::string out;
        for (const auto& w : t)
            if (ends_with(w.lower, "ly") && lex_->is_adverb(w.lower) &&
                !is_any(w.lower, {"finally", "only", "really", "eventually", "immediately", "suddenly", "briefly", "early", "nearly"}))
                out += ' ' + w.lower;
        return out;
    }

    bool body_part(const std::string& w) const {
        if (!body_part_) return false;
        for (const auto& lemma : lex_->lemmas(w, part_of_speech::noun)) {   // "hands": the lemma hands, then hand
            const auto senses = lex_->senses(lemma, part_of_speech::noun);
            if (senses.empty()) continue;
            for (const auto& a : lex_->hypernym_closure(senses[0], 8))
                if (a.synset == *body_part_) return true;
        }
        return false;
    }

    /// The place a clause names: a scene name or alias (longest first), or what "there", "to it", "that
    /// spot" refer to (`last`), or where a person is that it goes to ("runs to her", "over to them").
    std::optional<std::string> find_place(const std::vector<token>& t, const scene& sc,
                                          const std::optional<std::string>& last,
                                          const people_places* people = nullptr) const {
        auto base = [&](const std::string& w) {
            const auto l = lex_->lemmas(w, part_of_speech::noun);
            return l.empty() ? w : l.front();
        };
        std::string joined;
        for (const auto& w : t) joined += ' ' + base(w.lower);
        joined += ' ';
        std::size_t best_len = 0;
        std::optional<std::string> best;
        for (const auto& loc : sc.locations) {
            std::vector<std::string> names{loc.name};
            names.insert(names.end(), loc.aliases.begin(), loc.aliases.end());
            for (const auto& n : names) {
                std::string key = " ";
                for (const auto& w : words(n)) key += base(w.lower) + ' ';
                if (key.size() > best_len && joined.find(key) != std::string::npos) {
                    best_len = key.size();
                    best = loc.name;
                }
            }
        }
        if (best) return best;
        // "ran there", "went to it", "that spot"
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (t[i].lower == "there" && last) return last;
            if (i > 0 && t[i].lower == "it" &&
                is_any(t[i - 1].lower, {"to", "toward", "towards", "at", "near", "on", "in", "into", "onto", "beside", "by",
                                        "under", "around"}) && last)
                return last;
            if (i > 0 && t[i].lower == "spot" && t[i - 1].lower == "that" && last) return last;
        }
        // "runs to her": a person, not a possessive ("to her sister").
        if (people)
            for (std::size_t i = 1; i < t.size(); ++i) {
                if (!is_any(t[i].lower, {"her", "him", "them"}) || !is_any(t[i - 1].lower, {"to", "toward", "towards"})) continue;
                if (t[i].lower == "her" && i + 1 < t.size() &&
                    (lex_->is_noun(t[i + 1].lower) || (lex_->is_adjective(t[i + 1].lower) && !lex_->is_adverb(t[i + 1].lower))))
                    continue;
                if (const auto f = people->find(t[i].lower); f != people->end()) return f->second;
            }
        return std::nullopt;
    }

    std::optional<double> find_duration(const std::vector<token>& t) const {
        for (std::size_t i = 0; i < t.size(); ++i) {
            const std::string& w = t[i].lower;
            if (w == "briefly" || (w == "moment" && i > 0 && t[i - 1].lower == "a")) return options_.briefly_seconds;
            if (w == "while" && i > 1 && t[i - 1].lower == "a" && t[i - 2].lower == "for") return options_.a_while_seconds;
            // "for ten seconds"; "eats them in one minute" (a number, not "in a minute": soon)
            if (!(w == "for" || (w == "in" && i + 1 < t.size() && !is_any(t[i + 1].lower, {"a", "an"}))) || i + 2 >= t.size())
                continue;
            std::size_t k = i + 1;
            double value = 0;
            if (t[k].lower == "half" && k + 2 < t.size() && t[k + 1].lower == "a") {
                value = 0.5;
                k += 2;
            } else if (const auto n = number(t[k].lower)) {
                value = *n;
                ++k;
                if (k < t.size() && t[k].lower == "and" && k + 2 < t.size() && t[k + 1].lower == "a" && t[k + 2].lower == "half") {
                    value += 0.5;
                    k += 3;
                }
            } else {
                continue;
            }
            if (k >= t.size()) continue;
            const std::string& unit = t[k].lower;
            const double scale = unit.rfind("second", 0) == 0 ? 1.0 : unit.rfind("minute", 0) == 0 ? 60.0
                                 : unit.rfind("hour", 0) == 0 ? 3600.0 : 0.0;
            // "for a minute and a half"
            if (k + 3 < t.size() && t[k + 1].lower == "and" && t[k + 2].lower == "a" && t[k + 3].lower == "half") value += 0.5;
            // What a schedule may hold: more than nothing, at most a day ("for 0 minutes" says nothing).
            if (scale > 0.0 && value * scale > 0.0 && value * scale <= 86400.0) return value * scale;
        }
        return std::nullopt;
    }

    static std::optional<double> number(std::string_view w) {
        static constexpr std::string_view ones[] = {"zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
                                                    "ten", "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen",
                                                    "seventeen", "eighteen", "nineteen"};
        static constexpr std::string_view tens[] = {"", "", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"};
        if (w == "a" || w == "an") return 1.0;
        if (w == "a couple" || w == "couple") return 2.0;
        if (w == "few") return 3.0;
        for (std::size_t i = 0; i < std::size(ones); ++i)
            if (w == ones[i]) return double(i);
        for (std::size_t i = 2; i < std::size(tens); ++i) {
            if (w == tens[i]) return double(10 * i);
            if (w.size() > tens[i].size() + 1 && w.substr(0, tens[i].size()) == tens[i] && w[tens[i].size()] == '-')
                for (std::size_t j = 1; j < 10; ++j)
                    if (w.substr(tens[i].size() + 1) == ones[j]) return double(10 * i + j);
        }
        if (!w.empty() && w.size() <= 9 &&
            std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
            return std::stod(std::string(w));
        return std::nullopt;
    }

    const lexicon* lex_;
    rule_scheduler_options options_;
    manner_classifier travel_;   // only whether a text travels
    std::vector<synset_id> vocab_;
    std::optional<synset_id> person_, body_part_, male_, female_;
};

static_assert(story_scheduler<rule_scheduler>);

}  // namespace s2m::schedule
