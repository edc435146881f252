#pragma once
//! \file Building blocks of the tracking pick (issue 12, section 2; docs/tracking-pick.md).
//!
//! The tool meets a workpiece that moves at v_c along +x (the belt), matching its velocity at the
//! meeting instant, follows it at exactly v_c during the descent, the grip and the lift, then
//! leaves. Three plain pieces, each with the state at any instant and sampling:
//!   - intercept: from rest at P to the meeting point with velocity (v_c, 0, 0) at time T;
//!     x, y, z are per-axis jerk-limited profiles synchronized to T (motion::plan_synchronized);
//!   - follow: x = x_m + v_c t, y constant, z: rest-to-rest descent, rest (grip), rest-to-rest
//!     lift (vertical limits);
//!   - leave: from the follow's end state (moving at v_c along x) to a target at rest, synchronized.
//! Consecutive pieces join with equal position, velocity and acceleration (zero acceleration at
//! every junction), so the whole pick is one jerk-limited motion.
//!
//! Limits are per axis (x, y, z). The horizontal vector can then reach sqrt(2) times the
//! per-axis x/y limits; TrackingLimits::from_door_limits divides the level limits by sqrt(2)
//! when the level limits must hold for the horizontal vector as in the door path.
//!
//! The intercept and the leave do not hold door clearances (no start / end height): they move all
//! axes at once. Combining them with the blended door's vertical profile is later work.
//!
//! Units: mm, s, mm/s, mm/s^2, mm/s^3; cell frame, belt along +x.

#include <optional>
#include <vector>

#include "pickline/common/validation.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/motion/synchronized_profile.hpp"
#include "pickline/path/door_path.hpp"

namespace pickline::path {

//! A velocity in the cell frame.
struct Velocity3 {
  double x{0.0};  //!< along x [mm/s]
  double y{0.0};  //!< along y [mm/s]
  double z{0.0};  //!< along z [mm/s]
  bool operator==(const Velocity3&) const = default;
};

//! Per-axis limits of a tracking move.
struct TrackingLimits {
  motion::MotionLimits x;  //!< limits of the x axis (belt direction)
  motion::MotionLimits y;  //!< limits of the y axis
  motion::MotionLimits z;  //!< limits of the z axis

  //! x, y from the level limits divided by sqrt(2) (so |horizontal| <= level limits), z from the
  //! vertical limits. With hold_norm = false x and y get the level limits themselves.
  [[nodiscard]] static TrackingLimits from_door_limits(const DoorPathLimits& limits, bool hold_norm = true);
  //! Checks the three sets; fields are "x.max_velocity (F)", ...
  [[nodiscard]] Validation validate() const;
  bool operator==(const TrackingLimits&) const = default;
};

//! One state of the tool (position, velocity, acceleration, jerk) at one instant.
struct TrackingSample {
  double t{0.0};   //!< time since the start of the piece [s]
  double x{0.0};   //!< x [mm]
  double y{0.0};   //!< y [mm]
  double z{0.0};   //!< z [mm]
  double vx{0.0};  //!< velocity x [mm/s]
  double vy{0.0};  //!< velocity y [mm/s]
  double vz{0.0};  //!< velocity z [mm/s]
  double ax{0.0};  //!< acceleration x [mm/s^2]
  double ay{0.0};  //!< acceleration y [mm/s^2]
  double az{0.0};  //!< acceleration z [mm/s^2]
  double jx{0.0};  //!< jerk x [mm/s^3]
  double jy{0.0};  //!< jerk y [mm/s^3]
  double jz{0.0};  //!< jerk z [mm/s^3]
};

//! A synchronized three-axis move (intercept or leave).
struct TrackingMove {
  double duration{0.0};                 //!< T [s]
  motion::SynchronizedProfile profile;  //!< axes 0, 1, 2 = x, y, z

