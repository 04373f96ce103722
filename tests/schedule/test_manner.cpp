// Manners from WordNet and speeds from the database: which texts travel, in which locomotion content
// and at which pace, and the default database's measured speeds behind them.
#include <s2m/db/database_file.hpp>
#include <s2m/schedule/plan.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <filesystem>

using namespace s2m;

namespace {

std::filesystem::path data(const char* name) { return test::repo_data(name); }
const lexicon& lex() {
    static const lexicon l = lexicon::load(data("lexicon.s2mlex"));
    return l;
}
const schedule::motion_vocabulary& vocab() {
    static const auto v = schedule::motion_vocabulary::from(measure_content_speeds(load_database_file(data("default.s2mdb"))));
    return v;
}
const schedule::manner_classifier& classifier() {
    static const schedule::manner_classifier c(lex(), vocab().locomotion);
    return c;
}

struct expectation {
    const char* text;
    bool locomotion;
    const char* content;   // locomotion only
    int pace;
};

}  // namespace

TEST_CASE("the default database's clips give walking, running and dashing speeds in that order") {
    const auto& v = vocab();
    REQUIRE(v.locomotion.size() >= 3);
    CHECK(v.walk == "walk");
    const auto* walk = find_content(v.speeds, "walk");
    const auto* run = find_content(v.speeds, "run");
    const auto* dash = find_content(v.speeds, "dash");
    REQUIRE((walk && run && dash));
    CHECK(walk->median > 0.8);
    CHECK(walk->median < 1.6);    // people walk at 1.0-1.5 m/s
    CHECK(run->median > walk->median);
    CHECK(dash->median > run->median);
    CHECK(walk->p05 < walk->p25);
    CHECK(walk->p75 < walk->p95);
    for (const char* still : {"bow", "bye", "wave-both-hands", "raise-up-left-hand"}) {
        const auto* s = find_content(v.speeds, still);
        REQUIRE(s);
        CHECK(s->moving_fraction < 0.1);
        CHECK(std::find(v.locomotion.begin(), v.locomotion.end(), still) == v.locomotion.end());
    }
    CHECK(v.default_action_seconds > 2.0);
    CHECK(v.default_action_seconds < 10.0);
    CHECK(v.speed_of("walk", 0.2).typical < v.speed_of("walk", 0.5).typical);
    CHECK(v.speed_of("walk", 0.5).typical < v.speed_of("walk", 0.8).typical);
}

TEST_CASE("texts travel or not, in a content and at a pace, by WordNet") {
    const expectation cases[] = {
        {"run", true, "run", 0},
        {"ran over to the food cart", true, "run", 0},
        {"jog along the lake", true, "run", 0},
        {"sprinted", true, "run", 1},     // "run very fast, usually for a short distance"
        {"hurried", true, "run", 1},
        {"dash", true, "dash", 0},
        {"walk", true, "walk", 0},
        {"walked back slowly", true, "walk", -1},
        {"walk quickly", true, "walk", 1},
        {"a leisurely walk", true, "walk", -1},
        {"strolled", true, "walk", -1},   // "walk leisurely and with no apparent aim"
        {"ambled", true, "walk", -1},
        {"wandered around", true, "walk", 0},
        {"went back", true, "walk", 0},
        {"returned home", true, "walk", 0},
        {"headed to the dock", true, "walk", 0},
        {"approached the vendor", true, "walk", 0},
        {"dance happily", false, "", 0},
        {"wave goodbye with both hands", false, "", 0},
        {"bowed to thank him", false, "", 0},
        {"greeted him with a bow", false, "", 0},
        {"eat a hot dog", false, "", 0},
        {"kick", false, "", 0},
        {"raise both hands", false, "", 0},
        {"point the way", false, "", 0},
        {"look around", false, "", 0},
    };
    for (const auto& c : cases) {
        INFO(std::string(c.text));
        const auto m = classifier().classify(c.text);
        CHECK(m.locomotion == c.locomotion);
        if (c.locomotion) {
            CHECK(m.content == c.content);
            CHECK(m.pace == c.pace);
        }
    }
}

TEST_CASE("plan_actions resolves locations, speeds and default durations, and unknown locations name the pointer") {
    const scene sc = default_scene();
    const auto sched = parse_schedule(R"({"actions": [
        {"text": "walk slowly", "location": "hot dog stand"},
        {"text": "run", "location": "trees", "duration": 4},
        {"text": "dance"}]})");
    const auto p = schedule::plan_actions(sched, sc, vocab(), classifier());
    REQUIRE(p.actions.size() == 3);
    CHECK(p.actions[0].location == "food cart");   // through the alias
    CHECK(p.actions[0].locomotion);
    CHECK(p.actions[0].speed.typical == doctest::Approx(vocab().speed_of("walk", 0.2).typical));
    CHECK(p.actions[1].speed.typical == doctest::Approx(find_content(vocab().speeds, "run")->median));
    CHECK(p.actions[1].duration == 4.0);
    CHECK_FALSE(p.actions[2].locomotion);
    CHECK(p.actions[2].default_seconds == doctest::Approx(vocab().default_action_seconds));

    const auto bad = parse_schedule(R"({"actions": [{"text": "run"}, {"text": "run", "location": "the moon"}]})");
    try {
        (void)schedule::plan_actions(bad, sc, vocab(), classifier(), "s.json");
        FAIL("no error");
    } catch (const s2m::error& e) {
        CHECK(std::string(e.what()).rfind("s.json: /actions/1/location: unknown location 'the moon' (the scene has: ", 0) == 0);
    }
}

TEST_CASE("the lexicon carries verb definitions (DEFS), and a lexicon without them has none") {
    const auto stroll = lex().synset_named("stroll.v.01");
    REQUIRE(stroll);
    CHECK(lex().definition(*stroll) == "walk leisurely and with no apparent aim");
    const auto dog = lex().synset_named("dog.n.01");
    REQUIRE(dog);
    CHECK(lex().definition(*dog).empty());   // nouns: not stored
    const lexicon tiny = lexicon::load(std::filesystem::path(S2M_FIXTURES_DIR) / "lexicon" / "with-definitions.s2mlex");
    const auto walk = tiny.synset_named("walk.v.01");
    REQUIRE(walk);
    CHECK(tiny.definition(*walk) == "use one's feet to advance; advance by steps");
    const lexicon without = lexicon::load(std::filesystem::path(S2M_FIXTURES_DIR) / "lexicon" / "tiny.s2mlex");
    CHECK(without.definition(*without.synset_named("walk.v.01")).empty());
}
