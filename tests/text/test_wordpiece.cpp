// The BERT WordPiece tokenizer (text/wordpiece.hpp) on the committed tiny vocabulary
// (tests/fixtures/text/vocab_tiny.txt): ids checked by hand, punctuation, accents, CJK and hangul,
// [UNK], the 100-character word limit, truncation, control characters and invalid UTF-8, malformed
// vocabularies (file:line errors), and random bytes, which must never crash.
#include <s2m/text/wordpiece.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

using s2m::wordpiece_options;
using s2m::wordpiece_tokenizer;

namespace {

const wordpiece_tokenizer& tiny() {
    static const wordpiece_tokenizer t = wordpiece_tokenizer::load(s2m::test::fixture("text/vocab_tiny.txt"));
    return t;
}

std::vector<std::int32_t> ids(std::string_view text, std::size_t max_length = 512) { return tiny().encode(text, max_length); }
std::vector<std::string> words(std::string_view text) { return tiny().words(text); }

std::string error_of(std::string_view vocab) {
    try {
        wordpiece_tokenizer::parse(vocab, "v.txt");
    } catch (const s2m::error& e) {
        return e.what();
    }
    return "(no error)";
}

using strings = std::vector<std::string>;
using id_list = std::vector<std::int32_t>;

}  // namespace

TEST_CASE("wordpiece: the tiny vocabulary and its special tokens") {
    const auto& t = tiny();
    CHECK(t.size() == 117);
    CHECK(t.pad_id() == 0);
    CHECK(t.unk_id() == 1);
    CHECK(t.cls_id() == 2);
    CHECK(t.sep_id() == 3);
    CHECK(t.mask_id() == 4);
    CHECK(t.find("walk") == 20);
    CHECK(t.find("##s") == 21);
    CHECK(t.find("##ing") == 23);
    CHECK(t.find("走") == 108);
    CHECK(t.find("—") == 116);
    CHECK(!t.find("walking"));
    CHECK(!t.find("##walk"));
    CHECK(!t.find(""));
    CHECK(t.spelling(20) == "walk");
    CHECK(t.spelling(113) == "##\u11AB");
    CHECK(t.spelling(117).empty());
    CHECK(t.spelling(-1).empty());
}

TEST_CASE("wordpiece: sentences tokenized by hand") {
    // Every id below was checked by hand against vocab_tiny.txt: id = line number - 1
    // ([CLS] is line 3 -> 2, [SEP] line 4 -> 3, "walk" line 21 -> 20, "##s" line 22 -> 21, ...).
    CHECK(ids("A man walks slowly.") == id_list{2, 16, 17, 20, 21, 26, 27, 5, 3});
    // the woman i ##s run ##ning , then jump ##s !
    CHECK(ids("The woman is running, then jumps!") == id_list{2, 15, 18, 75, 21, 24, 25, 6, 39, 31, 21, 7, 3});
    // cafe naive resume: accents stripped, lowercased
    CHECK(ids("Café naïve RÉSUMÉ") == id_list{2, 53, 54, 55, 3});
    // un ##believ ##able ! ! !: longest match first ("un" before "u")
    CHECK(ids("Unbelievable!!!") == id_list{2, 56, 57, 58, 7, 7, 7, 3});
    // sit down on ( a ) bench : 1 ##0 2 ##1 (BEL and the zero-width space are dropped)
    CHECK(ids("sit\a down\u200B on (a) bench: 10 21") == id_list{2, 34, 35, 36, 12, 16, 13, 37, 14, 103, 106, 104, 107, 3});
    // he walk ##ed back ##wards: "back" + "##wards" (the longer continuation), then "walk" "##ed"
    CHECK(ids("He walked backwards") == id_list{2, 44, 20, 22, 47, 49, 3});
    // t ##a ##n: letters when no longer piece fits
    CHECK(ids("tan") == id_list{2, 86, 93, 98, 3});
    CHECK(tiny().tokenize("cheerful waves") == strings{"cheer", "##ful", "wave", "##s"});
}

