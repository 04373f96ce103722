// s2m schedule [--story FILE|-] [--scene FILE] [--db FILE] [--llm URL --model NAME] [--llm-timeout S]:
// the schedule of a story (interfaces.md, "Schedule"), from the rule-based scheduler (offline,
// WordNet), or from an OpenAI-compatible LLM with the rule-based one as its fallback. Prints {"actions": [{"text", "location",
// "duration", "sentence", "unmatched"}], "warnings": [...]}; without --story, the built-in story.
#include "commands.hpp"
#include "data_files.hpp"
#include "http_transport.hpp"

#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/schedule/default_story.hpp>
#include <s2m/schedule/llm_scheduler.hpp>
#include <s2m/schedule/rule_scheduler.hpp>

#include <cstdio>
#include <memory>
#include <set>
#include <string>

namespace s2m::cli {

registered add_schedule(CLI::App& app) {
    auto* cmd = app.add_subcommand("schedule", "print the schedule of a story: (text, location, duration) actions (JSON)");
    struct options {
        std::string story, scene, db, llm, model, timeout = "60";
    };
    auto o = std::make_shared<options>();
    cmd->add_option("--story", o->story, "story text file, or - for standard input; default: the built-in story");
    cmd->add_option("--scene", o->scene, "scene file (JSON) whose locations the story names; default: the built-in scene");
    cmd->add_option("--db", o->db, "motion database whose clip descriptions are the motion vocabulary; default: the built-in one");
    cmd->add_option("--llm", o->llm, "base URL of an OpenAI-compatible API (e.g. http://127.0.0.1:8080/v1); the key, if any, "
                                     "from S2M_LLM_API_KEY; without it, the offline rule-based scheduler");
    cmd->add_option("--model", o->model, "the model name to ask for (with --llm)");
    cmd->add_option("--llm-timeout", o->timeout, "seconds to wait for the LLM, per request")->default_val("60");
    return {cmd, [o]() {
        const std::string story = o->story.empty() ? std::string(schedule::default_story) : read_input(o->story);
        const scene sc = o->scene.empty() ? default_scene() : read_scene_file(o->scene);
        std::vector<std::string> vocabulary;
        if (o->db.empty()) {
            for (const auto& [content, meaning] : bandai::content_meanings) vocabulary.emplace_back(meaning);
        } else {
            std::set<std::string> seen;
            for (const auto& c : load_database_file(o->db).clips)
                if (seen.insert(c.labels.content).second) vocabulary.push_back(c.labels.content + " " + c.labels.text);
        }
        const lexicon lex = lexicon::load(data_file("lexicon.s2mlex"));
        const schedule::rule_scheduler rules(lex, vocabulary);
        action_schedule s;
        if (o->llm.empty()) {
            if (!o->model.empty()) throw s2m::error("--model", "needs --llm URL");
            s = rules.schedule(story, sc);
        } else {
            if (o->llm.rfind("http://", 0) != 0 && o->llm.rfind("https://", 0) != 0)
                throw s2m::error("--llm", "expected an http:// or https:// URL, found '" + o->llm + "'");
            double timeout = 0;
            if (!parse_number(o->timeout, timeout) || !(timeout > 0 && timeout <= 3600))
                throw s2m::error("--llm-timeout", "expected seconds from 0 to 3600, found '" + o->timeout + "'");
            schedule::llm_options lo;
            lo.model = o->model.empty() ? "default" : o->model;
            const schedule::llm_scheduler llm(http_transport{o->llm, timeout}, vocabulary, rules, lo);
            s = llm.schedule(story, sc);
        }
        std::printf("%s\n", to_json_with_warnings(s).dump().c_str());
        return 0;
    }};
}

}  // namespace s2m::cli
