// Auto-regressive motion matching (the paper's section 3.2, after Clavet 2016 and Holden et al. 2020):
// the character plays a database clip frame by frame; every few frames the current pose's features
// and the desired future trajectory form a query, the nearest candidate frames are found with the
// match/ indices (a box tree for large candidate sets, a SIMD scan for small ones), and when one beats carrying on, the character jumps there (one of the top-K2, drawn
// with the seed) and inertialisation hides the jump.
//
//   s2m::motion_matcher mm(db);
//   mm.set_candidates(clips);                        // the retrieval's candidate clips (indexed once)
//   mm.start(frame, s2m::character_frame<double>{}); // a database frame, placed in the world
//   for (...) mm.advance(target, pose);              // target(t) -> {position, facing}; pose: world, local
//
// Where the character goes: root motion is the played clip's own (the change of its character frame,
// applied to the output's), so feet stay planted. Two things pull it toward the target:
//  1. Dynamic target trajectory. The query's future positions are the target's, but the error between
//     where the character is and where it should be now is removed gradually over `correction_seconds`
//     (a future point at time tau is shifted by the error times 1 - tau / correction_seconds, clamped),
//     so one search never asks for an impossible jump and errors do not accumulate.
//  2. Root correction, bounded by the foot-skating limit. Each frame the root moves toward the target
//     by a share of the error (`correction_rate`), at most `max_correction_contact` m/s while a foot or
//     toe touches the floor (contact bits of the database), else `max_correction_free`. The spec counts
//     a foot as sliding when it moves more than 2.5 cm per 1/30 s while low; 0.4 m/s is 1.3 cm per
//     frame, and the foot locker (blend/foot_lock.hpp) keeps planted toes where they landed while
//     the body is corrected, so the correction bends the legs instead of sliding the feet. In flight
//     (running) nothing touches and the larger cap applies. Measured: the follow evaluation.
//
// Keeping jumps small (fast motion leaves little room to hide a jump): a scheduled search waits until
// the last jump's offsets have faded below `settle_offset`; frames whose pose is more than
// `max_jump_angle` from the shown one at some joint lose to any frame found within it; and the root
// correction and the offsets' fading are scaled back on frames where they would move a joint faster
// than `max_joint_speed` (about the fastest captured joints), so they happen in the slower frames.
//
// The output pose is expressed relative to the character frame while matching and inertialising
// (Hips rotation and position relative to it, every other joint local), then placed in the world.
// Deterministic for a seed on one platform. No allocation per frame once candidates are indexed.
#pragma once

#include <s2m/blend/foot_lock.hpp>
#include <s2m/blend/inertialization.hpp>
#include <s2m/core/character_frame.hpp>
#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>
#include <s2m/core/forward_kinematics.hpp>
#include <s2m/db/motion_database.hpp>
#include <s2m/match/box_tree.hpp>
#include <s2m/match/brute_force.hpp>
#include <s2m/match/knn_result.hpp>
#include <s2m/match/points.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <vector>