TEST_CASE("wordpiece: punctuation is split off, ASCII and Unicode") {
    CHECK(words("Hello, world!") == strings{"hello", ",", "world", "!"});
    CHECK(words("don't stop-now") == strings{"don", "'", "t", "stop", "-", "now"});
    CHECK(words("$5 #1 @me ~x^2 `q` |a|") ==
          strings{"$", "5", "#", "1", "@", "me", "~", "x", "^", "2", "`", "q", "`", "|", "a", "|"});
    CHECK(words("«cheer»") == strings{"«", "cheer", "»"});
    CHECK(words("a—b…c") == strings{"a", "—", "b", "…", "c"});
    CHECK(words("¿qué?") == strings{"¿", "que", "?"});
    CHECK(words("「走」。") == strings{"「", "走", "」", "。"});
    CHECK(words("[MASK]") == strings{"[", "mask", "]"});  // special tokens in a text are plain characters
    // « and » are not in the vocabulary: each is one [UNK]; the em dash is.
    CHECK(ids("«cheerful» —") == id_list{2, 1, 66, 67, 1, 116, 3});
}

TEST_CASE("wordpiece: lowercase and accents") {
    CHECK(words("Café NAÏVE Crème brûlée") == strings{"cafe", "naive", "creme", "brulee"});
    // Latin Extended-A: ł and ø have no decomposition (kept, lowercased), ó and ź do.
    CHECK(words("Łódź Ærø Šťastný Œuvre") == strings{"łodz", "ærø", "stastny", "œuvre"});
    CHECK(words("Tiếng Việt") == strings{"tieng", "viet"});  // Latin Extended Additional
    CHECK(words("İstanbul") == strings{"istanbul"});             // U+0130 -> i + U+0307 -> i
    CHECK(words("Καλή Ελληνικά") == strings{"καλη", "ελληνικα"});
    CHECK(words("Ёлка ЙОД") == strings{"елка", "иод"});
    CHECK(words("e\u0301le\u0300ve") == strings{"eleve"});  // combining marks after a letter
    CHECK(words("ＡＢＣ") == strings{"ａｂｃ"});                  // fullwidth letters lowercase
    CHECK(words("がギ") == strings{"かキ"});                      // kana lose their voiced mark, as NFD does
    CHECK(words("\u0301") == strings{});                        // a lone mark is nothing
    CHECK(ids("Καλή ёж") == id_list{2, 114, 115, 3});

    wordpiece_options cased;
    cased.lowercase = false;
    cased.strip_accents = false;
    const auto t = wordpiece_tokenizer::load(s2m::test::fixture("text/vocab_tiny.txt"), cased);
    CHECK(t.words("Café NAÏVE") == strings{"Café", "NAÏVE"});
    CHECK(t.encode("Walk walk") == id_list{2, 1, 20, 3});  // "W" is not in the vocabulary
    wordpiece_options lower_only;
    lower_only.strip_accents = false;
    CHECK(wordpiece_tokenizer::load(s2m::test::fixture("text/vocab_tiny.txt"), lower_only).words("Café") == strings{"café"});
    wordpiece_options strip_only;
    strip_only.lowercase = false;
    CHECK(wordpiece_tokenizer::load(s2m::test::fixture("text/vocab_tiny.txt"), strip_only).words("Café") == strings{"Cafe"});
}

TEST_CASE("wordpiece: CJK ideographs are words of their own, kana and hangul are not") {
    CHECK(words("我走了") == strings{"我", "走", "了"});
    CHECK(words("a走b") == strings{"a", "走", "b"});
    CHECK(words("ひらがな") == strings{"ひらかな"});  // one word (and が loses its mark)
    CHECK(words("한국") == strings{"\u1112\u1161\u11AB\u1100\u116E\u11A8"});  // syllables to jamo, as NFD does
    // 走 跑 人 and ᄒ ##ᅡ ##ᆫ (한 is one word of three jamo)
    CHECK(ids("走跑人 and 한") == id_list{2, 108, 109, 110, 38, 111, 112, 113, 3});
    CHECK(ids("我") == id_list{2, 1, 3});
    wordpiece_options keep;
    keep.split_cjk = false;
    CHECK(wordpiece_tokenizer::load(s2m::test::fixture("text/vocab_tiny.txt"), keep).words("我走了") == strings{"我走了"});
}

