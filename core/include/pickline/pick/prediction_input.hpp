#pragma once
//! \file Input of the dynamic prediction of the picking position (paper section "Dynamic
//! prediction method of workpiece picking position", Figures 6 and 7).
//!
//! The belt moves +X at v_c: the workpiece, now at D = (x_d, y_d), is at (x_d + v_c T, y_d) at
//! time T. The effector, now at E = (x_e, y_e), reaches a pick point F over the door path of
//! pickline/path/door_path.hpp in T_total(|EF|) (eq. (1)); a pick at T is possible iff
//! T >= T_total(|E F(T)|) and the level move E -> F is feasible (pickline/pick/level_move.hpp:
//! it stays outside the inner workspace circle and, when `arm` is given, within q1's and q2's
//! limits with the elbow held).
//!
//! Frame: the belt frame of conveyor I (+X downstream; docs/frames.md). A cell's problem is made
//! by the one mapping cell::prediction_input (cell/pick_problem.hpp), which maps E, D, the base and
//! the window from the cell frame; its answer goes back with cell::pick_point_in_cell.
//!
//! Units: mm, s, mm/s, mm/s^2, mm/s^3.

#include "pickline/common/validation.hpp"
#include <optional>

#include "pickline/path/blended_door_path.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/level_move.hpp"
#include "pickline/pick/pick_area.hpp"

namespace pickline::pick {

//! Largest conveyor velocity accepted by validate() [mm/s].
inline constexpr double kMaxConveyorVelocity = 1.0e5;
//! Smallest conveyor velocity accepted by validate() [mm/s] (= motion::kMinLimit). A smaller,
//! e.g. denormal, v_c makes the times of the critical points overflow to infinity: every pick
//! time is a distance (<= 4e6 mm) divided by v_c, so v_c >= 1e-6 keeps them below 4e12 s.
inline constexpr double kMinConveyorVelocity = 1.0e-6;

//! One prediction problem.
struct PredictionInput {
  Point2 effector{0.0, -300.0};       //!< E, current effector position [mm]
  Point2 workpiece{-500.0, 0.0};      //!< D, current workpiece position [mm]
  double conveyor_velocity{100.0};    //!< v_c, belt speed along +X [mm/s], in [1e-6, F)
  double up_height{80.0};             //!< L_up [mm], in (0, 1e6]
  double down_height{80.0};           //!< L_down [mm], in (0, 1e6]
  double blend_radius{0.0};           //!< r, corner arc radius [mm], in [0, min(L_up, L_down)];
                                      //!< shrunk to L_level/2 for short level moves
  path::DoorPathLimits limits;        //!< level limits (F, a_max, J_max) and optional vertical ones
  //! Door-path model of T_total: Sequential = eq. (1); Blended = the blended door path
  //! (path/blended_door_path.hpp: T_total(L) = max(T_up + T_down, t_up_to_start + T_level(L) +
  //! t_end_to_surface)), which ignores blend_radius (the arch replaces the corner arcs).
  path::DoorKind door{path::DoorKind::Sequential};
  //! Blended only: start height h_s above E, in [0, up_height], and end height h_e above the
  //! pick point, in [0, down_height] [mm] (docs/blended-door-path.md).
  path::ArchHeights arch;
  PickArea area;                      //!< workspace annulus and conveyor window
  //! The arm executing the level move (same frame as E and D). Empty: only the inner circle
  //! (area.r_min) restricts the level move; given: also q1's and q2's limits, elbow held.
  std::optional<LevelMoveArm> arm;

  //! Checks every field (limits, area, arm, then the rest); the message names the field and its
  //! allowed range. Fields: "effector.x", "workpiece.y", "conveyor_velocity" (also v_c >= F),
  //! "up_height", "down_height", "blend_radius", "arch.start_height", "arch.end_height" (blended
  //! only), "limits.level.max_velocity", ...,
  //! "area.r_min", "area.r_max" (r_min >= r_max), "area.x_max" (empty window), "arm.q1.max", ...,
  //! and "effector" when E is inside the inner circle or the arm cannot be at E within its
  //! limits with its elbow.
  [[nodiscard]] Validation validate() const;
  bool operator==(const PredictionInput&) const = default;
};

}  // namespace pickline::pick
