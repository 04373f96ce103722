// The WordNet-derived lexicon: morphy lemmatisation of regular and irregular forms, synsets in sense
// order, relations (hypernyms and their rebuilt inverses, pertainyms, antonyms, derivations),
// similarity, and the loader's errors on every malformed fixture, truncation and corruption.
#include "../test_util.hpp"

#include <s2m/text/lexicon.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace s2m;
using P = part_of_speech;
using strings = std::vector<std::string>;

namespace {

std::filesystem::path lexicon_path() {
    return test::repo_data("lexicon.s2mlex");
}

const lexicon& lex() {
    static const lexicon l = lexicon::load(lexicon_path());
    return l;
}

std::string read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

synset_id named(const char* name) {
    const auto s = lex().synset_named(name);
    REQUIRE_MESSAGE(s.has_value(), name);
    return *s;
}

bool contains(const std::vector<std::string_view>& v, std::string_view x) {
    return std::find(v.begin(), v.end(), x) != v.end();
}
bool contains(const strings& v, std::string_view x) { return std::find(v.begin(), v.end(), x) != v.end(); }

bool reaches(synset_id from, synset_id to, int max_depth) {
    for (const synset_ancestor& a : lex().hypernym_closure(from, max_depth))
        if (a.synset == to) return true;
    return false;
}

}  // namespace

TEST_CASE("the committed lexicon: size, counts, provenance") {
    CHECK(std::filesystem::file_size(lexicon_path()) < 3'000'000);   // 2.8 MB with the verbs' definitions
    const auto t0 = std::chrono::steady_clock::now();
    const lexicon l = lexicon::load(lexicon_path());
    MESSAGE("load: " << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()
                     << " ms");
    CHECK(l.synset_count() == 117659);  // WordNet 3.0: 82115 noun, 13767 verb, 18156 adjective, 3621 adverb
    CHECK(l.sense_count() == 206941);
    CHECK(l.word_count() == 151205);   // 147306 lemmas and the exception lists' other forms
    CHECK(l.exception_count() > 4000);
    CHECK(l.provenance().find("WordNet 3.0 Copyright 2006 by Princeton University") != std::string_view::npos);
    CHECK(l.provenance().find("scripts/gen-lexicon.py") != std::string_view::npos);
    std::size_t per_pos[4] = {};
    for (std::uint32_t s = 0; s < l.synset_count(); ++s) ++per_pos[std::size_t(l.pos_of(synset_id(s)))];
    CHECK(per_pos[0] == 82115);
    CHECK(per_pos[1] == 13767);
    CHECK(per_pos[2] == 18156);
    CHECK(per_pos[3] == 3621);
}

TEST_CASE("lemmas: regular and irregular verbs") {
    CHECK(lex().lemmas("strolled", P::verb) == strings{"stroll"});
    CHECK(lex().lemmas("ran", P::verb) == strings{"run"});
    CHECK(lex().lemmas("danced", P::verb) == strings{"dance"});
    CHECK(lex().lemmas("waving", P::verb) == strings{"wave"});
    CHECK(lex().lemmas("jogged", P::verb) == strings{"jog"});  // verb.exc (doubled consonant)
    CHECK(lex().lemmas("went", P::verb) == strings{"go"});
    CHECK(lex().lemmas("swam", P::verb) == strings{"swim"});
    CHECK(lex().lemmas("walks", P::verb) == strings{"walk"});
    CHECK(lex().lemmas("carries", P::verb) == strings{"carry"});
    CHECK(lex().lemmas("wandered", P::verb) == strings{"wander"});
    CHECK(lex().lemmas("sat", P::verb) == strings{"sit"});
    CHECK(lex().lemmas("walk", P::verb) == strings{"walk"});
    // The exception lists first, then the word itself.
    CHECK(lex().lemmas("saw", P::verb) == strings{"see", "saw"});
    CHECK(lex().lemmas("found", P::verb) == strings{"find", "found"});
    // Case, surrounding and inner spaces; multiword verbs inflect their first word.
    CHECK(lex().lemmas("  Strolled ", P::verb) == strings{"stroll"});
    CHECK(lex().lemmas("looking around", P::verb) == strings{"look_around"});
    CHECK(lex().lemmas("Looked  Around", P::verb) == strings{"look_around"});
    CHECK(lex().lemmas("ran_away", P::verb) == strings{"run_away"});
}

