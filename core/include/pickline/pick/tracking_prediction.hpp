#pragma once
//! \file The tracking pick in prediction (issue 12, section 2; docs/tracking-pick.md, section 7):
//! the earliest meet time at which the whole tracking pick exists within the limits, the pick
//! area and (robot given) the joint limits.
//!
//! The pick, all in the belt frame of the prediction problem (belt along +x at v_c):
//!   1. rise: z from the effector's height to the approach height (effector_z + L_up of the
//!      problem), rest to rest with the vertical limits, x and y at rest (the door path's up
//!      segment, paper Figure 3);
//!   2. intercept: x, y synchronized (z at rest) from rest to the point above the workpiece,
//!      arriving at the meet time T_m with velocity (v_c, 0, 0) (path::plan_intercept);
//!   3. follow: x = x_m + v_c t exactly; z descends L_down to the grip height, rests for the grip,
//!      lifts lift_height (path::plan_follow);
//!   4. leave: x, y synchronized (z at rest) from (v_c, 0, 0) to rest at the leave target at the
//!      lift height (path::plan_leave).
//! Horizontal motion happens only at the approach height or the lift height, as in the door path.
//! The pieces join with equal position, velocity and acceleration.
//!
//! The meet time: the earliest T_m with (a) the intercept feasible (path::earliest_intercept,
//! every axis starts at rest so any later T is reachable for y, z), (b) the whole follow inside one
//! stretch of the pick area along y = y_d (meeting at x_m >= the stretch entry, follow end
//! <= the stretch exit), (c) with a robot: every 1 ms sample of the four pieces within reach and the
//! joint position, velocity and acceleration limits (kinematics::check_joint_feasibility, elbow
//! held). When (c) fails at the earliest (a)+(b) time, later times are scanned in `scan_step` and
//! the first feasible one is refined by bisection to 1e-6 s towards the last infeasible one; a
//! feasible window narrower than the scan step can be missed.
//!
//! Units: mm, s, rad (mm/s, mm/s^2, mm/s^3).

#include <optional>
#include <string_view>
#include <vector>

#include "pickline/common/validation.hpp"
#include "pickline/kinematics/joint_feasibility.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/path/tracking_pick.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::pick {

//! How the robot picks (cell setting /strategy/pick_mode, `simulate --pick-mode`).
enum class PickMode {
  Static,    //!< the paper's pick: the door path ends at rest over the predicted pick point
  Tracking,  //!< meet the workpiece at its velocity, follow it for descent, grip and lift, leave
};

//! "static" or "tracking".
[[nodiscard]] std::string_view to_string(PickMode mode) noexcept;
//! Inverse of to_string(PickMode); nullopt for an unknown name.
[[nodiscard]] std::optional<PickMode> pick_mode_from_string(std::string_view name) noexcept;

//! One tracking pick problem.
struct TrackingPickInput {
  //! E, D, v_c, L_up (rise from E to the approach height), L_down (descent onto the workpiece),
  //! limits (level for x, y; vertical for z) and the pick area, in the belt frame: make it with
  //! cell::prediction_input (or sim::tracking_pick_input). blend_radius and arm are not used.
  PredictionInput problem;
  double effector_z{0.0};     //!< z of E [mm] (the belt and cell frames share z), |.| <= 1e6
  double lift_height{80.0};   //!< lift after the grip while following [mm], in [0, 1e6]
  double grip_time{0.05};     //!< dwell at the grip height while following [s], in [0, 10]
  //! Where the leave stops, at the lift height [mm] (belt frame). Empty: the tool brakes to rest
  //! along the belt (x_end + v_c T_s(v_c) / 2, eq. (6), with the x limits).
  std::optional<Point2> leave_target;
  //! true: x and y get the level limits / sqrt(2) (path::TrackingLimits::from_door_limits), so the
  //! horizontal vector holds the level limits as in the door path; false: each axis the level limits.
  bool hold_norm{true};
  //! The robot with its base in the belt frame (cell::BeltFrame::base_to_belt). Empty: no joint
  //! check (only the limits and the pick area).
  std::optional<kinematics::ScaraParameters> robot;
  //! Joints at E [rad, rad, mm, rad]: the elbow held, the turn hint; q4 is held during the pick.
  //! Empty: the nearest elbow, q4 = 0.
  std::optional<kinematics::JointVector> start_joints;
  double sample_period{1e-3};  //!< T_s of the joint check [s], in [1e-4, 0.1]
  double scan_step{0.01};      //!< meet-time scan step after a joint failure [s], in [1e-4, 1]

