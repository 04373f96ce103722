// s2m::lexicon: WordNet 3.0 in a compact, read-only form (data/lexicon.s2mlex, made by
// scripts/gen-lexicon.py): lemmatisation ("strolled" -> "stroll", "ran" -> "run"), synsets in sense
// order, hypernyms and the other relations a text pipeline uses, pertainyms ("slowly" -> "slow") and
// a hypernym-path similarity.
//
//   s2m::lexicon lex = s2m::lexicon::load("data/lexicon.s2mlex");  // 2.3 MB; about 10 MB in memory
//   lex.lemmas("jogged", s2m::part_of_speech::verb);              // {"jog"}
//   for (s2m::synset_id s : lex.synsets("jogged", s2m::part_of_speech::verb))
//       for (auto [h, depth] : lex.hypernym_closure(s, 3)) ...    // jog.v.03 -> run.v.01 (depth 1)
//   lex.pertainyms("slowly");                                     // {"slow"}
//
// Words are lowercase with underscores for multiword lemmas ("look_around"); lookups lowercase ASCII
// and turn runs of spaces into one underscore, so "Look  around" finds "look_around". `find`,
// `senses`, `words`, `links`, `for_each_lemma` and `contains` allocate nothing; the others allocate
// what they return (and the similarity helpers their closures).
//
// File layout, version 1, little-endian (scripts/gen-lexicon.py writes the same description):
//
//   header   32 bytes: magic "S2MLX\r\n\x1a" | version u32 | reserved u32 | payload size u64 |
//            CRC-32 of the payload u32 | reserved u32
//   payload  sections: tag (4 ASCII) | size u32 | data; unknown tags are skipped
//   INFO     text: source, license, the command that made the file
//   WORD     n, their total length, then n strings sorted bytewise and front-coded: a byte
//            shared * 16 + suffix length (shared < 15, suffix < 16) or 0xFF, varint shared, varint
//            suffix length; the suffix
//   SYNS     n, then runs of one lexicographer file, in part-of-speech order (noun, verb, adjective,
//            adverb): file byte, varint run length, synsets. A synset:
//            varint (word count - 1) | satellite << 5 | link count << 6; per word varint
//            word id << 2 | has tag count << 1 | has sense number, [sense number], [tag count]; per
//            link a kind byte (+0x80 lexical), the target as a zigzag delta from this synset, and for
//            lexical links varint (source word - 1) * 32 + (target word - 1). Sense numbers are
//            stored only for words whose sense order differs from synset order (all or none of a
//            word's senses in one part of speech). Symmetric relations are stored in one direction;
//            inverses (hyponyms) and the other direction are rebuilt on load.
//   DEFS     optional: n, then per entry varint synset id delta, varint length, ASCII definition
//   EXCP     n, then entries sorted by (word, pos): varint word id delta, pos byte, varint base
//            count, varint base word ids (WordNet's exception lists: "ran" -> "run")
//
// Every defect is an s2m::error naming the byte offset: `lexicon.s2mlex@6117: word id 774 out of
// range (769 words)`. The data is WordNet 3.0, (c) 2006 Princeton University, under the WordNet 3.0
// license (stored in the file: `provenance()`; see data/README.md).
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/io/file.hpp>
#include <s2m/text/detail/lexicon_format.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace s2m {

enum class part_of_speech : std::uint8_t { noun = 0, verb = 1, adjective = 2, adverb = 3 };

/// "noun", "verb", "adjective", "adverb".
constexpr std::string_view to_string(part_of_speech p) noexcept {
    constexpr std::string_view names[] = {"noun", "verb", "adjective", "adverb"};
    return names[std::size_t(p) & 3];
}

/// Relations between synsets (semantic) or between words of synsets (lexical: pertainym, antonym,
/// derivation; WordNet marks which).
enum class synset_relation : std::uint8_t {
    hypernym = 0,           ///< '@': jog.v.03 -> run.v.01, bench.n.01 -> seat.n.03
    instance_hypernym = 1,  ///< '@i': an instance's class (paris.n.01 -> national_capital.n.01)
    hyponym = 2,            ///< inverse of hypernym (rebuilt on load)
    instance_hyponym = 3,   ///< inverse of instance_hypernym (rebuilt on load)
    similar_to = 4,         ///< '&' adjectives: exhausted.s.01 <-> tired.a.01
    also_see = 5,           ///< '^'
    pertainym = 6,          ///< '\' adverb -> adjective (slowly -> slow), adjective -> noun
    antonym = 7,            ///< '!'
    derivation = 8,         ///< '+' derivationally related form: runner <-> run
    entailment = 9,         ///< '*' verbs: snore -> sleep
    cause = 10,             ///< '>' verbs
    verb_group = 11,        ///< '$'
};

/// Index of a synset in the lexicon (0 .. synset_count()-1).
enum class synset_id : std::uint32_t {};
/// Index of a word (a lemma or an inflected form of the exception lists) in the lexicon.
enum class word_id : std::uint32_t {};

/// One word of a synset.
struct synset_word {
    word_id word;
    std::uint16_t sense_number;  ///< 1-based rank of this synset among the word's senses in its part of speech
    std::uint16_t tag_count;     ///< how often the sense was tagged in WordNet's corpora (cntlist), 0 if never
};

/// One link from a synset.
struct synset_link {
    synset_id target;
    synset_relation kind;
    std::uint8_t source_word;  ///< lexical links: 1-based position of the word in this synset; 0 for semantic ones
    std::uint8_t target_word;  ///< lexical links: 1-based position in the target; 0 for semantic ones
};

/// A hypernym closure entry: a synset and the number of hypernym steps to it.
struct synset_ancestor {
    synset_id synset;
    int depth;
};

class lexicon {
public:
    using pos = part_of_speech;

    lexicon() = default;

    /// Reads a .s2mlex file. Throws s2m::error("FILE@OFFSET", ...) for a corrupt or truncated file.
    static lexicon load(const std::filesystem::path& path);
    /// Parses the bytes of a .s2mlex file; `source` names it in errors.
    static lexicon parse(std::string_view bytes, std::string_view source = "<memory>");

