#pragma once
//! \file "Reach this position and velocity at time T": per-axis jerk-limited profiles and their
//! time synchronization (issue 12, section 2; docs/tracking-pick.md derives everything).
//!
//! One axis goes from (p0, v0, a = 0) to (p_T, v_T, a = 0). The profiles are the two-sided
//! family of the core S-curve: a velocity change v0 -> v_c (paper eqs. (5)/(7): triangular or
//! trapezoidal acceleration, a = 0 at both ends), a cruise at v_c for t_c >= 0, a change
//! v_c -> v_T. The cruise velocity v_c in [-F, F] is the family's one parameter; it covers the
//! 7-segment peak profiles of plan_scurve (v_c above both end velocities), dips (below both),
//! profiles that keep accelerating or braking (between), and velocity reversals (v_c of the
//! other sign). For a duration T the cruise velocity is found by bisection (T is strictly
//! monotone in v_c on each admissible piece); the minimum duration and the set of all reachable
//! durations come from the roots of "distance without cruise = p_T - p0".
//!
//! The reachable durations of the family are a union of intervals, not always [T_min, inf):
//! some durations in between can be "blocked" (Ruckig's blocked intervals). An axis that starts
//! or ends at rest fills such a gap by resting first (or last) and then running the profile of
//! the longest reachable duration below it, so for it every duration >= T_min is reachable.
//! Otherwise AxisDurations lists the gaps, and synchronization picks the earliest duration every
//! axis can take.
//!
//! Units: mm, s, mm/s, mm/s^2, mm/s^3 (any length unit works, consistently).

#include <array>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "pickline/common/validation.hpp"
#include "pickline/motion/scurve.hpp"

namespace pickline::motion {

//! Largest position magnitude accepted by AxisMoveInput::validate() [mm].
inline constexpr double kMaxAxisPosition = 1.0e6;

//! One axis move between two states with zero acceleration.
struct AxisMoveInput {
  double start_position{0.0};   //!< p0 [mm], |p0| <= 1e6
  double start_velocity{0.0};   //!< v0 [mm/s], |v0| <= F
  double target_position{0.0};  //!< p_T [mm], |p_T| <= 1e6
  double target_velocity{0.0};  //!< v_T [mm/s], |v_T| <= F
  MotionLimits limits;          //!< symmetric limits: |v| <= F, |a| <= a_max, |j| <= J_max

  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const AxisMoveInput&) const = default;
};

//! A closed interval of durations [s]; hi may be +infinity.
struct DurationInterval {
  double lo{0.0};  //!< shortest duration of the interval [s]
  double hi{std::numeric_limits<double>::infinity()};  //!< longest duration [s]
  bool operator==(const DurationInterval&) const = default;
};

//! At most this many separate duration intervals are reported for one axis.
inline constexpr int kMaxDurationIntervals = 8;

//! Every duration one axis can take (a union of disjoint intervals, sorted; the last is unbounded).
struct AxisDurations {
  std::array<DurationInterval, kMaxDurationIntervals> intervals{};  //!< sorted, disjoint
  int count{0};                                                     //!< number of intervals used

  //! The minimum duration T_min [s] (+inf when count == 0).
  [[nodiscard]] double minimum() const noexcept;
  //! True when `duration` [s] lies in an interval (1e-12 relative slack).
  [[nodiscard]] bool contains(double duration) const noexcept;
  //! The smallest reachable duration >= `duration` [s].
  [[nodiscard]] double earliest_from(double duration) const noexcept;
};

//! The reachable durations of one axis. `input` must be valid.
[[nodiscard]] AxisDurations axis_durations(const AxisMoveInput& input);

//! One instant of an axis profile.
struct AxisSample {
  double t{0.0};         //!< time since the start [s]
  double position{0.0};  //!< p [mm]
  double velocity{0.0};  //!< v [mm/s]
  double acceleration{0.0};  //!< a [mm/s^2]
  double jerk{0.0};      //!< j [mm/s^3] (of the segment that contains t)
};

//! A planned axis profile: an optional rest, side v0 -> v_c (t1..t3), cruise (t4), side
//! v_c -> v_T (t5..t7), an optional rest.
struct AxisProfile {
  AxisMoveInput input;                       //!< the problem
  double rest_before{0.0};                   //!< rest at p0 before t1 (only when v0 = 0) [s]
  std::array<double, 7> durations{};         //!< t1..t7 [s]
  std::array<double, 7> jerks{};             //!< jerk of each segment [mm/s^3]
  std::array<AxisSample, 8> boundaries{};    //!< state at each segment start, then the end of t7, on the profile clock
  double rest_after{0.0};                    //!< rest at p_T after t7 (only when v_T = 0) [s]
  double cruise_velocity{0.0};               //!< v_c [mm/s]
  double duration{0.0};                      //!< rest_before + t1 + ... + t7 + rest_after [s]

  //! State at time t [s], clamped to [0, duration]; exact integration of constant jerk.
  [[nodiscard]] AxisSample at(double t) const noexcept;
  //! Samples at 0, T_s, 2 T_s, ... and the exact end; empty for an invalid period
  //! (see validate_sampling).
  [[nodiscard]] std::vector<AxisSample> sample(double period) const;
};

//! Outcome of an axis or synchronized plan.
enum class SyncStatus {
  Ok,                    //!< planned
  InvalidInput,          //!< a field is out of range (see error)
  BelowMinimumDuration,  //!< the requested duration is shorter than an axis' minimum (see error)
  DurationBlocked,       //!< the requested duration falls in a blocked interval of an axis (see error)
};

//! Result of plan_axis().
struct AxisPlanResult {
  SyncStatus status{SyncStatus::InvalidInput};
  Validation error;            //!< field and message when status != Ok
  AxisDurations durations;     //!< the axis' reachable durations (when the input was valid)
  AxisProfile profile;         //!< valid only when status == Ok

  [[nodiscard]] bool ok() const noexcept { return status == SyncStatus::Ok; }
};

//! Plans one axis: with `duration` it arrives exactly then (or reports why it cannot), without it
//! in the minimum time of the family. Never throws for bad input.
[[nodiscard]] AxisPlanResult plan_axis(const AxisMoveInput& input, std::optional<double> duration = std::nullopt);

//! Several axes synchronized to one duration.
struct SynchronizedProfile {
  double duration{0.0};             //!< common duration T [s]
  std::vector<AxisProfile> axes;    //!< one profile per input axis, all of duration T

  //! State of axis k at time t [s].
  [[nodiscard]] AxisSample at(std::size_t axis, double t) const noexcept { return axes[axis].at(t); }
};

//! Result of plan_synchronized().
struct SyncPlanResult {
  SyncStatus status{SyncStatus::InvalidInput};
  Validation error;              //!< field ("axes[k]....") and message when status != Ok
  std::vector<AxisDurations> durations;  //!< reachable durations per axis (when the inputs were valid)
  SynchronizedProfile profile;   //!< valid only when status == Ok

  [[nodiscard]] bool ok() const noexcept { return status == SyncStatus::Ok; }
};

//! Synchronizes the axes: with `duration` all arrive exactly then (or the status says which axis
//! cannot), without it at the earliest duration every axis can take (>= the largest minimum,
//! skipping blocked intervals). At most 16 axes. Never throws for bad input.
[[nodiscard]] SyncPlanResult plan_synchronized(std::span<const AxisMoveInput> axes,
                                               std::optional<double> duration = std::nullopt);

}  // namespace pickline::motion
