// The pipeline as a composition: the streamed motion is exactly retrieval along the timeline, the
// streamed report is valid JSON whose segments tile every frame, the streamed quality equals the
// measures of the whole motion, and every place of the default story is reached in order.
#include <s2m/core/forward_kinematics.hpp>
#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/pipeline.hpp>
#include <s2m/schedule/default_story.hpp>
#include <s2m/schedule/rule_scheduler.hpp>
#include <s2m/text/lexical_encoder.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <sstream>

using namespace s2m;

namespace {
struct fixture {
    motion_database db = load_database_file(test::repo_data("default.s2mdb"));
    lexicon lex = lexicon::load(test::repo_data("lexicon.s2mlex"));
    std::vector<std::string> vocabulary = [] {
        std::vector<std::string> v;
        for (const auto& [content, meaning] : bandai::content_meanings) v.emplace_back(meaning);
        return v;
    }();
    schedule::rule_scheduler rules{lex, vocabulary};
    lexical_encoder enc{lex};
    text_matcher<lexical_encoder> match{enc, db};
};
fixture& shared() {
    static fixture f;
    return f;
}

/// Keeps everything: the frames' poses, infos and the segments.
struct keeping_sink {
    clip motion;
    std::vector<retrieved_frame> infos;
    std::vector<motion_segment> segments;
    void frame(const stream_frame& f) {
        motion.append(pose_view<double>(*f.world_pose));
        infos.push_back(f.info);
    }
    void segment(const motion_segment& s) { segments.push_back(s); }
};
}  // namespace

TEST_CASE("pipeline: the default story streams the same motion as retrieval along its timeline") {
    auto& fx = shared();
    const story_pipeline pipe(fx.db, fx.lex, fx.rules, fx.match);
    pipeline_options o;
    o.seed = 3;
    const story_plan plan = pipe.plan_story(schedule::default_story, default_scene(), o);
    REQUIRE(plan.schedule.actions.size() == 8);
    REQUIRE(plan.frame_count == std::size_t(std::llround(plan.timeline.duration() * 30)) + 1);

    keeping_sink sink;
    sink.motion.joint_count = fx.db.joint_count();
    sink.motion.frame_time = plan.frame_time;
    std::size_t last_progress = 0;
    const auto r = pipe.generate(plan, o, sink, [&](std::size_t done, std::size_t total) {
        CHECK(done >= last_progress);
        CHECK(total == plan.frame_count);
        last_progress = done;
    });
    CHECK(last_progress == plan.frame_count);
    REQUIRE(sink.motion.frame_count() == plan.frame_count);

    // The same frames as the retrieval stage alone, with the same matcher options.
    matching_options mo;
    mo.seed = 3;
    motion_matcher mm(fx.db, mo);
    std::size_t f = 0, differ = 0;
    retrieve_timeline(mm, plan.timeline, plan.candidates, [&](const pose<double>& p, const retrieved_frame& info) {
        for (std::size_t j = 0; j < p.rotations.size(); ++j)
            differ += (p.translations[j] - sink.motion.translations[f * fx.db.joint_count() + j]).norm() > 1e-12;
        differ += info.match.clip != sink.infos[f].match.clip;
        ++f;
    });
    CHECK(f == plan.frame_count);
    CHECK(differ == 0);

    // Segments tile the frames, each from one clip.
    REQUIRE(!sink.segments.empty());
    CHECK(sink.segments.front().start_frame == 0);
    CHECK(sink.segments.back().end_frame == plan.frame_count);
    for (std::size_t i = 0; i + 1 < sink.segments.size(); ++i) CHECK(sink.segments[i].end_frame == sink.segments[i + 1].start_frame);
    for (const auto& s : sink.segments)
        for (std::size_t k = s.start_frame; k < s.end_frame; ++k) REQUIRE(sink.infos[k].match.clip == s.clip);
    // "eat" has no motion: its in-place frames stand.
    std::size_t standing = 0;
    for (const auto& s : sink.segments) standing += s.source == std::string_view("standing") ? s.end_frame - s.start_frame : 0;
    CHECK(standing > 30);

    // The streamed quality is that of the whole motion.
    const auto pos = global_positions(fx.db.skel, sink.motion);
    std::vector<vec2d> want(plan.frame_count);
    for (std::size_t k = 0; k < want.size(); ++k) {
        const auto s = plan.timeline.at(double(k) * plan.frame_time);
        want[k] = {s.position.x, s.position.z};
    }
    const auto q = measure_quality<double>(pos, fx.db.joint_count(), plan.frame_time, quality_joints::for_skeleton(fx.db.skel), want);
    CHECK(r.quality.trajectory_error == doctest::Approx(q.trajectory_error).epsilon(1e-9));
    CHECK(r.quality.foot_skating == doctest::Approx(q.foot_skating).epsilon(1e-9));
    CHECK(r.quality.joint_jump == doctest::Approx(q.joint_jump).epsilon(1e-9));
    CHECK(r.quality.physics_error == doctest::Approx(q.physics_error).epsilon(1e-9));

    // Every place is reached, in order.
    REQUIRE(r.arrivals.size() >= 4);
    for (std::size_t i = 0; i < r.arrivals.size(); ++i) {
        CAPTURE(r.arrivals[i].action);
        CHECK(r.arrivals[i].reached);
        if (i) CHECK(r.arrivals[i].frame >= r.arrivals[i - 1].frame);   // two actions at one place share it
    }
}

