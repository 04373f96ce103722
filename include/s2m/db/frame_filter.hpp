// Which database frames a match may land on. A frame too close to its clip's end cannot be played
// for long (and its trajectory features run past the clip), and frames right next to the one being
// played would only repeat it. The filter is an exclusion predicate for the match/ indices:
// `bool(std::uint32_t frame)`, true = never return this frame.
#pragma once

#include <s2m/db/motion_database.hpp>

#include <cstdint>
#include <vector>

namespace s2m {

class frame_filter {
public:
    /// Excludes the last `tail` frames of every clip (default: the feature layout's trajectory
    /// horizon, 30 frames for the default layout).
    explicit frame_filter(const motion_database& db) : frame_filter(db, db.layout.horizon()) {}
    frame_filter(const motion_database& db, std::uint32_t tail) : near_end_(db.frame_count(), 0) {
        for (const auto& c : db.clips) {
            const std::uint32_t from = c.frame_count > tail ? c.frame_count - tail : 0;
            for (std::uint32_t f = from; f < c.frame_count; ++f) near_end_[c.first_frame + f] = 1;
        }
    }

    /// Also excludes [frame - radius, frame + radius] (the frame being played); pass no frame to clear.
    void set_current(std::uint32_t frame, std::uint32_t radius) noexcept {
        current_ = frame;
        radius_ = radius;
        has_current_ = true;
    }
    void clear_current() noexcept { has_current_ = false; }

    bool operator()(std::uint32_t frame) const noexcept {
        if (near_end_[frame]) return true;
        if (!has_current_) return false;
        const std::uint32_t d = frame > current_ ? frame - current_ : current_ - frame;
        return d <= radius_;
    }

    std::size_t excluded_count() const noexcept {
        std::size_t n = 0;
        for (auto e : near_end_) n += e;
        return n;
    }

private:
    std::vector<std::uint8_t> near_end_;
    std::uint32_t current_ = 0, radius_ = 0;
    bool has_current_ = false;
};

}  // namespace s2m
