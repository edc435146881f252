#pragma once
//! \file The simulation's pick planning for one workpiece, callable on its own: the prediction
//! from the one mapping (cell/pick_problem.hpp), the pick and place door moves checked in joint
//! space with the cell's joint-limit handling. simulate() plans every pick this way; the GUI and
//! `pickline-cli predict` give the same pick point for the same state (docs/frames.md).

#include <cstddef>

#include "pickline/cell/cell.hpp"
#include "pickline/cell/frames.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::sim {

//! How one pick plan ended.
enum class PickPlanStatus {
  Planned,      //!< pick and place are feasible
  Unreachable,  //!< no pick before the workpiece leaves the pick area (see prediction.status)
  JointLimit,   //!< the moves break a joint limit (also after slowing down, if allowed)
};

//! The outcome of plan_pick_from_place().
struct PickPlanSummary {
  PickPlanStatus status{PickPlanStatus::Unreachable};  //!< planned or why not
  pick::PredictionResult prediction;  //!< the prediction of the planned pick (belt frame)
  cell::CellPoint pick;               //!< pick point [mm], cell frame (valid when predicted)
  double time_scale{1.0};             //!< slow-down of the pick move (1 = the cell's limits)
};

//! Plans the pick of a workpiece of `kind` whose centre is now at `workpiece` [mm, cell frame,
//! on conveyor I] by the robot at rest at place point `place_index` (joints by the cell's elbow
//! rule with q4 in mid-range: the state simulate() starts in), placing it at the next place point.
//! The cell must be valid and place_index < the number of place points.
[[nodiscard]] PickPlanSummary plan_pick_from_place(const cell::Cell& cell, std::size_t place_index,
                                                   const cell::CellPoint& workpiece,
                                                   WorkpieceKind kind = WorkpieceKind::WhiteRound);

}  // namespace pickline::sim
