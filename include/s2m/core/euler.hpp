// Euler angles in any of the 12 axis orders (6 Tait-Bryan, 6 proper Euler).
//
// Convention: an order "ZXY" with angles (a, b, c) is the rotation R = Rz(a) * Rx(b) * Ry(c), i.e.
// intrinsic rotations about the moving axes in the listed order. This is how BVH composes its
// rotation channels ("CHANNELS 3 Zrotation Xrotation Yrotation") and how Eigen's eulerAngles()
// reports them. Angles are radians; the io layer converts file degrees.
#pragma once

#include <s2m/core/math.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace s2m {

enum class axis : std::uint8_t { x = 0, y = 1, z = 2 };

struct euler_order {
    std::array<axis, 3> axes{axis::z, axis::x, axis::y};

    constexpr bool valid() const noexcept { return axes[0] != axes[1] && axes[1] != axes[2]; }
    /// Three distinct axes (XYZ, ZXY, ...) as opposed to proper Euler (ZXZ, YXY, ...).
    constexpr bool is_tait_bryan() const noexcept { return valid() && axes[0] != axes[2]; }

    std::string name() const {
        std::string s(3, ' ');
        for (int i = 0; i < 3; ++i) s[std::size_t(i)] = char('X' + int(axes[std::size_t(i)]));
        return s;
    }
    /// "ZXY", "zxy", "XYX", ...; nullopt for anything else (wrong length, letters, or a repeated
    /// neighbour such as "XXY").
    static constexpr std::optional<euler_order> parse(std::string_view s) noexcept {
        if (s.size() != 3) return std::nullopt;
        euler_order o;
        for (std::size_t i = 0; i < 3; ++i) {
            const char c = char(s[i] | 0x20);  // lower case
            if (c < 'x' || c > 'z') return std::nullopt;
            o.axes[i] = axis(c - 'x');
        }
        if (!o.valid()) return std::nullopt;
        return o;
    }
    friend constexpr bool operator==(const euler_order&, const euler_order&) = default;
};

/// Every valid order: the 6 Tait-Bryan ones first.
inline constexpr std::array<euler_order, 12> all_euler_orders{{
    {{axis::x, axis::y, axis::z}}, {{axis::x, axis::z, axis::y}}, {{axis::y, axis::x, axis::z}},
    {{axis::y, axis::z, axis::x}}, {{axis::z, axis::x, axis::y}}, {{axis::z, axis::y, axis::x}},
    {{axis::x, axis::y, axis::x}}, {{axis::x, axis::z, axis::x}}, {{axis::y, axis::x, axis::y}},
    {{axis::y, axis::z, axis::y}}, {{axis::z, axis::x, axis::z}}, {{axis::z, axis::y, axis::z}},
}};

/// The rotation by `angle` radians about one coordinate axis.
template <class T> quat<T> axis_rotation(axis a, T angle) {
    const T h = angle * T(0.5);
    const T s = std::sin(h);
    quat<T> q(std::cos(h), T(0), T(0), T(0));
    q.vec()[int(a)] = s;
    return q;
}

template <class T> quat<T> euler_to_quaternion(const vec3<T>& angles, euler_order order) {
    return axis_rotation(order.axes[0], angles[0]) * axis_rotation(order.axes[1], angles[1]) *
           axis_rotation(order.axes[2], angles[2]);
}

template <class T> mat3<T> euler_to_matrix(const vec3<T>& angles, euler_order order) {
    return euler_to_quaternion(angles, order).toRotationMatrix();
}

namespace detail {
template <class T> T wrap_pi(T a) {  // into (-pi, pi]
    a = std::remainder(a, T(2) * pi_v<T>);
    return a <= -pi_v<T> ? a + T(2) * pi_v<T> : a;
}
template <class T> T nearest_turn(T a, T reference) {  // a + 2*pi*k closest to reference
    return reference + wrap_pi(a - reference);
}
}  // namespace detail

/// The principal angles of a rotation matrix: for Tait-Bryan orders the middle angle is in
/// [-pi/2, pi/2], for proper Euler orders in [0, pi]; the outer angles are in (-pi, pi]. At gimbal
/// lock the split between the outer angles is arbitrary but the product is exact.
template <class T> vec3<T> matrix_to_euler(const mat3<T>& m, euler_order order) {
    // Eigen decomposes every order robustly; it reports the first angle in [0, pi]. Move to the
    // equivalent solution with the conventional middle-angle range instead.
    vec3<T> e = m.eulerAngles(int(order.axes[0]), int(order.axes[1]), int(order.axes[2]));
    const bool tb = order.is_tait_bryan();
    const bool middle_ok = tb ? std::abs(e[1]) <= pi_v<T> / 2 : e[1] >= T(0);
    if (!middle_ok) e = vec3<T>(e[0] + pi_v<T>, (tb ? pi_v<T> : T(0)) - e[1], e[2] + pi_v<T>);
    return vec3<T>(detail::wrap_pi(e[0]), detail::wrap_pi(e[1]), detail::wrap_pi(e[2]));
}

/// Of all angle triples that give `m` (the two solutions, each angle up to whole turns), the one
/// closest to `reference`. Writing animation curves frame by frame with the previous frame as
/// reference keeps them continuous, so that tools which interpolate Euler curves see no flips.
template <class T>
vec3<T> matrix_to_euler_near(const mat3<T>& m, euler_order order, const vec3<T>& reference) {
    const vec3<T> a = matrix_to_euler(m, order);
    const vec3<T> b(a[0] + pi_v<T>, (order.is_tait_bryan() ? pi_v<T> : T(0)) - a[1], a[2] + pi_v<T>);
    vec3<T> best;
    T best_d = std::numeric_limits<T>::infinity();
    for (const vec3<T>& s : {a, b}) {
        const vec3<T> c(detail::nearest_turn(s[0], reference[0]), detail::nearest_turn(s[1], reference[1]),
                        detail::nearest_turn(s[2], reference[2]));
        const T d = (c - reference).squaredNorm();
        if (d < best_d) best_d = d, best = c;
    }
    return best;
}

template <class T> vec3<T> quaternion_to_euler(const quat<T>& q, euler_order order) {
    return matrix_to_euler<T>(q.normalized().toRotationMatrix(), order);
}
template <class T>
vec3<T> quaternion_to_euler_near(const quat<T>& q, euler_order order, const vec3<T>& reference) {
    return matrix_to_euler_near<T>(q.normalized().toRotationMatrix(), order, reference);
}

}  // namespace s2m