  //! State at t [s] (clamped to [0, T]).
  [[nodiscard]] TrackingSample at(double t) const noexcept;
  //! Samples at 0, T_s, ... and the exact end; empty for an invalid period.
  [[nodiscard]] std::vector<TrackingSample> sample(double period) const;
};

//! Result of plan_intercept() / plan_leave().
struct TrackingResult {
  motion::SyncStatus status{motion::SyncStatus::InvalidInput};
  Validation error;   //!< field and message when status != Ok
  TrackingMove move;  //!< valid only when status == Ok
  [[nodiscard]] bool ok() const noexcept { return status == motion::SyncStatus::Ok; }
};

//! The intercept: from rest at `start` to `meeting` with velocity (v_c, 0, 0) at the meeting time.
struct InterceptInput {
  Point3 start;                        //!< tool position, at rest [mm]
  Point3 meeting;                      //!< tool position at the meeting instant (above the workpiece) [mm]
  double belt_velocity{100.0};         //!< v_c, belt velocity along +x [mm/s], |v_c| <= limits.x.max_velocity
  std::optional<double> meeting_time;  //!< T since the start [s]; nullopt: the earliest the axes allow
  TrackingLimits limits;               //!< per-axis limits

  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
};

//! Plans the intercept. With meeting_time the tool arrives exactly then (status
//! BelowMinimumDuration with the minimum in the message when it cannot be that early).
[[nodiscard]] TrackingResult plan_intercept(const InterceptInput& input);

//! Where a workpiece is: now at (x, y), moving at v_c along +x.
struct WorkpieceTrack {
  double x{0.0};               //!< x now [mm]
  double y{0.0};               //!< y [mm]
  double belt_velocity{100.0}; //!< v_c [mm/s] along +x
};

//! Outcome of earliest_intercept().
enum class InterceptSearchStatus {
  Found,              //!< meeting_time and meeting are set
  NoneWithinHorizon,  //!< no feasible meeting before the horizon
  InvalidInput,       //!< a field is out of range (see error)
};

//! Result of earliest_intercept().
struct EarliestIntercept {
  InterceptSearchStatus status{InterceptSearchStatus::InvalidInput};
  Validation error;          //!< field and message when status == InvalidInput
  double meeting_time{0.0};  //!< T [s] since now
  Point3 meeting;            //!< (x + v_c T, y, meeting_z) [mm]
};

//! The earliest meeting with `workpiece`: the smallest T at which the intercept from rest at
//! `start` to (x + v_c T, y, meeting_z) with velocity (v_c, 0, 0) can arrive. Each axis starts
//! at rest, so each can arrive at any T >= its minimum; x's minimum depends on T through the
//! meeting point. A scan of `step` [s] from the y/z minimum up to `horizon` [s], then bisection to
//! 1e-12 s at the first feasible step (a feasible window narrower than `step` can be missed).
[[nodiscard]] EarliestIntercept earliest_intercept(const Point3& start, const WorkpieceTrack& workpiece, double meeting_z,
                                                   const TrackingLimits& limits, double horizon = 10.0,
                                                   double step = 1e-3);

//! The follow: on the workpiece for descent, grip and lift.
struct FollowInput {
  Point3 meeting;               //!< tool position at the meeting instant [mm]
  double belt_velocity{100.0};  //!< v_c [mm/s] along +x
  double descent{20.0};         //!< descent from the meeting height to the grip height [mm], in [0, 1e6]
  double grip_time{0.05};       //!< rest at the grip height while the gripper closes [s], in [0, 1e3]
  double lift{20.0};            //!< lift after the grip [mm], in [0, 1e6]
  motion::MotionLimits z_limits;  //!< limits of the descent and the lift

  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
};

//! A planned follow segment.
struct FollowSegment {
  FollowInput input;                      //!< the problem
  motion::ScurveProfile descent_profile;  //!< z down, from t = 0
  motion::ScurveProfile lift_profile;     //!< z up, from t_grip_end
  double t_grip_start{0.0};               //!< end of the descent [s]
  double t_grip_end{0.0};                 //!< start of the lift [s]
  double duration{0.0};                   //!< descent + grip + lift [s]

  //! State at t [s] (clamped to [0, duration]); x = x_m + v_c t exactly.
  [[nodiscard]] TrackingSample at(double t) const noexcept;
  //! Samples at 0, T_s, ... and the exact end; empty for an invalid period.
  [[nodiscard]] std::vector<TrackingSample> sample(double period) const;
};

//! Result of plan_follow().
struct FollowResult {
  motion::SyncStatus status{motion::SyncStatus::InvalidInput};
  Validation error;       //!< field and message when status != Ok
  FollowSegment segment;  //!< valid only when status == Ok
  [[nodiscard]] bool ok() const noexcept { return status == motion::SyncStatus::Ok; }
};

//! Plans the follow segment. Never throws for bad input.
[[nodiscard]] FollowResult plan_follow(const FollowInput& input);

//! The leave: from the follow's end (moving at (v_c, 0, 0)) to a target at rest.
struct LeaveInput {
  Point3 start;                    //!< tool position at the end of the follow [mm]
  double belt_velocity{100.0};     //!< v_c [mm/s], the x velocity at the start
  Point3 target;                   //!< where to stop [mm]
  std::optional<double> duration;  //!< T [s]; nullopt: the earliest the axes allow
  TrackingLimits limits;           //!< per-axis limits

  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
};

//! Plans the leave. Never throws for bad input.
[[nodiscard]] TrackingResult plan_leave(const LeaveInput& input);

}  // namespace pickline::path