TEST_CASE("wordpiece: [UNK] for a word with no split and for a word over 100 characters") {
    CHECK(ids("xyzzy") == id_list{2, 1, 3});     // x ##y, then no "##z..." piece: the whole word
    CHECK(ids("xyzzy walk") == id_list{2, 1, 20, 3});
    CHECK(ids("qwerty") == id_list{2, 1, 3});
    const std::string hundred(100, 'a');  // a ##a ##a ... : 100 pieces
    const auto long_ids = ids(hundred);
    REQUIRE(long_ids.size() == 102);
    CHECK(long_ids[1] == 16);
    for (std::size_t i = 2; i < 101; ++i) CHECK(long_ids[i] == 93);
    CHECK(ids(hundred + "a") == id_list{2, 1, 3});
    CHECK(ids(hundred + "a walk") == id_list{2, 1, 20, 3});
    std::string accented;  // 101 code points (of 2 bytes each): too long, whatever stripping leaves
    for (int i = 0; i < 101; ++i) accented += "é";
    CHECK(ids(accented) == id_list{2, 1, 3});
    CHECK(ids(accented.substr(2)).size() == 102);  // 100: e ##e ##e ...
    CHECK(words(hundred + "a").size() == 1);
    CHECK(words(hundred + "a")[0].empty());  // a word too long to keep is reported empty
}

TEST_CASE("wordpiece: truncation keeps [CLS] and [SEP]") {
    CHECK(ids("A man walks slowly.", 5) == id_list{2, 16, 17, 20, 3});
    CHECK(ids("A man walks slowly.", 2) == id_list{2, 3});
    CHECK(ids("A man walks slowly.", 0) == id_list{2, 3});
    CHECK(ids("A man walks slowly.", 9) == id_list{2, 16, 17, 20, 21, 26, 27, 5, 3});
    CHECK(ids("") == id_list{2, 3});
    std::vector<std::int32_t> one(1, -7);
    CHECK(tiny().encode("walk", std::span<std::int32_t>(one)) == 0);
    CHECK(one[0] == -7);
    std::vector<std::int32_t> three(3);
    CHECK(tiny().pieces("walks slowly", std::span<std::int32_t>(three)) == 3);
    CHECK(three == id_list{20, 21, 26});
    std::size_t seen = 0;
    CHECK_FALSE(tiny().for_each_word("a b c d", [&](std::string_view) { return ++seen < 2; }));
    CHECK(seen == 2);
}

TEST_CASE("wordpiece: whitespace, control characters and invalid UTF-8") {
    CHECK(words(" \t\na\r\n b ") == strings{"a", "b"});
    CHECK(words("a\u00A0b\u3000c\u2028d\u2003e") == strings{"a", "b", "c", "d", "e"});
    CHECK(words("sit\adown") == strings{"sitdown"});  // a control character is dropped, not a space
    CHECK(words(std::string("a\0b", 3)) == strings{"ab"});
    CHECK(words("do\u200Bwn \uFEFFon") == strings{"down", "on"});
    CHECK(words("wa\xFFve") == strings{"wave"});                       // a byte that starts nothing
    CHECK(words("wa\xE2\x82ve") == strings{"wave"});                   // a truncated sequence
    CHECK(words("wa\xC0\xAFve") == strings{"wave"});                   // overlong '/'
    CHECK(words("wa\xED\xA0\x80ve") == strings{"wave"});               // a surrogate
    CHECK(words("wa\xF4\x90\x80\x80ve") == strings{"wave"});           // over U+10FFFF
    CHECK(words("wave\xE2") == strings{"wave"});                       // cut at the end
    CHECK(words("a\uFFFDb \U0010FFFF c\uE000d") == strings{"ab", "cd"});  // U+FFFD, noncharacters, private use
    CHECK(words("\U0001F600") == strings{"\U0001F600"});               // an emoji is a letter (So)
    CHECK(ids("wa\xFFves") == id_list{2, 32, 21, 3});
}

