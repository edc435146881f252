#pragma once
//! \file Timing inside a rest-to-rest S-curve and two minimum-time bounds from rest.
//!
//! These are the pieces the blended door path (docs/blended-door-path.md) needs in its inner loop:
//! the instant at which a time-optimal rest-to-rest profile passes a given position (when z
//! passes the start height), and, for its stated lower bound, the shortest times to reach a
//! distance from rest with a free end state or with zero end velocity only.
//!
//! All take valid limits (MotionLimits::validate() ok) and finite distances; closed forms (a
//! monotone Newton polish on the one cubic piece), no allocation. Units: mm, s.

#include "pickline/motion/scurve.hpp"

namespace pickline::motion {

//! Time [s] at which the time-optimal rest-to-rest profile of length `distance` [mm] (the one
//! plan_scurve and rest_to_rest_duration describe) first reaches `position` [mm]. position <= 0
//! gives 0; position >= distance gives exactly rest_to_rest_duration(distance).
[[nodiscard]] double rest_to_rest_time_at_position(double distance, double position,
                                                   const MotionLimits& limits) noexcept;

//! Position [mm] reached at time t [s] by "full throttle" from rest: jerk +J_max until a_max (or
//! until the velocity must level off at F), hold, jerk -J_max to arrive at F with a = 0, cruise
//! at F. No admissible motion from rest is further along at any instant (docs/blended-door-path.md).
[[nodiscard]] double full_throttle_distance(double time, const MotionLimits& limits) noexcept;

//! Inverse of full_throttle_distance: the shortest time [s] in which any admissible motion from
//! rest covers `distance` [mm] (end velocity and acceleration free).
[[nodiscard]] double full_throttle_time(double distance, const MotionLimits& limits) noexcept;

//! Shortest time [s] from rest to `distance` [mm] arriving with zero velocity and a free
//! (negative) acceleration: full throttle, then the hardest stop (jerk -J_max down to -a_max,
//! hold) without the final jerk ramp back to a = 0. The time to reach an apex, e.g. the top of a
//! door path, when the motion may turn round there without resting.
[[nodiscard]] double apex_arrival_time(double distance, const MotionLimits& limits) noexcept;

}  // namespace pickline::motion