namespace s2m {

/// Where the character should be at a time, and which way it should face.
struct target_sample {
    vec2d position = vec2d::Zero();
    vec2d facing = vec2d(0, 1);
};

/// A desired trajectory: `target(t)` for any t >= 0 (seconds from the start of matching).
template <class F>
concept trajectory_target = requires(const F& f, double t) {
    { f(t) } -> std::convertible_to<target_sample>;
};

struct matching_options {
    std::uint32_t search_interval = 10;   ///< frames between searches (1/3 s at 30 fps)
    std::size_t top_k = 3;                ///< K2: one of the K2 best distinct clips is played
    std::uint32_t exclude_radius = 20;    ///< never jump within this many frames of the playing one
    double switch_margin = 0.5;           ///< jump only when that much cheaper than carrying on
    double correction_seconds = 1.0;      ///< the dynamic target removes the error over this time
    double max_correction_contact = 0.4;  ///< m/s of root correction while a foot touches
    double max_correction_free = 1.5;     ///< m/s of root correction otherwise
    double correction_rate = 4.0;         ///< per second: the share of the error corrected (before the caps)
    double halflife = 0.1;                ///< inertialisation half-life, seconds
    bool inertialize = true;              ///< false: cut straight to the new frame
    /// How the joints' rotation offsets start (blend/inertialization.hpp): toward_offset keeps a limb
    /// that swings away from the new pose from swinging on past it and back (the joint jumps of fast
    /// arm swings at a cut between two dashes); the hips' position offset keeps its whole velocity.
    inertial_velocity rotation_velocity = inertial_velocity::toward_offset;
    /// m/s: the fading of the rotation offsets moves no joint faster than this, relative to the body
    /// and beyond what the new motion does (their decay is slowed where it would): a cut between poses
    /// far apart (an arm in the other phase of its swing) fades over more frames instead of adding
    /// its whole distance to the new motion's speed within a few. 0: no limit.
    double max_offset_speed = 1.5;
    /// m/s: the root correction and the offsets' fading are scaled back (together, by bisection) on a
    /// frame where they would move some joint faster than this in the world. About the fastest the
    /// captured joints move (a dash's hands: 0.30-0.34 m per frame at 30 fps), so a correction
    /// hides in slower frames instead of adding to the fastest ones; where the new motion alone is
    /// faster it adds nothing (the offsets then fade at 1/64 of their rate). 0: no limit.
    double max_joint_speed = 9.0;
    /// radians: a scheduled search is put off while some rotation offset of the last jump is larger
    /// (forced searches, at a clip's end or a new action, are not), so that jumps every
    /// search_interval do not pile offsets on offsets. 0: never put off.
    double settle_offset = 0.2;
    /// radians: frames whose pose is further than this from the shown one at some joint are not
    /// jumped to while a frame within it is among those found; when none is, only the nearest pose
    /// is (the switching bar still applies). 0: no limit.
    double max_jump_angle = 1.6;
    bool foot_lock = true;                ///< keep planted toes in place (blend/foot_lock.hpp)
    /// Per feature group multiplier, one per group of the database's layout. Empty: by group name,
    /// lower_body 1, upper_body 0.5, trajectory 3 (others 1), tuned on the follow evaluation: the
    /// trajectory must win over pose continuity for the character to keep to its path.
    std::vector<float> group_weights;
    /// Candidate sets of at least this many frames are indexed in a box tree, smaller ones scanned.
    /// Measured (bench_retrieve): a box tree takes about 10 ms to build over 2,400 frames and saves
    /// 17 us per search over a scan, so it pays only after some 600 searches (200 s of one action);
    /// over 120,000 frames it is 3x faster per search and a long follow amortises its build.
    std::size_t tree_min_frames = 40'000;
    /// Cost multiplier of preferred clips' frames (set_candidates).
    float preferred_scale = 0.6f;
    std::uint64_t seed = 0;
};

/// What an output frame was made of (for the report).
struct matched_frame {
    std::uint32_t db_frame = 0;   ///< global database frame shown (before the inertialisation offset)
    std::uint32_t clip = 0;
    std::uint32_t clip_frame = 0;
    bool jumped = false;          ///< this frame started a transition
    float cost = 0;               ///< squared feature distance of the last search's pick
};

class motion_matcher {
public:
    explicit motion_matcher(const motion_database& db, matching_options options = {})
        : db_(&db), opt_(std::move(options)), rng_(opt_.seed) {
        if (db.frame_count() == 0) throw error("motion_matcher", "the database has no frames");
        dt_ = db.clips.front().frame_time;
        for (const auto& c : db.clips)
            if (std::abs(c.frame_time - dt_) > 1e-9)
                throw error("motion_matcher", "clips of different frame rates (" + c.name + ")");
        const std::size_t d = db.feature_dimension();
        weights_.assign(d, 1.0f);
        if (opt_.group_weights.empty()) {
            for (const auto& g : db.layout.groups)
                opt_.group_weights.push_back(g.name == "upper_body" ? 0.5f : g.name == "trajectory" ? 3.0f : 1.0f);
        }
        {
            if (opt_.group_weights.size() != db.layout.groups.size())
                throw error("motion_matcher", "group_weights has " + std::to_string(opt_.group_weights.size()) +
                                                  " entries for " + std::to_string(db.layout.groups.size()) + " groups");
            for (std::size_t k = 0; k < d; ++k) weights_[k] = opt_.group_weights[db.layout.group_of(k)];
        }
        // Character frames of every database frame, computed per clip as the features were.
        frames_.resize(db.frame_count());
        for (const auto& c : db.clips) {
            vec2d facing(0, 1);
            for (std::uint32_t f = c.first_frame; f < c.end_frame(); ++f) {
                frames_[f] = make_character_frame<double>(root_position(f), root_rotation(f), db.root.forward_axis, facing);
                facing = frames_[f].facing;
            }
        }
        const std::size_t n = db.joint_count();
        rel_rot_.resize(n), prev_rot_.resize(n), shown_rot_.resize(n), rot_vel_.resize(n), new_rot_.resize(n), new_vel_.resize(n);
        inert_ = inertializer<double>(n, 1);
        inert_.halflife = opt_.halflife;
        fk_rot_.resize(n), fk_held_.resize(n), fk_out_.resize(n), trial_rot_.resize(n), last_world_.resize(n), gap_rot_.resize(n);
        fk_trans_ = db.skel.offsets;   // body_positions() sets the root's
        body_joint_.assign(n, 1);   // the hips and every joint below them (not a fixed root above)
        for (std::size_t j = 0; j < n; ++j)
            if (j != db.root.joint && !descends_from(db.skel, j, db.root.joint)) body_joint_[j] = 0;
        inert_.rotation_velocity = opt_.rotation_velocity;
        query_.resize(d);
        seed_features_.resize(d);
        if (opt_.foot_lock) locker_.emplace(db.skel, foot_lock_legs::for_skeleton(db.skel));
    }