TEST_CASE("pipeline: the streamed report is complete JSON") {
    auto& fx = shared();
    const story_pipeline pipe(fx.db, fx.lex, fx.rules, fx.match);
    const pipeline_options o;
    const auto plan = pipe.plan_schedule(
        parse_schedule(R"({"actions": [{"text": "walk", "location": "fountain"}, {"text": "wave"}, {"text": "eat a sandwich"}]})"),
        default_scene(), o);
    std::ostringstream text;
    struct report_sink {
        report_writer* w;
        void frame(const stream_frame&) {}
        void segment(const motion_segment& s) { w->segment(s); }
    };
    report_writer writer(text, fx.db, plan, o.seed, o.blend);
    report_sink sink{&writer};
    const auto r = pipe.generate(plan, o, sink);
    writer.finish(r.quality, generation_timing{});
    const auto j = nlohmann::json::parse(text.str());
    const std::size_t n = j.at("frame_count");
    CHECK(n == plan.frame_count);
    CHECK(j.at("planned_trajectory").size() == n);
    CHECK(j.at("actions").size() == 3);
    CHECK(j.at("actions").back().at("end_frame") == n);
    const auto& seg = j.at("segments");
    REQUIRE(!seg.empty());
    CHECK(seg.front().at("start_frame") == 0);
    CHECK(seg.back().at("end_frame") == n);
    for (std::size_t i = 0; i + 1 < seg.size(); ++i) CHECK(seg[i].at("end_frame") == seg[i + 1].at("start_frame"));
    // The unmatched text is a warning, never silent.
    bool warned = false;
    for (const auto& w : j.at("warnings")) warned |= w.get<std::string>().find("eat a sandwich") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("pipeline: an empty schedule makes no frames, pmt without a blender is an error") {
    auto& fx = shared();
    const story_pipeline pipe(fx.db, fx.lex, fx.rules, fx.match);
    const auto plan = pipe.plan_schedule(action_schedule{}, default_scene());
    CHECK(plan.frame_count == 0);
    keeping_sink sink;
    const auto r = pipe.generate(plan, pipeline_options{}, sink);
    CHECK(r.frame_count == 0);
    CHECK(sink.segments.empty());
    pipeline_options pmt;
    pmt.blend = blend_method::pmt;
    const auto walk = pipe.plan_schedule(parse_schedule(R"({"actions": [{"text": "walk", "location": "lake"}, {"text": "bow"}]})"),
                                         default_scene(), pmt);
    motion_stream s(fx.db, walk, pmt);
    CHECK_THROWS_AS(([&] { while (!s.done()) s.next(); })(), s2m::error);
}

TEST_CASE("pipeline: motion_generation answered stepwise gives what generate_motion gives with the blender") {
    auto& fx = shared();
    const story_pipeline pipe(fx.db, fx.lex, fx.rules, fx.match);
    pipeline_options o;
    o.blend = blend_method::pmt;
    const auto plan = pipe.plan_schedule(
        parse_schedule(R"({"actions": [{"text": "walk", "location": "lake"}, {"text": "bow"}, {"text": "run", "location": "fountain"}]})"),
        default_scene(), o);
    // A random-weight network with the real state layout (tests/fixtures/nn, make_transition_fixture.py).
    pmt_transition net(nn::safetensors::load(test::fixture("nn/pmt_layout.safetensors")), fx.db.skel);
    keeping_sink at_once;
    const auto r = generate_motion(fx.db, plan, o, at_once, {}, 30, arrival_options{}, pmt_blender(net));

    keeping_sink stepwise;
    motion_generation g(fx.db, plan, o);
    std::size_t waits = 0, answered = 0;
    while (!g.step(stepwise)) {
        ++waits;
        const auto waiting = g.stream().pending();
        REQUIRE(!waiting.empty());
        for (const auto& q : waiting) {   // prepare -> the network elsewhere -> finish, as the browser does
            const auto w = g.stream().window(q);
            std::vector<quatd> rot(q.length * fx.db.joint_count());
            std::vector<vec3d> tr(q.length * fx.db.joint_count());
            const auto x = net.prepare(w.rotations, w.translations, q.length, rot, tr);
            const std::size_t tokens = q.window_frames(), width = net.layout().state_width;
            std::vector<float> y(tokens * width);
            net.network().forward(x, tokens, y);
            net.finish(y, q.length, rot, tr);
            g.stream().complete(q.id, rot, tr);
            ++answered;
        }
    }
    CHECK(g.done());
    CHECK(waits > 0);
    CHECK(answered > 0);
    CHECK_THROWS_AS(motion_generation(fx.db, plan, o).result(), s2m::error);
    const auto s = g.result();
    REQUIRE(stepwise.motion.frame_count() == at_once.motion.frame_count());
    CHECK(stepwise.motion.rotations == at_once.motion.rotations);
    CHECK(stepwise.motion.translations == at_once.motion.translations);
    REQUIRE(stepwise.segments.size() == at_once.segments.size());
    std::size_t transitions = 0;
    for (std::size_t i = 0; i < stepwise.segments.size(); ++i) {
        CHECK(stepwise.segments[i].start_frame == at_once.segments[i].start_frame);
        CHECK(stepwise.segments[i].source == at_once.segments[i].source);
        transitions += stepwise.segments[i].source == std::string_view("transition");
    }
    CHECK(transitions == answered);
    CHECK(s.frame_count == r.frame_count);
    CHECK(s.quality.trajectory_error == r.quality.trajectory_error);
    CHECK(s.quality.joint_jump == r.quality.joint_jump);
    REQUIRE(s.arrivals.size() == r.arrivals.size());
    for (std::size_t i = 0; i < s.arrivals.size(); ++i) {
        CHECK(s.arrivals[i].distance == r.arrivals[i].distance);
        CHECK(s.arrivals[i].reached == r.arrivals[i].reached);
    }
}
