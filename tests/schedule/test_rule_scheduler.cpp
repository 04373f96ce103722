// The rule-based scheduler on the spec's default story (its expected schedule exactly) and on the
// story set of tests/fixtures/stories/ (written before the rules were tuned): how many expected actions
// it finds in order, and how many of those it places right. Every found action must be placed right;
// the floor of found actions sits just under what it measured when committed (see the README), so
// that a change that makes it worse fails. Each story's misses, extras and misplaced actions are
// printed (-s).
#include <s2m/db/bandai_labels.hpp>
#include <s2m/schedule/rule_scheduler.hpp>

#include "story_eval.hpp"

#include <doctest/doctest.h>

#include <filesystem>

using namespace s2m;

namespace {

std::filesystem::path repo(const char* rel) {
    return std::filesystem::path(S2M_FIXTURES_DIR).parent_path().parent_path() / rel;
}
const lexicon& lex() {
    static const lexicon l = lexicon::load(repo("data/lexicon.s2mlex"));
    return l;
}
std::vector<std::string> vocabulary() {
    std::vector<std::string> v;
    for (const auto& [content, meaning] : bandai::content_meanings) v.emplace_back(meaning);
    return v;
}
const schedule::rule_scheduler& scheduler() {
    static const auto vocab = vocabulary();
    static const schedule::rule_scheduler s(lex(), vocab);
    return s;
}

}  // namespace

TEST_CASE("the default story gives the spec's schedule") {
    const auto story = test::load_stories(repo("tests/fixtures/stories")).front();
    REQUIRE(story.id == "01-default-story");
    const auto got = scheduler().schedule(story.story, default_scene()).actions;
    struct want {
        const char* text;
        const char* location;   // "" = none
        bool unmatched;
    };
    const want expected[] = {{"dance", "modest buildings", false}, {"dance", "trees", false},
                             {"run", "food cart", false},          {"wave", "", false},
                             {"eat", "", true},                    {"bow", "", false},
                             {"walk slowly", "modest buildings", false},
                             {"wave goodbye with both hands", "modest buildings", false}};
    REQUIRE(got.size() == std::size(expected));
    for (std::size_t i = 0; i < got.size(); ++i) {
        INFO("action " << i << ": " << got[i].text);
        CHECK(got[i].text == expected[i].text);
        CHECK(got[i].location.value_or("") == expected[i].location);
        CHECK(got[i].unmatched == expected[i].unmatched);
        CHECK_FALSE(got[i].sentence.empty());
    }
    CHECK(got[0].duration == 10.0);   // "After a while": the first dance lasted a while
    CHECK_FALSE(got[1].duration);
}

TEST_CASE("durations, order words, anaphora and plural subjects") {
    const scene sc = default_scene();
    auto run = [&](const char* story) { return scheduler().schedule(story, sc).actions; };
    {
        const auto a = run("Before heading to the pier, she waved to the vendor. Anna danced for two minutes.");
        REQUIRE(a.size() == 3);
        CHECK(a[0].text == "wave");
        CHECK(a[1].location == "dock");   // "before X, Y": Y first
        CHECK(a[2].duration == 120.0);
    }
    {
        const auto a = run("We spotted a food cart. We ran there and ate briefly. The children then jogged to the swings.");
        REQUIRE(a.size() == 3);
        CHECK(a[0].location == "food cart");   // "there": the last place named, even in a non-action
        CHECK(a[1].unmatched);
        CHECK(a[1].duration == 2.0);
        CHECK(a[2].location == "playground");
    }
    {
        const auto a = run("The sun was shining. The air was filled with birdsong. It was a lovely day.");
        CHECK(a.empty());
    }
    {
        const auto a = run("Sam stands by the fountain and runs to the bench. He waves there.");
        REQUIRE(a.size() == 3);
        CHECK(a[0].location == "fountain");
        CHECK(a[1].location == "bench");   // a named place is not overridden by where it stood
        CHECK(a[2].location == "bench");
    }
    {
        const auto a = run("I walked to the bench for 30 seconds, then sat on it for half a minute.");
        REQUIRE(a.size() == 2);
        CHECK(a[0].duration == 30.0);
        CHECK(a[1].location == "bench");
        CHECK(a[1].duration == 30.0);
    }
}

