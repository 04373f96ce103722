// The report (../shared/spec/interfaces.md, "Report"), written as the motion streams: the header
// and actions first, each segment when it closes, then the planned trajectory (one [x, z] per frame,
// computed again from the timeline rather than kept), the quality measures, timings and warnings.
// Memory stays constant however long the story; the JSON is the same as one written at once.
//
//   s2m::report_writer r(out, db, plan, seed, blend);   // writes up to "segments": [
//   r.segment(s);                                       // per closed segment
//   r.finish(quality, timing, extra_warnings);          // the rest
#pragma once

#include <s2m/metrics/quality.hpp>
#include <s2m/pipeline/motion_stream.hpp>
#include <s2m/pipeline/story_plan.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

namespace s2m {

/// Milliseconds per stage of one generation (the report's timing_ms).
struct generation_timing {
    double schedule = 0, path = 0, retrieval = 0, blend = 0, write = 0, total = 0;
};

class report_writer {
public:
    report_writer(std::ostream& out, const motion_database& db, const story_plan& plan, std::uint64_t seed,
                  blend_method blend)
        : out_(&out), db_(&db), plan_(&plan) {
        using json = nlohmann::ordered_json;
        const double fps = 1.0 / plan.frame_time;
        *out_ << "{\"fps\":" << json(std::round(fps * 1e4) / 1e4).dump() << ",\"frame_count\":" << plan.frame_count
              << ",\"seed\":" << seed << ",\"blend\":" << json(std::string(to_string(blend))).dump() << ",\"actions\":[";
        const double ft = plan.frame_time;
        for (std::size_t i = 0; i < plan.timeline.actions().size(); ++i) {
            const auto& a = plan.timeline.actions()[i];
            const auto& p = plan.planned.actions[a.index];
            const auto& c = plan.candidates[a.index];
            json e;
            e["index"] = a.index;
            e["text"] = p.text;
            e["location"] = p.location.empty() ? json() : json(p.location);
            e["target"] = a.target ? json::array({r4(a.target->x), r4(a.target->z)}) : json();
            e["locomotion"] = a.locomotion;
            e["start_frame"] = frame_at(a.t_begin, ft);
            e["arrive_frame"] = frame_at(a.t_arrive, ft);
            // [start, end): the last action also holds the final frame.
            const bool last = i + 1 == plan.timeline.actions().size();
            e["end_frame"] = last ? plan.frame_count : std::min(frame_at(a.t_end, ft), plan.frame_count);
            e["reached"] = a.reached;
            e["matched"] = c.matched;
            e["similarity"] = r4(c.similarity);
            *out_ << (i ? "," : "") << e.dump();
        }
        *out_ << "],\"segments\":[";
    }

    void segment(const motion_segment& s) {
        using json = nlohmann::ordered_json;
        const auto& c = db_->clips[s.clip];
        json e;
        e["start_frame"] = s.start_frame;
        e["end_frame"] = s.end_frame;
        e["source"] = std::string(s.source);
        e["action"] = s.action;
        e["clip"] = c.name;
        e["content"] = c.labels.content;
        e["style"] = c.labels.style;
        e["clip_frame"] = s.clip_frame;
        e["similarity"] = r4(s.similarity);
        e["moving"] = s.moving;
        e["transition"] = std::string(s.transition);
        if (s.source == std::string_view("transition")) e["method"] = std::string(s.transition);
        *out_ << (segments_++ ? "," : "") << e.dump();
    }

    /// `arrivals`: pipeline.hpp's per-place result as {action, frame, distance, reached} objects.
    void finish(const motion_quality& q, const generation_timing& t, const nlohmann::ordered_json& arrivals = nlohmann::ordered_json::array(),
                const std::vector<std::string>& more_warnings = {}) {
        using json = nlohmann::ordered_json;
        *out_ << "],\"planned_trajectory\":[";
        std::string line;
        for (std::size_t f = 0; f < plan_->frame_count; ++f) {
            const auto s = plan_->timeline.at(double(f) * plan_->frame_time);
            line.clear();
            if (f) line += ',';
            line += '[';
            line += json(r4(s.position.x)).dump();
            line += ',';
            line += json(r4(s.position.z)).dump();
            line += ']';
            *out_ << line;
        }
        json tail;
        tail["quality"] = {{"trajectory_error", r4(q.trajectory_error)}, {"physics_error", r4(q.physics_error)},
                           {"foot_skating", r4(q.foot_skating)}, {"joint_jump", r4(q.joint_jump)},
                           {"joint_jump_frame", q.joint_jump_frame}, {"joint_jump_joint", db_->skel.names[q.joint_jump_joint]}};
        tail["arrivals"] = arrivals;
        tail["timing_ms"] = {{"schedule", r4(t.schedule)}, {"path", r4(t.path)}, {"retrieval", r4(t.retrieval)},
                             {"blend", r4(t.blend)}, {"write", r4(t.write)}, {"total", r4(t.total)}};
        std::vector<std::string> w = plan_->warnings;
        w.insert(w.end(), more_warnings.begin(), more_warnings.end());
        tail["warnings"] = w;
        const std::string rest = tail.dump();   // {"quality":...}: its members continue this object
        *out_ << "]," << std::string_view(rest).substr(1) << "\n";
    }

private:
    std::ostream* out_;
    const motion_database* db_;
    const story_plan* plan_;
    std::size_t segments_ = 0;

    static double r4(double v) { return std::round(v * 1e4) / 1e4; }
    static std::size_t frame_at(double t, double ft) { return std::size_t(std::llround(t / ft)); }
};

}  // namespace s2m
