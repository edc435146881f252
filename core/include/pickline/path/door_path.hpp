#pragma once
//! \file The "door" pick path of the paper's Figure 3 and its time model, eq. (1).
//!
//! Geometry (all in one vertical plane through the start and the target):
//!   P1 start -> up L_up -> P2 (corner) -> level -> P3 (corner) -> down L_down -> P4 target.
//! Each corner is rounded by a quarter arc of radius r (r = 0: sharp corners):
//!   P5 = arc start on P1P2, P6 = arc end on P2P3, P7 = arc start on P2P3, P8 = arc end on P3P4.
//!
//! Time model (paper eq. (1)): T_total = T_up + T_level + T_down, each a rest-to-rest S-curve
//! along the path's arc length:
//!   T_up    : P1 -> P5, straight, length L_up - r,                 vertical limits
//!   T_level : P5 -> P8, arc + level + arc, length L_level + (pi - 2) r, level limits
//!   T_down  : P8 -> P4, straight, length L_down - r,               vertical limits
//! With r = 0 this is exactly the paper's up / level / down split (P5 = P2, P8 = P3).
//! The effector stops (v = 0) at P5 and P8, as the paper's segment times imply.
//! docs/prediction.md discusses why the arcs belong to the level segment.
//!
//! Units: mm, s, mm/s, mm/s^2, mm/s^3.

#include <optional>
#include <vector>

#include "pickline/common/validation.hpp"
#include "pickline/motion/scurve.hpp"

namespace pickline::path {

//! Largest height, radius and coordinate magnitude accepted by validate() [mm].
inline constexpr double kMaxCoordinate = 1.0e6;

//! A point in the robot frame.
struct Point3 {
  double x{0.0};  //!< x [mm] (conveyor direction)
  double y{0.0};  //!< y [mm]
  double z{0.0};  //!< z [mm] (up)
  bool operator==(const Point3&) const = default;
};

//! Limits of the door path: level (horizontal) limits and optional separate vertical limits.
struct DoorPathLimits {
  motion::MotionLimits level;                    //!< F, a_max, J_max of the level segment P5P8
  std::optional<motion::MotionLimits> vertical;  //!< limits of P1P5 and P8P4; nullopt = level

  //! The limits used for the vertical segments (vertical if set, else level).
  [[nodiscard]] const motion::MotionLimits& vertical_limits() const noexcept {
    return vertical ? *vertical : level;
  }
  //! Checks both sets; fields are reported as "level.max_velocity", "vertical.max_jerk", ...
  [[nodiscard]] Validation validate() const;
  bool operator==(const DoorPathLimits&) const = default;
};

//! Segment times and lengths of the door time model, eq. (1).
struct DoorTimes {
  double t_up{0.0};           //!< T_up, rest-to-rest time of P1P5 [s]
  double t_level{0.0};        //!< T_level, rest-to-rest time of P5P8 [s]
  double t_down{0.0};         //!< T_down, rest-to-rest time of P8P4 [s]
  double t_total{0.0};        //!< T_total = T_up + T_level + T_down [s]
  double up_length{0.0};      //!< path length of P1P5 = L_up - r_eff [mm]
  double level_length{0.0};   //!< path length of P5P8 = L_level + (pi - 2) r_eff [mm]
  double down_length{0.0};    //!< path length of P8P4 = L_down - r_eff [mm]
  double blend_radius{0.0};   //!< r_eff = min(r, L_up, L_down, L_level / 2) actually used [mm]
  bool operator==(const DoorTimes&) const = default;
};

//! Eq. (1) for a level (horizontal) distance L_level [mm], heights L_up, L_down [mm] and arc
//! radius r [mm]. The radius is shrunk to fit (r_eff above). Inputs must be finite, >= 0, and
//! the limits valid. Closed form, no allocation: the inner loop of pick prediction.
[[nodiscard]] DoorTimes door_times(double level_distance, double up_height, double down_height,
                                   double blend_radius, const DoorPathLimits& limits) noexcept;

//! One door-path planning problem.
struct DoorPathInput {
  Point3 start;                  //!< P1, current effector position [mm]
  double target_x{0.0};          //!< x of the pick point P4 [mm]
  double target_y{0.0};          //!< y of the pick point P4 [mm]
  double up_height{80.0};        //!< L_up, P1P2 [mm], in (0, 1e6]
  double down_height{80.0};      //!< L_down, P3P4 [mm], in (0, 1e6]; P4.z = P1.z + L_up - L_down
  double blend_radius{0.0};      //!< r, corner arc radius [mm], in [0, min(L_up, L_down, L_level/2)]
  bool shrink_blend_to_fit{false};  //!< true: a too large r is shrunk (r_eff) instead of rejected
  DoorPathLimits limits;         //!< level and vertical limits

  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const DoorPathInput&) const = default;
};

