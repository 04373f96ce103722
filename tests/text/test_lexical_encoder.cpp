// The lexical (WordNet) text encoder on the real lexicon: paraphrases land near the Bandai content
// they mean ("strolled" near walk, "jogged" near run, "waved goodbye" near bye, "greeted with a bow"
// near bow, "pointed the way" near guide), unknown words give the zero vector, vectors are unit
// length and deterministic, function words and negation, and the time per phrase.
#include <s2m/db/bandai_labels.hpp>
#include <s2m/text/lexical_encoder.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

using namespace s2m;

namespace {

const lexicon& lex() {
    static const lexicon l = lexicon::load(std::filesystem::path(S2M_FIXTURES_DIR).parent_path().parent_path() /
                                           "data" / "lexicon.s2mlex");
    return l;
}
const lexical_encoder& enc() {
    static const lexical_encoder e(lex());
    return e;
}
std::vector<float> content(std::string_view label) {
    const auto m = bandai::meaning(label, true);
    REQUIRE_MESSAGE(m.has_value(), label);
    return encode(enc(), *m);
}
float sim(std::string_view text, std::string_view label) { return cosine(encode(enc(), text), content(label)); }

/// The Bandai content whose description is nearest to the text.
std::string nearest(std::string_view text) {
    const auto v = encode(enc(), text);
    std::string best;
    float best_sim = -2;
    for (const auto& [label, meaning] : bandai::content_meanings) {
        const float s = cosine(v, encode(enc(), meaning));
        if (s > best_sim) {
            best_sim = s;
            best = label;
        }
    }
    return best;
}

double norm(const std::vector<float>& v) {
    double n = 0;
    for (float x : v) n += double(x) * x;
    return std::sqrt(n);
}

}  // namespace

static_assert(text_encoder<lexical_encoder>);

TEST_CASE("lexical encoder: walking verbs are nearer walk than run, running verbs nearer run") {
    for (const char* w : {"strolled", "wandered", "walked", "ambled", "marched"}) {
        INFO(w);
        CHECK(sim(w, "walk") > sim(w, "run"));
    }
    for (const char* w : {"jogged", "hurried", "sprinted"}) {
        INFO(w);
        CHECK(std::max(sim(w, "run"), sim(w, "dash")) > sim(w, "walk"));
    }
}

TEST_CASE("lexical encoder: gestures find their content") {
    const std::string bye = nearest("waved goodbye");
    CHECK((bye == "bye" || bye == "byebye" || bye.starts_with("wave-")));
    CHECK(nearest("greeted with a bow") == "bow");
    CHECK(nearest("took a bow") == "bow");
    CHECK(nearest("pointed the way") == "guide");
    CHECK(nearest("threw a punch") == "punch");
    CHECK(nearest("kicked the ball") == "kick");
    CHECK(nearest("walked backwards") == "walk-back");
}

TEST_CASE("lexical encoder: unknown words give the zero vector, known ones a unit vector") {
    const auto z = encode(enc(), "xyzzy");
    CHECK(z.size() == enc().dimension());
    CHECK(enc().dimension() == 16384);
    CHECK(std::all_of(z.begin(), z.end(), [](float x) { return x == 0.0f; }));
    CHECK(norm(encode(enc(), "")) == 0.0);
    CHECK(norm(encode(enc(), "the of and to")) == 0.0);   // function words only
    CHECK(norm(encode(enc(), "walk")) == doctest::Approx(1.0).epsilon(1e-5));
    CHECK(norm(encode(enc(), "xyzzy walked")) == doctest::Approx(1.0).epsilon(1e-5));
    CHECK(encode(enc(), "xyzzy walked") == encode(enc(), "walked"));   // unknown words add nothing
    CHECK(cosine(z, encode(enc(), "walk")) == 0.0f);
}

TEST_CASE("lexical encoder: same text, same vector, whatever the case and punctuation") {
    CHECK(encode(enc(), "Waved Goodbye!") == encode(enc(), "waved goodbye"));
    lexical_encoder::workspace ws;
    std::vector<float> a(enc().dimension()), b(enc().dimension());
    enc().encode("walked slowly to the bench", a, ws);
    enc().encode("dance", b, ws);   // the workspace is reused
    enc().encode("walked slowly to the bench", b, ws);
    CHECK(a == b);
    // Another dimension.
    lexical_encoder_options o;
    o.dimension = 512;
    const lexical_encoder small(lex(), o);
    CHECK(encode(small, "walk").size() == 512);
    CHECK(cosine(encode(small, "strolled"), encode(small, "walk")) >
          cosine(encode(small, "strolled"), encode(small, "kick")));
}

