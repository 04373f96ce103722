// s2m::lexical_encoder: the embedded default text encoder (a text_encoder, text/text_encoder.hpp).
// No model and no download: what a word means comes from WordNet (s2m::lexicon, data/lexicon.s2mlex),
// so "strolled" lands near "walk", "jogged" near "run", "happily" near "happy" and "took a bow" near
// "bow".
//
//   const s2m::lexicon lex = s2m::lexicon::load("data/lexicon.s2mlex");
//   const s2m::lexical_encoder enc(lex);                  // keeps &lex: the lexicon must outlive it
//   std::vector<float> v = s2m::encode(enc, "waved goodbye");
//
// Words. Lowercase ASCII letters, split on everything else. A hyphenated word is one word when the
// lexicon has it ("good-bye", "side-step" as sidestep), and so is the longest run of up to four
// tokens that is a WordNet multiword lemma and does not end in a function word ("took a bow" ->
// take_a_bow, "called out" -> call_out; "walked in" stays two words); a compound's own words count
// too, at `component_weight`. Closed-class function words (articles and determiners, pronouns,
// prepositions, conjunctions, auxiliaries and modals, a few degree and time adverbs: the list
// below) are dropped: WordNet does not cover them. "not", "never" and "no" make the next word count
// through its antonyms ("not confident" -> diffident, unsure). The words of a place phrase (after a
// locative preposition: "to the bench", "across the square") weigh `place_weight`: they say where,
// not how; words that can be adverbs ("to the left") and an infinitive ("to answer") keep full
// weight.
//
// Features. Each word is lemmatised (morphy) in every part of speech it has and adds weighted
// features, ids that name a synset or a lemma:
//   - its senses' synsets, each weighted by WordNet's tag count plus a prior that decays with the
//     sense rank (earlier senses weigh more); synonyms share synsets, so they meet there;
//   - each sense's hypernyms up to `hypernym_depth` steps, `hypernym_decay` less per step (jog.v.03
//     -> run.v.01 -> travel_rapidly.v.01);
//   - adjectives: a satellite's head (exhausted -> tired) and what it "also sees";
//   - the senses' derivationally related forms (noun "bow" <-> verb "bow", "greeting" <-> "greet");
//   - what a sense pertains to, as a word with all its senses ("happily" -> happy, "musical" ->
//     music), an "-ly" adverb's adjective by its spelling where WordNet points elsewhere
//     ("cheerfully" pertains to upbeat; cheerful is added), an "-ish" or "-like" adjective's noun
//     by its spelling, which WordNet does not link (childish -> child);
//   - the lemma itself, whatever its part of speech (verb "wave" and noun "wave" share it).
// Two cheap context rules sharpen the part of speech: after a determiner or number ("a bow",
// "both hands"), and through the adjectives that follow it, verb senses count little; a text's or
// clause's first word, or the word after "to", "and" or "then", when it is itself a verb lemma
// ("walk", "bow, bend forward"), counts mostly as a verb.
//
// Vector. A word's features are L2-normalised (each word weighs the same however many senses it
// has), hashed into dimension() buckets with a hashed sign (feature hashing, Weinberger et al.
// 2009), and the sum is L2-normalised. The hashing trade: a phrase has tens to a few hundred
// features ("walk" 70, a Bandai description up to about 400); colliding features add or remove a
// little similarity at random (the sign makes the expected effect zero), about 1/sqrt(dimension)
// in a cosine: 0.016 at 4096 buckets, 0.008 at 16384. Style words are often a small part of an
// action text (cosine 0.1 to 0.2 with their style), so the default is 16384: over 32 hash seeds
// the phrase evaluation (tests/retrieve) never fails there, at 4096 one seed in 32 does. A vector
// is then 64 kB; encoding costs the same (only the buckets written are touched).
//
// encode() with a workspace allocates nothing once the workspace has grown; without one it makes
// its own. A short phrase takes about 8 microseconds.
#pragma once

#include <s2m/text/lexicon.hpp>
#include <s2m/text/text_encoder.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