//! Which piece of the door path a point lies on.
enum class DoorSegment {
  Up,       //!< P1 -> P5, straight up
  UpArc,    //!< P5 -> P6, first corner arc
  Level,    //!< P6 -> P7, straight level
  DownArc,  //!< P7 -> P8, second corner arc
  Down,     //!< P8 -> P4, straight down
};

//! One sample of the planned path.
struct PathSample {
  double t{0.0};      //!< time since the start [s]
  double s{0.0};      //!< arc length travelled from P1 [mm]
  double x{0.0};      //!< position x [mm]
  double y{0.0};      //!< position y [mm]
  double z{0.0};      //!< position z [mm]
  double speed{0.0};  //!< speed along the path [mm/s]
  DoorSegment segment{DoorSegment::Up};  //!< piece of the path
};

//! A planned door path: geometry, the three S-curves of eq. (1), evaluation and sampling.
struct DoorPath {
  DoorPathInput input;          //!< the problem this path solves
  Point3 p1, p2, p3, p4;        //!< start, corners, end [mm]
  Point3 p5, p6, p7, p8;        //!< arc end points (equal to the corners when r = 0) [mm]
  double blend_radius{0.0};     //!< r actually used [mm]
  double level_distance{0.0};   //!< horizontal distance |P2P3| [mm]
  double length{0.0};           //!< total path length [mm]
  DoorTimes times;              //!< T_up, T_level, T_down, T_total and segment lengths
  motion::ScurveProfile up_profile;     //!< S-curve along P1P5
  motion::ScurveProfile level_profile;  //!< S-curve along P5P8
  motion::ScurveProfile down_profile;   //!< S-curve along P8P4

  //! Point at arc length s [mm] from P1 (clamped to [0, length]).
  [[nodiscard]] Point3 point_at_length(double s) const noexcept;
  //! Segment at arc length s [mm] (clamped).
  [[nodiscard]] DoorSegment segment_at_length(double s) const noexcept;
  //! State at time t [s] (clamped to [0, T_total]).
  [[nodiscard]] PathSample at(double t) const noexcept;
  //! Samples at 0, T_s, 2 T_s, ... and at the exact end. Empty when the period is not valid
  //! (see motion::validate_sampling).
  [[nodiscard]] std::vector<PathSample> sample(double period) const;
};

//! Outcome of plan_door_path().
enum class DoorPathStatus {
  Ok,            //!< path is valid
  InvalidInput,  //!< a field is out of range (see error)
};

//! Result of door-path planning.
struct DoorPathResult {
  DoorPathStatus status{DoorPathStatus::InvalidInput};
  Validation error;  //!< field and message when status != Ok
  DoorPath path;     //!< valid only when status == Ok

  [[nodiscard]] bool ok() const noexcept { return status == DoorPathStatus::Ok; }
};

//! The door move from `start` to (target_x, target_y) with heights L_up, L_down and arc radius r
//! shrunk to fit short level moves: the one place every executed pick and place move is set up
//! (pick::door_path_for, cell::pick_move_input, cell::place_move_input).
[[nodiscard]] DoorPathInput door_move_input(const Point3& start, double target_x, double target_y, double up_height,
                                            double down_height, double blend_radius, const DoorPathLimits& limits);

//! Plans the door path and its eq. (1) timing. Never throws for bad input.
[[nodiscard]] DoorPathResult plan_door_path(const DoorPathInput& input);

}  // namespace pickline::path