  //! Checks every field: "problem." + PredictionInput::validate(), "effector_z", "lift_height",
  //! "grip_time", "leave_target.x", "robot." + ..., "sample_period", "scan_step", and
  //! "problem.conveyor_velocity" when v_c exceeds the x axis' F (level F / sqrt(2) with hold_norm).
  [[nodiscard]] Validation validate() const;
};

//! How a tracking pick plan ended.
enum class TrackingPickStatus {
  Planned,         //!< the plan exists
  InvalidInput,    //!< a field is out of range (see error)
  NoIntersection,  //!< the path y = y_d does not meet the pick area
  AlreadyPassed,   //!< no stretch leaves room for the whole follow downstream of the workpiece
  TooLate,         //!< the tool cannot meet the workpiece early enough for the follow to end in the area
  JointLimit,      //!< meetings in time exist, but every one breaks reach or a joint limit
};

//! "planned", "invalid input", "path misses the pick area", "workpiece has left the pick area",
//! "robot cannot meet the workpiece before it leaves the pick area", "every meeting in time
//! breaks a joint limit".
[[nodiscard]] std::string_view to_string(TrackingPickStatus status) noexcept;

//! A planned tracking pick. Times are since now (the prediction's t = 0, the effector at rest at E).
struct TrackingPickPlan {
  TrackingPickStatus status{TrackingPickStatus::InvalidInput};  //!< planned or why not
  Validation error;               //!< field and message when status == InvalidInput
  double meet_time{0.0};          //!< T_m: the tool is above the workpiece, moving with it [s]
  double earliest_meet{0.0};      //!< the earliest meet of the limits alone (path::earliest_intercept) [s]
  double grip_start{0.0};         //!< end of the descent: the gripper starts closing [s]
  double grip_end{0.0};           //!< start of the lift [s]
  double leave_start{0.0};        //!< end of the follow [s]
  double duration{0.0};           //!< end of the leave: the tool rests at the leave target [s]
  Point2 meeting;                 //!< (x_d + v_c T_m, y_d): where the tool meets the workpiece [mm]
  Point2 grip_point;              //!< the workpiece (= tool) position at grip_start [mm]
  double approach_z{0.0};         //!< z of the intercept [mm]
  double grip_z{0.0};             //!< z of the grip [mm]
  double lift_z{0.0};             //!< z of the leave [mm]
  int stretch{-1};                //!< index of the area stretch of the follow
  bool at_entry{false};           //!< the meeting was moved to the stretch entry (the robot waits)
  int candidates{0};              //!< meet times checked in joint space
  motion::ScurveProfile rise;     //!< z: effector_z -> approach_z, from t = 0
  path::TrackingMove intercept;   //!< from rise.duration to meet_time (z constant)
  path::FollowSegment follow;     //!< from meet_time to leave_start
  path::TrackingMove leave;       //!< from leave_start to duration (z constant)
  Point2 start;                   //!< E [mm]
  double q4{0.0};                 //!< q4 held during the pick [rad]
  kinematics::FeasibilityReport joints;  //!< the joint check of the plan (robot given; else default)

  [[nodiscard]] bool planned() const noexcept { return status == TrackingPickStatus::Planned; }
  //! Tool state at t [s] since now (clamped to [0, duration]); belt frame.
  [[nodiscard]] path::TrackingSample at(double t) const noexcept;
  //! The tool at 0, T_s, 2 T_s, ... and the exact end (rotation = q4, kinematics::RotationMode::Joint);
  //! empty for a period outside [1e-5, 0.1] s.
  [[nodiscard]] kinematics::SampledTrajectory sample(double period) const;
};

//! Plans the tracking pick at the earliest feasible meet time. Never throws for bad input.
[[nodiscard]] TrackingPickPlan plan_tracking_pick(const TrackingPickInput& input);

//! The x, y, z limits of a tracking pick for a problem's door limits (x, y from the level limits,
//! divided by sqrt(2) with hold_norm; z from the vertical ones, or the level ones).
[[nodiscard]] path::TrackingLimits tracking_limits(const PredictionInput& problem, bool hold_norm) noexcept;

}  // namespace pickline::pick
