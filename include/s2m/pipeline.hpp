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
#include <cmath>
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

/// Plays a plan into a sink step by step; one motion_stream, the quality measured on the way.
/// step(sink) hands frames to the sink until the motion is done (true) or, with pmt and no
/// blender, transitions wait (false): answer stream().pending() with stream().complete() (later,
/// asynchronously: onnxruntime-web in the browser) and step again. The frames, segments and result
/// are those generate_motion() gives with the same answers.
class motion_generation {
public:
    motion_generation(const motion_database& db, const story_plan& plan, const pipeline_options& o,
                      const arrival_options& ao = {}, const transition_blender& blender = {})
        : stream_(db, plan, o), quality_(quality_joints::for_skeleton(db.skel), stream_.frame_time()), ao_(ao),
          hips_(quality_joints::for_skeleton(db.skel).hips) {
        if (blender) stream_.set_blender(blender);
        // Arrival windows, in timeline order (arrivals only grow, so one cursor walks them).
        for (const auto& a : plan.timeline.actions()) {
            if (!a.target) continue;
            const auto f0 = std::size_t(std::llround(a.t_arrive / stream_.frame_time()));
            const auto f1 = std::size_t(std::llround((a.t_arrive + ao.window) / stream_.frame_time()));
            windows_.push_back({f0, f1, vec2d(a.target->x, a.target->z)});
            r_.arrivals.push_back({a.index, f0, std::numeric_limits<double>::infinity(), false});
        }
    }

    motion_stream& stream() noexcept { return stream_; }
    /// Every frame and the last segment went to the sink.
    bool done() const noexcept { return finished_; }

    /// Frames to the sink until done (true) or transitions wait for answers (false).
    template <motion_sink Sink> bool step(Sink& sink, const progress_callback& progress = {}, std::size_t progress_every = 30) {
        using clock = std::chrono::steady_clock;
        if (finished_) return true;
        const auto t0 = clock::now();
        double sink_s = 0;
        bool waiting = false;
        while (!stream_.done()) {
            const stream_frame* fp = stream_.try_next();
            if (!fp) {
                waiting = true;
                break;
            }
            const stream_frame& f = *fp;
            quality_.add(f.positions, &f.planned);
            while (first_open_ < windows_.size() && windows_[first_open_].last < f.index) ++first_open_;
            for (std::size_t w = first_open_; w < windows_.size() && windows_[w].first <= f.index; ++w) {
                if (f.index > windows_[w].last) continue;
                const vec3d& h = f.positions[hips_];
                const double d = std::hypot(h.x() - windows_[w].target.x(), h.z() - windows_[w].target.y());
                if (d < r_.arrivals[w].distance) r_.arrivals[w].distance = d, r_.arrivals[w].frame = f.index;
            }
            const auto s0 = clock::now();
            if (f.closed) sink.segment(*f.closed);
            sink.frame(f);
            sink_s += std::chrono::duration<double>(clock::now() - s0).count();
            if (progress && (f.index + 1) % progress_every == 0) progress(f.index + 1, stream_.frame_count());
        }
        if (!waiting) {
            if (stream_.frame_count() > 0) {
                const auto s0 = clock::now();
                sink.segment(stream_.finish_segment());
                sink_s += std::chrono::duration<double>(clock::now() - s0).count();
            }
            if (progress) progress(stream_.frame_count(), stream_.frame_count());
            finished_ = true;
        }
        const double total = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
        r_.sink_ms += sink_s * 1e3;
        r_.retrieval_ms += total - sink_s * 1e3;
        return finished_;
    }

    /// The result, once done(): retrieval_ms and sink_ms are the time spent in step() (not the
    /// time an outside network took between steps).
    generation_result result() const {
        if (!finished_) throw error("motion_generation", "result() before the last frame");
        generation_result r = r_;
        r.quality = quality_.result();
        for (auto& a : r.arrivals) a.reached = a.distance <= ao_.tolerance;
        r.frame_count = stream_.frame_count();
        return r;
    }

private:
    struct window { std::size_t first, last; vec2d target; };
    motion_stream stream_;
    quality_accumulator quality_;
    arrival_options ao_;
    std::size_t hips_;
    std::vector<window> windows_;
    std::size_t first_open_ = 0;
    generation_result r_;
    bool finished_ = false;
};

/// Plays a plan into a sink; one motion_stream, the quality measured on the way. With pmt a
/// blender must be given (else motion_generation answers the transitions stepwise).
template <motion_sink Sink>
generation_result generate_motion(const motion_database& db, const story_plan& plan, const pipeline_options& o,
                                  Sink& sink, const progress_callback& progress = {}, std::size_t progress_every = 30,
                                  const arrival_options& ao = {}, const transition_blender& blender = {}) {
    motion_generation g(db, plan, o, ao, blender);
    if (!g.step(sink, progress, progress_every))
        throw error("motion_stream", "transitions wait for answers: set_blender() or use try_next()");
    return g.result();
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
