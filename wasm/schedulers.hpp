// What the bindings share: the scheduler's vocabulary, and the lexicon and the rule-based scheduler
// once loadLexicon() has run (schedule_bindings.cpp), also used by generate() (pipeline_bindings.cpp).
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/db/bandai_labels.hpp>
#include <s2m/schedule/rule_scheduler.hpp>
#include <s2m/text/lexicon.hpp>

#include <memory>
#include <string>
#include <vector>

namespace s2m::wasm {

struct schedulers {
    std::vector<std::string> vocabulary;
    std::unique_ptr<s2m::lexicon> lex;
    std::unique_ptr<s2m::schedule::rule_scheduler> rules;

    schedulers() {
        for (const auto& [content, meaning] : s2m::bandai::content_meanings) vocabulary.emplace_back(meaning);
    }
    const s2m::schedule::rule_scheduler& need_rules() const {
        if (!rules) throw s2m::error("ruleSchedule", "no lexicon: call loadLexicon(bytes of data/lexicon.s2mlex) first");
        return *rules;
    }
};

/// One instance for the whole module (an inline function's static: one across translation units).
inline schedulers& shared() {
    static schedulers s;
    return s;
}

}  // namespace s2m::wasm