TEST_CASE("where: other people, the way construction, timed states, relative clauses, activities") {
    const scene sc = default_scene();
    auto run = [&](const char* story) { return scheduler().schedule(story, sc).actions; };
    {   // "her" is the mother, placed by the relative clause; "she waved back" is the mother's doing
        const auto a = run("Sam waved at his mother, who stood by the food cart. She waved back. He ran to her.");
        REQUIRE(a.size() == 2);
        CHECK_FALSE(a[0].location);
        CHECK(a[1].text == "run");
        CHECK(a[1].location == "food cart");
    }
    {   // a person's place is no place of a wave towards them
        const auto a = run("Tom ran to the bench. His sister was at the swings. He waved to her and walked to her.");
        REQUIRE(a.size() == 3);
        CHECK_FALSE(a[1].location);
        CHECK(a[2].location == "playground");
    }
    {   // the way construction; "After lunch" is a time
        const auto a = run("After lunch he made his way slowly to the pier. Anna hurried her way back to the houses.");
        REQUIRE(a.size() == 2);
        CHECK(a[0].text == "walk slowly");
        CHECK(a[0].location == "dock");
        CHECK_FALSE(a[0].unmatched);
        CHECK(a[1].text == "hurry");
        CHECK(a[1].location == "modest buildings");
    }
    {   // a state with a length of time is done; without one it is not
        const auto a = run("We waited at the bus stop for a minute and a half. We loved this kind of weather.");
        REQUIRE(a.size() == 1);
        CHECK(a[0].text == "wait");
        CHECK(a[0].location == "bus stop");
        CHECK(a[0].duration == 90.0);
    }
    {   // a relative clause does not change who acts; "our warm-up" places what follows
        const auto a = run("Our warm-up starts next to the fountain. We run for ten seconds, which is hard, and bow.");
        REQUIRE(a.size() == 2);
        CHECK(a[0].location == "fountain");
        CHECK(a[1].text == "bow");
    }
    {   // "while" with someone else's doing in the main clause: the character's motion is the action
        const auto a = run("I walked to the bench. While we walk slowly along the shore, she tells me a story.");
        REQUIRE(a.size() == 2);
        CHECK(a[1].text == "walk slowly");
        CHECK(a[1].location == "lake");
    }
}

TEST_CASE("the story set: expected actions found in order and placed right") {
    static const std::vector<std::string> loco{"walk", "run", "dash", "walk-back", "walk-left", "walk-right",
                                               "walk-turn-left", "walk-turn-right"};
    const schedule::manner_classifier manners(lex(), loco);
    test::story_score total;
    const auto stories = test::load_stories(repo("tests/fixtures/stories"));
    REQUIRE(stories.size() >= 20);
    for (const auto& c : stories) {
        const auto got = scheduler().schedule(c.story, default_scene());
        const auto s = test::score(got.actions, c.expected, lex(), manners);
        MESSAGE(c.id << ": " << s.found << "/" << s.expected << " found, " << s.located << " placed right, "
                     << s.produced << " produced");
        for (const auto& d : s.diffs) MESSAGE(c.id << ": " << d);
        total.expected += s.expected;
        total.found += s.found;
        total.located += s.located;
        total.produced += s.produced;
        total.timed += s.timed;
        total.durations += s.durations;
    }
    const double found = double(total.found) / double(total.expected);
    const double located = double(total.located) / double(total.found);
    MESSAGE("all: " << total.found << "/" << total.expected << " found (" << 100 * found << "%), " << total.located
                    << " of them placed right (" << 100 * located << "%), " << total.produced << " produced, "
                    << total.timed << " of the " << total.durations << " stated durations right");
    CHECK(found >= 0.99);
    CHECK(total.located == total.found);   // every found action placed right
}

TEST_CASE("a run-on sentence: every action, each with the sentence cut to 400 bytes") {
    std::string story;
    for (int i = 0; i < 2000; ++i) story += "She walked, ";
    const auto got = scheduler().schedule(story, default_scene()).actions;
    CHECK(got.size() == 2000);
    for (const auto& a : got) {
        CHECK(a.text == "walk");
        CHECK(a.sentence.size() <= 403);
        CHECK(a.sentence.ends_with("..."));
    }
    const auto short_one = scheduler().schedule("She walked to the bench.", default_scene()).actions;
    REQUIRE(short_one.size() == 1);
    CHECK(short_one[0].sentence == "She walked to the bench.");
}