TEST_CASE("wordpiece: malformed vocabularies name the file and line") {
    const std::string specials = "[PAD]\n[UNK]\n[CLS]\n[SEP]\n";
    CHECK(error_of(specials + "walk\nrun\nwalk\n") == "v.txt:7: duplicate token 'walk' (first on line 5)");
    CHECK(error_of(specials + "##s\n##s\n") == "v.txt:6: duplicate token '##s' (first on line 5)");
    CHECK(error_of("[PAD]\n[CLS]\n[SEP]\n") == "v.txt:3: no [UNK] token in the vocabulary's 3 lines");
    CHECK(error_of("[UNK]\n[CLS]\n[SEP]\nwalk") == "v.txt:4: no [PAD] token in the vocabulary's 4 lines");
    CHECK(error_of("[PAD]\n[UNK]\n[SEP]\n") == "v.txt:3: no [CLS] token in the vocabulary's 3 lines");
    CHECK(error_of("[PAD]\n[UNK]\n[CLS]\n") == "v.txt:3: no [SEP] token in the vocabulary's 3 lines");
    CHECK(error_of("[PAD]\n\n[UNK]\n") == "v.txt:2: empty line (one token a line)");
    CHECK(error_of("[PAD]\nwalk run\n") == "v.txt:2: a token with a space or tab (vocab.txt has one token a line)");
    CHECK(error_of("[PAD]\nwalk\t7\n") == "v.txt:2: a token with a space or tab (vocab.txt has one token a line)");
    CHECK(error_of("[PAD]\nwa\xFFlk\n") == "v.txt:2: not valid UTF-8");
    CHECK(error_of("") == "v.txt: the vocabulary is empty (one token a line)");
    CHECK(error_of("\n") == "v.txt:1: empty line (one token a line)");
    // CRLF line ends, a byte-order mark, no final newline, no [MASK]: all fine.
    const auto t = wordpiece_tokenizer::parse("\xEF\xBB\xBF[PAD]\r\n[UNK]\r\n[CLS]\r\n[SEP]\r\nwalk\r\n##s");
    CHECK(t.size() == 6);
    CHECK(t.find("[PAD]") == 0);
    CHECK(t.find("walk") == 4);
    CHECK(t.mask_id() == -1);
    CHECK(t.encode("walks") == id_list{2, 4, 5, 3});
    CHECK(wordpiece_tokenizer::parse(specials + "\uFFFD").size() == 5);  // a valid U+FFFD is a token like any other
    CHECK_THROWS_WITH_AS(wordpiece_tokenizer::load("/nonexistent/vocab.txt"),
                         doctest::Contains("/nonexistent/vocab.txt: cannot open"), s2m::error);
}

TEST_CASE("wordpiece: random bytes never crash and give ids of the vocabulary") {
    std::mt19937 rng(12345);
    static const char pieces_of_utf8[] = "ab \xC3\xA9\xE2\x80\x94\xF0\x9F\x98\x80.\x07#";
    const auto& t = tiny();
    std::vector<std::int32_t> out(40);
    std::size_t total = 0;
    for (int round = 0; round < 3000; ++round) {
        std::string text(rng() % 300, '\0');
        const unsigned mode = unsigned(round % 3);
        for (char& c : text) {
            const auto r = unsigned(rng());
            if (mode == 0) c = char(r & 0xFF);  // any byte
            else if (mode == 1) c = char(r % 4 == 0 ? 0x80 | (r >> 8 & 0x3F) : r % 4 == 1 ? 0xC0 | (r >> 8 & 0x3F) : 0x20 + (r >> 8) % 0x60);
            else c = pieces_of_utf8[(r >> 4) % (sizeof pieces_of_utf8 - 1)];  // valid sequences, cut anywhere
        }
        const std::size_t n = t.encode(text, std::span<std::int32_t>(out));
        REQUIRE(n >= 2);
        REQUIRE(n <= out.size());
        CHECK(out[0] == 2);
        CHECK(out[n - 1] == 3);
        for (std::size_t i = 0; i < n; ++i) REQUIRE((out[i] >= 0 && std::size_t(out[i]) < t.size()));
        for (const auto& w : t.words(text)) REQUIRE(w.size() <= 4 * wordpiece_tokenizer::max_word_chars);
        total += n;
    }
    CHECK(total > 3000 * 2);
    // A long text: truncation stops early, and the whole of it tokenizes too.
    std::string big;
    for (int i = 0; i < 20000; ++i) big += "walks slowly, ";
    CHECK(t.encode(big, 512).size() == 512);
    std::vector<std::int32_t> all(100000);
    CHECK(t.pieces(big, std::span<std::int32_t>(all)) == 20000 * 5);
}
