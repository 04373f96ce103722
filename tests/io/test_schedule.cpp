// Schedule files: the spec's example reads as written, null and absent fields mean "not given", and
// every malformed field is an error naming its JSON pointer (syntax errors name the line).
#include <s2m/io/schedule.hpp>

#include <doctest/doctest.h>

#include <string>

using namespace s2m;

namespace {

std::string error_of(std::string_view text) {
    try {
        (void)parse_schedule(text, "s.json");
    } catch (const s2m::error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST_CASE("the spec's schedule reads as written and writes back") {
    const auto s = parse_schedule(R"({"actions": [
      {"text": "dance happily", "location": "modest buildings", "duration": 8.0},
      {"text": "run", "location": "trees"},
      {"text": "wave goodbye", "location": null, "duration": null, "sentence": "we waved goodbye"}]})");
    REQUIRE(s.actions.size() == 3);
    CHECK(s.actions[0].text == "dance happily");
    CHECK(s.actions[0].location == "modest buildings");
    CHECK(s.actions[0].duration == 8.0);
    CHECK(s.actions[1].location == "trees");
    CHECK_FALSE(s.actions[1].duration);
    CHECK_FALSE(s.actions[2].location);
    CHECK_FALSE(s.actions[2].duration);
    CHECK(s.actions[2].sentence == "we waved goodbye");
    const auto again = parse_schedule(to_json(s).dump());
    REQUIRE(again.actions.size() == 3);
    CHECK(again.actions[0].duration == 8.0);
    CHECK(again.actions[2].sentence == "we waved goodbye");
    CHECK(parse_schedule(R"({"actions": []})").actions.empty());
}

TEST_CASE("malformed schedules name the JSON pointer or the line") {
    CHECK(error_of("[]") == "s.json: /: must be an object");
    CHECK(error_of("{}") == "s.json: /actions: missing");
    CHECK(error_of(R"({"actions": {}})") == "s.json: /actions: must be an array");
    CHECK(error_of(R"({"actions": [3]})") == "s.json: /actions/0: must be an object");
    CHECK(error_of(R"({"actions": [{"location": "x"}]})") == "s.json: /actions/0/text: missing");
    CHECK(error_of(R"({"actions": [{"text": 5}]})") == "s.json: /actions/0/text: must be a string");
    CHECK(error_of(R"({"actions": [{"text": "  "}]})") == "s.json: /actions/0/text: must not be empty");
    CHECK(error_of(R"({"actions": [{"text": "run", "location": 2}]})") == "s.json: /actions/0/location: must be a string");
    CHECK(error_of(R"({"actions": [{"text": "run", "location": ""}]})").find("/actions/0/location: must not be empty") !=
          std::string::npos);
    CHECK(error_of(R"({"actions": [{"text": "a"}, {"text": "b", "duration": -1}]})") ==
          "s.json: /actions/1/duration: must be a positive number");
    CHECK(error_of(R"({"actions": [{"text": "a", "duration": 0}]})") == "s.json: /actions/0/duration: must be a positive number");
    CHECK(error_of(R"({"actions": [{"text": "a", "duration": "8"}]})") == "s.json: /actions/0/duration: must be a positive number");
    CHECK(error_of(R"({"actions": [{"text": "a", "duration": 90000}]})") == "s.json: /actions/0/duration: must be at most 86400 seconds");
    CHECK(error_of(R"({"actions": [{"text": "a", "sentence": []}]})") == "s.json: /actions/0/sentence: must be a string");
    CHECK(error_of("{\n\"actions\": [\n{\"text\": }]}").rfind("s.json:3: invalid JSON", 0) == 0);
    CHECK(error_of("").rfind("s.json:1: invalid JSON", 0) == 0);
}
