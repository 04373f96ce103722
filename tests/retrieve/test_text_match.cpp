// Text-based retrieval's text half: the phrase evaluation on the default database (79 action phrases
// of tests/fixtures/phrases/phrases.json, written before any tuning: the top-1 clip's content must be
// one the phrase allows, and its style too where the phrase names a style the database has), style
// steering, the normal style's preference, top-K1 order and ties, and another encoder in the concept.
#include "../test_util.hpp"

#include <s2m/db/database_file.hpp>
#include <s2m/retrieve/text_match.hpp>
#include <s2m/text/lexical_encoder.hpp>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

using namespace s2m;

namespace {

std::filesystem::path data(const char* name) { return test::repo_data(name); }
const lexicon& lex() {
    static const lexicon l = lexicon::load(data("lexicon.s2mlex"));
    return l;
}
const motion_database& db() {
    static const motion_database d = load_database_file(data("default.s2mdb"));
    return d;
}
const lexical_encoder& encoder() {
    static const lexical_encoder e(lex());
    return e;
}
const text_matcher<lexical_encoder>& matcher() {
    static const text_matcher<lexical_encoder> m(encoder(), db());
    return m;
}

bool has(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

motion_database labelled(const std::vector<std::pair<std::string, std::string>>& labels) {
    motion_database d;
    for (const auto& [content, style] : labels) {
        db_clip c;
        c.name = content + "_" + style;
        c.labels.content = content;
        c.labels.style = style;
        d.clips.push_back(c);
    }
    return d;
}

}  // namespace

static_assert(text_encoder<lexical_encoder>);

TEST_CASE("phrase evaluation: the top-1 clip's content and style for 79 hand-written action phrases") {
    std::ifstream in(test::fixture("phrases/phrases.json"));
    REQUIRE(in.good());
    const auto phrases = nlohmann::json::parse(in);
    REQUIRE(phrases.size() >= 40);

    std::set<std::pair<std::string, std::string>> pairs;  // (content, style) the database has
    std::set<std::string> contents_in_db;
    for (const auto& c : db().clips) {
        pairs.insert({c.labels.content, c.labels.style});
        contents_in_db.insert(c.labels.content);
    }
    int content_counted = 0, content_hits = 0, style_counted = 0, style_hits = 0;
    std::set<std::string> covered;
    for (const auto& p : phrases) {
        const std::string text = p.at("text");
        const auto contents = p.at("contents").get<std::vector<std::string>>();
        const auto styles = p.at("styles").get<std::vector<std::string>>();
        for (const auto& c : contents) covered.insert(c);
        const auto best = matcher().top_k(text, 1);
        REQUIRE(best.size() == 1);
        const clip_labels& got = db().clips[best[0].clip].labels;
        // Only contents and styles the database has count (it has no dance-long).
        bool in_db = false;
        for (const auto& c : contents) in_db = in_db || contents_in_db.count(c);
        const bool content_ok = has(contents, got.content);
        if (in_db) {
            ++content_counted;
            content_hits += content_ok;
        }
        bool style_ok = true, counted = false;
        for (const auto& c : contents)
            for (const auto& s : styles) counted = counted || pairs.count({c, s});
        if (counted) {
            ++style_counted;
            style_ok = has(styles, got.style);
            style_hits += style_ok;
        }
        if ((in_db && !content_ok) || !style_ok)
            std::printf("  miss: \"%s\" -> %s %s (%.3f)\n", text.c_str(), got.content.c_str(), got.style.c_str(),
                        double(best[0].similarity));
        else if (!in_db)
            std::printf("  not counted (no such content in the database): \"%s\"\n", text.c_str());
    }
    const double content_rate = double(content_hits) / double(content_counted);
    const double style_rate = style_counted ? double(style_hits) / double(style_counted) : 1.0;
    std::printf("phrase evaluation: content %d / %d (%.1f%%), style %d / %d (%.1f%%)\n", content_hits,
                content_counted, 100 * content_rate, style_hits, style_counted, 100 * style_rate);
    CHECK(covered.size() == 25);  // every Bandai content has phrases
    CHECK(content_counted >= 75);
    CHECK(style_counted >= 20);
    CHECK(content_rate >= 0.90);
    CHECK(style_rate >= 0.80);
}

TEST_CASE("style steering: a tired old man walks in a tired, old, elderly or exhausted style") {
    const std::vector<std::string> styles{"tired", "old", "elderly", "exhausted"};
    std::size_t n = 0;  // how many walk clips have those styles
    for (const auto& c : db().clips) n += c.labels.content == "walk" && has(styles, c.labels.style);
    REQUIRE(n >= 4);
    const auto best = matcher().top_k("a tired old man walks", n);
    for (const auto& b : best) {
        const auto& l = db().clips[b.clip].labels;
        INFO(l.content, " ", l.style);
        CHECK(l.content == "walk");
        CHECK(has(styles, l.style));
    }
}

TEST_CASE("style steering: walk happily prefers happy walks, a plain walk is a normal walk") {
    const auto happy = db().clips[matcher().top_k("walk happily", 1)[0].clip].labels;
    CHECK(happy.content == "walk");
    CHECK((happy.style == "happy" || happy.style == "active"));
    const auto sad = db().clips[matcher().top_k("walked sadly", 1)[0].clip].labels;
    CHECK(sad.content == "walk");
    CHECK(sad.style == "sad");
    const auto plain = db().clips[matcher().top_k("walk", 1)[0].clip].labels;
    CHECK(plain.content == "walk");
    CHECK(plain.style == "normal");
}

TEST_CASE("style steering: a style never lifts a clip whose content does not fit") {
    // The default database has dance-short, kick, respond and call in the normal style only.
    const std::vector<std::pair<const char*, const char*>> cases{
        {"danced happily", "dance-short"}, {"a tired man danced", "dance-short"}, {"kicked angrily", "kick"},
        {"sadly responded", "respond"},    {"beckoned sadly", "call"},            {"punched proudly", "punch"}};
    for (const auto& c : cases) {
        INFO(c.first);
        CHECK(db().clips[matcher().top_k(c.first, 1)[0].clip].labels.content == c.second);
    }
    // With the plain sum (the style terms not scaled by the content cosine) happy clips of other
    // contents come first.
    text_match_options plain;
    plain.style_scaled_by_content = false;
    const text_matcher<lexical_encoder> sum(encoder(), db(), plain);
    CHECK(db().clips[sum.top_k("danced happily", 1)[0].clip].labels.content != "dance-short");
}

TEST_CASE("text matcher: content decides over style, normal preference, ties to the lower clip") {
    const auto d = labelled({{"run", "happy"}, {"walk", "happy"}, {"walk", "normal"}, {"walk", "sad"},
                             {"walk", "normal"}, {"kick", "normal"}});
    const text_matcher<lexical_encoder> m(encoder(), d);
    CHECK(m.clip_count() == 6);
    CHECK(m.content_text(5) == "kick");
    CHECK(m.style_text(3) == "sad");

    // No style named: the normal walks, the lower index first.
    auto best = m.top_k("strolled to the bench", 3);
    REQUIRE(best.size() == 3);
    CHECK(best[0].clip == 2);
    CHECK(best[1].clip == 4);
    CHECK(best[0].similarity == best[1].similarity);
    CHECK(best[0].similarity > best[2].similarity);
    // A style steers among the walks, but a happy run stays behind a sad walk for "walk".
    best = m.top_k("walked happily", 6);
    CHECK(best[0].clip == 1);
    const auto scores = m.scores("walked happily");
    CHECK(scores[3] > scores[0]);
    CHECK(scores[5] < scores[3]);
    // Unknown words: every score 0 but the (small) normal preference.
    for (const float s : m.scores("xyzzy plugh"))
        CHECK((s == 0.0f || s == doctest::Approx(m.options().normal_preference)));
    // k larger than the database, and k = 0.
    CHECK(m.top_k("kick", 10).size() == 6);
    CHECK(m.top_k("kick", 0).empty());
    CHECK(m.top_k("kicked the ball", 1)[0].clip == 5);
}

TEST_CASE("text matcher: clips without Bandai labels use their content label, else their text") {
    motion_database d = labelled({{"jump", ""}, {"", ""}, {"sit down", ""}});
    d.clips[1].labels.text = "climb a ladder";
    const text_matcher<lexical_encoder> m(encoder(), d);
    CHECK(m.content_text(0) == "jump");
    CHECK(m.content_text(1) == "climb a ladder");
    CHECK(m.top_k("leaped over the fence", 1)[0].clip == 0);
    CHECK(m.top_k("climbed up", 1)[0].clip == 1);
    CHECK(m.top_k("sat on the bench", 1)[0].clip == 2);
}

namespace {
// Another text_encoder: letters counted (a stand-in for a dense sentence encoder).
struct letter_encoder {
    std::size_t dimension() const { return 26; }
    void encode(std::string_view text, std::span<float> out) const {
        std::fill(out.begin(), out.end(), 0.0f);
        float n = 0;
        for (char ch : text)
            if (ch >= 'a' && ch <= 'z') out[std::size_t(ch - 'a')] += 1, n += 1;
        double norm = 0;
        for (float x : out) norm += double(x) * x;
        if (norm > 0)
            for (float& x : out) x = float(x / std::sqrt(norm));
    }
};
}  // namespace
static_assert(text_encoder<letter_encoder>);

TEST_CASE("text matcher: any text_encoder works") {
    const auto d = labelled({{"walk", "normal"}, {"kick", "normal"}});
    const letter_encoder e;
    const text_matcher<letter_encoder> m(e, d);
    CHECK(m.top_k("kick", 1)[0].clip == 1);
    CHECK(m.top_k("walk", 1)[0].clip == 0);
}
