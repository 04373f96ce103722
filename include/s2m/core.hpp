// The core motion types in one include.
#pragma once

#include <s2m/core/character_frame.hpp>
#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>
#include <s2m/core/euler.hpp>
#include <s2m/core/forward_kinematics.hpp>
#include <s2m/core/math.hpp>
#include <s2m/core/quaternion.hpp>
#include <s2m/core/rotation6d.hpp>
#include <s2m/core/skeleton.hpp>