    // --- Sizes and provenance -----------------------------------------------------------------
    std::size_t word_count() const noexcept { return word_begin_.empty() ? 0 : word_begin_.size() - 1; }
    std::size_t synset_count() const noexcept { return syn_info_.size(); }
    /// (word, synset) pairs: WordNet's word senses.
    std::size_t sense_count() const noexcept { return senses_.size(); }
    /// Links, counting both directions of symmetric relations and hyponyms.
    std::size_t link_count() const noexcept { return links_.size(); }
    std::size_t exception_count() const noexcept { return exceptions_.size(); }
    /// Where the data comes from, its license and the command that made the file (the INFO section).
    std::string_view provenance() const noexcept { return info_; }

    // --- Words ---------------------------------------------------------------------------------
    /// The word with exactly this spelling (lowercase, underscores), if the lexicon has it.
    std::optional<word_id> find(std::string_view exact) const noexcept;
    std::string_view text(word_id w) const noexcept {
        const auto i = std::size_t(w);
        return std::string_view(chars_.data() + word_begin_[i], word_begin_[i + 1] - word_begin_[i]);
    }
    /// The synsets of a lemma in one part of speech, in WordNet's sense order (most frequent first).
    std::span<const synset_id> senses(word_id w, pos p) const noexcept {
        // A word's senses are sorted by part of speech, then sense number; a word has few.
        const synset_id* first = senses_.data() + sense_begin_[std::size_t(w)];
        const synset_id* const last = senses_.data() + sense_begin_[std::size_t(w) + 1];
        while (first != last && pos_of(*first) < p) ++first;
        const synset_id* end = first;
        while (end != last && pos_of(*end) == p) ++end;
        return {first, end};
    }
    /// senses() of an exact lemma; empty if it is not one.
    std::span<const synset_id> senses(std::string_view lemma, pos p) const noexcept {
        const auto w = find(lemma);
        return w ? senses(*w, p) : std::span<const synset_id>{};
    }

    // --- Morphology (WordNet's morphy) -------------------------------------------------------------
    /// Calls f(word_id) for each base form of `word` that is a lemma of part of speech p, each once:
    /// first the bases the exception lists give ("ran" -> "run"), then the word itself, then the
    /// results of WordNet's detachment rules ("strolled" -> "stroll"; nouns "s", "ses", "xes", "zes",
    /// "ches", "shes", "men", "ies", and "-ful" kept: "boxesful" -> "boxful"; verbs "s", "ies", "es",
    /// "ed", "ing"; adjectives "er", "est"). For a multiword verb the first word is inflected
    /// ("looking_around" -> "look_around"), for a multiword noun the last. Allocates nothing.
    template <class F>
    void for_each_lemma(std::string_view word, pos p, F&& f) const;
    /// The base forms, in for_each_lemma's order: "children" -> {"child"}, "happier" -> {"happy"},
    /// "saw" (verb) -> {"see", "saw"}.
    std::vector<std::string> lemmas(std::string_view word, pos p) const;
    /// Whether some base form of `word` is a lemma of part of speech p.
    bool contains(std::string_view word, pos p) const noexcept;
    bool is_noun(std::string_view word) const noexcept { return contains(word, pos::noun); }
    bool is_verb(std::string_view word) const noexcept { return contains(word, pos::verb); }
    bool is_adjective(std::string_view word) const noexcept { return contains(word, pos::adjective); }
    bool is_adverb(std::string_view word) const noexcept { return contains(word, pos::adverb); }
    /// The synsets of all base forms of `word`, in lemma order then sense order, each once:
    /// synsets("jogged", verb) are jog's six senses, ramble_on.v.01 (sense 1) to jog.v.06.
    std::vector<synset_id> synsets(std::string_view word, pos p) const;

    // --- Synsets -------------------------------------------------------------------------------
    pos pos_of(synset_id s) const noexcept { return pos(syn_info_[std::size_t(s)] & 3); }
    /// An adjective satellite (a member of a head adjective's cluster, linked to it by similar_to).
    bool is_satellite(synset_id s) const noexcept { return syn_info_[std::size_t(s)] & 4; }
    /// The lexicographer file: "verb.motion", "noun.artifact", "adj.all", ...
    std::string_view lexname(synset_id s) const noexcept {
        return lexicon_format::lexfiles[syn_lexfile_[std::size_t(s)]].name;
    }
    /// The synset's definition (its gloss up to the first example: "walk leisurely and with no apparent
    /// aim"), where the file has one (the default lexicon: verbs); else empty.
    std::string_view definition(synset_id s) const noexcept {
        const auto i = std::size_t(s);
        if (i + 1 >= def_begin_.size()) return {};
        return std::string_view(def_chars_).substr(def_begin_[i], def_begin_[i + 1] - def_begin_[i]);
    }
    /// The synset's words, in WordNet's order (the first is its usual name).
    std::span<const synset_word> words(synset_id s) const noexcept {
        const auto i = std::size_t(s);
        return {syn_words_.data() + syn_word_begin_[i], syn_words_.data() + syn_word_begin_[i + 1]};
    }
    /// The texts of words(s).
    std::vector<std::string_view> lemmas_of(synset_id s) const;
    /// NLTK-style name: first word, n/v/a/s/r, its sense number: "walk.v.01", "exhausted.s.01".
    std::string name(synset_id s) const;
    /// The synset of such a name ("jog.v.01"; 'a' and 's' both accepted for adjectives).
    std::optional<synset_id> synset_named(std::string_view name) const noexcept;
    /// All links from s, sorted by kind, then target.
    std::span<const synset_link> links(synset_id s) const noexcept {
        const auto i = std::size_t(s);
        return {links_.data() + link_begin_[i], links_.data() + link_begin_[i + 1]};
    }
    /// The links of one kind.
    std::span<const synset_link> links(synset_id s, synset_relation kind) const noexcept;

    // --- Word relations -------------------------------------------------------------------------
    /// Words that a word's senses in part of speech p link to by `kind`, each once, in sense order.
    /// Lexical links are followed from the word itself only; semantic links give all target words.
    std::vector<std::string> related_words(std::string_view word, pos p, synset_relation kind) const;
    /// What a word pertains to: adverb -> adjective ("slowly" -> "slow", "happily" -> "happy"),
    /// adjective -> noun ("musical" -> "music").
    std::vector<std::string> pertainyms(std::string_view word, pos p = pos::adverb) const {
        return related_words(word, p, synset_relation::pertainym);
    }

