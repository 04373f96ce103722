// The LLM scheduler: asks any OpenAI-compatible chat-completions endpoint (llama.cpp's server, Ollama,
// vLLM, OpenAI) for the schedule, as the paper prompts ChatGPT (its Figure 2). Header-only and
// network-free: the caller supplies the transport, a callable that POSTs a JSON body to
// `<base URL>/chat/completions` and returns the HTTP status and body, or a transport error (the
// program uses cpp-httplib, the browser build fetch()). The API key, if any, lives in the transport
// and never reaches this code, its messages or its warnings.
//
// The prompt gives the story, the scene's location names and the database's motion vocabulary, and
// asks for the schedule's JSON only. The answer is validated like a schedule file (parse_schedule),
// with prose or code fences around the JSON tolerated, and every location checked against the scene.
// A bad answer is sent back once with the validation error; if the second answer is bad too, or the
// request fails (connection, timeout, HTTP error), the fallback scheduler (the rule-based one) answers
// and the warnings say why.
//
// llm_conversation is that exchange step by step (next_request() / on_reply()), for a transport that
// cannot block: the browser build drives it from JavaScript with fetch() (wasm/llm_fetch.mjs);
// llm_scheduler drives it with a synchronous transport.
#pragma once

#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>
#include <s2m/schedule/scheduler.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <concepts>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace s2m::schedule {

/// What a transport returns: an HTTP status and body, or (status 0) a transport error.
struct http_reply {
    int status = 0;
    std::string body;
    std::string error;   ///< "timed out after 5 s", "connection refused", ...: no secrets
};

/// `t(json_body)` POSTs to the endpoint's chat/completions and returns the reply; it must not throw.
template <class T>
concept chat_transport = requires(const T& t, const std::string& body) {
    { t(body) } -> std::convertible_to<http_reply>;
};

struct llm_options {
    std::string model = "default";
    double temperature = 0.0;
    int max_tries = 2;   ///< the first answer and one retry with the validation error
};

/// The answer of one chat completion: the assistant's text, or an error saying what was wrong.
struct chat_answer {
    std::optional<std::string> content;
    std::string error;
};

namespace detail {

/// The assistant's message text of a chat-completions response body.
inline chat_answer answer_of(const http_reply& r) {
    if (r.status == 0) return {std::nullopt, "request failed: " + r.error};
    if (r.status != 200) {
        std::string snippet = r.body.substr(0, 200);
        for (char& c : snippet)
            if (c == '\n' || c == '\r') c = ' ';
        return {std::nullopt, "HTTP " + std::to_string(r.status) + (snippet.empty() ? "" : ": " + snippet)};
    }
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(r.body);
    } catch (const nlohmann::json::exception&) {
        return {std::nullopt, "the response is not JSON"};
    }
    const auto* choices = j.is_object() && j.contains("choices") ? &j["choices"] : nullptr;
    if (!choices || !choices->is_array() || choices->empty() || !(*choices)[0].is_object())
        return {std::nullopt, "the response has no choices"};
    const auto& c = (*choices)[0];
    const auto msg = c.find("message");
    if (msg == c.end() || !msg->is_object() || !msg->contains("content") || !(*msg)["content"].is_string())
        return {std::nullopt, "the response's first choice has no message content"};
    return {(*msg)["content"].get<std::string>(), {}};
}

/// The JSON object inside a model's text: from the first '{' to its matching '}' (strings and escapes
/// respected), so prose and ``` fences around it do not matter.
inline std::optional<std::string_view> json_object_in(std::string_view text) {
    const auto begin = text.find('{');
    if (begin == std::string_view::npos) return std::nullopt;
    int depth = 0;
    bool in_string = false, escaped = false;
    for (std::size_t i = begin; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
            continue;
        }
        if (c == '"') in_string = true;
        else if (c == '{') ++depth;
        else if (c == '}' && --depth == 0) return text.substr(begin, i - begin + 1);
    }
    return std::nullopt;
}

}  // namespace detail

/// Validates a model's answer as a schedule on `sc`; throws s2m::error naming the JSON pointer.
inline action_schedule parse_llm_schedule(std::string_view answer, const scene& sc) {
    const auto object = detail::json_object_in(answer);
    if (!object) throw error("answer", "no JSON object in the answer");
    action_schedule s = parse_schedule(*object, "answer");
    for (std::size_t i = 0; i < s.actions.size(); ++i) {
        auto& a = s.actions[i];
        if (!a.location) continue;
        const scene_location* loc = sc.find_location(*a.location);
        if (!loc) {
            std::string names;
            for (const auto& l : sc.locations) names += (names.empty() ? "" : ", ") + l.name;
            throw error::at_pointer("answer", "/actions/" + std::to_string(i) + "/location",
                                    "unknown location '" + *a.location + "' (the scene has: " + names + ")");
        }
        a.location = loc->name;   // aliases to the name
    }
    return s;
}