    double frame_time() const noexcept { return dt_; }
    const motion_database& database() const noexcept { return *db_; }
    const matching_options& options() const noexcept { return opt_; }

    /// The clips searched from now on. Each distinct set is indexed once and kept. Frames of the
    /// `preferred` clips (a subset: say, the style the text asked for, when other styles were added
    /// so that the path can be followed) cost `preferred_scale` times their feature distance.
    void set_candidates(std::span<const std::uint32_t> clips, std::span<const std::uint32_t> preferred = {}) {
        auto sorted = [](std::span<const std::uint32_t> v) {
            std::vector<std::uint32_t> k(v.begin(), v.end());
            std::sort(k.begin(), k.end());
            k.erase(std::unique(k.begin(), k.end()), k.end());
            return k;
        };
        std::vector<std::uint32_t> key = sorted(clips);
        if (key.empty()) throw error("motion_matcher", "no candidate clips");
        for (auto c : key)
            if (c >= db_->clips.size()) throw error("motion_matcher", "candidate clip " + std::to_string(c) + " out of range");
        const std::vector<std::uint32_t> pref = sorted(preferred);
        const std::size_t n_clips = key.size();
        key.push_back(0xffffffffu);   // separates the preferred clips in the cache key
        key.insert(key.end(), pref.begin(), pref.end());
        auto it = indices_.find(key);
        if (it == indices_.end())
            it = indices_.emplace(key, build_index(std::span(key).first(n_clips), pref)).first;
        index_ = it->second.get();
        index_->prepare(result_, opt_.top_k * 8);
        force_search_ = true;
        hold_ = false;
    }

    /// Starts on database frame `frame`, its character frame placed at `at`.
    void start(std::uint32_t frame, const character_frame<double>& at) {
        if (frame >= db_->frame_count()) throw error("motion_matcher", "start frame " + std::to_string(frame) + " out of range");
        current_ = frame;
        seeded_ = false;
        world_ = at;
        time_ = 0;
        since_search_ = 0;
        force_search_ = true;
        inert_.clear();
        if (locker_) locker_->reset();
        has_last_world_ = false;
        relative_pose(frame, rel_rot_, rel_hips_);
        shown_rot_ = rel_rot_, prev_rot_ = rel_rot_;
        shown_hips_ = prev_hips_ = rel_hips_;
        info_ = describe(frame, false, 0);
    }

    /// Starts from a pose that is not in the database (a seed take): `pose` and `previous` (one frame
    /// earlier, for velocities) are local poses of the database skeleton; `normalized_features` its
    /// features, normalised with the database's normaliser (lower and upper body are read from it).
    /// The pose is placed so that its character frame is `at`.
    void start_from_pose(pose_view<double> pose, pose_view<double> previous, std::span<const float> normalized_features,
                         const character_frame<double>& at) {
        if (normalized_features.size() != seed_features_.size())
            throw error("motion_matcher", "seed features have " + std::to_string(normalized_features.size()) +
                                              " values, the database " + std::to_string(seed_features_.size()));
        start(0, at);
        seeded_ = true;
        std::copy(normalized_features.begin(), normalized_features.end(), seed_features_.begin());
        const vec2d facing(0, 1);
        auto rel = [&](pose_view<double> p, std::vector<quatd>& rot, vec3d& hips) {
            const std::size_t r = db_->root.joint;
            const auto cf = make_character_frame<double>(p.translations[r], p.rotations[r], db_->root.forward_axis, facing);
            for (std::size_t j = 0; j < rot.size(); ++j) rot[j] = p.rotations[j];
            rot[r] = cf.rotation().conjugate() * p.rotations[r];
            hips = cf.to_local(p.translations[r]);
        };
        rel(pose, shown_rot_, shown_hips_);
        rel(previous, prev_rot_, prev_hips_);
        rel_rot_ = shown_rot_, rel_hips_ = shown_hips_;
        info_ = matched_frame{};
    }