    // --- Similarity ---------------------------------------------------------------------------
    /// s and its hypernyms (and instance hypernyms) up to max_depth steps, each once at its smallest
    /// depth, in breadth-first order: s at depth 0 first.
    std::vector<synset_ancestor> hypernym_closure(synset_id s, int max_depth = 16) const;
    /// The fewest hypernym steps from a and b to a common ancestor (a + b steps), if there is one
    /// within max_depth of each.
    std::optional<int> hypernym_distance(synset_id a, synset_id b, int max_depth = 16) const;
    /// 1 / (1 + hypernym_distance), 0 without a common ancestor (verbs have no single root).
    double path_similarity(synset_id a, synset_id b, int max_depth = 16) const;
    /// The best path_similarity between any synsets of the two words in part of speech p (after
    /// lemmatisation); 0 if either is unknown. For an encoder's vocabulary, not an inner loop.
    double similarity(std::string_view a, std::string_view b, pos p) const;

private:
    class reader;

    /// Lowercases, trims and turns whitespace runs into '_'; the length, or 0 if empty or too long.
    static std::size_t normalise(std::string_view word, char* out) noexcept;
    /// Calls f(base, end) for the base candidates of one token: its exception-list bases (if
    /// `exceptions`), then the detachment rules' results; a candidate is base + end. Not checked
    /// against the lemmas.
    template <class F>
    void token_bases(std::string_view token, pos p, bool exceptions, F&& f) const;
    std::span<const word_id> exception_bases(word_id w, pos p) const noexcept;

    std::string chars_;                     // all words, concatenated in sorted order
    std::vector<std::uint32_t> word_begin_;  // word i is chars_[word_begin_[i], word_begin_[i+1])
    std::vector<std::uint32_t> sense_begin_;  // word -> range of senses_ (by pos, then sense number)
    std::vector<synset_id> senses_;
    std::vector<std::uint8_t> syn_info_;     // pos | satellite << 2
    std::vector<std::uint8_t> syn_lexfile_;
    std::vector<std::uint32_t> syn_word_begin_;
    std::vector<synset_word> syn_words_;
    std::vector<std::uint32_t> link_begin_;
    std::vector<synset_link> links_;
    struct exception_entry {
        std::uint32_t word;  // word_id
        std::uint32_t pos;
        std::uint32_t begin, end;  // range of exception_bases_
    };
    std::vector<exception_entry> exceptions_;  // sorted by (word, pos)
    std::vector<word_id> exception_bases_;
    std::string info_;
    std::string def_chars_;                  // DEFS: the definitions, concatenated by synset
    std::vector<std::uint32_t> def_begin_;   // synset -> its range of def_chars_ (empty without DEFS)
};

// ================================================================================================
// Loading

class lexicon::reader {
public:
    reader(std::string_view bytes, std::string_view source) : b_(bytes), src_(source) {}

    lexicon run() {
        namespace f = lexicon_format;
        if (b_.empty()) fail(0, "empty file (not a story2motion lexicon)");
        const std::size_t m = std::min<std::size_t>(b_.size(), 8);
        if (std::memcmp(b_.data(), f::magic, m) != 0) fail(0, "not a story2motion lexicon (bad magic)");
        if (b_.size() < f::header_size)
            fail(b_.size(), "truncated header (" + std::to_string(b_.size()) + " of 32 bytes)");
        const std::uint32_t ver = f::get_u32(b_, 8);
        if (ver != f::version)
            fail(8, "unsupported lexicon version " + std::to_string(ver) + " (this build reads version " +
                        std::to_string(f::version) + ")");
        const std::uint64_t size = f::get_u64(b_, 16);
        const std::size_t have = b_.size() - f::header_size;
        if (size > have)
            fail(b_.size(), "truncated: the header promises " + std::to_string(size) +
                                " payload bytes, the file has " + std::to_string(have));
        if (size < have) fail(f::header_size + std::size_t(size), "trailing data after the payload");
        if (f::crc32(b_.substr(f::header_size)) != f::get_u32(b_, 24))
            fail(24, "checksum mismatch (the file is corrupt)");

        struct span_at {
            std::size_t begin = 0, end = 0;
            bool seen = false;
        };
        span_at word, syns, excp, info, defs;
        for (std::size_t at = f::header_size; at < b_.size();) {
            if (b_.size() - at < 8) fail(at, "truncated section header");
            const std::string_view tag = b_.substr(at, 4);
            const std::size_t n = f::get_u32(b_, at + 4);
            const std::size_t data_at = at + 8;
            if (n > b_.size() - data_at)
                fail(at + 4, "section '" + f::printable_tag(tag) + "' runs past the end of the payload");
            span_at* which = tag == "WORD" ? &word : tag == "SYNS" ? &syns : tag == "EXCP" ? &excp
                           : tag == "INFO" ? &info : tag == "DEFS" ? &defs : nullptr;
            if (which) {  // unknown sections are skipped: later versions may add some
                if (which->seen) fail(at, "duplicate " + std::string(tag) + " section");
                *which = {data_at, data_at + n, true};
            }
            at = data_at + n;
        }
        if (!word.seen) fail(f::header_size, "no WORD section");
        if (!syns.seen) fail(f::header_size, "no SYNS section");
        if (!excp.seen) fail(f::header_size, "no EXCP section");
        if (info.seen) lex_.info_ = std::string(b_.substr(info.begin, info.end - info.begin));

        read_words(f::cursor(b_, word.begin, word.end, src_, "WORD"));
        read_synsets(f::cursor(b_, syns.begin, syns.end, src_, "SYNS"));
        read_exceptions(f::cursor(b_, excp.begin, excp.end, src_, "EXCP"));
        if (defs.seen) read_definitions(f::cursor(b_, defs.begin, defs.end, src_, "DEFS"));
        return std::move(lex_);
    }

private:
    [[noreturn]] void fail(std::size_t offset, std::string what) const {
        throw error::at_offset(src_, offset, std::move(what));
    }

    std::string quoted(std::uint32_t w) const {
        std::string q(1, '\'');  // (appending, not "'" + s + "'", which trips GCC 12's -Wrestrict)
        q += lex_.text(word_id(w));
        q += '\'';
        return q;
    }

