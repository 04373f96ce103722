// The character frame: where the character stands on the ground and which way it faces.
//
// Origin: the root joint's (for Bandai: the Hips') global position projected on the floor (y = 0).
// Facing: a local axis of that joint (Bandai: the Hips' +Z, data README) projected on the floor.
// Axes of the frame: +Y up, +Z the facing, +X = Y x Z (the character's left). Matching features,
// trajectories and the transition network all work in this frame, so motion is compared
// independently of where in the world and in which direction it was captured.
#pragma once

#include <s2m/core/math.hpp>

#include <cmath>

namespace s2m {

template <class T> struct character_frame {
    vec2<T> position = vec2<T>::Zero();      // (x, z) on the ground, meters
    vec2<T> facing = vec2<T>(T(0), T(1));    // unit (x, z)

    /// Heading angle: 0 facing +Z, positive turning +Z toward +X (a right-handed turn about +Y).
    T yaw() const { return std::atan2(facing.x(), facing.y()); }
    quat<T> rotation() const { return quat<T>(Eigen::AngleAxis<T>(yaw(), vec3<T>::UnitY())); }

    vec3<T> origin() const { return {position.x(), T(0), position.y()}; }

    /// World point -> character frame.
    vec3<T> to_local(const vec3<T>& p) const { return local_direction(vec3<T>(p - origin())); }
    /// World direction (velocity, axis) -> character frame.
    vec3<T> local_direction(const vec3<T>& d) const {
        // Inverse of the rotation about +Y by yaw: x' = x cos - z sin, z' = x sin + z cos,
        // written with the facing (sin, cos) directly.
        const T s = facing.x(), c = facing.y();
        return {c * d.x() - s * d.z(), d.y(), s * d.x() + c * d.z()};
    }
    vec3<T> to_world(const vec3<T>& p) const { return world_direction(p) + origin(); }
    vec3<T> world_direction(const vec3<T>& d) const {
        const T s = facing.x(), c = facing.y();
        return {c * d.x() + s * d.z(), d.y(), -s * d.x() + c * d.z()};
    }
    /// Ground point (x, z) -> character frame (x, z).
    vec2<T> ground_to_local(const vec2<T>& g) const {
        const vec3<T> l = to_local(vec3<T>(g.x(), T(0), g.y()));
        return {l.x(), l.z()};
    }
    /// Ground direction (x, z) -> character frame (x, z).
    vec2<T> ground_direction_to_local(const vec2<T>& g) const {
        const vec3<T> l = local_direction(vec3<T>(g.x(), T(0), g.y()));
        return {l.x(), l.z()};
    }
};

/// The character frame of a root joint with global rotation `rotation` at global `position`.
/// `forward_axis` is the joint's local axis that points where the character walks. When that axis
/// is (nearly) vertical, as in a deep bow or lying down, the facing is ill-defined and
/// `fallback_facing` (say, the previous frame's facing) is used instead.
template <class T>
character_frame<T> make_character_frame(const vec3<T>& position, const quat<T>& rotation,
                                        const vec3<T>& forward_axis = vec3<T>::UnitZ(),
                                        const vec2<T>& fallback_facing = vec2<T>(T(0), T(1))) {
    character_frame<T> f;
    f.position = {position.x(), position.z()};
    const vec3<T> fw = rotation * forward_axis;
    const vec2<T> g(fw.x(), fw.z());
    const T n = g.norm();
    f.facing = n > T(1e-3) ? vec2<T>(g / n) : vec2<T>(fallback_facing.normalized());
    return f;
}

}  // namespace s2m
