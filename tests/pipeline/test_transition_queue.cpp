// The transition queue: cuts become requests whose windows are complete before they are pending,
// frames come out in order and only once final, answers replace exactly the gaps, the delay line
// stays bounded, and answering late in batches gives the same motion as answering at once.
#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/pipeline.hpp>
#include <s2m/schedule/default_story.hpp>
#include <s2m/schedule/rule_scheduler.hpp>
#include <s2m/text/lexical_encoder.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <set>

using namespace s2m;

namespace {
/// The built-in story planned on the built-in database (loaded once for the suite).
struct default_story_plan {
    motion_database db = load_database_file(test::repo_data("default.s2mdb"));
    lexicon lex = lexicon::load(test::repo_data("lexicon.s2mlex"));
    story_plan plan = [this] {
        std::vector<std::string> vocabulary;
        for (const auto& entry : bandai::content_meanings) vocabulary.emplace_back(entry.second);
        const schedule::rule_scheduler rules(lex, vocabulary);
        const lexical_encoder enc(lex);
        const text_matcher match(enc, db);
        return story_planner(db, lex).plan(rules.schedule(schedule::default_story, default_scene()), default_scene(), match);
    }();
    static const default_story_plan& shared() {
        static const default_story_plan f;
        return f;
    }
};

/// Plays `plan` with blend `b` and collects each frame's Hips and whether it was generated. With
/// `late`, no blender is set: waiting transitions are answered in batches by `answer` through
/// pending()/window()/complete(), as an asynchronous caller would (`waits` counts the pauses);
/// otherwise the stream answers them itself (set_blender(answer), when given).
struct streamed {
    std::vector<vec3d> hips;
    std::vector<bool> generated;
    std::size_t waits = 0;
};
streamed stream_hips(const motion_database& db, const story_plan& plan, blend_method b, bool late, const transition_blender& answer) {
    pipeline_options o;
    o.blend = b;
    motion_stream s(db, plan, o);
    if (late) s.set_blender({});
    else if (answer) s.set_blender(answer);
    streamed out;
    while (!s.done()) {
        const stream_frame* f = late ? s.try_next() : &s.next();
        if (!f) {
            ++out.waits;
            for (const auto& r : s.pending()) {
                const auto w = s.window(r);
                std::vector<quatd> rot(r.length * db.joint_count());
                std::vector<vec3d> tr(r.length * db.joint_count());
                answer(w, rot, tr);
                s.complete(r.id, rot, tr);
            }
            continue;
        }
        out.hips.push_back(f->world_pose->translations[db.root.joint]);
        out.generated.push_back(s.finish_segment().source == std::string_view("transition"));   // this frame's segment
    }
    return out;
}

/// One joint whose translation x is the frame index; cuts where asked.
void push_frame(transition_queue& q, std::size_t f, const std::set<std::size_t>& cuts) {
    const quatd r = quatd::Identity();
    const vec3d t(double(f), 0, 0);
    retrieved_frame info;
    info.match.jumped = cuts.count(f) > 0;
    info.match.clip_frame = std::uint32_t(f);
    q.push(pose_view<double>{std::span<const quatd>(&r, 1), std::span<const vec3d>(&t, 1)}, info);
}
/// Answers a request with x = -1000 - (frame in the gap).
void answer(transition_queue& q, const transition_request& r) {
    const auto w = q.window(r);
    CHECK(w.rotations.size() == r.window_frames());
    // The last known frame and the target as pushed (earlier context frames may be generated ones).
    CHECK(w.translations[r.context - 1].x() == double(r.gap_begin() - 1));
    CHECK(w.translations[r.window_frames() - 1].x() == double(r.gap_end()));
    std::vector<quatd> rot(r.length, quatd::Identity());
    std::vector<vec3d> tr(r.length);
    for (std::size_t k = 0; k < r.length; ++k) tr[k] = vec3d(-1000.0 - double(r.gap_begin() + k), 0, 0);
    q.complete(r.id, rot, tr);
}
/// Runs n frames through a queue, answering pending requests when `eager`, else only when full or
/// at the end; returns each output frame's x.
std::vector<double> run(std::size_t n, const std::set<std::size_t>& cuts, bool eager, transition_options o,
                        std::vector<transition_request>* seen = nullptr) {
    transition_queue q(1, o);
    std::vector<double> out;
    std::size_t f = 0;
    std::size_t most = 0;
    while (out.size() < n) {
        if (q.ready()) {
            CHECK(q.front_info().index == out.size());
            out.push_back(q.front_pose().translations[0].x());
            q.pop();
            continue;
        }
        const auto p = q.pending();
        if (!p.empty() && (eager || !q.can_push() || f == n)) {
            for (const auto& r : p) {
                if (seen) seen->push_back(r);
                answer(q, r);
            }
            continue;
        }
        REQUIRE(f < n);
        REQUIRE(q.can_push());
        push_frame(q, f++, cuts);
        most = std::max(most, q.pushed() - q.released());
        if (f == n) q.finish();
    }
    CHECK(most <= q.capacity());
    return out;
}
}  // namespace

