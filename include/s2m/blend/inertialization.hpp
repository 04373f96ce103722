// Inertialisation (Bollo 2016; Holden's spring formulation): at a transition the output jumps to the
// new motion, and the difference between what was being shown and the new motion (an offset in
// value and velocity per rotation and per vector) is added back and decays to zero with a critically
// damped spring. Unlike a cross-fade it needs only the new motion, so the old one can stop at once.
//
//   s2m::inertializer<double> in(joints, 1);
//   in.transition(shown_rot, shown_rot_vel, new_rot, new_rot_vel, shown_vec, shown_vec_vel, new_vec, new_vec_vel);
//   every frame: in.update(dt); in.apply(rot, vec);   // rot, vec: the new motion's frame, in place
//
// Rotations are offsets q_off with shown = q_off * new, decayed in their scaled-angle-axis form.
// Velocities are angular (scaled angle axis per second) and linear, in the same frame as the values.
// No allocation after construction.
#pragma once

#include <s2m/core/math.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace s2m {

/// Scaled angle axis of a rotation (the shorter way round) and back.
template <class T> vec3<T> quat_log(quat<T> q) {
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    const vec3<T> v = q.vec();
    const T s = v.norm();
    if (s < T(1e-8)) return v * T(2);
    return v * (T(2) * std::atan2(s, q.w()) / s);
}
template <class T> quat<T> quat_exp(const vec3<T>& v) {
    const T a = v.norm();
    if (a < T(1e-8)) return quat<T>(T(1), v.x() / 2, v.y() / 2, v.z() / 2).normalized();
    const vec3<T> axis = v / a;
    return quat<T>(Eigen::AngleAxis<T>(a, axis));
}
/// Angular velocity taking a to b in dt, in the frame the rotations are expressed in.
template <class T> vec3<T> angular_velocity(const quat<T>& a, const quat<T>& b, T dt) {
    return quat_log<T>(b * a.conjugate()) / dt;
}

/// Decays (x, v) of a critically damped spring toward 0 over dt; half-life in seconds.
template <class T, class V> void decay_spring(V& x, V& v, T halflife, T dt) {
    const T y = T(4 * 0.69314718055994531) / (halflife + T(1e-5)) / T(2);
    const V j1 = v + x * y;
    const T e = std::exp(-y * dt);
    x = (x + j1 * dt) * e;
    v = (v - j1 * (y * dt)) * e;
}

/// How a transition's velocity offsets start.
enum class inertial_velocity {
    full,           ///< the whole velocity difference: the output's velocity is continuous (Holden)
    toward_offset,  ///< only the part along the offset that closes it (Bollo 2016): the offset never
                    ///< grows, so a limb swinging away from the new pose does not swing on past it
                    ///< and back (which doubles its speed); the velocity may change at the cut
};

/// The initial velocity offset v for offset x under `mode`.
template <class T> vec3<T> initial_velocity_offset(const vec3<T>& x, const vec3<T>& v, inertial_velocity mode) {
    if (mode == inertial_velocity::full) return v;
    const T n = x.norm();
    if (n < T(1e-9)) return vec3<T>::Zero();
    const vec3<T> axis = x / n;
    return axis * std::min(T(0), v.dot(axis));
}