    /// DEFS: definitions by increasing synset id (optional; the program's lexicon has the verbs').
    void read_definitions(lexicon_format::cursor c) {
        const std::size_t count_at = c.offset();
        const std::uint32_t n = c.varint();
        const std::size_t synsets = lex_.synset_count();
        if (n > synsets || n > c.remaining() / 2)
            fail(count_at, "definition count " + std::to_string(n) + " does not fit");
        lex_.def_begin_.assign(synsets + 1, 0);
        std::uint64_t id = 0;
        std::vector<std::pair<std::uint32_t, std::string_view>> entries;
        entries.reserve(n);
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::size_t at = c.offset();
            const std::uint32_t delta = c.varint();
            if (i > 0 && delta == 0) fail(at, "definitions not in increasing synset order");
            id += delta;
            if (id >= synsets) fail(at, "definition of synset " + std::to_string(id) + " out of range (" +
                                            std::to_string(synsets) + " synsets)");
            const std::uint32_t len = c.varint();
            entries.emplace_back(static_cast<std::uint32_t>(id), c.bytes(len));
        }
        if (!c.at_end()) fail(c.offset(), "data after the last definition");
        std::size_t next = 0;
        for (std::size_t s = 0; s < synsets; ++s) {
            lex_.def_begin_[s] = static_cast<std::uint32_t>(lex_.def_chars_.size());
            if (next < entries.size() && entries[next].first == s) lex_.def_chars_ += entries[next++].second;
        }
        lex_.def_begin_[synsets] = static_cast<std::uint32_t>(lex_.def_chars_.size());
    }

    void read_words(lexicon_format::cursor c) {
        const std::size_t count_at = c.offset();
        const std::uint32_t n = c.varint();
        // Every entry takes at least two bytes (a header and a non-empty suffix: an empty one would
        // repeat a prefix of the previous word, which sorts before it).
        if (n > c.remaining() / 2)
            fail(count_at, "word count " + std::to_string(n) + " does not fit the section's " +
                               std::to_string(c.remaining()) + " bytes");
        const std::size_t total_at = c.offset();
        const std::uint32_t total = c.varint();
        if (total > std::size_t(n) * lexicon_format::max_word_length)
            fail(total_at, "total length " + std::to_string(total) + " does not fit " + std::to_string(n) + " words");
        lex_.word_begin_.reserve(std::size_t(n) + 1);
        lex_.chars_.reserve(total);
        lex_.word_begin_.push_back(0);
        char prev[lexicon_format::max_word_length + 1];
        std::size_t prev_len = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::size_t at = c.offset();
            const std::uint8_t h = c.byte();
            std::size_t shared = h >> 4, len = h & 15;
            if (h == 0xFF) {
                shared = c.varint();
                len = c.varint();
            }
            if (shared > prev_len)
                fail(at, "shared prefix of " + std::to_string(shared) + " bytes but the previous word has " +
                             std::to_string(prev_len));
            if (len > lexicon_format::max_word_length - shared) fail(at, "word longer than 255 bytes");
            const std::string_view suffix = c.bytes(len);
            for (std::size_t k = 0; k < suffix.size(); ++k)
                if (std::uint8_t(suffix[k]) < 0x21 || std::uint8_t(suffix[k]) > 0x7E)
                    fail(at, "bad byte " + std::to_string(std::uint8_t(suffix[k])) + " in a word");
            // The words share `shared` bytes, so the order is decided by the rest.
            if (i > 0 && !(suffix > std::string_view(prev + shared, prev_len - shared))) {
                std::string now(prev, shared);
                now += suffix;
                fail(at, "'" + now + "' is not sorted after '" + std::string(prev, prev_len) + "'");
            }
            if (!suffix.empty()) std::memcpy(prev + shared, suffix.data(), suffix.size());
            prev_len = shared + len;
            lex_.chars_.append(prev, prev_len);
            lex_.word_begin_.push_back(std::uint32_t(lex_.chars_.size()));
        }
        if (!c.at_end())
            fail(c.offset(), "data after the last word (" + std::to_string(c.remaining()) + " bytes)");
        if (lex_.chars_.size() != total)
            fail(total_at, "the words take " + std::to_string(lex_.chars_.size()) + " bytes, not " +
                               std::to_string(total));
    }

    void read_synsets(lexicon_format::cursor c) {
        const std::size_t count_at = c.offset();
        const std::uint32_t n = c.varint();
        if (n > c.remaining() / 2)  // a header and at least one word each
            fail(count_at, "synset count " + std::to_string(n) + " does not fit the section's " +
                               std::to_string(c.remaining()) + " bytes");
        const std::size_t words = lex_.word_count();
        lex_.syn_info_.reserve(n);
        lex_.syn_lexfile_.reserve(n);
        lex_.syn_word_begin_.reserve(std::size_t(n) + 1);
        lex_.syn_word_begin_.push_back(0);
        lex_.syn_words_.reserve(c.remaining() / 6);  // about 3 bytes a word, 3 a link: one allocation
        std::vector<std::uint16_t> count(words * 4, 0);  // senses per (word, pos)
        std::vector<std::uint8_t> numbered(words, 0);    // 2 bits per pos: 1 implicit sense numbers, 2 stored
        std::vector<std::uint32_t> placed;                // second walk: senses placed per word
        std::vector<std::uint32_t> link_at(std::size_t(n) + 2, 0);  // links per synset, then where they go
        constexpr auto empty = synset_id(0xFFFFFFFFu);

        auto inverse = [](std::uint8_t k) -> int {
            switch (synset_relation(k)) {
                case synset_relation::hypernym: return int(synset_relation::hyponym);
                case synset_relation::instance_hypernym: return int(synset_relation::instance_hyponym);
                case synset_relation::similar_to:
                case synset_relation::antonym:
                case synset_relation::derivation:
                case synset_relation::verb_group: return k;
                default: return -1;
            }
        };
        auto word_count_of = [&](std::uint32_t s) { return lex_.syn_word_begin_[s + 1] - lex_.syn_word_begin_[s]; };

        // Two walks over the section: the first reads and checks everything and counts senses and
        // links; the second, once all counts are known, puts senses and links in place. Synsets
        // come in part-of-speech order, so each word's senses fill its range pos by pos: stored
        // sense numbers pick their slot, implicit ones follow synset order.
        auto walk = [&](lexicon_format::cursor r, bool place) {
            std::uint32_t id = 0, j = 0;
            std::uint8_t prev_pos = 0;
            while (id < n) {
                const std::size_t run_at = r.offset();
                const std::uint8_t lexfile = r.byte();
                if (lexfile >= lexicon_format::lexfiles.size())
                    fail(run_at, "bad lexicographer file " + std::to_string(lexfile));
                const std::uint8_t p = lexicon_format::lexfiles[lexfile].pos;
                if (p < prev_pos)
                    fail(run_at, std::string(lexicon_format::lexfiles[lexfile].name) + " synsets after " +
                                     std::string(to_string(pos(prev_pos))) +
                                     " synsets (they come in the order noun, verb, adjective, adverb)");
                prev_pos = p;
                const std::size_t run_len_at = r.offset();
                const std::uint32_t run = r.varint();
                if (run == 0 || run > n - id)
                    fail(run_len_at, "bad run length " + std::to_string(run) + " (" + std::to_string(n - id) +
                                         " synsets left)");
                for (const std::uint32_t end = id + run; id < end; ++id) {
                    const std::size_t rec_at = r.offset();
                    const std::uint32_t h = r.varint();
                    const std::uint32_t wc = (h & 31) + 1, lc = h >> 6;
                    const bool satellite = h & 32;
                    if (satellite && p != std::uint8_t(pos::adjective))
                        fail(rec_at, "satellite flag on a " + std::string(to_string(pos(p))) + " synset");
                    if (lc > r.remaining() / 2)  // a kind byte and a target each
                        fail(rec_at, "link count " + std::to_string(lc) + " does not fit the section");
                    if (!place) {
                        lex_.syn_info_.push_back(std::uint8_t(p | (satellite ? 4 : 0)));
                        lex_.syn_lexfile_.push_back(lexfile);
                    }
                    for (std::uint32_t k = 0; k < wc; ++k, ++j) {
                        const std::size_t w_at = r.offset();
                        const std::uint32_t v = r.varint();
                        const std::uint32_t w = v >> 2;
                        const std::size_t num_at = r.offset();
                        const std::uint32_t sense = (v & 1) ? r.varint() : 0;
                        const std::uint32_t tag = (v & 2) ? r.varint() : 0;
                        if (place) {
                            const std::uint16_t* c4 = count.data() + std::size_t(w) * 4;
                            std::uint32_t before = 0;  // this word's senses in earlier parts of speech
                            for (std::uint8_t q = 0; q < p; ++q) before += c4[q];
                            std::uint32_t rank = placed[w]++ - before + 1;
                            if (sense) {
                                auto what = [&] {
                                    return "sense " + std::to_string(sense) + " of " + quoted(w) + " (" +
                                           std::string(to_string(pos(p))) + ")";
                                };
                                if (sense > c4[p]) fail(num_at, what() + ", which has " + std::to_string(c4[p]));
                                rank = sense;
                            }
                            synset_id& slot = lex_.senses_[lex_.sense_begin_[w] + before + rank - 1];
                            if (slot != empty) fail(num_at, "sense " + std::to_string(sense) + " of " + quoted(w) + " (" +
                                                               std::string(to_string(pos(p))) + ") given twice");
                            slot = synset_id(id);
                            lex_.syn_words_[j].sense_number = std::uint16_t(rank);
                            continue;
                        }
                        if (w >= words)
                            fail(w_at, "word id " + std::to_string(w) + " out of range (" + std::to_string(words) +
                                           " words)");
                        if ((v & 1) && (sense == 0 || sense > 0xFFFF))
                            fail(num_at, "bad sense number " + std::to_string(sense));
                        const unsigned shift = 2u * p, kind = (v & 1) ? 2u : 1u;
                        const unsigned state = (numbered[w] >> shift) & 3u;
                        if (state && state != kind)
                            fail(w_at, quoted(w) + " (" + std::string(to_string(pos(p))) +
                                           ") has senses with and without stored numbers");
                        numbered[w] = std::uint8_t(numbered[w] | (kind << shift));
                        if (count[std::size_t(w) * 4 + p] == 0xFFFF)
                            fail(w_at, "more than 65535 senses of " + quoted(w));
                        ++count[std::size_t(w) * 4 + p];
                        for (std::uint32_t i = lex_.syn_word_begin_.back(); i < lex_.syn_words_.size(); ++i)
                            if (std::uint32_t(lex_.syn_words_[i].word) == w)
                                fail(w_at, quoted(w) + " appears twice in one synset");
                        lex_.syn_words_.push_back({word_id(w), std::uint16_t(sense),
                                                   std::uint16_t(std::min<std::uint32_t>(tag, 0xFFFF))});
                    }
                    if (!place) lex_.syn_word_begin_.push_back(std::uint32_t(lex_.syn_words_.size()));
                    for (std::uint32_t k = 0; k < lc; ++k) {
                        const std::size_t l_at = r.offset();
                        const std::uint8_t kind = r.byte();
                        const std::uint8_t rel = kind & 0x7F;
                        if (rel > std::uint8_t(synset_relation::verb_group))
                            fail(l_at, "unknown link kind " + std::to_string(rel));
                        if (rel == std::uint8_t(synset_relation::hyponym) || rel == std::uint8_t(synset_relation::instance_hyponym))
                            fail(l_at, "link kind " + std::to_string(rel) + " (a hyponym) is rebuilt on load, not stored");
                        const std::size_t t_at = r.offset();
                        const std::uint32_t z = r.varint();
                        const std::int64_t to = std::int64_t(id) + ((z & 1) ? -std::int64_t(z >> 1) - 1 : std::int64_t(z >> 1));
                        if (to < 0 || to >= std::int64_t(n))
                            fail(t_at, "link target " + std::to_string(to) + " out of range (" + std::to_string(n) +
                                           " synsets)");
                        const auto target = std::uint32_t(to);
                        std::uint8_t sw = 0, tw = 0;
                        if (kind & 0x80) {
                            const std::size_t words_at = r.offset();
                            const std::uint32_t st = r.varint();
                            if (st >= 32 * 32) fail(words_at, "bad word positions " + std::to_string(st));
                            sw = std::uint8_t(st / 32 + 1);
                            tw = std::uint8_t(st % 32 + 1);
                            if (sw > wc)
                                fail(words_at, "link from word " + std::to_string(sw) + " of a synset with " +
                                                   std::to_string(wc) + " words");
                            if (place && tw > word_count_of(target))
                                fail(words_at, "link to word " + std::to_string(tw) + " of a synset with " +
                                                   std::to_string(word_count_of(target)) + " words");
                        }
                        const int inv = inverse(rel);
                        if (!place) {
                            ++link_at[id + 2];
                            if (inv >= 0) ++link_at[target + 2];
                        } else {
                            lex_.links_[link_at[id + 1]++] = {synset_id(target), synset_relation(rel), sw, tw};
                            if (inv >= 0) lex_.links_[link_at[target + 1]++] = {synset_id(id), synset_relation(inv), tw, sw};
                        }
                    }
                }
            }
            if (!r.at_end())
                fail(r.offset(), "data after the last synset (" + std::to_string(r.remaining()) + " bytes)");
        };
        walk(c, false);

        lex_.sense_begin_.assign(words + 1, 0);
        for (std::size_t w = 0; w < words; ++w) {
            const std::uint16_t* c4 = count.data() + w * 4;
            lex_.sense_begin_[w + 1] = lex_.sense_begin_[w] + c4[0] + c4[1] + c4[2] + c4[3];
        }
        lex_.senses_.assign(lex_.sense_begin_.back(), empty);
        placed.assign(words, 0);
        numbered = {};
        // Links: the stored ones, the inverse of hypernyms and the other direction of symmetric ones.
        // link_at[s + 1] is where synset s's next link goes; afterwards link_at[s] .. link_at[s + 1].
        for (std::size_t i = 2; i < link_at.size(); ++i) link_at[i] += link_at[i - 1];
        lex_.links_.resize(link_at.back());
        walk(c, true);  // (every slot is filled: k distinct sense numbers in 1..k, or k in order)
        count = {};
        placed = {};
        // Sort each synset's links by (kind, target, words) and drop duplicates (a symmetric link
        // stored in both directions).
        auto key = [](const synset_link& x) {
            return std::tuple(std::uint8_t(x.kind), std::uint32_t(x.target), x.source_word, x.target_word);
        };
        lex_.link_begin_.assign(std::size_t(n) + 1, 0);
        std::size_t out = 0;
        for (std::size_t s = 0; s < n; ++s) {
            synset_link* const first = lex_.links_.data() + link_at[s];
            synset_link* const last = lex_.links_.data() + link_at[s + 1];
            std::sort(first, last, [&](const synset_link& a, const synset_link& b) { return key(a) < key(b); });
            for (synset_link* it = first; it != last; ++it)
                if (it == first || key(*it) != key(lex_.links_[out - 1])) lex_.links_[out++] = *it;
            lex_.link_begin_[s + 1] = std::uint32_t(out);
        }
        lex_.links_.resize(out);
    }

    void read_exceptions(lexicon_format::cursor c) {
        const std::size_t count_at = c.offset();
        const std::uint32_t n = c.varint();
        if (n > c.remaining() / 4)  // a word, a pos, a count and a base each
            fail(count_at, "exception count " + std::to_string(n) + " does not fit the section's " +
                               std::to_string(c.remaining()) + " bytes");
        const std::size_t words = lex_.word_count();
        lex_.exceptions_.reserve(n);
        std::uint64_t prev_word = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::size_t at = c.offset();
            const std::uint64_t w = prev_word + c.varint();
            if (w >= words)
                fail(at, "word id " + std::to_string(w) + " out of range (" + std::to_string(words) + " words)");
            const std::size_t pos_at = c.offset();
            const std::uint8_t p = c.byte();
            if (p > 3) fail(pos_at, "bad part of speech " + std::to_string(p));
            if (i > 0 && w == prev_word && p <= lex_.exceptions_.back().pos)
                fail(at, "exceptions not sorted by word and part of speech");
            const std::size_t bases_at = c.offset();
            const std::uint32_t nb = c.varint();
            if (nb == 0 || nb > c.remaining()) fail(bases_at, "bad base count " + std::to_string(nb));
            const auto begin = std::uint32_t(lex_.exception_bases_.size());
            for (std::uint32_t k = 0; k < nb; ++k) {
                const std::size_t b_at = c.offset();
                const std::uint32_t b = c.varint();
                if (b >= words)
                    fail(b_at, "word id " + std::to_string(b) + " out of range (" + std::to_string(words) +
                                   " words)");
                lex_.exception_bases_.push_back(word_id(b));
            }
            lex_.exceptions_.push_back({std::uint32_t(w), p, begin, std::uint32_t(lex_.exception_bases_.size())});
            prev_word = w;
        }
        if (!c.at_end())
            fail(c.offset(), "data after the last exception (" + std::to_string(c.remaining()) + " bytes)");
    }

    std::string_view b_;
    std::string src_;
    lexicon lex_;
};