TEST_CASE("transition queue: cuts become gaps, the rest is copied, frames come out in order") {
    transition_options o;
    o.context = 10;
    o.length = 5;
    o.max_length = 12;
    o.batch = 1;
    std::vector<transition_request> seen;
    // 3: too early for a context; 20 and 23: one gap extended to 20..27; 40: a gap 40..44;
    // 47: a gap 47..51 whose context reads the generated 40..44; 96: the target would be past the
    // end, stays a cut.
    const auto out = run(100, {3, 20, 23, 40, 47, 96}, true, o, &seen);
    REQUIRE(out.size() == 100);
    REQUIRE(seen.size() == 3);
    CHECK(seen[0].gap_begin() == 20);
    CHECK(seen[0].length == 8);    // 20 .. 23 + 5
    CHECK(seen[1].gap_begin() == 40);
    CHECK(seen[2].gap_begin() == 47);
    for (std::size_t f = 0; f < 100; ++f) {
        CAPTURE(f);
        const bool gap = (f >= 20 && f < 28) || (f >= 40 && f < 45) || (f >= 47 && f < 52);
        CHECK(out[f] == (gap ? -1000.0 - double(f) : double(f)));
    }
}

TEST_CASE("transition queue: an extension stops at max_length, answers may come late in batches") {
    transition_options o;
    o.context = 4;
    o.length = 6;
    o.max_length = 10;
    o.batch = 3;
    // 10, 13 (extends to 10..18), 17 (would make 10..22: longer than 10, stays a cut).
    std::vector<transition_request> seen;
    const std::set<std::size_t> cuts{10, 13, 17, 30, 50, 51, 70, 90};
    const auto eager = run(120, cuts, true, o);
    const auto late = run(120, cuts, false, o, &seen);
    CHECK(eager == late);
    REQUIRE(!seen.empty());
    CHECK(seen[0].gap_begin() == 10);
    CHECK(seen[0].length == 9);
    for (std::size_t f = 19; f < 30; ++f) CHECK(late[f] == double(f));   // the cut at 17 stayed a cut
}

TEST_CASE("transition queue: bad answers are errors") {
    transition_queue q(1, transition_options{});
    for (std::size_t f = 0; f < 40; ++f) push_frame(q, f, {12});
    const auto p = q.pending();
    REQUIRE(p.size() == 1);
    std::vector<quatd> rot(3);
    std::vector<vec3d> tr(3);
    CHECK_THROWS_AS(q.complete(p[0].id, rot, tr), s2m::error);   // wrong size
    CHECK_THROWS_AS(q.complete(999, rot, tr), s2m::error);       // no such request
    while (q.ready()) q.pop();
    CHECK(q.released() == 12);   // the gap holds the rest
    CHECK_THROWS_AS(q.pop(), s2m::error);
}

TEST_CASE("motion stream: slerp transitions replace only the cuts, answered in next() or later through try_next()") {
    const default_story_plan& fx = default_story_plan::shared();
    const motion_database& db = fx.db;
    const story_plan& plan = fx.plan;

    const transition_blender slerp = slerp_blender;
    const streamed cut = stream_hips(db, plan, blend_method::none, false, {});
    const streamed at_once = stream_hips(db, plan, blend_method::slerp, false, {});
    const streamed late = stream_hips(db, plan, blend_method::slerp, true, slerp);
    CHECK(late.waits > 0);
    const auto& cut_hips = cut.hips;
    const auto& slerp_hips = at_once.hips;
    const auto& slerp_gen = at_once.generated;
    const auto& async_hips = late.hips;
    REQUIRE(cut_hips.size() == plan.frame_count);
    REQUIRE(slerp_hips.size() == plan.frame_count);
    CHECK(async_hips == slerp_hips);
    std::size_t replaced = 0, copied = 0, differ = 0;
    for (std::size_t f = 0; f < cut_hips.size(); ++f) {
        if (slerp_gen[f]) ++replaced;
        else {
            ++copied;
            differ += (cut_hips[f] - slerp_hips[f]).norm() > 0;
        }
    }
    MESSAGE("slerp transitions: " << replaced << " frames generated, " << copied << " copied");
    CHECK(replaced > 0);
    CHECK(differ == 0);
}

TEST_CASE("motion stream: the network's transitions fill the same gaps, the same whether answered at once or late") {
    const default_story_plan& fx = default_story_plan::shared();
    const motion_database& db = fx.db;
    const story_plan& plan = fx.plan;
    // A random-weight network with the real state layout (tests/fixtures/nn, make_transition_fixture.py).
    pmt_transition net(nn::safetensors::load(test::fixture("nn/pmt_layout.safetensors")), db.skel);

    const transition_blender answer = pmt_blender(net);
    const streamed slerp = stream_hips(db, plan, blend_method::slerp, false, {});
    const streamed at_once = stream_hips(db, plan, blend_method::pmt, false, answer);
    const streamed late = stream_hips(db, plan, blend_method::pmt, true, answer);
    const auto& slerp_hips = slerp.hips;
    const auto& slerp_gen = slerp.generated;
    const auto& pmt_hips = at_once.hips;
    const auto& pmt_gen = at_once.generated;
    const auto& late_hips = late.hips;
    REQUIRE(pmt_hips.size() == plan.frame_count);
    CHECK(pmt_gen == slerp_gen);
    CHECK(late_hips == pmt_hips);
    std::size_t inside = 0, moved = 0, outside_differ = 0;
    for (std::size_t f = 0; f < pmt_hips.size(); ++f) {
        if (pmt_gen[f]) {
            ++inside;
            moved += (pmt_hips[f] - slerp_hips[f]).norm() > 1e-6;
        } else {
            outside_differ += (pmt_hips[f] - slerp_hips[f]).norm() > 0;
        }
    }
    CHECK(inside > 0);
    CHECK(moved > inside / 2);   // the network, not the placeholder
    CHECK(outside_differ == 0);
}