    /// The pose of the current output frame (after start: the start pose), world space, local rotations.
    void current_pose(pose<double>& out) const { compose(out); }
    const matched_frame& current_info() const noexcept { return info_; }
    const character_frame<double>& character() const noexcept { return world_; }
    double time() const noexcept { return time_; }

    /// Makes the next output frame (time() + frame_time()) and writes its world pose into `out`.
    template <trajectory_target Target> const matched_frame& advance(const Target& target, pose<double>& out) {
        if (!index_) throw error("motion_matcher", "set_candidates() before advance()");
        if (hold_) return advance_held(target, out);
        std::uint32_t next = current_ + 1;
        // The last horizon + 1 frames of a clip are not indexed (their features run past its end):
        // reaching them forces a jump.
        const std::uint32_t clip_end = db_->clips[db_->clip_of(current_)].end_frame();
        const bool ending = seeded_ || next + db_->layout.horizon() + 1 >= clip_end;
        bool jumped = false;
        // A scheduled search waits while the last jump's offsets are still large, so that jumps do
        // not pile offsets on offsets (a clip ping-pong between dashes in opposite phases).
        const auto settled = [&] { return opt_.settle_offset <= 0 || inert_.largest_rotation_offset() <= opt_.settle_offset; };
        if (force_search_ || ending || (since_search_ >= opt_.search_interval && settled())) {
            const auto pick = search(target, seeded_ || next >= clip_end ? std::nullopt : std::optional(next));
            since_search_ = 0;
            force_search_ = false;
            if (pick) {
                next = *pick;
                jumped = true;
            }
        }
        if (next >= db_->clips[db_->clip_of(current_)].end_frame() && !jumped) next = current_;  // nothing left: hold
        seeded_ = false;

        // Root motion: the new frame's own step (from the frame before it in its clip).
        const std::uint32_t c0 = db_->clips[db_->clip_of(next)].first_frame;
        const std::uint32_t a = next > c0 ? next - 1 : next, b = next > c0 ? next : next + 1;
        const vec2d step = frames_[a].ground_to_local(frames_[b].position);
        const double turn = frames_[b].yaw() - frames_[a].yaw();
        world_.position += world_vector(step);
        world_.facing = rotate(world_.facing, turn);
        time_ += dt_;
        ++since_search_;

        correct_root(target, next);

        return finish_frame(next, jumped, a, b, out);
    }

    /// Stands: from the next advance() the character shows database frame `frame` (a still pose,
    /// say resting_frame()) without root motion until set_candidates() or release(); the switch to it
    /// is inertialised. For an action with no motion in the database ("replaced by standing").
    void hold(std::uint32_t frame) {
        if (frame >= db_->frame_count()) throw error("motion_matcher", "hold frame " + std::to_string(frame) + " out of range");
        hold_ = true;
        hold_frame_ = frame;
    }
    void release() noexcept {
        hold_ = false;
        force_search_ = true;
    }
    bool holding() const noexcept { return hold_; }

    /// Restarts the random choice among the top K2 (the indexed candidates are kept).
    void reseed(std::uint64_t seed) { rng_.seed(seed); }

    /// Forces a search on the next advance() (a new action, a new target).
    void request_search() noexcept { force_search_ = true; }

private:
    /// A held frame: no search and no root motion; the root still moves toward the target (capped).
    template <class Target> const matched_frame& advance_held(const Target& target, pose<double>& out) {
        const std::uint32_t next = hold_frame_;
        const bool jumped = next != current_;
        time_ += dt_;
        correct_root(target, next);
        const std::uint32_t c0 = db_->clips[db_->clip_of(next)].first_frame;
        const std::uint32_t a = next > c0 ? next - 1 : next, b = next > c0 ? next : next + 1;
        seeded_ = false;
        return finish_frame(next, jumped, a, b, out);
    }

    /// Root correction toward the target, capped by contact (see the header).
    template <class Target> void correct_root(const Target& target, std::uint32_t shown) {
        const target_sample now = target(time_);
        const vec2d err = now.position - world_.position;
        const bool touching = db_->contacts[shown] != 0;
        const double cap = (touching ? opt_.max_correction_contact : opt_.max_correction_free) * dt_;
        vec2d fix = err * (1.0 - std::exp(-opt_.correction_rate * dt_));
        if (fix.norm() > cap) fix *= cap / fix.norm();
        root_fix_ = fix;   // applied by finish_frame, as far as max_joint_speed allows
    }