TEST_CASE("lemmas: nouns, adjectives, adverbs") {
    CHECK(lex().lemmas("children", P::noun) == strings{"child"});
    CHECK(lex().lemmas("women", P::noun) == strings{"woman"});
    CHECK(lex().lemmas("benches", P::noun) == strings{"bench"});
    CHECK(lex().lemmas("boxes", P::noun) == strings{"box"});
    CHECK(lex().lemmas("carts", P::noun) == strings{"cart"});
    CHECK(lex().lemmas("ponies", P::noun) == strings{"pony"});
    CHECK(lex().lemmas("glasses", P::noun) == strings{"glasses", "glass"});
    CHECK(lex().lemmas("glass", P::noun) == strings{"glass"});  // "ss" is not a plural: no "glas"
    CHECK(lex().lemmas("boxesful", P::noun) == strings{"boxful"});
    CHECK(lex().lemmas("shopping carts", P::noun) == strings{"shopping_cart"});
    CHECK(lex().lemmas("happier", P::adjective) == strings{"happy"});
    CHECK(lex().lemmas("bigger", P::adjective) == strings{"big", "bigger"});  // "bigger" is a lemma too
    CHECK(lex().lemmas("slower", P::adjective) == strings{"slow"});
    CHECK(lex().lemmas("oldest", P::adjective) == strings{"old"});
    CHECK(lex().lemmas("nicer", P::adjective) == strings{"nice"});
    CHECK(lex().lemmas("tired", P::adjective) == strings{"tired"});
    CHECK(lex().lemmas("better", P::adjective) == strings{"good", "well", "better"});
    CHECK(lex().lemmas("harder", P::adverb) == strings{"hard"});
    CHECK(lex().lemmas("better", P::adverb) == strings{"well", "better"});
    CHECK(lex().lemmas("slowly", P::adverb) == strings{"slowly"});
    CHECK(lex().lemmas("slowlier", P::adverb).empty());  // adverbs have no rules
}

TEST_CASE("lemmas: unknown, empty and oversized input") {
    CHECK(lex().lemmas("xyzzyx", P::verb).empty());
    CHECK(lex().lemmas("", P::noun).empty());
    CHECK(lex().lemmas("   ", P::noun).empty());
    CHECK(lex().lemmas(std::string(300, 'a'), P::noun).empty());
    CHECK(lex().lemmas(std::string("walk\0ed", 7), P::verb).empty());
    CHECK(lex().lemmas("s", P::verb).empty());
    CHECK(lex().lemmas("_walking", P::verb).empty());
    CHECK(lex().synsets("xyzzyx", P::noun).empty());
    CHECK(lex().similarity("xyzzyx", "walk", P::verb) == 0.0);

    const lexicon none;
    CHECK(none.word_count() == 0);
    CHECK(none.lemmas("walk", P::verb).empty());
    CHECK_FALSE(none.is_verb("walk"));
    CHECK_FALSE(none.find("walk").has_value());
}

TEST_CASE("part-of-speech conveniences") {
    CHECK(lex().is_verb("jogging"));
    CHECK(lex().is_verb("strolled"));
    CHECK(lex().is_noun("benches"));
    CHECK_FALSE(lex().is_noun("happily"));
    CHECK(lex().is_adverb("slowly"));
    CHECK_FALSE(lex().is_verb("slowly"));
    CHECK(lex().is_adjective("tired"));
    CHECK(lex().is_adjective("happier"));
    CHECK_FALSE(lex().is_adjective("the"));
}