template <class T> class inertializer {
public:
    inertializer() = default;
    inertializer(std::size_t rotations, std::size_t vectors)
        : rot_x_(rotations, vec3<T>::Zero()), rot_v_(rotations, vec3<T>::Zero()),
          vec_x_(vectors, vec3<T>::Zero()), vec_v_(vectors, vec3<T>::Zero()) {}

    T halflife = T(0.1);  ///< seconds for an offset to halve (about 0.3 s to fade out)
    inertial_velocity rotation_velocity = inertial_velocity::full;  ///< of the rotation offsets
    inertial_velocity vector_velocity = inertial_velocity::full;    ///< of the vector offsets

    /// Starts a transition from what is shown (values and velocities) to the new motion.
    /// Offsets still decaying are folded in, since `shown` already includes them.
    void transition(std::span<const quat<T>> shown_rot, std::span<const vec3<T>> shown_rot_vel,
                    std::span<const quat<T>> new_rot, std::span<const vec3<T>> new_rot_vel,
                    std::span<const vec3<T>> shown_vec, std::span<const vec3<T>> shown_vec_vel,
                    std::span<const vec3<T>> new_vec, std::span<const vec3<T>> new_vec_vel) noexcept {
        for (std::size_t i = 0; i < rot_x_.size(); ++i) {
            rot_x_[i] = quat_log<T>(shown_rot[i] * new_rot[i].conjugate());
            rot_v_[i] = initial_velocity_offset<T>(rot_x_[i], shown_rot_vel[i] - new_rot_vel[i], rotation_velocity);
        }
        for (std::size_t i = 0; i < vec_x_.size(); ++i) {
            vec_x_[i] = shown_vec[i] - new_vec[i];
            vec_v_[i] = initial_velocity_offset<T>(vec_x_[i], shown_vec_vel[i] - new_vec_vel[i], vector_velocity);
        }
    }

    /// Moves the offsets dt seconds toward zero.
    void update(T dt) noexcept {
        for (std::size_t i = 0; i < rot_x_.size(); ++i) decay_spring(rot_x_[i], rot_v_[i], halflife, dt);
        for (std::size_t i = 0; i < vec_x_.size(); ++i) decay_spring(vec_x_[i], vec_v_[i], halflife, dt);
    }

    /// Adds the current offsets to a frame of the new motion, in place.
    void apply(std::span<quat<T>> rot, std::span<vec3<T>> vec) const noexcept {
        for (std::size_t i = 0; i < rot_x_.size(); ++i) rot[i] = (quat_exp<T>(rot_x_[i]) * rot[i]).normalized();
        for (std::size_t i = 0; i < vec_x_.size(); ++i) vec[i] += vec_x_[i];
    }

    /// Moves the offsets dt seconds toward zero, except the rotations flagged in `slowed` (one flag
    /// per rotation), which move slow_dt (a decay slowed for some joints, e.g. to cap how fast a
    /// fading offset may move an arm).
    void update(T dt, T slow_dt, std::span<const unsigned char> slowed) noexcept {
        for (std::size_t i = 0; i < rot_x_.size(); ++i) decay_spring(rot_x_[i], rot_v_[i], halflife, slowed[i] ? slow_dt : dt);
        for (std::size_t i = 0; i < vec_x_.size(); ++i) decay_spring(vec_x_[i], vec_v_[i], halflife, dt);
    }

    /// Adds the offsets as update(dt, slow_dt, slowed) would leave them to a frame, in place,
    /// leaving the state as it is (to try a decay before committing to it).
    void apply_after(T dt, T slow_dt, std::span<const unsigned char> slowed, std::span<quat<T>> rot,
                     std::span<vec3<T>> vec) const noexcept {
        for (std::size_t i = 0; i < rot_x_.size(); ++i) {
            vec3<T> x = rot_x_[i], v = rot_v_[i];
            decay_spring(x, v, halflife, slowed[i] ? slow_dt : dt);
            rot[i] = (quat_exp<T>(x) * rot[i]).normalized();
        }
        for (std::size_t i = 0; i < vec_x_.size(); ++i) {
            vec3<T> x = vec_x_[i], v = vec_v_[i];
            decay_spring(x, v, halflife, dt);
            vec[i] += x;
        }
    }

    /// The largest rotation offset left, radians (0 once the transition has faded).
    T largest_rotation_offset() const noexcept {
        T m = 0;
        for (const auto& x : rot_x_) m = std::max(m, x.norm());
        return m;
    }
    /// The largest vector offset left (0 once the transition has faded).
    T largest_vector_offset() const noexcept {
        T m = 0;
        for (const auto& x : vec_x_) m = std::max(m, x.norm());
        return m;
    }
    void clear() noexcept {
        for (auto* v : {&rot_x_, &rot_v_, &vec_x_, &vec_v_})
            for (auto& e : *v) e.setZero();
    }

private:
    std::vector<vec3<T>> rot_x_, rot_v_, vec_x_, vec_v_;
};

}  // namespace s2m
