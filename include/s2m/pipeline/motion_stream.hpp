// The motion of a story_plan, one frame at a time: auto-regressive motion matching along the
// timeline (retrieve/timeline_retrieval.hpp) with the chosen transitions. Memory is one pose, the
// matcher's indices of the current candidate set and one frame of global positions, however long
// the story: frames are handed out as they are made and nothing is kept.
//
//   s2m::motion_stream stream(db, plan, options);
//   while (!stream.done()) {
//       const s2m::stream_frame& f = stream.next();   // f.world_pose, f.positions (global, m), f.segment
//       ...
//   }
//   stream.finish_segment();   // the last segment, for the report
//
// Segments (the report's "segments") are runs of frames played from one clip without a jump, in one
// action; each names its clip, the clip frame it starts at and the clip's text similarity to the
// action. A segment begun by a jump says how the jump was hidden (inertial, or none for a cut).
//
// Transitions by a blender outside the matcher (blend_method::slerp, ::pmt): the matcher cuts, and a
// transition_queue (transition_queue.hpp) holds frames until each cut's transition is made. With a
// blender set (set_blender) next() answers them as they come; without one, try_next() returns
// nullptr while transitions wait: answer pending() with complete() (in batches, asynchronously, as
// the browser's onnxruntime-web does) and call it again. Generated frames form "transition" segments.
#pragma once

#include <s2m/blend/foot_lock.hpp>
#include <s2m/blend/pmt_transition.hpp>
#include <s2m/blend/slerp_transition.hpp>
#include <s2m/core/forward_kinematics.hpp>
#include <s2m/pipeline/story_plan.hpp>
#include <s2m/pipeline/transition_queue.hpp>
#include <s2m/retrieve/timeline_retrieval.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

namespace s2m {

/// A run of output frames [start_frame, end_frame) from one source.
struct motion_segment {
    std::size_t start_frame = 0, end_frame = 0;
    std::string_view source = "retrieved";   ///< retrieved | standing (an unmatched action) | transition
    std::size_t action = 0;
    std::uint32_t clip = 0;
    std::uint32_t clip_frame = 0;            ///< the clip's frame at start_frame
    float similarity = 0;                    ///< the clip's text similarity to the action
    bool moving = false;                     ///< on a move of the timeline (else in place)
    std::string_view transition = "none";    ///< how the jump into this segment was hidden
};

struct stream_frame {
    std::size_t index = 0;
    const pose<double>* world_pose = nullptr;      ///< world pose, local rotations, meters
    std::span<const vec3d> positions;              ///< global joint positions, meters
    retrieved_frame info;
    vec2d planned = vec2d::Zero();                 ///< the timeline's (x, z) at this frame
    /// Set on the frame that closes the previous segment (the segment just ended).
    std::optional<motion_segment> closed;
};

/// Answers one transition: the window in, `length` poses out (frame-major rotations, translations).
using transition_blender = std::function<void(const transition_window&, std::span<quatd>, std::span<vec3d>)>;

/// The weightless blender: slerp from the last context frame to the target (blend/slerp_transition.hpp).
inline void slerp_blender(const transition_window& w, std::span<quatd> rot, std::span<vec3d> trans) {
    const auto& r = *w.request;
    const std::size_t j = w.joints, before = (r.context - 1) * j, after = (r.context + r.length) * j;
    slerp_transition(std::span<const quatd>(w.rotations).subspan(before, j), std::span<const vec3d>(w.translations).subspan(before, j),
                     std::span<const quatd>(w.rotations).subspan(after, j), std::span<const vec3d>(w.translations).subspan(after, j),
                     r.length, rot, trans);
}

/// The network's blender (blend/pmt_transition.hpp), bound to `net` (which must outlive it). The
/// queue's context must be the network's (transition_options::context, 10 by default).
inline transition_blender pmt_blender(pmt_transition& net) {
    return [&net](const transition_window& w, std::span<quatd> rot, std::span<vec3d> trans) {
        if (w.request->context != net.context())
            throw error("pmt_blender", "the transition window has " + std::to_string(w.request->context) +
                                           " context frames, the network takes " + std::to_string(net.context()));
        net.generate(w.rotations, w.translations, w.request->length, rot, trans);
    };
}

class motion_stream {
public:
    motion_stream(const motion_database& db, const story_plan& plan, const pipeline_options& o = {},
                  transition_options to = {})
        : db_(&db), plan_(&plan), mm_(db, matcher_options(o)), player_(mm_, plan.timeline, plan.candidates),
          blend_(o.blend), queue_(db.joint_count(), to), pose_(db.joint_count()), out_pose_(db.joint_count()),
          global_rot_(db.joint_count()), positions_(db.joint_count()) {
        if (o.blend == blend_method::slerp) blender_ = slerp_blender;
        // The queue's frames get a foot locker of their own: a blender's transition moves the body
        // without knowing where the feet stand (the matcher's locker ran before the queue).
        if (external() && o.matching.foot_lock) transition_lock_.emplace(db.skel, foot_lock_legs::for_skeleton(db.skel));
    }

    std::size_t frame_count() const noexcept { return player_.frame_count(); }
    /// Frames handed out so far.
    std::size_t position() const noexcept { return out_; }
    bool done() const noexcept { return out_ >= player_.frame_count(); }
    double frame_time() const noexcept { return mm_.frame_time(); }
    blend_method blend() const noexcept { return blend_; }
    /// Transitions outside the matcher (slerp, pmt) go through the queue.
    bool external() const noexcept { return blend_ == blend_method::slerp || blend_ == blend_method::pmt; }