TEST_CASE("synsets in sense order, names, lexicographer files") {
    const auto run = lex().senses("run", P::verb);
    REQUIRE(run.size() == 41);
    CHECK(lex().name(run[0]) == "run.v.01");
    CHECK(contains(lex().lemmas_of(run[0]), "run"));
    CHECK(lex().words(run[0])[0].tag_count > 0);  // cntlist: the most tagged sense comes first
    CHECK(lex().senses("run", P::noun).size() == 16);
    CHECK(lex().senses("xyzzyx", P::verb).empty());

    const auto jog = lex().synsets("jogged", P::verb);
    REQUIRE(jog.size() == 6);
    CHECK(lex().name(jog[0]) == "ramble_on.v.01");  // first sense of "jog", named by its first word
    CHECK(lex().name(jog[2]) == "jog.v.03");
    CHECK(lex().lexname(jog[2]) == "verb.motion");

    const synset_id walk = named("walk.v.01");
    CHECK(lex().name(walk) == "walk.v.01");
    CHECK(lex().pos_of(walk) == P::verb);
    CHECK(lex().lexname(walk) == "verb.motion");
    CHECK(lex().lexname(named("dock.n.01")) == "noun.artifact");
    CHECK(lex().lexname(named("bench.n.01")) == "noun.artifact");
    CHECK(lex().lexname(named("slowly.r.01")) == "adv.all");
    CHECK(lex().is_satellite(named("exhausted.s.01")));
    CHECK(lex().is_satellite(named("exhausted.a.01")));  // 'a' and 's' are both accepted
    CHECK_FALSE(lex().is_satellite(named("tired.a.01")));
    CHECK(lex().name(named("exhausted.a.01")) == "exhausted.s.01");

    CHECK_FALSE(lex().synset_named("walk.x.01"));
    CHECK_FALSE(lex().synset_named("walk.v.00"));
    CHECK_FALSE(lex().synset_named("walk.v.99"));
    CHECK_FALSE(lex().synset_named("walk.v."));
    CHECK_FALSE(lex().synset_named("walk.v.1x"));
    CHECK_FALSE(lex().synset_named("walk"));
    CHECK_FALSE(lex().synset_named(""));
    CHECK_FALSE(lex().synset_named(".v.01"));
}

TEST_CASE("every sense is consistent: sense numbers, names, sorted links, rebuilt inverses") {
    const lexicon& l = lex();
    std::size_t senses = 0;
    for (std::uint32_t i = 0; i < l.synset_count(); ++i) {
        const synset_id s{i};
        const auto ws = l.words(s);
        REQUIRE(!ws.empty());
        for (const synset_word& w : ws) {
            const auto list = l.senses(w.word, l.pos_of(s));
            REQUIRE(w.sense_number >= 1);
            REQUIRE(w.sense_number <= list.size());
            REQUIRE(list[w.sense_number - 1u] == s);
            ++senses;
        }
        REQUIRE(l.synset_named(l.name(s)) == s);
        const auto links = l.links(s);
        for (std::size_t k = 1; k < links.size(); ++k) REQUIRE(links[k - 1].kind <= links[k].kind);
        for (const synset_link& link : l.links(s, synset_relation::hypernym)) {
            const auto back = l.links(link.target, synset_relation::hyponym);
            REQUIRE(std::any_of(back.begin(), back.end(), [&](const synset_link& x) { return x.target == s; }));
        }
        for (const synset_link& link : l.links(s, synset_relation::derivation)) {
            const auto back = l.links(link.target, synset_relation::derivation);
            REQUIRE(std::any_of(back.begin(), back.end(), [&](const synset_link& x) {
                return x.target == s && x.source_word == link.target_word && x.target_word == link.source_word;
            }));
        }
    }
    CHECK(senses == l.sense_count());
}

TEST_CASE("hypernyms: manner verbs reach their plain verb") {
    const synset_id jog = named("jog.v.03"), run = named("run.v.01"), walk = named("walk.v.01");
    const synset_id stroll = named("stroll.v.01"), travel = named("travel.v.01");
    const auto h = lex().links(jog, synset_relation::hypernym);
    REQUIRE(h.size() == 1);
    CHECK(h[0].target == run);
    CHECK(reaches(jog, named("travel_rapidly.v.01"), 3));
    CHECK(reaches(named("trot.v.01"), run, 1));
    CHECK(reaches(stroll, walk, 1));
    CHECK_FALSE(reaches(stroll, walk, 0));
    CHECK(reaches(named("wander.v.03"), travel, 3));
    // Closure order: the synset itself at depth 0, then by depth.
    const auto c = lex().hypernym_closure(stroll);
    REQUIRE(c.size() >= 3);
    CHECK(c[0].synset == stroll);
    CHECK(c[0].depth == 0);
    CHECK(c[1].synset == walk);
    CHECK(c[1].depth == 1);
    for (std::size_t i = 1; i < c.size(); ++i) CHECK(c[i - 1].depth <= c[i].depth);
    // Hyponyms are rebuilt on load.
    const auto kinds_of_walking = lex().links(walk, synset_relation::hyponym);
    CHECK(std::any_of(kinds_of_walking.begin(), kinds_of_walking.end(),
                      [&](const synset_link& x) { return x.target == stroll; }));
    // Nouns for places and objects.
    CHECK(reaches(named("bench.n.01"), named("seat.n.03"), 1));
    CHECK(reaches(named("cart.n.01"), named("vehicle.n.01"), 4));
    CHECK(reaches(named("dock.n.01"), named("structure.n.01"), 4));
}

