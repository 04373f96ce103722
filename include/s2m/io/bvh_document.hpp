// What a BVH file holds: a skeleton, a clip, each joint's channel list and the file's length unit.
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/core/euler.hpp>
#include <s2m/core/skeleton.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace s2m::bvh {

enum class channel : std::uint8_t { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

inline constexpr std::array<std::string_view, 6> channel_names{"Xposition", "Yposition", "Zposition",
                                                               "Xrotation", "Yrotation", "Zrotation"};

inline std::optional<channel> parse_channel(std::string_view s) noexcept {
    for (std::size_t i = 0; i < channel_names.size(); ++i) {
        const std::string_view n = channel_names[i];
        if (s.size() == n.size() && std::equal(s.begin(), s.end(), n.begin(), [](char a, char b) {
                return (a | 0x20) == (b | 0x20);
            }))
            return channel(i);
    }
    return std::nullopt;
}
constexpr bool is_position(channel c) noexcept { return c <= channel::z_position; }
constexpr axis channel_axis(channel c) noexcept { return axis(int(c) % 3); }

/// The channels of one joint, in file order. Any subset of the six, each at most once.
struct joint_channels {
    std::vector<channel> list;

    bool has_position() const noexcept {
        return std::any_of(list.begin(), list.end(), [](channel c) { return is_position(c); });
    }
    std::size_t rotation_count() const noexcept {
        return std::size_t(std::count_if(list.begin(), list.end(), [](channel c) { return !is_position(c); }));
    }
    /// The rotation axes in file order, completed to a full order when fewer than three are listed
    /// (missing axes appended in X, Y, Z order); nullopt when the joint has no rotation channel.
    std::optional<euler_order> rotation_order() const noexcept {
        std::array<axis, 3> a{};
        std::size_t n = 0;
        for (channel c : list)
            if (!is_position(c)) a[n++] = channel_axis(c);
        if (n == 0) return std::nullopt;
        for (int k = 0; k < 3 && n < 3; ++k)
            if (std::find(a.begin(), a.begin() + std::ptrdiff_t(n), axis(k)) == a.begin() + std::ptrdiff_t(n))
                a[n++] = axis(k);
        return euler_order{a};
    }
    /// The canonical writable form: Xposition Yposition Zposition if any position channel, then
    /// three rotation channels in rotation_order() (or none).
    joint_channels completed() const {
        joint_channels out;
        if (has_position()) out.list = {channel::x_position, channel::y_position, channel::z_position};
        if (auto o = rotation_order())
            for (axis a : o->axes) out.list.push_back(channel(3 + int(a)));
        return out;
    }
};

/// A layout for motion that did not come from a BVH file: position channels on the roots (and on
/// `animated` joints), three rotation channels in `order` everywhere.
inline std::vector<joint_channels> default_channels(const skeleton& s, euler_order order = {},
                                                    const std::vector<bool>& animated = {}) {
    std::vector<joint_channels> out(s.size());
    for (std::size_t j = 0; j < s.size(); ++j) {
        if (s.parents[j] < 0 || (j < animated.size() && animated[j]))
            out[j].list = {channel::x_position, channel::y_position, channel::z_position};
        for (axis a : order.axes) out[j].list.push_back(channel(3 + int(a)));
    }
    return out;
}

struct document {
    skeleton skel;                       // meters
    clip motion;                         // meters, radians inside the quaternions
    std::vector<joint_channels> channels;
    double meters_per_unit = 1.0;        // the file's length unit (0.01 for centimeters)

    std::size_t channel_count() const noexcept {
        std::size_t n = 0;
        for (const auto& c : channels) n += c.list.size();
        return n;
    }
};

}  // namespace s2m::bvh