inline lexicon lexicon::parse(std::string_view bytes, std::string_view source) {
    return reader(bytes, source).run();
}

inline lexicon lexicon::load(const std::filesystem::path& path) {
    const io::mapped_file file(path);  // memory-mapped and pre-faulted where possible
    return parse(file.text(), path.string());
}

// ================================================================================================
// Lookups

inline std::optional<word_id> lexicon::find(std::string_view exact) const noexcept {
    std::size_t lo = 0, hi = word_count();
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        const int c = text(word_id(mid)).compare(exact);
        if (c == 0) return word_id(mid);
        if (c < 0) lo = mid + 1;
        else hi = mid;
    }
    return std::nullopt;
}

inline std::span<const word_id> lexicon::exception_bases(word_id w, pos p) const noexcept {
    const auto key = std::pair(std::uint32_t(w), std::uint32_t(p));
    const auto it = std::lower_bound(exceptions_.begin(), exceptions_.end(), key,
                                     [](const exception_entry& e, const std::pair<std::uint32_t, std::uint32_t>& k) {
                                         return std::pair(e.word, e.pos) < k;
                                     });
    if (it == exceptions_.end() || it->word != key.first || it->pos != key.second) return {};
    return {exception_bases_.data() + it->begin, exception_bases_.data() + it->end};
}