    /// Shows database frame `next` (after the root has moved): relative pose, inertialisation across
    /// a jump, the world pose and the foot locks. `a`, `b`: the frame pair giving its velocity.
    const matched_frame& finish_frame(std::uint32_t next, bool jumped, std::uint32_t a, std::uint32_t b, pose<double>& out) {
        // The pose relative to the character frame, inertialised across a jump.
        relative_pose(next, rel_rot_, rel_hips_);
        if (jumped && opt_.inertialize) {
            for (std::size_t j = 0; j < rot_vel_.size(); ++j) rot_vel_[j] = angular_velocity<double>(prev_rot_[j], shown_rot_[j], dt_);
            relative_pose(b == next ? a : b, new_rot_, new_hips_prev_);
            for (std::size_t j = 0; j < new_vel_.size(); ++j)
                new_vel_[j] = b == next ? angular_velocity<double>(new_rot_[j], rel_rot_[j], dt_)
                                        : angular_velocity<double>(rel_rot_[j], new_rot_[j], dt_);
            const vec3d new_hips_vel = (b == next ? rel_hips_ - new_hips_prev_ : new_hips_prev_ - rel_hips_) / dt_;
            const vec3d shown_hips_vel = (shown_hips_ - prev_hips_) / dt_;
            inert_.transition(shown_rot_, rot_vel_, rel_rot_, new_vel_, std::span(&shown_hips_, 1),
                              std::span(&shown_hips_vel, 1), std::span(&rel_hips_, 1), std::span(&new_hips_vel, 1));
        }
        const double share = opt_.inertialize && opt_.max_offset_speed > 0 ? body_decay_share() : 1.0;
        const double scale = joint_speed_scale(share);
        world_.position += root_fix_ * scale;
        root_fix_.setZero();
        if (share < 1.0 || scale < 1.0)
            inert_.update(dt_, dt_ * std::max(1.0 / 64, share * scale), body_joint_);
        else
            inert_.update(dt_);
        prev_rot_ = shown_rot_;
        prev_hips_ = shown_hips_;
        shown_rot_ = rel_rot_;
        shown_hips_ = rel_hips_;
        if (opt_.inertialize) inert_.apply(shown_rot_, std::span(&shown_hips_, 1));

        current_ = next;
        info_ = describe(next, jumped, jumped ? last_cost_ : info_.cost);
        compose(out);
        if (locker_) {
            const std::uint8_t bits = db_->contacts[next];
            locker_->apply(out, {(bits & 3u) != 0, (bits & 12u) != 0}, dt_);
        }
        if (opt_.max_joint_speed > 0) {
            forward_kinematics<double>(db_->skel, pose_view<double>(out), fk_rot_, last_world_);
            has_last_world_ = true;
        }
        return info_;
    }


    struct candidate_index {
        std::vector<std::uint32_t> frames;   // global frame of each indexed row
        std::vector<float> rows;
        bool use_tree = false;
        match::box_tree<> tree;
        match::brute_force<> scan;           // reads `rows` in place
        std::vector<float> scale;            // cost multiplier per indexed row (preferred clips < 1)

        void prepare(match::knn_result& r, std::size_t k) const { use_tree ? tree.prepare(r, k) : scan.prepare(r, k); }
        template <class Excluded> void knn(std::span<const float> q, std::size_t k, match::knn_result& r, Excluded& ex) const {
            if (use_tree) tree.knn(q, k, r, ex);
            else scan.knn(q, k, r, ex);
        }
    };

    std::unique_ptr<candidate_index> build_index(std::span<const std::uint32_t> clips, std::span<const std::uint32_t> preferred) const {
        auto ix = std::make_unique<candidate_index>();
        const std::size_t d = db_->feature_dimension();
        const std::uint32_t tail = db_->layout.horizon() + 1;
        for (auto c : clips) {
            const auto& info = db_->clips[c];
            // Frames too near the end cannot be played until the next search: never land there.
            const std::uint32_t end = info.frame_count > tail ? info.end_frame() - tail : info.first_frame;
            const bool pref = std::binary_search(preferred.begin(), preferred.end(), c);
            for (std::uint32_t f = info.first_frame; f < end; ++f) {
                ix->frames.push_back(f);
                ix->scale.push_back(pref ? opt_.preferred_scale : 1.0f);
            }
        }
        if (ix->frames.empty()) throw error("motion_matcher", "the candidate clips are all shorter than the trajectory horizon");
        ix->rows.resize(ix->frames.size() * d);
        for (std::size_t i = 0; i < ix->frames.size(); ++i) {
            const auto row = db_->normalized_row(ix->frames[i]);
            std::copy(row.begin(), row.end(), ix->rows.begin() + std::ptrdiff_t(i * d));
        }
        ix->use_tree = ix->frames.size() >= opt_.tree_min_frames;
        if (ix->use_tree) ix->tree = match::box_tree<>(match::dense_points<>(ix->rows, d), weights_);
        else ix->scan = match::brute_force<>(match::dense_points<>(ix->rows, d), weights_);
        return ix;
    }