TEST_CASE("similarity: walk and stroll share hypernym paths, jog and run are related") {
    const synset_id walk = named("walk.v.01"), stroll = named("stroll.v.01"), run = named("run.v.01");
    CHECK(lex().hypernym_distance(stroll, walk) == 1);
    CHECK(lex().hypernym_distance(walk, walk) == 0);
    CHECK(lex().path_similarity(stroll, walk) == doctest::Approx(0.5));
    CHECK(lex().hypernym_distance(stroll, run) == 4);  // both reach travel.v.01 in two steps
    CHECK(lex().path_similarity(named("eat.v.01"), walk) == 0.0);  // verbs have no common root
    CHECK(lex().similarity("jogged", "run", P::verb) == doctest::Approx(0.5));
    CHECK(lex().similarity("strolled", "walking", P::verb) == doctest::Approx(0.5));
    CHECK(lex().similarity("stroll", "walk", P::verb) > lex().similarity("stroll", "run", P::verb));
    CHECK(lex().similarity("jog", "run", P::verb) > lex().similarity("jog", "eat", P::verb));
    CHECK(lex().similarity("dog", "cat", P::noun) > lex().similarity("dog", "bench", P::noun));
}

TEST_CASE("pertainyms, antonyms, derivations, similar adjectives") {
    CHECK(lex().pertainyms("slowly") == strings{"slow"});
    CHECK(lex().pertainyms("happily") == strings{"happy"});
    CHECK(lex().pertainyms("quickly") == strings{"quick"});
    CHECK(lex().pertainyms("tiredly") == strings{"tired"});
    CHECK(contains(lex().pertainyms("musical", P::adjective), "music"));
    CHECK(lex().pertainyms("xyzzyx").empty());
    CHECK(contains(lex().related_words("slow", P::adjective, synset_relation::antonym), "fast"));
    CHECK(contains(lex().related_words("slowly", P::adverb, synset_relation::antonym), "quickly"));
    CHECK(contains(lex().related_words("runner", P::noun, synset_relation::derivation), "run"));
    CHECK(contains(lex().related_words("run", P::verb, synset_relation::derivation), "runner"));  // rebuilt direction
    CHECK(contains(lex().related_words("dancer", P::noun, synset_relation::derivation), "dance"));
    // Semantic links give all the target's words: tired.a.01's cluster holds "exhausted", and back.
    const auto tired = lex().links(named("tired.a.01"), synset_relation::similar_to);
    CHECK(std::any_of(tired.begin(), tired.end(), [&](const synset_link& x) { return x.target == named("exhausted.s.01"); }));
    CHECK(contains(lex().related_words("exhausted", P::adjective, synset_relation::similar_to), "tired"));
}

TEST_CASE("the tiny fixture agrees with the full lexicon") {
    const lexicon tiny = lexicon::load(test::fixture("lexicon/tiny.s2mlex"));
    CHECK(tiny.synset_count() > 100);
    CHECK(tiny.synset_count() < 1000);
    CHECK(tiny.lemmas("ran", P::verb) == strings{"run"});
    CHECK(tiny.lemmas("children", P::noun) == strings{"child"});
    CHECK(tiny.lemmas("strolled", P::verb) == strings{"stroll"});
    CHECK(tiny.pertainyms("slowly") == strings{"slow"});
    CHECK(tiny.similarity("stroll", "walk", P::verb) == doctest::Approx(0.5));
    // Every tiny synset is a full one: the same words, lexicographer file and hypernyms (the tiny
    // lexicon keeps the hypernym closure of what it holds).
    auto hypernym_words = [](const lexicon& l, synset_id s) {
        std::vector<std::vector<std::string_view>> out;
        for (const synset_link& h : l.links(s, synset_relation::hypernym)) out.push_back(l.lemmas_of(h.target));
        std::sort(out.begin(), out.end());
        return out;
    };
    for (std::uint32_t i = 0; i < tiny.synset_count(); ++i) {
        const synset_id s{i};
        const auto full = lex().senses(tiny.text(tiny.words(s)[0].word), tiny.pos_of(s));
        const auto same = std::find_if(full.begin(), full.end(), [&](synset_id f) {
            return lex().lemmas_of(f) == tiny.lemmas_of(s) && lex().lexname(f) == tiny.lexname(s) &&
                   hypernym_words(lex(), f) == hypernym_words(tiny, s);
        });
        CHECK_MESSAGE(same != full.end(), tiny.name(s));
    }
}