inline std::size_t lexicon::normalise(std::string_view word, char* out) noexcept {
    auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; };
    std::size_t n = 0;
    bool gap = false;
    for (const char c : word) {
        if (space(c)) {
            gap = n > 0;
            continue;
        }
        if (gap) {
            if (n == lexicon_format::max_word_length) return 0;
            out[n++] = '_';
            gap = false;
        }
        if (n == lexicon_format::max_word_length) return 0;
        out[n++] = (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c;
    }
    return n;
}

namespace lexicon_format {
struct rule {
    std::string_view suffix, ending;
};
// WordNet 3.0 morph.c: sufx[] and addr[] per part of speech.
inline constexpr rule noun_rules[] = {{"s", ""},     {"ses", "s"},   {"xes", "x"},   {"zes", "z"},
                                      {"ches", "ch"}, {"shes", "sh"}, {"men", "man"}, {"ies", "y"}};
inline constexpr rule verb_rules[] = {{"s", ""},  {"ies", "y"}, {"es", "e"},  {"es", ""},
                                      {"ed", "e"}, {"ed", ""},   {"ing", "e"}, {"ing", ""}};
inline constexpr rule adjective_rules[] = {{"er", ""}, {"est", ""}, {"er", "e"}, {"est", "e"}};
}  // namespace lexicon_format

