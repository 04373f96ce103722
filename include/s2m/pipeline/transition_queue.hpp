// Transitions made outside the matcher (a network: the Progressive Mask Transformer), on a stream.
// The matcher cuts at each jump; the queue turns a cut at frame j into a request to generate frames
// [j, j + length) from `context` frames before j and the target frame j + length, and holds the
// frames in a bounded delay line until the request is answered. Requests whose windows are complete
// wait in pending(), so they can be answered in batches and later (asynchronously: onnxruntime-web
// in the browser answers with a Promise); frames come out in order, each once it is final.
//
//   queue.push(pose, info);                  // producer: the matcher's frames, in order
//   for (auto& r : queue.pending()) ...      // blender: queue.window(r) in, queue.complete(r.id, frames)
//   while (queue.ready()) use(queue.front()), queue.pop();
//
// A cut closer than `length` to the previous one extends that request's gap (up to max_length
// frames), so gaps never overlap; cuts in the first `context` frames, or whose target would lie
// past the end (finish()), stay cuts. A window whose context reaches into an earlier gap reads the
// generated frames: it is pending only once that gap is answered, so the motion is the same however
// late the answers come. Memory: capacity() frames, fixed at construction.
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>
#include <s2m/retrieve/timeline_retrieval.hpp>

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace s2m {

struct transition_options {
    std::size_t context = 10;      ///< known frames before a gap (the paper's 10)
    std::size_t length = 15;       ///< frames a cut is replaced by
    std::size_t max_length = 70;   ///< a gap extended by later cuts stops growing here
    std::size_t batch = 4;         ///< room for this many unanswered windows before push() must wait
};

/// A transition to generate. The window is frames [first, first + context + length] of the output:
/// `context` known frames, `length` to generate, the target.
struct transition_request {
    std::uint64_t id = 0;
    std::size_t first = 0;
    std::size_t context = 0;
    std::size_t length = 0;
    std::size_t gap_begin() const noexcept { return first + context; }
    std::size_t gap_end() const noexcept { return first + context + length; }   ///< the target frame
    std::size_t window_frames() const noexcept { return context + length + 1; }
};

/// A request's frames for a blender: frame-major local rotations and translations (world root),
/// window_frames() x joints; the gap holds the matcher's frames as they were (a placeholder).
struct transition_window {
    const transition_request* request = nullptr;
    std::size_t joints = 0;
    std::vector<quatd> rotations;
    std::vector<vec3d> translations;
};

/// What a queued frame carries besides its pose.
struct queued_frame {
    std::size_t index = 0;
    retrieved_frame info;
    bool generated = false;   ///< inside an answered gap
    std::uint64_t request = 0;
};

class transition_queue {
public:
    transition_queue(std::size_t joints, transition_options o = {}) : joints_(joints), opt_(o) {
        if (o.length == 0 || o.length > o.max_length) throw error("transition_queue", "length must be 1 to max_length");
        capacity_ = o.context + (o.max_length + 1) * std::max<std::size_t>(o.batch, 1) + 1;
        rot_.resize(capacity_ * joints);
        trans_.resize(capacity_ * joints);
        meta_.resize(capacity_);
    }

    std::size_t capacity() const noexcept { return capacity_; }
    /// Frames pushed so far.
    std::size_t pushed() const noexcept { return pushed_; }
    /// False while the delay line is full of frames that wait for answers: answer pending() first.
    bool can_push() const noexcept { return pushed_ - retained_ < capacity_; }

    /// The next frame of the matcher; info.match.jumped marks a cut.
    void push(pose_view<double> p, const retrieved_frame& info) {
        if (finished_) throw error("transition_queue", "push() after finish()");
        if (!can_push()) throw error("transition_queue", "full: answer the pending transitions first");
        const std::size_t f = pushed_++;
        const std::size_t slot = f % capacity_;
        std::copy(p.rotations.begin(), p.rotations.end(), rot_.begin() + std::ptrdiff_t(slot * joints_));
        std::copy(p.translations.begin(), p.translations.end(), trans_.begin() + std::ptrdiff_t(slot * joints_));
        meta_[slot] = queued_frame{f, info, false, 0};
        if (info.match.jumped && f >= opt_.context) cut(f);
        // Open gaps whose target has arrived become pending.
        for (auto& g : gaps_)
            if (!g.pending && !g.answered && f == g.request.gap_end()) g.pending = true;
    }

    /// The end of the stream: gaps whose target never came are dropped (those cuts stay cuts).
    void finish() {
        finished_ = true;
        gaps_.erase(std::remove_if(gaps_.begin(), gaps_.end(), [&](const gap& g) { return !g.pending && !g.answered; }),
                    gaps_.end());
    }

    /// Requests whose window is complete and that wait for an answer, oldest first. A window whose
    /// context reaches into an earlier gap waits until that gap is answered, so the motion does not
    /// depend on when answers come.
    std::vector<transition_request> pending() const {
        std::vector<transition_request> out;
        for (std::size_t i = 0; i < gaps_.size(); ++i)
            if (answerable(i)) out.push_back(gaps_[i].request);
        return out;
    }

    /// The window's frames (copied: a blender may run while the queue goes on).
    transition_window window(const transition_request& r) const {
        transition_window w;
        w.request = &find(r.id).request;
        w.joints = joints_;
        w.rotations.resize(r.window_frames() * joints_);
        w.translations.resize(r.window_frames() * joints_);
        for (std::size_t k = 0; k < r.window_frames(); ++k) {
            const std::size_t slot = (r.first + k) % capacity_;
            std::copy_n(rot_.begin() + std::ptrdiff_t(slot * joints_), joints_, w.rotations.begin() + std::ptrdiff_t(k * joints_));
            std::copy_n(trans_.begin() + std::ptrdiff_t(slot * joints_), joints_, w.translations.begin() + std::ptrdiff_t(k * joints_));
        }
        return w;
    }

    /// The generated frames of request `id`: length x joints, frame-major.
    void complete(std::uint64_t id, std::span<const quatd> rotations, std::span<const vec3d> translations) {
        gap& g = find(id);
        if (!answerable(std::size_t(&g - gaps_.data()))) throw error("transition_queue", "request " + std::to_string(id) + " is not pending");
        const std::size_t n = g.request.length * joints_;
        if (rotations.size() != n || translations.size() != n)
            throw error("transition_queue", "request " + std::to_string(id) + " needs " + std::to_string(n) + " values per channel");
        for (std::size_t k = 0; k < g.request.length; ++k) {
            const std::size_t f = g.request.gap_begin() + k;
            const std::size_t slot = f % capacity_;
            std::copy_n(rotations.begin() + std::ptrdiff_t(k * joints_), joints_, rot_.begin() + std::ptrdiff_t(slot * joints_));
            std::copy_n(translations.begin() + std::ptrdiff_t(k * joints_), joints_, trans_.begin() + std::ptrdiff_t(slot * joints_));
            meta_[slot].generated = true;
            meta_[slot].request = id;
        }
        g.answered = true;
    }

    /// The next frame in order is final: outside every gap that is open or waiting.
    bool ready() const noexcept {
        if (released_ >= pushed_) return false;
        for (const auto& g : gaps_)
            if (!g.answered && released_ >= g.request.gap_begin() && (released_ < g.request.gap_end() || !g.pending))
                return false;
        return true;   // a later cut starts its gap at the newest frame: this one stays as it is
    }
    const queued_frame& front_info() const { return meta_[released_ % capacity_]; }
    pose_view<double> front_pose() const {
        const std::size_t slot = released_ % capacity_;
        return {std::span<const quatd>(rot_).subspan(slot * joints_, joints_),
                std::span<const vec3d>(trans_).subspan(slot * joints_, joints_)};
    }
    void pop() {
        if (!ready()) throw error("transition_queue", "pop() of a frame that is not final");
        ++released_;
        // Keep `context` released frames readable (future windows start that far back).
        retained_ = released_ > opt_.context ? released_ - opt_.context : 0;
        gaps_.erase(std::remove_if(gaps_.begin(), gaps_.end(), [&](const gap& g) { return g.answered && g.request.gap_end() <= released_; }),
                    gaps_.end());
    }
    std::size_t released() const noexcept { return released_; }

private:
    struct gap {
        transition_request request;
        bool pending = false, answered = false;
    };
    std::size_t joints_;
    transition_options opt_;
    std::size_t capacity_ = 0;
    std::vector<quatd> rot_;
    std::vector<vec3d> trans_;
    std::vector<queued_frame> meta_;
    std::vector<gap> gaps_;   // a few: the open and the waiting ones
    std::size_t pushed_ = 0, released_ = 0, retained_ = 0;
    std::uint64_t next_id_ = 1;
    bool finished_ = false;

    void cut(std::size_t f) {
        // Within the last open gap (its target not yet pushed): extend it, up to max_length.
        if (!gaps_.empty()) {
            gap& last = gaps_.back();
            if (!last.pending && !last.answered && f <= last.request.gap_end()) {
                const std::size_t end = f + opt_.length;
                if (end - last.request.gap_begin() <= opt_.max_length) last.request.length = end - last.request.gap_begin();
                return;   // too long: this cut stays a cut inside the gap's placeholder
            }
        }
        gap g;
        g.request.id = next_id_++;
        g.request.first = f - opt_.context;
        g.request.context = opt_.context;
        g.request.length = opt_.length;
        gaps_.push_back(g);
    }
    bool answerable(std::size_t i) const {
        const gap& g = gaps_[i];
        if (!g.pending || g.answered) return false;
        for (std::size_t k = 0; k < i; ++k)
            if (!gaps_[k].answered && gaps_[k].request.gap_end() >= g.request.first) return false;
        return true;
    }
    const gap& find(std::uint64_t id) const {
        for (const auto& g : gaps_)
            if (g.request.id == id) return g;
        throw error("transition_queue", "no request " + std::to_string(id));
    }
    gap& find(std::uint64_t id) {
        return const_cast<gap&>(static_cast<const transition_queue&>(*this).find(id));
    }
};

}  // namespace s2m
