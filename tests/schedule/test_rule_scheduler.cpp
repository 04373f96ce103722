// The rule-based scheduler on the spec's default story (its expected schedule exactly) and on the
// story set of tests/fixtures/stories/ (written before the rules were tuned): how many expected actions
// it finds in order, and how many of those it places right. The floors sit just under what it measured
// when committed (see the README), so that a change that makes it worse fails.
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
        total.expected += s.expected;
        total.found += s.found;
        total.located += s.located;
        total.produced += s.produced;
    }
    const double found = double(total.found) / double(total.expected);
    const double located = double(total.located) / double(total.found);
    MESSAGE("all: " << total.found << "/" << total.expected << " found (" << 100 * found << "%), " << total.located
                    << " of them placed right (" << 100 * located << "%), " << total.produced << " produced");
    CHECK(found >= 0.88);
    CHECK(located >= 0.93);
}
