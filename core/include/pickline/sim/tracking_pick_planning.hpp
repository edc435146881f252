#pragma once
//! \file The tracking pick of a cell (issue 12, section 2; docs/tracking-pick.md, section 7): the
//! problem from the one mapping cell::prediction_input, the plan (pick::plan_tracking_pick, joint
//! check at the cell's sample period), and the comparison with the static pick of
//! sim::plan_pick_from_place: pick position error against a timing error of the grip, cycle time,
//! joint-limit margin.

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/cell/pick_problem.hpp"
#include "pickline/pick/tracking_prediction.hpp"
#include "pickline/sim/pick_planning.hpp"

namespace pickline::sim {

//! The tracking pick problem of `cell` for the state: cell::prediction_input (E, D, v_c, L_up of
//! the pick move = rise to the approach height, L_down, door limits, pick area; belt frame), the
//! lift = heights.up_height (L_up), the grip dwell = strategy.grip_time, the robot with its base in
//! the belt frame and the effector's joints (cell::effector_joints), T_s = strategy.sample_period,
//! and, with `leave_to`, the leave ending above that place point at the lift height.
[[nodiscard]] pick::TrackingPickInput tracking_pick_input(const cell::Cell& cell, const cell::EffectorState& effector,
                                                          const cell::WorkpieceState& workpiece,
                                                          const std::optional<cell::PlacePoint>& leave_to = std::nullopt,
                                                          bool hold_norm = true);

//! A tracking pick of a cell with its way to the place point.
struct TrackingPickSummary {
  PickPlanStatus status{PickPlanStatus::Unreachable};  //!< planned, or why not
  pick::TrackingPickStatus tracking_status{pick::TrackingPickStatus::InvalidInput};  //!< the plan's status
  pick::TrackingPickPlan plan;        //!< belt frame
  cell::CellPoint meeting;            //!< where the tool meets the workpiece [mm], cell frame, at the approach height
  cell::CellPoint grip;               //!< where the grip starts [mm], cell frame, at the belt surface
  motion::ScurveProfile place_descent;  //!< vertical, from the leave's end (above the place point) to it
  double cycle_time{0.0};             //!< plan.duration + place descent + release dwell [s]
};

//! Plans the tracking pick of the workpiece now at `workpiece` [mm, cell frame] by the robot at rest
//! at place point `place_index` (the state sim::plan_pick_from_place starts in), leaving to the next
//! place point. The cell must be valid and place_index < the number of place points.
[[nodiscard]] TrackingPickSummary plan_tracking_pick_from_place(const cell::Cell& cell, std::size_t place_index,
                                                                const cell::CellPoint& workpiece,
                                                                bool hold_norm = true);

//! One mode's figures for one case of compare_pick_modes().
struct PickModeFigures {
  bool planned{false};        //!< the mode found a pick
  double pick_time{0.0};      //!< nominal grip instant since now [s]: static T (arrival at F), tracking grip_start
  double cycle_time{0.0};     //!< now -> released at the place point [s] (moves, grip and release dwells)
  //! Horizontal tool-workpiece distance [mm] when the grip happens at pick_time + offsets[k].
  std::vector<double> position_error;
  //! Tool height above the grip height [mm] at pick_time + offsets[k] (> 0: not yet down / lifting).
  std::vector<double> height_error;
  double velocity_margin{0.0};      //!< min over joints q1..q3 of 1 - peak |q'| / limit over the cycle's moves [-]
  double acceleration_margin{0.0};  //!< min over joints q1..q3 of 1 - peak |q''| / limit [-]
};

//! Static and tracking pick of one case.
struct PickModeComparison {
  std::vector<double> offsets;  //!< timing errors of the grip [s]
  PickModeFigures static_pick;  //!< sim::plan_pick_from_place, its door paths
  PickModeFigures tracking;     //!< plan_tracking_pick_from_place
};

//! Both pick modes for the workpiece now at `workpiece` and the robot at place point `place_index`.
//! Joint margins from check_joint_feasibility of the 1 ms samples (q4 held: both modes would turn
//! it the same way).
[[nodiscard]] PickModeComparison compare_pick_modes(const cell::Cell& cell, std::size_t place_index,
                                                    const cell::CellPoint& workpiece,
                                                    const std::vector<double>& offsets, bool hold_norm = true);

}  // namespace pickline::sim
