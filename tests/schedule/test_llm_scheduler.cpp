// The LLM scheduler with a scripted transport: a good answer, JSON inside prose and code fences, an
// invalid answer retried with its error, two bad answers, HTTP errors and transport failures falling
// back to the rule-based scheduler with a warning, and what the request carries.
#include <s2m/schedule/llm_scheduler.hpp>
#include <s2m/schedule/rule_scheduler.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <memory>

using namespace s2m;
using schedule::http_reply;

namespace {

const lexicon& lex() {
    static const lexicon l =
        lexicon::load(test::repo_data("lexicon.s2mlex"));
    return l;
}
const std::vector<std::string>& vocabulary() {
    static const std::vector<std::string> v{"walk", "run", "dance", "wave goodbye with one hand", "bow"};
    return v;
}
const schedule::rule_scheduler& rules() {
    static const schedule::rule_scheduler r(lex(), vocabulary());
    return r;
}

/// Replies from a script, one per request, and keeps the requests.
struct scripted {
    std::shared_ptr<std::vector<http_reply>> replies = std::make_shared<std::vector<http_reply>>();
    std::shared_ptr<std::vector<std::string>> requests = std::make_shared<std::vector<std::string>>();
    http_reply operator()(const std::string& body) const {
        requests->push_back(body);
        if (requests->size() > replies->size()) return {0, "", "no more scripted replies"};
        return (*replies)[requests->size() - 1];
    }
};

http_reply chat(const std::string& content) {
    return {200, nlohmann::json{{"choices", {{{"message", {{"role", "assistant"}, {"content", content}}}}}}}.dump(), ""};
}

constexpr const char* story = "We ran to the food cart and waved goodbye.";

}  // namespace

TEST_CASE("a good answer is the schedule, aliases become names, and the request carries the prompt") {
    scripted t;
    t.replies->push_back(chat(R"({"actions": [{"text": "run", "location": "hot dog stand"}, {"text": "wave goodbye", "duration": 3}]})"));
    const schedule::llm_scheduler llm(t, vocabulary(), rules(), {"my-model"});
    const auto s = llm.schedule(story, default_scene());
    REQUIRE(s.actions.size() == 2);
    CHECK(s.actions[0].location == "food cart");
    CHECK(s.actions[1].duration == 3.0);
    CHECK(s.warnings.empty());
    REQUIRE(t.requests->size() == 1);
    const auto body = nlohmann::json::parse(t.requests->front());
    CHECK(body["model"] == "my-model");
    CHECK(body["messages"][1]["content"] == story);
    const std::string system = body["messages"][0]["content"];
    CHECK(system.find("food cart") != std::string::npos);
    CHECK(system.find("wave goodbye with one hand") != std::string::npos);
}

TEST_CASE("JSON inside prose and code fences is found") {
    scripted t;
    t.replies->push_back(chat("Sure! Here is the schedule:\n```json\n{\"actions\": [{\"text\": \"run {fast}\", \"location\": null}]}\n```\nEnjoy."));
    const auto s = schedule::llm_scheduler(t, vocabulary(), rules()).schedule(story, default_scene());
    REQUIRE(s.actions.size() == 1);
    CHECK(s.actions[0].text == "run {fast}");
    CHECK(s.warnings.empty());
}

TEST_CASE("an invalid answer is sent back once with its error, and the second answer is used") {
    scripted t;
    t.replies->push_back(chat(R"({"actions": [{"text": "run", "location": "the moon"}]})"));
    t.replies->push_back(chat(R"({"actions": [{"text": "run", "location": "trees"}]})"));
    const auto s = schedule::llm_scheduler(t, vocabulary(), rules()).schedule(story, default_scene());
    REQUIRE(s.actions.size() == 1);
    CHECK(s.actions[0].location == "trees");
    REQUIRE(s.warnings.size() == 1);
    CHECK(s.warnings[0].find("/actions/0/location") != std::string::npos);
    REQUIRE(t.requests->size() == 2);
    const auto retry = nlohmann::json::parse((*t.requests)[1]);
    const std::string feedback = retry["messages"].back()["content"];
    CHECK(feedback.find("unknown location 'the moon'") != std::string::npos);
}

TEST_CASE("two bad answers, HTTP errors and transport failures fall back to the rule-based scheduler") {
    const auto fallback = rules().schedule(story, default_scene());
    auto check_fallback = [&](const scripted& t, const char* why, std::size_t requests) {
        const auto s = schedule::llm_scheduler(t, vocabulary(), rules()).schedule(story, default_scene());
        REQUIRE(s.actions.size() == fallback.actions.size());
        for (std::size_t i = 0; i < s.actions.size(); ++i) CHECK(s.actions[i].text == fallback.actions[i].text);
        REQUIRE_FALSE(s.warnings.empty());
        CHECK(s.warnings[0].find(why) != std::string::npos);
        CHECK(s.warnings[0].find("rule-based") != std::string::npos);
        CHECK(t.requests->size() == requests);
    };
    {
        scripted t;   // invalid JSON, then a wrong schema
        t.replies->push_back(chat("{\"actions\": [{\"text\": \"run\",]}"));
        t.replies->push_back(chat(R"({"steps": []})"));
        check_fallback(t, "/actions: missing", 2);
    }
    {
        scripted t;   // negative duration twice
        t.replies->push_back(chat(R"({"actions": [{"text": "run", "duration": -2}]})"));
        t.replies->push_back(chat(R"({"actions": [{"text": "run", "duration": -2}]})"));
        check_fallback(t, "must be a positive number", 2);
    }
    {
        scripted t;
        t.replies->push_back({500, "internal error", ""});
        check_fallback(t, "HTTP 500: internal error", 1);
    }
    {
        scripted t;
        t.replies->push_back({0, "", "timed out after 1 s"});
        check_fallback(t, "timed out after 1 s", 1);
    }
    {
        scripted t;
        t.replies->push_back({200, "<html>not json</html>", ""});
        check_fallback(t, "not JSON", 1);
    }
    {
        scripted t;
        t.replies->push_back({200, R"({"choices": []})", ""});
        check_fallback(t, "no choices", 1);
    }
    {
        scripted t;
        t.replies->push_back(chat("I cannot help with that."));
        t.replies->push_back(chat("Still no."));
        check_fallback(t, "no JSON object", 2);
    }
}

TEST_CASE("the conversation step by step, as a transport that cannot block drives it") {
    const auto sc = default_scene();
    schedule::llm_conversation c(schedule::llm_system_prompt(sc, vocabulary()), story, sc, {"m"});
    REQUIRE_FALSE(c.done());
    const auto first = nlohmann::json::parse(c.next_request());
    CHECK(first["model"] == "m");
    CHECK(first["messages"].size() == 2);
    c.on_reply(chat(R"({"actions": [{"text": "run", "location": "the moon"}]})"));
    REQUIRE_FALSE(c.done());
    const auto retry = nlohmann::json::parse(c.next_request());
    REQUIRE(retry["messages"].size() == 4);
    CHECK(retry["messages"][3]["content"] == schedule::llm_retry_message(c.failure()));
    c.on_reply({0, "", "connection refused"});
    REQUIRE(c.done());
    CHECK_FALSE(c.result());
    CHECK(c.failure() == "request failed: connection refused");
    const auto s = c.finish(rules());
    REQUIRE_FALSE(s.warnings.empty());
    CHECK(s.warnings[0] == schedule::llm_fallback_warning("request failed: connection refused"));
    c.on_reply(chat(R"({"actions": [{"text": "run"}]})"));   // after the end: ignored
    CHECK_FALSE(c.result());
}