/// The instructions: the schema, the scene's locations and the motion vocabulary (the database's
/// contents' descriptions).
inline std::string llm_system_prompt(const scene& sc, std::span<const std::string> vocabulary) {
    std::string locations, motions;
    for (const auto& l : sc.locations) locations += (locations.empty() ? "" : ", ") + l.name;
    for (const auto& v : vocabulary) motions += "\n- " + v;
    return "You schedule the actions of one character (a group acting together counts as one) in a story. "
           "List, in the order they happen, only what the character does with its body; skip descriptions "
           "of the world, feelings and thoughts. Answer with only a JSON object: "
           "{\"actions\": [{\"text\": \"short action phrase, verb first, with its manner words, e.g. "
           "'walk slowly' or 'wave goodbye with both hands'\", \"location\": \"one of the scene's locations, "
           "or null for where the character already is\", \"duration\": seconds as a number, or null when "
           "the story does not say}]}. A movement to a place is one action with that location. "
           "The scene's locations: " +
           locations + ". The motions the character can perform:" + motions;
}

/// The user message that sends an invalid answer back, with what was wrong with it.
inline std::string llm_retry_message(std::string_view why) {
    return "That answer is invalid: " + std::string(why) + ". Answer again with only the JSON object, in the same schema.";
}

/// The first warning of a schedule the fallback made because the LLM failed.
inline std::string llm_fallback_warning(std::string_view why) {
    return "LLM scheduler failed (" + std::string(why) + "): the rule-based scheduler made this schedule";
}

/// One schedule request to the endpoint, step by step, for transports that cannot block (the browser's
/// fetch() is asynchronous): while !done(), POST next_request() and hand its reply to on_reply(); then
/// finish(fallback) is the schedule. llm_scheduler::schedule drives it with a synchronous transport.
///
///     llm_conversation c(llm_system_prompt(sc, vocabulary), story, sc, options);
///     while (!c.done()) c.on_reply(post(c.next_request()));
///     action_schedule s = c.finish(rules);   // the LLM's schedule, or the rules' with a warning
class llm_conversation {
public:
    llm_conversation(std::string system_prompt, std::string_view story, scene sc, llm_options options = {})
        : story_(story), scene_(std::move(sc)), options_(std::move(options)) {
        messages_.push_back({{"role", "system"}, {"content", std::move(system_prompt)}});
        messages_.push_back({{"role", "user"}, {"content", story_}});
    }

    /// Whether the conversation is over: an answer was valid, or it failed (failure() says why).
    bool done() const noexcept { return done_; }

    /// The chat-completions request body to POST next (JSON); only while !done().
    std::string next_request() const {
        const nlohmann::json body = {{"model", options_.model}, {"messages", messages_}, {"temperature", options_.temperature}};
        return body.dump();
    }

    /// Takes the reply to next_request(). A failed request ends the conversation (asking again would
    /// wait again); an invalid answer is sent back with its error while tries are left.
    void on_reply(const http_reply& reply) {
        if (done_) return;
        const chat_answer answer = detail::answer_of(reply);
        if (!answer.content) {
            why_ = answer.error;
            done_ = true;
            return;
        }
        try {
            action_schedule s = parse_llm_schedule(*answer.content, scene_);
            if (attempts_ > 0) s.warnings.push_back("the LLM's first answer was invalid (" + why_ + "); its second was used");
            result_ = std::move(s);
            done_ = true;
        } catch (const s2m::error& e) {
            why_ = e.what();
            messages_.push_back({{"role", "assistant"}, {"content", *answer.content}});
            messages_.push_back({{"role", "user"}, {"content", llm_retry_message(why_)}});
        }
        if (!done_ && ++attempts_ >= std::max(1, options_.max_tries)) done_ = true;
    }

    /// Once done: the LLM's schedule, or null when it failed.
    const std::optional<action_schedule>& result() const noexcept { return result_; }
    /// Once done without a result: why (the last validation or request error).
    const std::string& failure() const noexcept { return why_; }

    /// Once done: the LLM's schedule, or the fallback's for the story with llm_fallback_warning first.
    template <story_scheduler Fallback> action_schedule finish(const Fallback& fallback) const {
        if (result_) return *result_;
        action_schedule s = fallback.schedule(story_, scene_);
        s.warnings.insert(s.warnings.begin(), llm_fallback_warning(why_));
        return s;
    }

private:
    std::string story_;
    scene scene_;
    llm_options options_;
    nlohmann::json messages_ = nlohmann::json::array();
    int attempts_ = 0;   ///< invalid answers so far
    bool done_ = false;
    std::string why_;
    std::optional<action_schedule> result_;
};

template <chat_transport Transport, story_scheduler Fallback> class llm_scheduler {
public:
    /// `vocabulary`: the motions the database has (its contents' descriptions).
    llm_scheduler(Transport transport, std::vector<std::string> vocabulary, const Fallback& fallback, llm_options options = {})
        : transport_(std::move(transport)), vocabulary_(std::move(vocabulary)), fallback_(&fallback), options_(std::move(options)) {}

    action_schedule schedule(std::string_view story, const scene& sc) const {
        llm_conversation c(system_prompt(sc), story, sc, options_);
        while (!c.done()) c.on_reply(transport_(c.next_request()));
        return c.finish(*fallback_);
    }

    /// The instructions: the schema, the scene's locations and the motion vocabulary.
    std::string system_prompt(const scene& sc) const { return llm_system_prompt(sc, vocabulary_); }

private:
    Transport transport_;
    std::vector<std::string> vocabulary_;
    const Fallback* fallback_;
    llm_options options_;
};

}  // namespace s2m::schedule
