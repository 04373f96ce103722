// Candidate selection on the default database: top-K1 by text, outliers removed, and texts with no
// motion reported.
#include <s2m/db/database_file.hpp>
#include <s2m/retrieve/candidates.hpp>
#include <s2m/text/lexical_encoder.hpp>
#include <s2m/text/lexicon.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <filesystem>

using namespace s2m;

TEST_CASE("candidates: a known motion keeps its clips, an unknown one is reported") {
    static const motion_database db = load_database_file(test::repo_data("default.s2mdb"));
    const lexicon lex = lexicon::load(test::repo_data("lexicon.s2mlex"));
    const lexical_encoder enc(lex);
    const text_matcher match(enc, db);

    const auto bow = select_candidates(db, match.top_k("bowed to thank him", 16));
    REQUIRE(bow.matched);
    REQUIRE(!bow.clips.empty());
    CHECK(bow.clips.size() + bow.outliers.size() <= 16);
    for (float sim : bow.similarity) CHECK(sim >= 0.5f * bow.similarity.front());
    CHECK(db.clips[bow.clips.front()].labels.content == "bow");
    std::size_t bows = 0;
    for (auto c : bow.clips) bows += db.clips[c].labels.content == "bow";
    CHECK(bows * 10 >= bow.clips.size() * 8);  // mostly bows (a "call" clip's text also bends forward)

    // The default database has few dances: the top 16 by text are filled with walks of a tenth of
    // the similarity, which the relative cut keeps out (else matching picks them for their pose).
    const auto dance = select_candidates(db, match.top_k("dance", 16));
    REQUIRE(dance.matched);
    for (auto c : dance.clips) CHECK(db.clips[c].labels.content.rfind("dance", 0) == 0);

    const auto eat = select_candidates(db, match.top_k("ate a hot dog", 16));
    CHECK_FALSE(eat.matched);
    CHECK(eat.clips.empty());
    CHECK(eat.warning.find("similarity") != std::string::npos);
}

TEST_CASE("candidates: a clip far from the others is removed as an outlier") {
    static const motion_database db = load_database_file(test::repo_data("default.s2mdb"));
    // Twelve walking clips and one bow, all with the same (made-up) text similarity.
    std::vector<clip_similarity> ranked;
    std::size_t bow = 0;
    for (std::size_t c = 0; c < db.clips.size(); ++c) {
        if (db.clips[c].labels.content == "walk" && db.clips[c].labels.style == "normal" && ranked.size() < 12) ranked.push_back({c, 0.9f});
        if (db.clips[c].labels.content == "kick") bow = c;
    }
    REQUIRE(ranked.size() >= 5);
    ranked.push_back({bow, 0.9f});
    candidate_options o;
    o.k1 = ranked.size();
    const auto c = select_candidates(db, ranked, o);
    REQUIRE(c.outliers.size() >= 1);
    CHECK(std::find(c.outliers.begin(), c.outliers.end(), std::uint32_t(bow)) != c.outliers.end());
    CHECK(c.clips.size() + c.outliers.size() == ranked.size());
}