namespace lexical_encoder_detail {
// Closed classes, sorted (checked below): articles and determiners, pronouns and possessives,
// prepositions, conjunctions, auxiliaries and modals, contraction pieces ("didn't" -> didn), a few
// degree, place and time adverbs. Directional particles (up, down, out, off, back, away, forward)
// are content words: "raise up", "step back".
inline constexpr auto function_words = std::to_array<std::string_view>({
    "a", "about", "above", "across", "after", "again", "all", "almost", "along", "already", "also",
    "although", "am", "among", "an", "and", "another", "any", "anybody", "anyone", "anything",
    "are", "aren", "around", "as", "at", "be", "because", "been", "before", "being", "below",
    "beneath", "beside", "besides", "between", "beyond", "but", "by", "can", "could", "couldn", "d",
    "did", "didn", "do", "does", "doesn", "don", "during", "each", "either", "else", "even", "ever",
    "every", "everybody", "everyone", "everything", "except", "few", "for", "from", "had", "has",
    "have", "having", "he", "her", "here", "hers", "herself", "him", "himself", "his", "how", "i",
    "if", "in", "into", "is", "isn", "it", "its", "itself", "just", "less", "like", "ll", "m",
    "many", "may", "me", "might", "more", "most", "much", "must", "my", "myself", "near", "neither",
    "no", "nobody", "none", "nor", "not", "nothing", "of", "on", "onto", "or", "other", "our",
    "ours", "ourselves", "over", "past", "quite", "rather", "re", "really", "s", "shall", "she",
    "should", "since", "so", "some", "somebody", "someone", "something", "still", "such", "t",
    "than", "that", "the", "their", "them", "themselves", "then", "there", "these", "they", "this",
    "those", "though", "through", "till", "to", "too", "toward", "towards", "under", "unless",
    "until", "upon", "us", "ve", "very", "via", "was", "wasn", "we", "were", "what", "when",
    "whenever", "where", "whereas", "whether", "which", "while", "who", "whom", "whose", "why",
    "will", "with", "within", "without", "would", "yet", "you", "your", "yours", "yourself",
    "yourselves",
});
// Words that open a noun phrase: what follows them is a noun or adjective ("a bow", "both hands").
inline constexpr auto determiners = std::to_array<std::string_view>({
    "a", "an", "another", "any", "both", "each", "either", "every", "few", "her", "his", "its", "many",
    "my", "one", "our", "some", "that", "the", "their", "these", "this", "those", "two", "your"});
// Prepositions that open a place phrase ("to the bench"): its words say where, not how.
inline constexpr auto locatives = std::to_array<std::string_view>({
    "above", "across", "along", "among", "around", "at", "behind", "below", "beneath", "beside", "between",
    "beyond", "by", "from", "into", "near", "onto", "over", "past", "through", "to", "toward", "towards",
    "under", "upon", "via", "within"});
inline constexpr auto negations = std::to_array<std::string_view>({"never", "no", "not"});
constexpr bool sorted_unique(std::span<const std::string_view> v) {
    for (std::size_t i = 1; i < v.size(); ++i)
        if (!(v[i - 1] < v[i])) return false;
    return true;
}
static_assert(sorted_unique(function_words), "function_words must be sorted and unique");
}  // namespace lexical_encoder_detail

struct lexical_encoder_options {
    std::size_t dimension = 16384;  ///< hash buckets
    std::uint64_t seed = 0x5eed2d0ce5ULL;  ///< of the feature hash
    int max_senses = 12;            ///< senses per lemma and part of speech
    float sense_prior = 1.0f;       ///< pseudo tag count of a lemma's first sense
    float sense_decay = 0.6f;       ///< the prior's factor per further sense
    float tag_exponent = 1.0f;      ///< tag counts are raised to this
    int hypernym_depth = 4;         ///< hypernym steps followed
    float hypernym_decay = 0.6f;    ///< weight factor per hypernym step
    float similar_weight = 0.6f;    ///< an adjective satellite's head
    float also_see_weight = 0.3f;   ///< adjectives' "also see"
    float derivation_weight = 0.3f; ///< derivationally related forms
    float pertainym_weight = 1.0f;  ///< what an adverb or adjective pertains to
    float lemma_weight = 0.25f;     ///< the lemma itself
    float component_weight = 0.5f;  ///< a compound's or multiword lemma's own words
    float nominal_verb_factor = 0.1f;      ///< verb senses after a determiner
    float verb_position_factor = 0.25f;    ///< other senses of a verb lemma in verb position
    float place_weight = 0.35f;     ///< words of a place phrase ("to the bench")
};