    vec3d root_position(std::size_t f) const {
        const auto& tj = db_->translated_joints;
        for (std::size_t i = 0; i < tj.size(); ++i)
            if (tj[i] == db_->root.joint) return db_->translations[f * tj.size() + i].cast<double>();
        return db_->skel.offsets[db_->root.joint];
    }
    quatd root_rotation(std::size_t f) const {
        return db_->rotations[f * db_->joint_count() + db_->root.joint].cast<double>();
    }

    /// Each joint's position in the body-relative pose rot/hips (fk_trans_ holds the rest offsets).
    void body_positions(const std::vector<quatd>& rot, const vec3d& hips, std::vector<vec3d>& out) {
        fk_trans_[db_->root.joint] = hips;
        forward_kinematics<double>(db_->skel, pose_view<double>{rot, fk_trans_}, fk_rot_, out);
    }

    /// The share of this frame's decay the rotation offsets of the body (body_joint_: the hips and
    /// below) may take so that the decay itself moves none of its joints more than
    /// max_offset_speed * dt against holding them (bisection, at least 1/64 so that every offset
    /// fades). The new motion's own speed is never limited, nor the hips' position offset (the
    /// feet's height). No allocation.
    double body_decay_share() {
        if (inert_.largest_rotation_offset() < 1e-4) return 1.0;
        body_positions(trial_rot_, decayed_pose(0.0), fk_held_);
        const double cap = opt_.max_offset_speed * dt_;
        auto moves = [&](double share) {
            body_positions(trial_rot_, decayed_pose(share), fk_out_);
            double m = 0;
            for (std::size_t j = 0; j < fk_out_.size(); ++j)
                if (body_joint_[j]) m = std::max(m, (fk_out_[j] - fk_held_[j]).norm());
            return m > cap;
        };
        if (!moves(1.0)) return 1.0;
        return bisect(1.0 / 64, 1.0, moves);
    }

    /// The new frame's body-relative pose with the offsets as they would be after this frame's
    /// decay, the body's rotation offsets at `share` of it: rotations in trial_rot_, the hips returned.
    vec3d decayed_pose(double share) {
        trial_rot_ = rel_rot_;
        vec3d hips = rel_hips_;
        if (opt_.inertialize) inert_.apply_after(dt_, dt_ * share, body_joint_, trial_rot_, std::span(&hips, 1));
        return hips;
    }

    /// The largest x in [lo, hi] (to 1/64 of the interval) with too_much(x) false, given too_much(hi).
    template <class TooMuch> static double bisect(double lo, double hi, TooMuch&& too_much) {
        for (int i = 0; i < 6; ++i) {
            const double mid = (lo + hi) / 2;
            (too_much(mid) ? hi : lo) = mid;
        }
        return lo;
    }

    /// The share (0..1) of this frame's root correction and offset fading (at `share` of its rate)
    /// that keeps every joint within max_joint_speed * dt of where it was shown last frame, when
    /// doing all of it would not (bisection). 1 when there is no limit or no previous frame.
    double joint_speed_scale(double share) {
        if (opt_.max_joint_speed <= 0 || !has_last_world_) return 1.0;
        const double cap = opt_.max_joint_speed * dt_;
        const std::size_t r = db_->root.joint;
        auto fastest = [&](double s) {
            const vec3d hips = decayed_pose(std::max(1.0 / 64, share * s));
            character_frame<double> w = world_;
            w.position += root_fix_ * s;
            trial_rot_[r] = (w.rotation() * trial_rot_[r]).normalized();
            fk_trans_[r] = w.to_world(hips);
            forward_kinematics<double>(db_->skel, pose_view<double>{trial_rot_, fk_trans_}, fk_rot_, fk_out_);
            double m = 0;
            for (std::size_t j = 0; j < fk_out_.size(); ++j) m = std::max(m, (fk_out_[j] - last_world_[j]).squaredNorm());
            return std::sqrt(m);
        };
        if (fastest(1.0) <= cap) return 1.0;
        if (fastest(0.0) >= cap) return 0.0;
        return bisect(0.0, 1.0, [&](double s) { return fastest(s) > cap; });
    }

