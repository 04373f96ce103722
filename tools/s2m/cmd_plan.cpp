// s2m plan --schedule FILE [--scene FILE] [--db FILE] [--radius M] [--fps N]: the timeline S(t) of a
// schedule on a scene. Prints
//   {"fps", "frame_count", "duration",
//    "actions": [{"index", "text", "location", "target", "locomotion", "content", "speed", "pace",
//                 "t_begin", "t_arrive", "t_end", "start_frame", "end_frame", "path_length"}],
//    "planned_trajectory": [[x, z], ...],   one per frame, frame i at time i / fps
//    "warnings": [...]}
// Speeds and default durations come from the database's clips (the default database without --db),
// manners from the WordNet lexicon (data/lexicon.s2mlex).
#include "commands.hpp"
#include "data_files.hpp"

#include <s2m/db/database_file.hpp>
#include <s2m/schedule/plan.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace s2m::cli {

namespace {
nlohmann::ordered_json xz(path::vec2 p) { return nlohmann::ordered_json::array({round4(p.x), round4(p.z)}); }
double parse_positive(const std::string& option, const std::string& v, double lo, double hi) {
    double x = 0;
    if (parse_number(v, x) && x >= lo && x <= hi) return x;
    throw s2m::error(option, "expected a number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", found '" + v + "'");
}
}  // namespace

registered add_plan(CLI::App& app) {
    auto* cmd = app.add_subcommand("plan", "print the timeline of a schedule: times, speeds and the planned trajectory (JSON)");
    struct options {
        std::string schedule, scene, db, radius = "0.3", fps = "30";
    };
    auto o = std::make_shared<options>();
    cmd->add_option("--schedule", o->schedule, "schedule file (JSON), or - for standard input")->required();
    cmd->add_option("--scene", o->scene, "scene file (JSON); default: the built-in default scene");
    cmd->add_option("--db", o->db, "motion database (.s2mdb) whose clips give the speeds; default: the built-in one");
    cmd->add_option("--radius", o->radius, "the character's radius in meters")->default_val("0.3");
    cmd->add_option("--fps", o->fps, "frames per second of the planned trajectory")->default_val("30");
    return {cmd, [o]() {
        const double radius = parse_positive("--radius", o->radius, 0.0, 1000.0);
        const double fps = parse_positive("--fps", o->fps, 1.0, 1000.0);
        const std::string name = o->schedule == "-" ? "<stdin>" : o->schedule;
        const s2m::action_schedule sched = parse_schedule(read_input(o->schedule), name);
        const scene sc = o->scene.empty() ? default_scene() : read_scene_file(o->scene);
        const motion_database db = load_database_file(o->db.empty() ? data_file("default.s2mdb") : std::filesystem::path(o->db));
        const lexicon lex = lexicon::load(data_file("lexicon.s2mlex"));
        const auto vocab = schedule::motion_vocabulary::from(measure_content_speeds(db));
        const schedule::manner_classifier manners(lex, vocab.locomotion);
        const auto planned = schedule::plan_actions(sched, sc, vocab, manners, name);
        const path::planner planner(sc.to_world(), radius);
        const auto tl = schedule::plan_timeline(planned.actions, planner, sc.start_position, sc.start_facing,
                                                schedule::walking_options(vocab));

        nlohmann::ordered_json j;
        const auto frames = tl.sampled(fps);
        j["fps"] = fps;
        j["frame_count"] = frames.size();
        j["duration"] = round4(tl.duration());
        j["actions"] = nlohmann::ordered_json::array();
        for (const auto& a : tl.actions()) {
            const auto& p = planned.actions[a.index];
            const auto& m = planned.manners[a.index];
            nlohmann::ordered_json e;
            e["index"] = a.index;
            e["text"] = p.text;
            e["location"] = p.location.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(p.location);
            e["target"] = a.target ? xz(*a.target) : nlohmann::ordered_json();
            e["locomotion"] = a.locomotion;
            e["content"] = m.locomotion ? nlohmann::ordered_json(m.content) : nlohmann::ordered_json();
            e["speed"] = round4(a.speed);
            e["pace"] = m.pace < 0 ? "slow" : m.pace > 0 ? "fast" : "typical";
            e["t_begin"] = round4(a.t_begin);
            e["t_arrive"] = round4(a.t_arrive);
            e["t_end"] = round4(a.t_end);
            e["start_frame"] = std::lround(a.t_begin * fps);
            e["end_frame"] = std::lround(a.t_end * fps);
            e["path_length"] = round4(a.path_length);
            j["actions"].push_back(std::move(e));
        }
        j["planned_trajectory"] = nlohmann::ordered_json::array();
        for (const auto& p : frames) j["planned_trajectory"].push_back(xz(p));
        j["warnings"] = tl.warnings();
        std::printf("%s\n", j.dump().c_str());
        return 0;
    }};
}

}  // namespace s2m::cli