template <class F>
void lexicon::token_bases(std::string_view token, pos p, bool exceptions, F&& f) const {
    namespace lf = lexicon_format;
    if (exceptions)
        if (const auto w = find(token))
            for (const word_id b : exception_bases(*w, p)) f(text(b), std::string_view{});
    std::span<const lf::rule> rules;
    std::string_view stem = token, end;
    switch (p) {
        case pos::noun:
            rules = lf::noun_rules;
            if (token.ends_with("ful")) {  // "boxesful" -> "boxful"
                stem = token.substr(0, token.size() - 3);
                end = "ful";
            } else if (token.ends_with("ss") || token.size() <= 2) {
                return;
            }
            break;
        case pos::verb: rules = lf::verb_rules; break;
        case pos::adjective: rules = lf::adjective_rules; break;
        case pos::adverb: return;
    }
    char buf[lf::max_word_length + 8];
    for (const lf::rule& r : rules) {
        if (stem.size() <= r.suffix.size() || !stem.ends_with(r.suffix)) continue;
        const std::size_t keep = stem.size() - r.suffix.size();
        std::memcpy(buf, stem.data(), keep);
        std::memcpy(buf + keep, r.ending.data(), r.ending.size());
        f(std::string_view(buf, keep + r.ending.size()), end);
    }
}

template <class F>
void lexicon::for_each_lemma(std::string_view word, pos p, F&& f) const {
    namespace lf = lexicon_format;
    char form_buf[lf::max_word_length];
    const std::size_t n = normalise(word, form_buf);
    if (n == 0 || word_begin_.empty()) return;
    const std::string_view form(form_buf, n);

    std::array<word_id, 32> seen;
    std::size_t seen_count = 0;
    auto emit = [&](word_id w) {
        if (senses(w, p).empty()) return;
        for (std::size_t i = 0; i < seen_count; ++i)
            if (seen[i] == w) return;
        if (seen_count == seen.size()) return;
        seen[seen_count++] = w;
        f(w);
    };
    // Candidates are assembled as prefix + base + end + rest (a multiword form's other words).
    char buf[2 * lf::max_word_length + 16];
    auto emit_text = [&](std::string_view prefix, std::string_view base, std::string_view end, std::string_view rest) {
        const std::size_t len = prefix.size() + base.size() + end.size() + rest.size();
        if (len > lf::max_word_length) return;
        char* o = buf;
        for (const std::string_view part : {prefix, base, end, rest}) {
            if (!part.empty()) std::memcpy(o, part.data(), part.size());
            o += part.size();
        }
        if (const auto w = find(std::string_view(buf, len))) emit(*w);
    };

    const auto self = find(form);
    if (self)
        for (const word_id b : exception_bases(*self, p)) emit(b);
    if (self) emit(*self);
    token_bases(form, p, false, [&](std::string_view base, std::string_view end) { emit_text({}, base, end, {}); });
    const std::size_t first_gap = form.find('_'), last_gap = form.rfind('_');
    if (first_gap == std::string_view::npos || first_gap == 0 || last_gap + 1 == form.size()) return;
    if (p == pos::verb) {  // "looking_around" -> "look_around"
        const std::string_view head = form.substr(0, first_gap), rest = form.substr(first_gap);
        token_bases(head, p, true, [&](std::string_view base, std::string_view end) { emit_text({}, base, end, rest); });
    } else if (p == pos::noun) {  // "shopping_carts" -> "shopping_cart"
        const std::string_view prefix = form.substr(0, last_gap + 1), tail = form.substr(last_gap + 1);
        token_bases(tail, p, true, [&](std::string_view base, std::string_view end) { emit_text(prefix, base, end, {}); });
    }
}

inline std::vector<std::string> lexicon::lemmas(std::string_view word, pos p) const {
    std::vector<std::string> out;
    for_each_lemma(word, p, [&](word_id w) { out.emplace_back(text(w)); });
    return out;
}

inline bool lexicon::contains(std::string_view word, pos p) const noexcept {
    bool found = false;
    for_each_lemma(word, p, [&](word_id) { found = true; });
    return found;
}

namespace lexicon_detail {
/// Removes later repeats of any value, keeping order; O(n log n).
template <class T>
void keep_first(std::vector<T>& v) {
    if (v.size() < 2) return;
    std::vector<std::pair<T, std::size_t>> by_value(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) by_value[i] = {v[i], i};
    std::sort(by_value.begin(), by_value.end());
    std::vector<bool> repeat(v.size(), false);
    for (std::size_t i = 1; i < by_value.size(); ++i)
        if (by_value[i].first == by_value[i - 1].first) repeat[by_value[i].second] = true;
    std::size_t out = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!repeat[i]) v[out++] = v[i];
    v.resize(out);
}
}  // namespace lexicon_detail

inline std::vector<synset_id> lexicon::synsets(std::string_view word, pos p) const {
    std::vector<synset_id> out;
    int lemmas = 0;
    for_each_lemma(word, p, [&](word_id w) {
        const auto list = senses(w, p);
        out.insert(out.end(), list.begin(), list.end());
        ++lemmas;
    });
    if (lemmas > 1) lexicon_detail::keep_first(out);  // one lemma's senses are distinct
    return out;
}

inline std::vector<std::string_view> lexicon::lemmas_of(synset_id s) const {
    std::vector<std::string_view> out;
    for (const synset_word& w : words(s)) out.push_back(text(w.word));
    return out;
}

