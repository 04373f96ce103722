// Fuzzes the lexicon loader and, for what it accepts, the lookups. Mutated files almost never keep
// a valid CRC, so each input is tried as it is (header and checksum checks) and with its payload
// size and CRC recomputed (so the section parsers behind them are reached). Only s2m::error may
// escape the loader; lookups on whatever loads must not crash, hang or break the invariants below.
#include <s2m/text/lexicon.hpp>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

void exercise(const s2m::lexicon& lex) {
    using P = s2m::part_of_speech;
    const std::size_t n = lex.synset_count();
    for (std::uint32_t i = 0; i < n; ++i) {
        const auto links = lex.links(s2m::synset_id(i));
        for (std::size_t k = 1; k < links.size(); ++k)
            if (links[k - 1].kind > links[k].kind) std::abort();
    }
    if (lex.word_count() == 0 || n == 0) return;
    const std::string first(lex.text(s2m::word_id(0)));
    const std::string last(lex.text(s2m::word_id(std::uint32_t(lex.word_count() - 1))));
    const char* words[] = {"walked", "children", "happier", "slowly", "looking around", "boxesful",
                           first.c_str(), last.c_str()};
    for (const char* w : words) {
        for (int p = 0; p < 4; ++p) {
            const auto pos = P(p);
            (void)lex.lemmas(w, pos);
            const auto ss = lex.synsets(w, pos);
            (void)lex.pertainyms(w, pos);
            for (int r = 0; r <= int(s2m::synset_relation::verb_group); ++r) (void)lex.related_words(w, pos, s2m::synset_relation(r));
            if (!ss.empty() && ss.size() <= 64) (void)lex.similarity(w, first, pos);
        }
    }
    for (const std::size_t i : {std::size_t(0), n / 2, n - 1}) {
        const auto s = s2m::synset_id(std::uint32_t(i));
        if (lex.synset_named(lex.name(s)) != s) std::abort();  // a name always finds its synset
        (void)lex.hypernym_closure(s, 16);
        (void)lex.hypernym_distance(s, s2m::synset_id(0));
        for (const s2m::synset_word& w : lex.words(s)) {
            const auto list = lex.senses(w.word, lex.pos_of(s));
            if (w.sense_number == 0 || w.sense_number > list.size() || list[w.sense_number - 1u] != s) std::abort();
        }
    }
}

void attempt(const std::string& bytes) {
    s2m::lexicon lex;
    try {
        lex = s2m::lexicon::parse(bytes, "fuzz.s2mlex");
    } catch (const s2m::error&) {
        return;
    }
    exercise(lex);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    attempt(bytes);
    namespace f = s2m::lexicon_format;
    if (bytes.size() >= f::header_size) {
        const std::uint64_t payload = bytes.size() - f::header_size;
        std::memcpy(bytes.data() + 16, &payload, 8);
        const std::uint32_t crc = f::crc32(std::string_view(bytes).substr(f::header_size));
        std::memcpy(bytes.data() + 24, &crc, 4);
        attempt(bytes);
    }
    return 0;
}