    /// Answers transitions in next(); slerp has one already, pmt needs the network's.
    void set_blender(transition_blender b) { blender_ = std::move(b); }
    std::vector<transition_request> pending() const { return queue_.pending(); }
    transition_window window(const transition_request& r) const { return queue_.window(r); }
    void complete(std::uint64_t id, std::span<const quatd> rot, std::span<const vec3d> trans) { queue_.complete(id, rot, trans); }

    /// The next frame, or nullptr while transitions wait for complete() (never with a blender set).
    const stream_frame* try_next() {
        if (done()) throw error("motion_stream", "next() after the last frame");
        if (!external()) return &emit_direct();
        for (;;) {
            if (queue_.ready()) return &emit_queued();
            const auto waiting = queue_.pending();
            if (!waiting.empty() && blender_) {
                answer(waiting);
                continue;
            }
            if (!player_.done() && queue_.can_push()) {
                const retrieved_frame info = player_.next(pose_);
                queue_.push(pose_view<double>(pose_), info);
                if (player_.done()) queue_.finish();
                continue;
            }
            if (!waiting.empty()) return nullptr;   // the caller answers
            throw error("motion_stream", "no frame can be made (internal)");
        }
    }
    /// The next frame; with external transitions a blender must be set (else use try_next()).
    const stream_frame& next() {
        const stream_frame* f = try_next();
        if (!f) throw error("motion_stream", "transitions wait for answers: set_blender() or use try_next()");
        return *f;
    }

    /// The segment still open (after the last frame: the last segment).
    motion_segment finish_segment() const {
        motion_segment s = open_;
        s.end_frame = out_;
        return s;
    }

private:
    const motion_database* db_;
    const story_plan* plan_;
    motion_matcher mm_;
    timeline_player player_;
    blend_method blend_;
    transition_queue queue_;
    transition_blender blender_;
    pose<double> pose_, out_pose_;
    std::optional<foot_locker> transition_lock_;
    std::vector<quatd> global_rot_;
    std::vector<vec3d> positions_;
    std::vector<quatd> gen_rot_;
    std::vector<vec3d> gen_trans_;
    stream_frame frame_;
    motion_segment open_;
    std::size_t out_ = 0;
    std::uint64_t open_request_ = 0;

    static matching_options matcher_options(const pipeline_options& o) {
        matching_options m = o.matching;
        m.seed = o.seed;
        m.inertialize = o.blend == blend_method::inertial;
        return m;
    }

    void answer(const std::vector<transition_request>& waiting) {
        for (const auto& r : waiting) {
            const transition_window w = queue_.window(r);
            gen_rot_.resize(r.length * db_->joint_count());
            gen_trans_.resize(r.length * db_->joint_count());
            blender_(w, gen_rot_, gen_trans_);
            queue_.complete(r.id, gen_rot_, gen_trans_);
        }
    }

    const stream_frame& emit_direct() {
        const retrieved_frame info = player_.next(pose_);
        return emit(pose_, info, false, 0);
    }
    const stream_frame& emit_queued() {
        const queued_frame q = queue_.front_info();
        const auto p = queue_.front_pose();
        std::copy(p.rotations.begin(), p.rotations.end(), out_pose_.rotations.begin());
        std::copy(p.translations.begin(), p.translations.end(), out_pose_.translations.begin());
        queue_.pop();
        // Toes under the floor height hold where they landed (the locker's height rule: no contact bits).
        if (transition_lock_) transition_lock_->apply(out_pose_, {false, false}, mm_.frame_time());
        return emit(out_pose_, q.info, q.generated, q.request);
    }

    const stream_frame& emit(const pose<double>& p, const retrieved_frame& info, bool generated, std::uint64_t request) {
        const std::size_t f = out_++;
        forward_kinematics(db_->skel, pose_view<double>(p), std::span<quatd>(global_rot_), std::span<vec3d>(positions_));
        frame_.index = f;
        frame_.world_pose = &p;
        frame_.positions = positions_;
        frame_.info = info;
        const auto s = plan_->timeline.at(double(f) * mm_.frame_time());
        frame_.planned = vec2d(s.position.x, s.position.z);
        frame_.closed.reset();
        const auto& c = plan_->candidates[std::min(info.action, plan_->candidates.size() - 1)];
        const bool standing = !info.moving && !c.matched;
        const std::string_view source = generated ? "transition" : standing ? "standing" : "retrieved";
        const bool starts = f == 0 || source != open_.source || (generated && request != open_request_) ||
                            (!generated && (info.match.jumped || info.match.clip != open_.clip || open_.source == std::string_view("transition"))) ||
                            info.action != open_.action;
        if (starts) {
            if (f > 0) {
                open_.end_frame = f;
                frame_.closed = open_;
            }
            open_ = motion_segment{};
            open_.start_frame = f;
            open_.source = source;
            open_.action = info.action;
            open_.clip = info.match.clip;
            open_.clip_frame = info.match.clip_frame;
            open_.similarity = c.similarity_of(info.match.clip);
            open_.moving = info.moving;
            open_.transition = generated ? to_string(blend_)
                                         : f > 0 && info.match.jumped ? (blend_ == blend_method::inertial ? "inertial" : "none") : "none";
            open_request_ = request;
        }
        return frame_;
    }
};

}  // namespace s2m