    /// Local rotations of frame f with the root's expressed relative to f's character frame.
    void relative_pose(std::uint32_t f, std::vector<quatd>& rot, vec3d& hips) const {
        const std::size_t n = db_->joint_count(), r = db_->root.joint;
        for (std::size_t j = 0; j < n; ++j) rot[j] = db_->rotations[f * n + j].cast<double>();
        rot[r] = frames_[f].rotation().conjugate() * rot[r];
        hips = frames_[f].to_local(root_position(f));
    }

    void compose(pose<double>& out) const {
        const std::size_t n = db_->joint_count(), r = db_->root.joint;
        out.rotations.resize(n);
        out.translations.resize(n);
        for (std::size_t j = 0; j < n; ++j) {
            out.rotations[j] = shown_rot_[j];
            out.translations[j] = db_->skel.offsets[j];
        }
        out.rotations[r] = (world_.rotation() * shown_rot_[r]).normalized();
        out.translations[r] = world_.to_world(shown_hips_);
    }

    vec2d world_vector(const vec2d& local) const {
        const vec3d w = world_.world_direction(vec3d(local.x(), 0, local.y()));
        return {w.x(), w.z()};
    }
    static vec2d rotate(const vec2d& facing, double yaw) {
        // Yaw turns +Z toward +X: facing (sin, cos) of the heading.
        const double h = std::atan2(facing.x(), facing.y()) + yaw;
        return {std::sin(h), std::cos(h)};
    }

    matched_frame describe(std::uint32_t f, bool jumped, float cost) const {
        const auto c = db_->clip_of(f);
        return {f, std::uint32_t(c), f - db_->clips[c].first_frame, jumped, cost};
    }

    /// Fills query_: the pose groups of what is shown, the trajectory from the target.
    template <class Target> void build_query(const Target& target) {
        const auto& layout = db_->layout;
        const auto& nz = db_->normalizer;
        const std::span<const float> pose_row = seeded_ ? std::span<const float>(seed_features_) : db_->normalized_row(current_);
        const vec2d err = target(time_).position - world_.position;
        std::size_t o = 0;
        for (const auto& g : layout.groups)
            for (const auto& t : g.terms) {
                if (t.kind == feature_term_kind::joint_position || t.kind == feature_term_kind::joint_velocity ||
                    t.kind == feature_term_kind::learned_code) {
                    for (std::size_t k = 0; k < t.dimension(); ++k, ++o) query_[o] = pose_row[o];
                    continue;
                }
                const double tau = double(t.index) * dt_;
                const target_sample s = target(time_ + tau);
                vec2d v;
                if (t.kind == feature_term_kind::future_position) {
                    const double keep = std::clamp(1.0 - tau / std::max(opt_.correction_seconds, 1e-6), 0.0, 1.0);
                    v = world_.ground_to_local(s.position - err * keep);
                } else {
                    v = world_.ground_direction_to_local(s.facing);
                }
                for (int k = 0; k < 2; ++k, ++o) query_[o] = (float(v[k]) - nz.mean[o]) * nz.scale[o];
            }
    }

