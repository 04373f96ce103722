// The scheduler bindings of s2m_wasm: the rule-based scheduler and the LLM scheduler's conversation,
// which wasm/llm_fetch.mjs drives with fetch() (the browser cannot block on a request).
//
//   Module.loadLexicon(bytes)          -> {ok, words, error}; bytes: data/lexicon.s2mlex (Uint8Array)
//   Module.defaultVocabulary()         -> ["walk", "run", "dash, sprint", ...]: the built-in database's
//                                         motions, the vocabulary `s2m schedule` uses without --db
//   Module.ruleSchedule(story, scene)  -> {ok, schedule, error}: schedule is the JSON text `s2m schedule`
//                                         prints; scene is a scene file's JSON text, or null for the
//                                         built-in scene; needs loadLexicon first
//   new Module.LlmConversation(story, scene, model)
//     .done()                          -> true once an answer was valid or the LLM failed
//     .nextRequest()                   -> the chat-completions request body (JSON text) to POST next
//     .onReply(status, body, error)    -> the reply to it (status 0: the request failed, error says why)
//     .result()                        -> {ok, schedule, llm, error}: the LLM's schedule (llm: true), or
//                                         the rule-based scheduler's with the warning why (llm: false)
//     .delete()                        -> frees it
// The conversation is s2m::schedule::llm_conversation, the one the native llm_scheduler runs: the same
// prompt, validation, retry message and warnings. The API key never reaches this code.
#include "js_util.hpp"
#include "schedulers.hpp"

#include <s2m/db/bandai_labels.hpp>
#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>
#include <s2m/schedule/llm_scheduler.hpp>
#include <s2m/schedule/rule_scheduler.hpp>
#include <s2m/text/lexicon.hpp>

#include <emscripten/bind.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using emscripten::val;

using s2m::wasm::shared;

/// The scene of a JS argument: a scene file's JSON text, or null / undefined for the built-in scene.
s2m::scene scene_of(const val& scene_json) {
    if (scene_json.isNull() || scene_json.isUndefined()) return s2m::default_scene();
    if (!scene_json.isString()) throw s2m::error("scene.json", "expected the scene's JSON text, or null for the built-in scene");
    return s2m::parse_scene(scene_json.as<std::string>(), "scene.json");
}

/// The schedule as `s2m schedule` prints it: the actions and every warning, unmatched actions included.
std::string schedule_json(const s2m::action_schedule& s) { return s2m::to_json_with_warnings(s).dump(); }

val load_lexicon(const std::string& bytes) {
    auto& sh = shared();
    val o = s2m::wasm::guarded([&](val& r) {
        auto lex = std::make_unique<s2m::lexicon>(s2m::lexicon::parse(bytes, "lexicon.s2mlex"));
        auto rules = std::make_unique<s2m::schedule::rule_scheduler>(*lex, sh.vocabulary);
        sh.rules = std::move(rules);   // the scheduler points at its lexicon: replace both together
        sh.lex = std::move(lex);
        r.set("words", double(sh.lex->word_count()));
        r.set("error", std::string());
    });
    if (!o["ok"].as<bool>()) o.set("words", 0);
    return o;
}

val default_vocabulary() {
    val a = val::array();
    for (const auto& v : shared().vocabulary) a.call<void>("push", v);
    return a;
}

val rule_schedule(const std::string& story, const val& scene_json) {
    val o = s2m::wasm::guarded([&](val& r) {
        const s2m::scene sc = scene_of(scene_json);
        r.set("schedule", schedule_json(shared().need_rules().schedule(story, sc)));
        r.set("error", std::string());
    });
    if (!o["ok"].as<bool>()) o.set("schedule", std::string());
    return o;
}

/// s2m::schedule::llm_conversation for JavaScript: constructing it never throws (a bad scene ends the
/// conversation at once, and result() reports the error).
class llm_conversation_js {
public:
    llm_conversation_js(const std::string& story, const val& scene_json, const std::string& model) {
        try {
            s2m::scene sc = scene_of(scene_json);
            s2m::schedule::llm_options options;
            options.model = model.empty() ? "default" : model;
            std::string prompt = s2m::schedule::llm_system_prompt(sc, shared().vocabulary);
            conversation_.emplace(std::move(prompt), story, std::move(sc), std::move(options));
        } catch (const std::exception& e) {
            error_ = e.what();
        }
    }

    bool done() const { return !conversation_ || conversation_->done(); }

    std::string next_request() const { return done() ? std::string() : conversation_->next_request(); }

    void on_reply(int status, const std::string& body, const std::string& error) {
        if (!done()) conversation_->on_reply({status, body, error});
    }

    val result() const {
        val o = s2m::wasm::guarded([&](val& r) {
            if (!conversation_) throw s2m::error("", error_);
            if (!conversation_->done()) throw s2m::error("LlmConversation", "result() before done()");
            const auto& c = *conversation_;
            if (!c.result() && !shared().rules)
                throw s2m::error("LlmConversation", "LLM scheduler failed (" + c.failure() +
                                                        ") and the rule-based fallback has no lexicon: call "
                                                        "loadLexicon(bytes of data/lexicon.s2mlex) first");
            r.set("schedule", c.result() ? schedule_json(*c.result()) : schedule_json(c.finish(*shared().rules)));
            r.set("llm", bool(c.result()));
            r.set("error", std::string());
        });
        if (!o["ok"].as<bool>()) {
            o.set("schedule", std::string());
            o.set("llm", false);
        }
        return o;
    }

private:
    std::optional<s2m::schedule::llm_conversation> conversation_;
    std::string error_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(s2m_schedule) {
    emscripten::function("loadLexicon", &load_lexicon);
    emscripten::function("defaultVocabulary", &default_vocabulary);
    emscripten::function("ruleSchedule", &rule_schedule);
    emscripten::class_<llm_conversation_js>("LlmConversation")
        .constructor<const std::string&, const val&, const std::string&>()
        .function("done", &llm_conversation_js::done)
        .function("nextRequest", &llm_conversation_js::next_request)
        .function("onReply", &llm_conversation_js::on_reply)
        .function("result", &llm_conversation_js::result);
}
