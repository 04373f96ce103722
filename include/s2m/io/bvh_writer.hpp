// BVH writer. Writes a skeleton and motion in a given channel layout and length unit, so that a
// file read and written again gives the same forward kinematics (within 1e-4 of the file unit,
// tested on every Bandai ds1 take and the CMU takes).
//
// Layouts are written in their completed form (joint_channels::completed()): position channels as
// X Y Z, rotations as three channels in the joint's order. Euler angles are chosen frame by frame
// closest to the previous frame's, so curves stay continuous for tools that interpolate them.
//
// For streaming, `writer` emits the header once and then frames as they come; `write()` does all.
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>
#include <s2m/core/euler.hpp>
#include <s2m/io/bvh_document.hpp>
#include <s2m/io/detail/numbers.hpp>
#include <s2m/io/file.hpp>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace s2m::bvh {

struct write_options {
    int precision = 9;         // significant digits of every value
    double zero_below = 1e-9;  // motion values smaller than this (file units, degrees) are written as 0
};

class writer {
public:
    /// `channels` is one entry per joint (completed on construction); lengths are divided by
    /// `meters_per_unit` on output (0.01 writes centimeters).
    writer(const skeleton& s, std::span<const joint_channels> channels, double meters_per_unit = 1.0,
           write_options o = {})
        : skel_(s), unit_(meters_per_unit), opt_(o) {
        if (channels.size() != s.size())
            throw error("bvh writer", "channel layout has " + std::to_string(channels.size()) +
                                          " joints, the skeleton " + std::to_string(s.size()));
        if (!(meters_per_unit > 0)) throw error("bvh writer", "meters_per_unit must be positive");
        s.validate();
        layout_.reserve(s.size());
        for (const auto& c : channels) layout_.push_back(c.completed());
        for (const auto& c : layout_) width_ += c.list.size();
        previous_.assign(s.size(), vec3d::Zero());
    }

    /// HIERARCHY and the MOTION header.
    void header(std::string& out, std::size_t frame_count, double frame_time) const {
        out += "HIERARCHY\n";
        // Children lists, then an explicit-stack walk (no recursion: any depth is fine).
        std::vector<std::vector<std::size_t>> children(skel_.size());
        for (std::size_t j = 0; j < skel_.size(); ++j)
            if (skel_.parents[j] >= 0) children[std::size_t(skel_.parents[j])].push_back(j);
        struct item { std::size_t joint; std::size_t next_child; };
        std::vector<item> stack;
        for (std::size_t r = 0; r < skel_.size(); ++r) {
            if (skel_.parents[r] >= 0) continue;
            open_joint(out, r, 0);
            stack.push_back({r, 0});
            while (!stack.empty()) {
                item& top = stack.back();
                const auto& kids = children[top.joint];
                if (top.next_child < kids.size()) {
                    const std::size_t c = kids[top.next_child++];
                    open_joint(out, c, stack.size());
                    stack.push_back({c, 0});
                    continue;
                }
                const std::size_t depth = stack.size() - 1;
                if (skel_.end_sites[top.joint]) {
                    indent(out, depth + 1), out += "End Site\n";
                    indent(out, depth + 1), out += "{\n";
                    indent(out, depth + 2), out += "OFFSET ";
                    append_vec(out, *skel_.end_sites[top.joint] / unit_);
                    out += '\n';
                    indent(out, depth + 1), out += "}\n";
                }
                indent(out, depth), out += "}\n";
                stack.pop_back();
            }
        }
        out += "MOTION\nFrames: ";
        out += std::to_string(frame_count);
        out += "\nFrame Time: ";
        s2m::detail::append_double(out, frame_time, opt_.precision);
        out += '\n';
    }

    /// One frame row. Frames must come in order (Euler continuity follows the previous row).
    void frame(std::string& out, pose_view<double> p) {
        if (p.joint_count() != skel_.size())
            throw error("bvh writer", "pose has " + std::to_string(p.joint_count()) + " joints, the skeleton " +
                                          std::to_string(skel_.size()));
        bool first = true;
        auto put = [&](double v) {
            if (!first) out += ' ';
            first = false;
            // Round-off of the Euler decomposition (1e-15) is written as 0, so that converting a
            // converted file gives the same text.
            s2m::detail::append_double(out, std::abs(v) < opt_.zero_below ? 0.0 : v, opt_.precision);
        };
        for (std::size_t j = 0; j < skel_.size(); ++j) {
            const auto& list = layout_[j].list;
            if (list.empty()) continue;
            std::size_t k = 0;
            if (is_position(list[0])) {
                for (int a = 0; a < 3; ++a) put(p.translations[j][a] / unit_);
                k = 3;
            }
            if (k < list.size()) {
                const euler_order order{{channel_axis(list[k]), channel_axis(list[k + 1]), channel_axis(list[k + 2])}};
                const vec3d e = quaternion_to_euler_near(p.rotations[j], order, previous_[j]);
                previous_[j] = e;
                for (int a = 0; a < 3; ++a) put(radians_to_degrees(e[a]));
            }
        }
        out += '\n';
    }

    std::size_t values_per_frame() const noexcept { return width_; }

private:
    const skeleton& skel_;
    double unit_;
    write_options opt_;
    std::vector<joint_channels> layout_;
    std::size_t width_ = 0;
    std::vector<vec3d> previous_;  // last written Euler angles per joint (radians)

    static void indent(std::string& out, std::size_t depth) { out.append(depth, '\t'); }
    void append_vec(std::string& out, const vec3d& v) const {
        for (int a = 0; a < 3; ++a) {
            if (a) out += ' ';
            s2m::detail::append_double(out, v[a], opt_.precision);
        }
    }
    void open_joint(std::string& out, std::size_t j, std::size_t depth) const {
        indent(out, depth);
        out += skel_.parents[j] < 0 ? "ROOT " : "JOINT ";
        out += skel_.names[j];
        out += '\n';
        indent(out, depth), out += "{\n";
        indent(out, depth + 1), out += "OFFSET ";
        append_vec(out, skel_.offsets[j] / unit_);
        out += '\n';
        indent(out, depth + 1);
        out += "CHANNELS ";
        out += std::to_string(layout_[j].list.size());
        for (channel c : layout_[j].list) {
            out += ' ';
            out += channel_names[std::size_t(c)];
        }
        out += '\n';
    }
};

/// The whole file as text.
inline std::string write(const skeleton& s, const clip& motion, std::span<const joint_channels> channels,
                         double meters_per_unit = 1.0, write_options o = {}) {
    if (motion.joint_count != s.size())
        throw error("bvh writer", "clip has " + std::to_string(motion.joint_count) + " joints, the skeleton " +
                                      std::to_string(s.size()));
    writer w(s, channels, meters_per_unit, o);
    std::string out;
    out.reserve(512 + motion.frame_count() * w.values_per_frame() * 12);
    w.header(out, motion.frame_count(), motion.frame_time);
    for (std::size_t f = 0; f < motion.frame_count(); ++f) w.frame(out, motion.frame(f));
    return out;
}

inline std::string write(const document& d, write_options o = {}) {
    return write(d.skel, d.motion, d.channels, d.meters_per_unit, o);
}

/// Writes atomically: a failure leaves no file under `path`.
inline void write_file(const std::filesystem::path& path, const document& d, write_options o = {}) {
    io::write_file_atomic(path, write(d, o));
}

}  // namespace s2m::bvh
