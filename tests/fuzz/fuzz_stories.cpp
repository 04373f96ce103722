// Fuzzes the rule-based scheduler: any bytes as a story give a schedule (perhaps empty) whose every
// action has a text and a known location or none, and never crash or hang.
#include <s2m/db/bandai_labels.hpp>
#include <s2m/schedule/rule_scheduler.hpp>

#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace {
const s2m::schedule::rule_scheduler& scheduler() {
    static const s2m::lexicon lex = s2m::lexicon::load(S2M_DATA_DIR "/lexicon.s2mlex");
    static const std::vector<std::string> vocab = [] {
        std::vector<std::string> v;
        for (const auto& [content, meaning] : s2m::bandai::content_meanings) v.emplace_back(meaning);
        return v;
    }();
    static const s2m::schedule::rule_scheduler s(lex, vocab);
    return s;
}
const s2m::scene& scene() {
    static const s2m::scene s = s2m::default_scene();
    return s;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view story(reinterpret_cast<const char*>(data), size);
    const auto out = scheduler().schedule(story, scene());
    for (const auto& a : out.actions) {
        if (a.text.empty()) std::abort();
        if (a.location && !scene().find_location(*a.location)) std::abort();
        if (a.duration && !(*a.duration > 0)) std::abort();
    }
    return 0;
}
