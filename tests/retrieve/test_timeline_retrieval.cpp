// Retrieval along the default story's timeline on the default scene and database: every action gets
// frames of an acceptable content, locomotion reaches its places, "eat" is reported and stood out.
#include <s2m/core/forward_kinematics.hpp>
#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/content_speeds.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/io/scene.hpp>
#include <s2m/metrics/quality.hpp>
#include <s2m/retrieve/timeline_retrieval.hpp>
#include <s2m/schedule/default_story.hpp>
#include <s2m/schedule/plan.hpp>
#include <s2m/schedule/rule_scheduler.hpp>
#include <s2m/text/lexical_encoder.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <set>

using namespace s2m;

TEST_CASE("timeline retrieval: the default story acts out its schedule") {
    const motion_database db = load_database_file(test::repo_data("default.s2mdb"));
    const lexicon lex = lexicon::load(test::repo_data("lexicon.s2mlex"));
    std::vector<std::string> vocabulary;
    for (const auto& [content, meaning] : bandai::content_meanings) vocabulary.emplace_back(meaning);
    const schedule::rule_scheduler rules(lex, vocabulary);
    const scene sc = default_scene();
    const action_schedule sched = rules.schedule(schedule::default_story, sc);
    const auto vocab = schedule::motion_vocabulary::from(measure_content_speeds(db));
    const schedule::manner_classifier manners(lex, vocab.locomotion);
    const auto planned = schedule::plan_actions(sched, sc, vocab, manners);
    const path::planner planner(sc.to_world(), 0.3);
    const auto tl = schedule::plan_timeline(planned.actions, planner, sc.start_position, sc.start_facing,
                                            schedule::walking_options(vocab));

    const lexical_encoder enc(lex);
    const text_matcher match(enc, db);
    const auto cands = plan_candidates(db, match, planned.actions);
    REQUIRE(cands.size() == sched.actions.size());

    motion_matcher mm(db);
    clip out;
    out.joint_count = db.joint_count();
    out.frame_time = mm.frame_time();
    std::vector<retrieved_frame> frames;
    retrieve_timeline(mm, tl, cands, [&](const pose<double>& p, const retrieved_frame& f) {
        out.append(p);
        frames.push_back(f);
    });
    REQUIRE(frames.size() == std::size_t(std::llround(tl.duration() * 30)) + 1);

    // Per action, the contents of its in-place frames (moving frames are walks or runs).
    std::map<std::size_t, std::map<std::string, int>> contents;
    for (const auto& f : frames) contents[f.action][db.clips[f.match.clip].labels.content] += 1;
    const std::map<std::string, std::set<std::string>> acceptable = {
        {"dance", {"dance-short", "dance-long", "walk", "walk-turn-left", "walk-turn-right"}},
        {"run", {"run", "dash", "walk", "walk-turn-left", "walk-turn-right"}},
        {"wave", {"wave-both-hands", "wave-left-hand", "wave-right-hand", "bye", "byebye", "walk", "walk-turn-left", "walk-turn-right"}},
        {"bow", {"bow", "walk", "walk-turn-left", "walk-turn-right"}},
        {"walk", {"walk", "walk-turn-left", "walk-turn-right"}},
    };
    std::size_t acted = 0;
    for (std::size_t a = 0; a < sched.actions.size(); ++a) {
        const std::string& text = sched.actions[a].text;
        CAPTURE(text);
        if (!cands[a].matched) {
            CHECK(text.find("eat") != std::string::npos);
            CHECK(cands[a].warning.find("standing") != std::string::npos);
            continue;
        }
        for (const auto& [verb, ok] : acceptable) {
            if (text.find(verb) == std::string::npos) continue;
            int good = 0, all = 0;
            for (const auto& [content, count] : contents[a]) {
                all += count;
                if (ok.count(content)) good += count;
            }
            CHECK(good >= all * 9 / 10);
            ++acted;
            break;
        }
    }
    CHECK(acted >= 6);

    // Every located action's place is reached: the Hips come within 0.8 m of its target by 2 s after
    // the planned arrival. (Measured 0.71 m for "walk slowly": the database's normal walks are faster
    // than the slow walk planned, and the character overshoots the turn before the last place.)
    const auto pos = global_positions(db.skel, out);
    const auto hips = joint_for(db.skel, joint_role::hips);
    for (const auto& a : tl.actions()) {
        if (!a.target) continue;
        double nearest = 1e9;
        for (auto f = std::size_t(std::llround(a.t_arrive * 30)); f < frames.size() && double(f) / 30 <= a.t_arrive + 2.0; ++f) {
            const auto& h = pos[f * db.joint_count() + hips];
            nearest = std::min(nearest, std::hypot(h.x() - a.target->x, h.z() - a.target->z));
        }
        CAPTURE(a.index);
        CHECK(nearest < 0.8);
    }
    std::vector<vec2d> want(frames.size());
    for (std::size_t f = 0; f < want.size(); ++f) {
        const auto s = tl.at(double(f) / 30);
        want[f] = {s.position.x, s.position.z};
    }
    const auto q = measure_quality<double>(pos, db.joint_count(), out.frame_time, quality_joints::for_skeleton(db.skel), want);
    MESSAGE("default story: " << frames.size() << " frames, trajectory error " << q.trajectory_error << " m, skating "
                              << q.foot_skating << ", physics " << q.physics_error << " m, joint jump " << q.joint_jump << " m");
    CHECK(q.trajectory_error < 0.3);
    CHECK(q.foot_skating < 0.03);
    CHECK(q.joint_jump < 0.35);
}