inline std::string lexicon::name(synset_id s) const {
    const synset_word& first = words(s).front();
    static constexpr char letters[] = "nvar";
    std::string out(text(first.word));
    out += '.';
    out += is_satellite(s) ? 's' : letters[std::size_t(pos_of(s))];
    out += '.';
    if (first.sense_number < 10) out += '0';
    out += std::to_string(first.sense_number);
    return out;
}

inline std::optional<synset_id> lexicon::synset_named(std::string_view name) const noexcept {
    const std::size_t dot2 = name.rfind('.');
    if (dot2 == std::string_view::npos || dot2 < 2 || name[dot2 - 2] != '.') return std::nullopt;
    pos p;
    switch (name[dot2 - 1]) {
        case 'n': p = pos::noun; break;
        case 'v': p = pos::verb; break;
        case 'a':
        case 's': p = pos::adjective; break;
        case 'r': p = pos::adverb; break;
        default: return std::nullopt;
    }
    std::size_t number = 0;
    const std::string_view digits = name.substr(dot2 + 1);
    if (digits.empty() || digits.size() > 5) return std::nullopt;
    for (const char c : digits) {
        if (c < '0' || c > '9') return std::nullopt;
        number = number * 10 + std::size_t(c - '0');
    }
    const auto list = senses(name.substr(0, dot2 - 2), p);
    if (number == 0 || number > list.size()) return std::nullopt;
    return list[number - 1];
}

inline std::span<const synset_link> lexicon::links(synset_id s, synset_relation kind) const noexcept {
    const auto all = links(s);
    const auto lo = std::lower_bound(all.begin(), all.end(), kind,
                                     [](const synset_link& l, synset_relation k) { return l.kind < k; });
    const auto hi = std::upper_bound(lo, all.end(), kind,
                                     [](synset_relation k, const synset_link& l) { return k < l.kind; });
    return all.subspan(std::size_t(lo - all.begin()), std::size_t(hi - lo));
}

inline std::vector<std::string> lexicon::related_words(std::string_view word, pos p, synset_relation kind) const {
    std::vector<word_id> found;
    for_each_lemma(word, p, [&](word_id lemma) {
        for (const synset_id s : senses(lemma, p)) {
            const auto ws = words(s);
            std::size_t position = 0;  // 1-based position of the lemma in s
            for (std::size_t i = 0; i < ws.size(); ++i)
                if (ws[i].word == lemma) position = i + 1;
            for (const synset_link& l : links(s, kind)) {
                const auto targets = words(l.target);
                if (l.source_word == 0) {
                    for (const synset_word& t : targets) found.push_back(t.word);
                } else if (l.source_word == position && l.target_word <= targets.size()) {
                    found.push_back(targets[l.target_word - 1u].word);
                }
            }
        }
    });
    lexicon_detail::keep_first(found);
    std::vector<std::string> out;
    out.reserve(found.size());
    for (const word_id w : found) out.emplace_back(text(w));
    return out;
}

// ================================================================================================
// Similarity

inline std::vector<synset_ancestor> lexicon::hypernym_closure(synset_id s, int max_depth) const {
    std::vector<synset_ancestor> out{{s, 0}};
    std::vector<bool> seen;  // used once the closure is big (never for WordNet's, which stay small)
    auto known = [&](synset_id x) {
        if (!seen.empty()) return bool(seen[std::size_t(x)]);
        for (const synset_ancestor& a : out)
            if (a.synset == x) return true;
        return false;
    };
    for (std::size_t i = 0; i < out.size(); ++i) {  // breadth first: depths never decrease
        if (out[i].depth >= max_depth) break;
        for (const synset_link& l : links(out[i].synset)) {
            if (l.kind > synset_relation::instance_hypernym) break;  // links are sorted by kind
            if (known(l.target)) continue;
            out.push_back({l.target, out[i].depth + 1});
            if (!seen.empty()) {
                seen[std::size_t(l.target)] = true;
            } else if (out.size() > 64) {
                seen.assign(synset_count(), false);
                for (const synset_ancestor& a : out) seen[std::size_t(a.synset)] = true;
            }
        }
    }
    return out;
}

namespace lexicon_detail {
/// The closure sorted by synset, for lookups.
inline std::vector<synset_ancestor> by_synset(std::vector<synset_ancestor> c) {
    std::sort(c.begin(), c.end(), [](const synset_ancestor& a, const synset_ancestor& b) { return a.synset < b.synset; });
    return c;
}
/// The smallest depth sum over the ancestors two closures share (`b` sorted by synset), or -1.
inline int common_depth(const std::vector<synset_ancestor>& a, const std::vector<synset_ancestor>& b_sorted) {
    int best = -1;
    for (const synset_ancestor& x : a) {
        const auto it = std::lower_bound(b_sorted.begin(), b_sorted.end(), x.synset,
                                         [](const synset_ancestor& y, synset_id s) { return y.synset < s; });
        if (it != b_sorted.end() && it->synset == x.synset && (best < 0 || x.depth + it->depth < best))
            best = x.depth + it->depth;
    }
    return best;
}
}  // namespace lexicon_detail

inline std::optional<int> lexicon::hypernym_distance(synset_id a, synset_id b, int max_depth) const {
    const int d = lexicon_detail::common_depth(hypernym_closure(a, max_depth),
                                               lexicon_detail::by_synset(hypernym_closure(b, max_depth)));
    return d < 0 ? std::nullopt : std::optional<int>(d);
}

inline double lexicon::path_similarity(synset_id a, synset_id b, int max_depth) const {
    const auto d = hypernym_distance(a, b, max_depth);
    return d ? 1.0 / (1.0 + *d) : 0.0;
}

inline double lexicon::similarity(std::string_view a, std::string_view b, pos p) const {
    const auto sa = synsets(a, p), sb = synsets(b, p);
    std::vector<std::vector<synset_ancestor>> cb;
    cb.reserve(sb.size());
    for (const synset_id s : sb) cb.push_back(lexicon_detail::by_synset(hypernym_closure(s)));
    int best = -1;
    for (const synset_id s : sa) {
        const auto ca = hypernym_closure(s);
        for (const auto& c : cb)
            if (const int d = lexicon_detail::common_depth(ca, c); d >= 0 && (best < 0 || d < best)) best = d;
    }
    return best < 0 ? 0.0 : 1.0 / (1.0 + best);
}

}  // namespace s2m