TEST_CASE("lexical encoder: words kept, multiword lemmas, compounds, function words, negation") {
    using strings = std::vector<std::string>;
    CHECK(enc().words("The man walked to the bench") == strings{"man", "walked", "bench"});
    CHECK(enc().words("took a bow") == strings{"took_a_bow", "took", "bow"});
    CHECK(enc().words("called out") == strings{"called_out", "called", "out"});
    CHECK(enc().words("side-stepped") == strings{"sidestepped", "side", "stepped"});
    CHECK(enc().words("not confident") == strings{"!confident"});
    CHECK(lexical_encoder::is_function_word("with"));
    CHECK(!lexical_encoder::is_function_word("back"));
    // "not confident" is near "unsure" and "timid", and far from "confident".
    const auto timid = encode(enc(), "timid"), not_confident = encode(enc(), "not confident");
    CHECK(cosine(not_confident, encode(enc(), "unsure")) > 0.5f);
    CHECK(cosine(not_confident, timid) > 2 * cosine(encode(enc(), "confident"), timid));
    CHECK(cosine(not_confident, encode(enc(), "confident")) < 0.1f);
    CHECK(cosine(encode(enc(), "not happy"), encode(enc(), "sad")) > cosine(encode(enc(), "happy"), encode(enc(), "sad")));
    // Adverbs through their adjectives, satellites through their heads.
    CHECK(cosine(encode(enc(), "happily"), encode(enc(), "happy")) > 0.4f);
    CHECK(cosine(encode(enc(), "cheerfully"), encode(enc(), "cheerful")) > 0.4f);   // by its spelling
    CHECK(cosine(encode(enc(), "exhausted"), encode(enc(), "tired")) > 0.2f);
    CHECK(cosine(encode(enc(), "elderly"), encode(enc(), "old")) > 0.2f);
}

TEST_CASE("lexical encoder: any bytes give a unit or a zero vector") {
    std::mt19937 rng(7);
    const std::string alphabet = "abcdefghijklmnopqrstuvwxyz ABC-'-.,;:!?\t\n\x01\xff\xc3\xa9";
    lexical_encoder::workspace ws;
    std::vector<float> out(enc().dimension());
    std::vector<std::string> texts{std::string(300, 'a'), std::string(300, '-'), "a-b-c-d-e-f-g-h", "'''", "-walk-",
                                   "not", "not not happy", "walk_around", "took a", "took a bow" + std::string(260, 'w') + "ly"};
    for (int i = 0; i < 300; ++i) {
        std::string t(std::size_t(rng() % 60), ' ');
        for (char& ch : t) ch = alphabet[rng() % alphabet.size()];
        texts.push_back(t);
    }
    for (const auto& t : texts) {
        enc().encode(t, out, ws);
        double n = 0;
        for (float x : out) n += double(x) * x;
        INFO(t);
        CHECK((n == 0.0 || std::abs(n - 1.0) < 1e-4));
    }
}

TEST_CASE("lexical encoder: time per short phrase") {
    const std::vector<std::string> phrases{"strolled along the river", "a tired old man walks", "waved goodbye with both hands",
                                           "greeted with a bow", "pointed the way to the dock", "jogged"};
    lexical_encoder::workspace ws;
    std::vector<float> out(enc().dimension());
    for (const auto& p : phrases) enc().encode(p, out, ws);  // warm up
    const int rounds = 200;
    const auto t0 = std::chrono::steady_clock::now();
    float sink = 0;
    for (int r = 0; r < rounds; ++r)
        for (const auto& p : phrases) {
            enc().encode(p, out, ws);
            sink += out[0];
        }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
                      double(rounds * int(phrases.size()));
    std::printf("lexical encoder: %.1f us per phrase (dimension %zu)%s\n", us, enc().dimension(), sink > 1e30f ? "!" : "");
    CHECK(us < 2000);   // generous: shared, sanitised and WebAssembly builds run this too
}