class lexical_encoder {
public:
    /// Scratch memory for encode(); reuse one per thread to encode without allocating.
    struct workspace {
        std::string lower, candidate;
        struct token {
            std::uint32_t begin, size;
            bool hyphen_next;   // joined to the next token by a hyphen
            bool clause_break;  // punctuation before it
        };
        std::vector<token> tokens;
        struct sense {
            synset_id synset;
            float weight;
            std::uint8_t position;  // 1-based place of the lemma among the synset's words
        };
        std::vector<sense> senses;
        std::vector<word_id> lemmas;
        std::vector<std::pair<std::uint32_t, float>> features;
        std::vector<synset_ancestor> closure;
        std::vector<std::uint32_t> touched;  // buckets written
    };

    explicit lexical_encoder(const lexicon& lex, lexical_encoder_options options = {})
        : lex_(&lex), options_(options) {
        if (options_.dimension == 0) options_.dimension = 1;
    }

    std::size_t dimension() const noexcept { return options_.dimension; }
    const lexical_encoder_options& options() const noexcept { return options_; }
    const lexicon& lexicon_used() const noexcept { return *lex_; }

    /// Writes dimension() floats (out.size() must be dimension()): unit length, or all zero when no
    /// word of the text is in the lexicon.
    void encode(std::string_view text, std::span<float> out) const {
        workspace ws;
        encode(text, out, ws);
    }
    void encode(std::string_view text, std::span<float> out, workspace& ws) const;
    std::vector<float> encode(std::string_view text) const { return s2m::encode(*this, text); }

    /// The words encode() keeps, in order, as the lexicon spells them ("took a bow" -> {"took_a_bow",
    /// "took", "bow"}: a compound, then its own words); negated ones start with '!'.
    std::vector<std::string> words(std::string_view text) const {
        workspace ws;
        std::vector<std::string> out;
        for_each_word(text, ws, [&](std::string_view w, const word_context& c) {
            std::string s(c.negated ? 1 : 0, '!');
            s.append(w);
            out.push_back(std::move(s));
        });
        return out;
    }

    /// Whether a (lowercase) word is one of the closed-class words the encoder drops.
    static bool is_function_word(std::string_view w) noexcept {
        namespace d = lexical_encoder_detail;
        return std::binary_search(d::function_words.begin(), d::function_words.end(), w);
    }

private:
    struct word_context {
        bool negated = false;
        bool nominal = false;        // after a determiner (or an adjective after one)
        bool verb_position = false;  // text or clause start, or after "to", "and", "then"
        float weight = 1.0f;
    };

    template <class F>
    void for_each_word(std::string_view text, workspace& ws, F&& f) const;
    void tokenize(std::string_view text, workspace& ws) const;
    bool known(std::string_view form) const noexcept {
        bool found = false;
        for (int p = 0; p < 4 && !found; ++p) lex_->for_each_lemma(form, part_of_speech(p), [&](word_id) { found = true; });
        return found;
    }

    void add_word(std::string_view form, const word_context& c, workspace& ws, std::span<float> out) const;
    /// Appends a lemma's senses in one part of speech (not yet in ws.senses) with raw weights.
    void collect(word_id lemma, part_of_speech p, float factor, workspace& ws) const;
    void expand(synset_id s, float w, workspace& ws) const;
    void add_feature(std::uint32_t id, float w, workspace& ws) const { ws.features.emplace_back(id, w); }
    static std::uint32_t lemma_feature(word_id w) noexcept { return (1u << 30) | std::uint32_t(w); }
    std::uint64_t hash(std::uint32_t id) const noexcept {  // splitmix64 of (seed, id)
        std::uint64_t z = options_.seed + 0x9e3779b97f4a7c15ULL * (std::uint64_t(id) + 1);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }

    const lexicon* lex_;
    lexical_encoder_options options_;
};

// ================================================================================================

inline void lexical_encoder::tokenize(std::string_view text, workspace& ws) const {
    ws.lower.clear();
    ws.tokens.clear();
    auto letter = [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z'); };
    bool clause_break = false;
    std::size_t i = 0;
    while (i < text.size()) {
        const char ch = text[i];
        if (!letter(ch)) {
            if (ch == ',' || ch == ';' || ch == ':' || ch == '.' || ch == '!' || ch == '?' || ch == '(' || ch == ')')
                clause_break = true;
            ++i;
            continue;
        }
        const auto begin = std::uint32_t(ws.lower.size());
        while (i < text.size() && letter(text[i])) {
            const char c = text[i++];
            ws.lower += (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c;
        }
        const bool hyphen = i + 1 < text.size() && text[i] == '-' && letter(text[i + 1]);
        ws.tokens.push_back({begin, std::uint32_t(ws.lower.size()) - begin, hyphen, clause_break});
        clause_break = false;
        if (i < text.size() && text[i] == '\'') {  // "one's", "didn't": the piece after it goes
            ++i;
            while (i < text.size() && letter(text[i])) ++i;
        }
    }
}

template <class F>
void lexical_encoder::for_each_word(std::string_view text, workspace& ws, F&& f) const {
    tokenize(text, ws);
    const auto& t = ws.tokens;
    auto tok = [&](std::size_t k) { return std::string_view(ws.lower).substr(t[k].begin, t[k].size); };
    auto in = [](const auto& list, std::string_view w) { return std::find(list.begin(), list.end(), w) != list.end(); };
    namespace d = lexical_encoder_detail;
    auto base_verb = [&](std::string_view w) {
        const auto self = lex_->find(w);
        return self && !lex_->senses(*self, part_of_speech::verb).empty();
    };

    // State: the next word negated; inside a noun phrase (after a determiner, through its
    // adjectives); in verb position; inside a place phrase (after a locative preposition), or
    // right after "to" (a place, or an infinitive when a verb follows at once).
    bool negate = false, nominal = false, verb_position = true, place = false, after_to = false;
    for (std::size_t i = 0; i < t.size();) {
        if (t[i].clause_break) {
            negate = nominal = place = after_to = false;
            verb_position = true;
        }
        const std::string_view w = tok(i);
        // A compound: a hyphenated word the lexicon has (hyphenated, closed up or with an
        // underscore), else the longest multiword lemma of up to four tokens within a clause that
        // does not end in a function word ("walked in" is not walk_in).
        std::size_t n = 1;
        bool compound = false;
        std::string& c = ws.candidate;
        while (i + n - 1 < t.size() && t[i + n - 1].hyphen_next) ++n;
        if (n > 1) {
            for (const std::string_view sep : {"-", "", "_"}) {
                c.clear();
                for (std::size_t k = 0; k < n; ++k) {
                    if (k) c += sep;
                    c += tok(i + k);
                }
                if ((compound = known(c))) break;
            }
            if (!compound) n = 1;
        }
        if (!compound && !is_function_word(w) && !in(d::negations, w)) {
            for (std::size_t m = std::min<std::size_t>(4, t.size() - i); m >= 2 && !compound; --m) {
                bool ok = !is_function_word(tok(i + m - 1));
                for (std::size_t k = 1; k < m && ok; ++k) ok = !t[i + k].clause_break;
                if (!ok) continue;
                c.clear();
                for (std::size_t k = 0; k < m; ++k) {
                    if (k) c += '_';
                    c += tok(i + k);
                }
                if (known(c)) {
                    compound = true;
                    n = m;
                }
            }
        }
        if (!compound) {
            if (in(d::negations, w)) {
                negate = true;
                ++i;
                continue;
            }
            if (is_function_word(w)) {
                const bool locative = in(d::locatives, w);
                if (in(d::determiners, w)) nominal = true;
                else if (!locative) place = false;
                if (locative) place = true;
                after_to = w == "to" || w == "toward" || w == "towards";
                verb_position = w == "to" || w == "and" || w == "then";
                if (w == "and" || w == "then") nominal = false;
                ++i;
                continue;
            }
        }
        const std::string_view form = compound ? std::string_view(c) : w;
        if (after_to && base_verb(form)) place = false;  // "to answer": an infinitive
        // A place phrase goes on through nouns and adjectives ("to the food cart", "to the left").
        if (place && !lex_->contains(form, part_of_speech::noun) && !lex_->contains(form, part_of_speech::adjective))
            place = false;
        // Words that can be adverbs say which way ("to the left", "back home"), not where.
        const bool where = place && !lex_->contains(form, part_of_speech::adverb);
        word_context ctx{negate, nominal, verb_position && !nominal, where ? options_.place_weight : 1.0f};
        f(form, ctx);
        if (compound) {
            ctx.weight *= options_.component_weight;
            for (std::size_t k = 0; k < n; ++k)
                if (!is_function_word(tok(i + k)) && !in(d::negations, tok(i + k))) f(tok(i + k), ctx);
        }
        // A noun phrase goes on through adjectives ("a tired old man", "the left hand"); "both",
        // "one" open one themselves.
        nominal = in(d::determiners, form) || (nominal && lex_->contains(form, part_of_speech::adjective));
        negate = verb_position = after_to = false;
        i += n;
    }
}

inline void lexical_encoder::expand(synset_id s, float w, workspace& ws) const {
    const lexicon& lex = *lex_;
    add_feature(std::uint32_t(s), w, ws);
    if (options_.hypernym_depth > 0) {
        auto& c = ws.closure;
        c.clear();
        c.push_back({s, 0});
        for (std::size_t k = 0; k < c.size(); ++k) {
            if (c[k].depth >= options_.hypernym_depth) break;
            for (const synset_link& l : lex.links(c[k].synset)) {
                if (l.kind > synset_relation::instance_hypernym) break;  // sorted by kind
                bool seen = false;
                for (const synset_ancestor& a : c) seen = seen || a.synset == l.target;
                if (seen) continue;
                c.push_back({l.target, c[k].depth + 1});
            }
        }
        for (std::size_t k = 1; k < c.size(); ++k)
            add_feature(std::uint32_t(c[k].synset), w * std::pow(options_.hypernym_decay, float(c[k].depth)), ws);
    }
    if (lex.pos_of(s) == part_of_speech::adjective) {
        if (lex.is_satellite(s))
            for (const synset_link& l : lex.links(s, synset_relation::similar_to))
                add_feature(std::uint32_t(l.target), w * options_.similar_weight, ws);
        for (const synset_link& l : lex.links(s, synset_relation::also_see))
            add_feature(std::uint32_t(l.target), w * options_.also_see_weight, ws);
    }
}

inline void lexical_encoder::collect(word_id lemma, part_of_speech p, float factor, workspace& ws) const {
    const lexicon& lex = *lex_;
    const auto list = lex.senses(lemma, p);
    const std::size_t n = std::min<std::size_t>(list.size(), std::size_t(std::max(options_.max_senses, 1)));
    float prior = options_.sense_prior;
    for (std::size_t r = 0; r < n; ++r, prior *= options_.sense_decay) {
        const synset_id s = list[r];
        bool seen = false;
        for (const auto& e : ws.senses) seen = seen || e.synset == s;
        if (seen) continue;
        std::uint8_t position = 0;
        float tags = 0;
        const auto words = lex.words(s);
        for (std::size_t k = 0; k < words.size(); ++k)
            if (words[k].word == lemma) {
                position = std::uint8_t(std::min<std::size_t>(k + 1, 255));
                tags = float(words[k].tag_count);
                break;
            }
        if (options_.tag_exponent != 1.0f && tags > 0) tags = std::pow(tags, options_.tag_exponent);
        ws.senses.push_back({s, factor * (tags + prior), position});
    }
}

inline void lexical_encoder::add_word(std::string_view form, const word_context& c, workspace& ws,
                                      std::span<float> out) const {
    const lexicon& lex = *lex_;
    ws.senses.clear();
    ws.lemmas.clear();
    ws.features.clear();
    // Part-of-speech factors from the context.
    float factor[4] = {1, 1, 1, 1};
    if (c.nominal) factor[int(part_of_speech::verb)] = options_.nominal_verb_factor;
    if (c.verb_position) {
        const auto self = lex.find(form);
        if (self && !lex.senses(*self, part_of_speech::verb).empty())
            for (int p : {0, 2, 3}) factor[p] = options_.verb_position_factor;
    }
    for (int pi = 0; pi < 4; ++pi) {
        const auto p = part_of_speech(pi);
        lex.for_each_lemma(form, p, [&](word_id lemma) {
            if (std::find(ws.lemmas.begin(), ws.lemmas.end(), lemma) == ws.lemmas.end()) ws.lemmas.push_back(lemma);
            collect(lemma, p, factor[pi], ws);
        });
    }
    auto normalise = [&](std::size_t from, float sum) {
        float total = 0;
        for (std::size_t k = from; k < ws.senses.size(); ++k) total += ws.senses[k].weight;
        if (total > 0)
            for (std::size_t k = from; k < ws.senses.size(); ++k) ws.senses[k].weight *= sum / total;
    };
    normalise(0, 1.0f);
    // What a sense pertains to, as a word with all its senses ("happily" -> happy), sharing the
    // sense's weight.
    const std::size_t own = ws.senses.size();
    float adverb_weight = 0, adjective_weight = 0;
    std::array<word_id, 8> pertained{};
    std::size_t pertained_count = 0;
    for (std::size_t k = 0; k < own; ++k) {
        const auto e = ws.senses[k];
        if (lex.pos_of(e.synset) == part_of_speech::adverb) adverb_weight += e.weight;
        if (lex.pos_of(e.synset) == part_of_speech::adjective) adjective_weight += e.weight;
        for (const synset_link& l : lex.links(e.synset, synset_relation::pertainym)) {
            if (l.source_word != e.position) continue;
            const auto targets = lex.words(l.target);
            if (l.target_word == 0 || l.target_word > targets.size()) continue;
            const word_id target = targets[l.target_word - 1u].word;
            if (pertained_count < pertained.size()) pertained[pertained_count++] = target;
            const std::size_t from = ws.senses.size();
            collect(target, lex.pos_of(l.target), 1.0f, ws);
            normalise(from, e.weight * options_.pertainym_weight);
        }
    }
    // An "-ly" adverb's adjective by its spelling too, where WordNet's pertainym points elsewhere or
    // nowhere ("cheerfully" pertains to upbeat; "-ily" -> "-y", "-ly" -> "", "-ly" -> "-le").
    if (adverb_weight > 0 && form.size() > 4 && form.ends_with("ly")) {
        const std::string_view stem = form.substr(0, form.size() - 2);
        char buf[lexicon_format::max_word_length];
        for (const std::string_view end : {"", "y", "le"}) {
            std::string_view base = stem;
            if (end == "y") {
                if (!stem.ends_with('i')) continue;
                base.remove_suffix(1);
            }
            if (base.size() + end.size() > sizeof buf) continue;
            std::copy(base.begin(), base.end(), buf);
            std::copy(end.begin(), end.end(), buf + base.size());
            const auto adj = lex.find(std::string_view(buf, base.size() + end.size()));
            if (!adj || lex.senses(*adj, part_of_speech::adjective).empty()) continue;
            if (std::find(pertained.begin(), pertained.begin() + std::ptrdiff_t(pertained_count), *adj) !=
                pertained.begin() + std::ptrdiff_t(pertained_count))
                break;  // the pertainym already
            const std::size_t from = ws.senses.size();
            collect(*adj, part_of_speech::adjective, 1.0f, ws);
            normalise(from, adverb_weight * options_.pertainym_weight);
            break;
        }
    }
    // An "-ish" or "-like" adjective's noun by its spelling, which WordNet does not link ("childish",
    // "childlike" -> child, "boyish" -> boy), at the pertainym weight as for "-ly".
    for (const std::string_view suffix : {std::string_view("ish"), std::string_view("like")}) {
        if (adjective_weight <= 0 || form.size() < suffix.size() + 3 || !form.ends_with(suffix)) continue;
        const auto noun = lex.find(form.substr(0, form.size() - suffix.size()));
        if (!noun || lex.senses(*noun, part_of_speech::noun).empty()) continue;
        const std::size_t from = ws.senses.size();
        collect(*noun, part_of_speech::noun, 1.0f, ws);
        normalise(from, adjective_weight * options_.pertainym_weight);
    }
    if (ws.senses.empty()) return;

    for (const auto& e : ws.senses) {
        const float w = e.weight;
        if (c.negated) {  // the word's antonyms (a satellite's through its head) stand for it
            auto antonyms = [&](synset_id s, std::uint8_t position, float weight) {
                for (const synset_link& l : lex.links(s, synset_relation::antonym))
                    if (l.source_word == 0 || l.source_word == position) expand(l.target, weight, ws);
            };
            antonyms(e.synset, e.position, w);
            if (lex.is_satellite(e.synset))
                for (const synset_link& l : lex.links(e.synset, synset_relation::similar_to))
                    antonyms(l.target, 0, w * options_.similar_weight);
            continue;
        }
        expand(e.synset, w, ws);
        for (const synset_link& l : lex.links(e.synset, synset_relation::derivation))
            if (l.source_word == e.position) expand(l.target, w * options_.derivation_weight, ws);
    }
    if (!c.negated && options_.lemma_weight > 0)
        for (const word_id l : ws.lemmas)
            add_feature(lemma_feature(l), options_.lemma_weight / float(ws.lemmas.size()), ws);
    if (ws.features.empty()) return;

    // Merge repeats, normalise the word, hash it in.
    auto& fs = ws.features;
    std::sort(fs.begin(), fs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t m = 0;
    for (std::size_t k = 0; k < fs.size(); ++k) {
        if (m > 0 && fs[m - 1].first == fs[k].first) fs[m - 1].second += fs[k].second;
        else fs[m++] = fs[k];
    }
    fs.resize(m);
    double norm = 0;
    for (const auto& [id, w] : fs) norm += double(w) * double(w);
    if (norm <= 0) return;
    const float scale = c.weight / float(std::sqrt(norm));
    const std::uint64_t dim = options_.dimension;
    for (const auto& [id, w] : fs) {
        const std::uint64_t h = hash(id);
        const auto bucket = std::size_t(((h & 0xffffffffULL) * dim) >> 32);
        out[bucket] += (h >> 63) ? -w * scale : w * scale;
        ws.touched.push_back(std::uint32_t(bucket));
    }
}

inline void lexical_encoder::encode(std::string_view text, std::span<float> out, workspace& ws) const {
    std::fill(out.begin(), out.end(), 0.0f);
    if (out.size() < options_.dimension) return;
    ws.touched.clear();
    for_each_word(text, ws, [&](std::string_view w, const word_context& c) { add_word(w, c, ws, out); });
    // Only the buckets written can be nonzero: normalise those.
    std::sort(ws.touched.begin(), ws.touched.end());
    ws.touched.erase(std::unique(ws.touched.begin(), ws.touched.end()), ws.touched.end());
    double norm = 0;
    for (const std::uint32_t b : ws.touched) norm += double(out[b]) * double(out[b]);
    if (norm <= 0) return;
    const auto inv = float(1.0 / std::sqrt(norm));
    for (const std::uint32_t b : ws.touched) out[b] *= inv;
}

}  // namespace s2m
