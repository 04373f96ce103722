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
#pragma once

#include <s2m/core/forward_kinematics.hpp>
#include <s2m/pipeline/story_plan.hpp>
#include <s2m/retrieve/timeline_retrieval.hpp>

#include <cstdint>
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

class motion_stream {
public:
    motion_stream(const motion_database& db, const story_plan& plan, const pipeline_options& o = {})
        : db_(&db), plan_(&plan), mm_(db, matcher_options(o)), player_(mm_, plan.timeline, plan.candidates),
          blend_(o.blend), pose_(db.joint_count()), global_rot_(db.joint_count()), positions_(db.joint_count()) {
        if (o.blend == blend_method::pmt)
            throw error("motion_stream", "the pmt blender is not available yet: use inertial or none");
    }

    std::size_t frame_count() const noexcept { return player_.frame_count(); }
    std::size_t position() const noexcept { return player_.position(); }
    bool done() const noexcept { return player_.done(); }
    double frame_time() const noexcept { return mm_.frame_time(); }
    blend_method blend() const noexcept { return blend_; }

    /// The next frame; the reference stays valid until the next call.
    const stream_frame& next() {
        const std::size_t f = player_.position();
        const retrieved_frame info = player_.next(pose_);
        forward_kinematics(db_->skel, pose_view<double>(pose_), std::span<quatd>(global_rot_), std::span<vec3d>(positions_));
        frame_.index = f;
        frame_.world_pose = &pose_;
        frame_.positions = positions_;
        frame_.info = info;
        const auto s = plan_->timeline.at(double(f) * mm_.frame_time());
        frame_.planned = vec2d(s.position.x, s.position.z);
        frame_.closed.reset();
        const auto& c = plan_->candidates[std::min(info.action, plan_->candidates.size() - 1)];
        const bool standing = !info.moving && !c.matched;
        const bool starts = f == 0 || info.match.jumped || info.match.clip != open_.clip || info.action != open_.action ||
                            standing != (open_.source == std::string_view("standing"));
        if (starts) {
            if (f > 0) {
                open_.end_frame = f;
                frame_.closed = open_;
            }
            open_ = motion_segment{};
            open_.start_frame = f;
            open_.source = standing ? "standing" : "retrieved";
            open_.action = info.action;
            open_.clip = info.match.clip;
            open_.clip_frame = info.match.clip_frame;
            open_.similarity = c.similarity_of(info.match.clip);
            open_.moving = info.moving;
            open_.transition = f > 0 && info.match.jumped ? (blend_ == blend_method::none ? "none" : "inertial") : "none";
        }
        return frame_;
    }

    /// The segment still open (after the last frame: the last segment).
    motion_segment finish_segment() const {
        motion_segment s = open_;
        s.end_frame = player_.position();
        return s;
    }

private:
    const motion_database* db_;
    const story_plan* plan_;
    motion_matcher mm_;
    timeline_player player_;
    blend_method blend_;
    pose<double> pose_;
    std::vector<quatd> global_rot_;
    std::vector<vec3d> positions_;
    stream_frame frame_;
    motion_segment open_;

    static matching_options matcher_options(const pipeline_options& o) {
        matching_options m = o.matching;
        m.seed = o.seed;
        m.inertialize = o.blend != blend_method::none;
        return m;
    }
};

}  // namespace s2m