TEST_CASE("every malformed fixture is an error naming file and byte offset") {
    // expected-errors.txt is written with the fixtures by scripts/gen-lexicon.py --fixtures, which
    // knows where it put each defect.
    std::ifstream in(test::fixture("lexicon/expected-errors.txt"));
    REQUIRE(in);
    std::string line;
    std::size_t cases = 0, failures = 0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::string file, offset, message;
        fields >> file >> offset;
        std::getline(fields >> std::ws, message);
        const auto path = test::fixture("lexicon/" + file);
        CAPTURE(file);
        REQUIRE(std::filesystem::exists(path));
        ++cases;
        if (offset == "-") {
            CHECK_NOTHROW((void)lexicon::load(path));
            continue;
        }
        ++failures;
        try {
            (void)lexicon::load(path);
            FAIL("loaded without an error");
        } catch (const s2m::error& e) {
            CHECK(e.where() == path.string() + "@" + offset);
            CHECK_MESSAGE(e.message().rfind(message, 0) == 0, e.what());
        }
        // The same from memory, named as given.
        try {
            (void)lexicon::parse(read_bytes(path), "mem.s2mlex");
            FAIL("parsed without an error");
        } catch (const s2m::error& e) {
            CHECK(e.where() == "mem.s2mlex@" + offset);
        }
    }
    CHECK(failures >= 20);
    // Every file in the folder is covered.
    std::size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(test::fixture("lexicon")))
        files += e.path().extension() == ".s2mlex";
    CHECK(files == cases);
}

TEST_CASE("missing file, every truncation, random corruption behind a valid checksum") {
    try {
        (void)lexicon::load(test::fixture("lexicon/no-such-file.s2mlex"));
        FAIL("no error");
    } catch (const s2m::error& e) {
        CHECK(e.where() == test::fixture("lexicon/no-such-file.s2mlex").string());
        CHECK(e.message().rfind("cannot open", 0) == 0);
    }

    const std::string good = read_bytes(test::fixture("lexicon/tiny.s2mlex"));
    REQUIRE(good.size() > 1000);
    for (std::size_t n = 0; n < good.size(); ++n) {
        CAPTURE(n);
        CHECK_THROWS_AS((void)lexicon::parse(std::string_view(good).substr(0, n), "cut.s2mlex"), s2m::error);
    }

    // Flipped bytes in the payload with the checksum recomputed reach the section parsers: they
    // must load or throw s2m::error, nothing else.
    std::mt19937 rng(7);
    std::size_t loaded = 0, rejected = 0;
    for (int trial = 0; trial < 400; ++trial) {
        std::string bad = good;
        const int flips = 1 + int(rng() % 4);
        for (int k = 0; k < flips; ++k) {
            const std::size_t at = lexicon_format::header_size + rng() % (bad.size() - lexicon_format::header_size);
            bad[at] = char(std::uint8_t(bad[at]) ^ std::uint8_t(1u << (rng() % 8)));
        }
        const std::uint32_t crc = lexicon_format::crc32(std::string_view(bad).substr(lexicon_format::header_size));
        for (int b = 0; b < 4; ++b) bad[24 + std::size_t(b)] = char((crc >> (8 * b)) & 0xFF);
        try {
            const lexicon l = lexicon::parse(bad, "flip.s2mlex");
            (void)l.lemmas("walked", P::verb);
            (void)l.similarity("walk", "stroll", P::verb);
            ++loaded;
        } catch (const s2m::error& e) {
            CHECK(e.where().rfind("flip.s2mlex@", 0) == 0);
            ++rejected;
        }
    }
    CHECK(loaded + rejected == 400);
    CHECK(rejected > 0);
}

TEST_CASE("crc32 is zlib's") {
    CHECK(lexicon_format::crc32("") == 0u);
    CHECK(lexicon_format::crc32("123456789") == 0xCBF43926u);
    CHECK(lexicon_format::crc32("The quick brown fox jumps over the lazy dog") == 0x414FA339u);
}