    /// The frame to jump to, or nothing when carrying on (`next`) is at least as good.
    template <class Target> std::optional<std::uint32_t> search(const Target& target, std::optional<std::uint32_t> next) {
        build_query(target);
        const auto& ix = *index_;
        const std::uint32_t playing = current_;
        const std::uint32_t radius = opt_.exclude_radius;
        const bool near_allowed = seeded_;
        auto excluded = [&](std::uint32_t i) {
            if (near_allowed) return false;
            const std::uint32_t f = ix.frames[i];
            return (f > playing ? f - playing : playing - f) <= radius;
        };
        ix.knn(query_, opt_.top_k * 8, result_, excluded);
        if (result_.empty()) return std::nullopt;
        // Costs: distance times the row's preference scale, ascending (a stable re-rank of the few
        // neighbours found; ties keep the index's order).
        const std::size_t found = std::min<std::size_t>(result_.size(), 64);
        std::array<std::pair<float, std::uint32_t>, 64> cost;
        for (std::size_t i = 0; i < found; ++i)
            cost[i] = {result_[i].distance2 * ix.scale[result_[i].index], result_[i].index};
        std::stable_sort(cost.begin(), cost.begin() + std::ptrdiff_t(found),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        // Frames whose pose is further than max_jump_angle from the shown one at some joint are left
        // out while any frame found is within it: the offset such a jump leaves would take long to
        // fade at max_offset_speed (a dash's arms in the opposite phase).
        std::array<bool, 64> far{};
        if (opt_.max_jump_angle > 0) {
            std::array<double, 64> gap{};
            double nearest = 1e9;
            for (std::size_t i = 0; i < found; ++i) {
                gap[i] = pose_gap(ix.frames[cost[i].second]);
                nearest = std::min(nearest, gap[i]);
            }
            // None within the limit: only the nearest pose (the usual switching bar still applies).
            const double limit = std::max(opt_.max_jump_angle, nearest);
            for (std::size_t i = 0; i < found; ++i) far[i] = gap[i] > limit;
        }
        // The best frame of each of the first K2 distinct clips.
        std::size_t picks[64];
        std::size_t n_picks = 0;
        for (std::size_t i = 0; i < found && n_picks < std::min<std::size_t>(opt_.top_k, 64); ++i) {
            if (far[i]) continue;
            const auto c = db_->clip_of(ix.frames[cost[i].second]);
            bool seen = false;
            for (std::size_t p = 0; p < n_picks; ++p) seen |= db_->clip_of(ix.frames[cost[picks[p]].second]) == c;
            if (!seen) picks[n_picks++] = i;
        }
        if (next) {
            const auto at = std::lower_bound(ix.frames.begin(), ix.frames.end(), *next);
            if (at != ix.frames.end() && *at == *next) {
                // Jump only to frames clearly better than carrying on: every jump costs some foot sliding.
                const float carry_on = distance2(db_->normalized_row(*next)) * ix.scale[std::size_t(at - ix.frames.begin())];
                const float bar = carry_on * float(1.0 - opt_.switch_margin);
                while (n_picks > 0 && cost[picks[n_picks - 1]].first >= bar) --n_picks;
                if (n_picks == 0) return std::nullopt;
            }
        }
        const std::size_t chosen = picks[n_picks > 1 ? std::uniform_int_distribution<std::size_t>(0, n_picks - 1)(rng_) : 0];
        last_cost_ = cost[chosen].first;
        return ix.frames[cost[chosen].second];
    }

    /// The largest rotation (radians) between the shown pose and database frame f, over the joints.
    double pose_gap(std::uint32_t f) {
        vec3d hips;
        relative_pose(f, gap_rot_, hips);
        double worst = 1;   // smallest |cos(angle / 2)|
        for (std::size_t j = 0; j < gap_rot_.size(); ++j) worst = std::min(worst, std::abs(gap_rot_[j].dot(shown_rot_[j])));
        return 2 * std::acos(std::min(1.0, worst));
    }

    float distance2(std::span<const float> row) const noexcept {
        float s = 0;
        for (std::size_t k = 0; k < row.size(); ++k) {
            const float d = row[k] - query_[k];
            s += weights_[k] * d * d;
        }
        return s;
    }

    const motion_database* db_;
    matching_options opt_;
    std::mt19937_64 rng_;
    double dt_ = 1.0 / 30.0;
    std::vector<float> weights_;
    std::vector<character_frame<double>> frames_;
    std::map<std::vector<std::uint32_t>, std::unique_ptr<candidate_index>> indices_;
    const candidate_index* index_ = nullptr;
    match::knn_result result_;
    std::vector<float> query_, seed_features_;

    std::uint32_t current_ = 0;
    bool seeded_ = false, force_search_ = true;
    character_frame<double> world_;
    double time_ = 0;
    std::uint32_t since_search_ = 0;
    float last_cost_ = 0;
    matched_frame info_;

    std::vector<quatd> rel_rot_, prev_rot_, shown_rot_, new_rot_;
    std::vector<vec3d> rot_vel_, new_vel_;
    vec3d rel_hips_ = vec3d::Zero(), prev_hips_ = vec3d::Zero(), shown_hips_ = vec3d::Zero(), new_hips_prev_ = vec3d::Zero();
    inertializer<double> inert_;
    std::vector<quatd> fk_rot_, trial_rot_;                     // body_decay_share()'s scratch
    std::vector<vec3d> fk_held_, fk_out_, fk_trans_;
    std::vector<unsigned char> body_joint_;                     // the joints whose offsets' fading is capped
    vec2d root_fix_ = vec2d::Zero();                            // this frame's root correction (correct_root)
    std::vector<vec3d> last_world_;                             // the last output's joint positions, world
    bool has_last_world_ = false;
    std::vector<quatd> gap_rot_;                                // pose_gap()'s scratch

    static bool descends_from(const skeleton& s, std::size_t j, std::size_t ancestor) {
        for (int p = s.parents[j]; p >= 0; p = s.parents[std::size_t(p)])
            if (std::size_t(p) == ancestor) return true;
        return false;
    }
    std::optional<foot_locker> locker_;
    bool hold_ = false;
    std::uint32_t hold_frame_ = 0;
};

}  // namespace s2m
