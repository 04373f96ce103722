// The whole of story-to-motion as one composition of replaceable stages (../shared/design.md):
//
//   story --scheduler--> schedule --plan + path finder--> timeline S(t) --text matcher--> candidates
//         --motion matching + blending--> frames --sinks--> BVH / GLB / report, streamed
//
// Any scheduler that satisfies schedule::story_scheduler (the rule-based one, the LLM one, a
// user's) and any clip_scorer (the text matcher over the lexical or a BERT encoder) plug in;
// everything before the first frame is planned up front (pipeline/story_plan.hpp, O(actions)),
// the motion streams (pipeline/motion_stream.hpp): frames go to the sink as they are made, and
// memory stays bounded however long the story, apart from what the sink keeps.
//
//   s2m::story_pipeline pipe(db, lexicon, scheduler, text_matcher);
//   s2m::story_plan plan = pipe.plan_story(story, scene, options);
//   s2m::generation_result r = pipe.generate(plan, options, sink);  // sink.frame(f), sink.segment(s)
#pragma once

#include <s2m/metrics/quality.hpp>
#include <s2m/pipeline/motion_stream.hpp>
#include <s2m/pipeline/report_writer.hpp>
#include <s2m/pipeline/story_plan.hpp>
#include <s2m/schedule/scheduler.hpp>

#include <chrono>
#include <concepts>
#include <functional>
#include <limits>
#include <vector>

namespace s2m {

/// Where frames go: `frame(f)` for every frame in order, `segment(s)` for every segment as it
/// closes (the last one after the last frame).
template <class S>
concept motion_sink = requires(S& s, const stream_frame& f, const motion_segment& seg) {
    s.frame(f);
    s.segment(seg);
};

/// Did the character get to an action's place: the least distance of the Hips' ground projection to
/// its target from the planned arrival until `arrival_window` seconds later.
struct arrival {
    std::size_t action = 0;
    std::size_t frame = 0;        ///< the frame of the least distance
    double distance = 0;          ///< m
    bool reached = false;         ///< distance <= arrival_tolerance
};

struct arrival_options {
    double window = 2.0;          ///< seconds after the planned arrival
    double tolerance = 1.0;       ///< m: within it the place counts as reached
};

struct generation_result {
    motion_quality quality;       ///< the spec's measures against the planned trajectory
    std::vector<arrival> arrivals;   ///< one per action with a target, in timeline order
    std::size_t frame_count = 0;
    double retrieval_ms = 0;      ///< making the frames (matching, inertialisation, FK)
    double sink_ms = 0;           ///< the sink's share (formatting and writing)
};

/// Progress: frames made so far and the total; called every `progress_every` frames and at the end.
using progress_callback = std::function<void(std::size_t done, std::size_t total)>;

/// Plays a plan into a sink; one motion_stream, the quality measured on the way.
template <motion_sink Sink>
generation_result generate_motion(const motion_database& db, const story_plan& plan, const pipeline_options& o,
                                  Sink& sink, const progress_callback& progress = {}, std::size_t progress_every = 30,
                                  const arrival_options& ao = {}, const transition_blender& blender = {}) {
    using clock = std::chrono::steady_clock;
    generation_result r;
    motion_stream stream(db, plan, o);
    if (blender) stream.set_blender(blender);
    quality_accumulator quality(quality_joints::for_skeleton(db.skel), stream.frame_time());
    // Arrival windows, in timeline order (arrivals only grow, so one cursor walks them).
    struct window { std::size_t first, last; vec2d target; };
    std::vector<window> windows;
    for (const auto& a : plan.timeline.actions()) {
        if (!a.target) continue;
        const auto f0 = std::size_t(std::llround(a.t_arrive / stream.frame_time()));
        const auto f1 = std::size_t(std::llround((a.t_arrive + ao.window) / stream.frame_time()));
        windows.push_back({f0, f1, vec2d(a.target->x, a.target->z)});
        r.arrivals.push_back({a.index, f0, std::numeric_limits<double>::infinity(), false});
    }
    const std::size_t hips = quality_joints::for_skeleton(db.skel).hips;
    std::size_t first_open = 0;
    double sink_s = 0;
    const auto t0 = clock::now();
    while (!stream.done()) {
        const stream_frame& f = stream.next();
        quality.add(f.positions, &f.planned);
        while (first_open < windows.size() && windows[first_open].last < f.index) ++first_open;
        for (std::size_t w = first_open; w < windows.size() && windows[w].first <= f.index; ++w) {
            if (f.index > windows[w].last) continue;
            const vec3d& h = f.positions[hips];
            const double d = std::hypot(h.x() - windows[w].target.x(), h.z() - windows[w].target.y());
            if (d < r.arrivals[w].distance) r.arrivals[w].distance = d, r.arrivals[w].frame = f.index;
        }
        const auto s0 = clock::now();
        if (f.closed) sink.segment(*f.closed);
        sink.frame(f);
        sink_s += std::chrono::duration<double>(clock::now() - s0).count();
        if (progress && (f.index + 1) % progress_every == 0) progress(f.index + 1, stream.frame_count());
    }
    if (stream.frame_count() > 0) {
        const auto s0 = clock::now();
        sink.segment(stream.finish_segment());
        sink_s += std::chrono::duration<double>(clock::now() - s0).count();
    }
    if (progress) progress(stream.frame_count(), stream.frame_count());
    const double total = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    r.quality = quality.result();
    for (auto& a : r.arrivals) a.reached = a.distance <= ao.tolerance;
    r.frame_count = stream.frame_count();
    r.sink_ms = sink_s * 1e3;
    r.retrieval_ms = total - r.sink_ms;
    return r;
}

/// The stages bound together: a database (with what planning derives from it), a scheduler and a
/// text matcher. Each is borrowed: they must outlive the pipeline.
template <class Scheduler, clip_scorer Matcher>
    requires schedule::story_scheduler<Scheduler>
class story_pipeline {
public:
    story_pipeline(const motion_database& db, const lexicon& lex, const Scheduler& scheduler, const Matcher& matcher)
        : db_(&db), planner_(db, lex), scheduler_(&scheduler), matcher_(&matcher) {}

    const motion_database& database() const noexcept { return *db_; }
    const story_planner& planner() const noexcept { return planner_; }

    story_plan plan_story(std::string_view story, const scene& sc, const pipeline_options& o = {}) const {
        return planner_.plan_story(story, sc, *scheduler_, *matcher_, o);
    }
    story_plan plan_schedule(action_schedule s, const scene& sc, const pipeline_options& o = {},
                             std::string_view file = "schedule") const {
        return planner_.plan(std::move(s), sc, *matcher_, o, file);
    }
    template <motion_sink Sink>
    generation_result generate(const story_plan& plan, const pipeline_options& o, Sink& sink,
                               const progress_callback& progress = {}, const transition_blender& blender = {}) const {
        return generate_motion(*db_, plan, o, sink, progress, 30, arrival_options{}, blender);
    }

private:
    const motion_database* db_;
    story_planner planner_;
    const Scheduler* scheduler_;
    const Matcher* matcher_;
};

}  // namespace s2m
