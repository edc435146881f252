#pragma once
//! \file The one mapping from a cell and the present state (effector, workpiece) to the pick
//! prediction problem, and of its answer back to the cell frame (docs/frames.md). The GUI,
//! `pickline-cli predict` and the simulation's pick planning all call it, so the three pick the
//! same point for the same state. The door moves that execute a pick and a place are built here
//! too (cell frame).

#include "pickline/cell/cell.hpp"
#include "pickline/cell/frames.hpp"
#include "pickline/common/validation.hpp"
#include <optional>

#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/level_move.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::cell {

//! The effector when the pick move starts.
struct EffectorState {
  CellPoint position;  //!< tool point [mm], cell frame; its z sets the pick move's heights
                       //!< (pick_move_heights): below surface_z + L_down - arc_radius
  //! The robot's present joints [rad, rad, mm, rad] at `position`: their elbow (sign of q2) is held
  //! during the level move and q1 picks the turn (pick::arm_from_robot). Empty: the joints the
  //! simulation starts with, kinematics::inverse with the cell's strategy.elbow_rule and every
  //! joint's mid-range as the reference (effector_joints()).
  std::optional<kinematics::JointVector> joints;
  bool operator==(const EffectorState&) const = default;
};

//! The workpiece now.
struct WorkpieceState {
  CellPoint position;  //!< centre [mm], cell frame; z is not used (it lies on conveyor I)
  bool operator==(const WorkpieceState&) const = default;
};

//! The prediction problem of `cell` for the state, in the belt frame: E and D mapped by
//! belt_frame(cell.conveyor); v_c = conveyor.speed; the heights of the pick move from E's z
//! (pick_move_heights: up = L_down + surface_z - z, down = L_down), the arc radius, the door model
//! heights.door and the pick move's arch (pick_move_arch); the level
//! and vertical limits (door_path_limits); the pick area = the workspace annulus around the base
//! (kinematics::workspace) intersected with the pick window, both mapped to the belt frame.
//! The arm of the level-move rule (pick::LevelMoveArm, docs/prediction.md section 5): the cell's
//! robot with effector_joints(), its base pose mapped to the belt frame (the frames are a rotation,
//! so the joint angles and the elbow are the same in both).
//! Valid for either belt direction and any base pose. Check it with validate_pick_problem().
[[nodiscard]] pick::PredictionInput prediction_input(const Cell& cell, const EffectorState& effector,
                                                     const WorkpieceState& workpiece);

//! The joints of the effector state: effector.joints, or the elbow rule's inverse kinematics at
//! effector.position (tool rotation 0, mid-range reference; the principal values if unreachable).
[[nodiscard]] kinematics::JointVector effector_joints(const Cell& cell, const EffectorState& effector) noexcept;

//! The pick problem's arm (belt frame) for the joints `q` (cell's robot).
[[nodiscard]] pick::LevelMoveArm belt_level_move_arm(const Cell& cell, const kinematics::JointVector& q) noexcept;

//! The pick area of prediction_input() in the belt frame: the workspace annulus around the base
//! (kinematics::workspace) intersected with the pick window.
[[nodiscard]] pick::PickArea belt_pick_area(const Cell& cell) noexcept;

//! Checks the cell and the state for prediction_input(): the cell (Cell::validate, JSON
//! pointers), then E and D ("effector.x", "effector.y", "effector.z", "workpiece.x",
//! "workpiece.y", cell-frame values) and that E's z leaves a pick move (up >= arc radius).
[[nodiscard]] Validation validate_pick_problem(const Cell& cell, const EffectorState& effector,
                                               const WorkpieceState& workpiece);

//! The pick point of a reachable prediction of prediction_input(cell, ...) in the cell frame,
//! at the belt surface (z = conveyor.surface_z).
[[nodiscard]] CellPoint pick_point_in_cell(const Cell& cell, const pick::PredictionResult& result) noexcept;

//! A prediction result with its pick point in the cell frame (for views and reports; the other
//! members are frame-free).
[[nodiscard]] pick::PredictionResult in_cell_frame(const Cell& cell, pick::PredictionResult result) noexcept;
//! Critical points and intervals in the cell frame (for views and reports). For a -x belt an
//! interval's x_begin (upstream) is greater than its x_end.
[[nodiscard]] pick::CriticalPoints in_cell_frame(const Cell& cell, pick::CriticalPoints points) noexcept;
//! The problem's E, D, base and window in the cell frame (for views and reports: for a -x belt
//! the result is not a prediction problem, its workpiece moves towards -x).
[[nodiscard]] pick::PredictionInput in_cell_frame(const Cell& cell, pick::PredictionInput input) noexcept;

//! The pick move in the cell frame: from the effector to `target` (on the belt) with the pick
//! move's heights, the cell's arc radius (shrunk to fit) and `limits` (door_path_limits(cell), or
//! slowed down).
[[nodiscard]] path::DoorPathInput pick_move_input(const Cell& cell, const EffectorState& effector,
                                                  const CellPoint& target, const path::DoorPathLimits& limits);
//! The place move in the cell frame: from the pick point `from` (on the belt) to place point `to`
//! with place_move_heights, the cell's arc radius (shrunk to fit) and `limits`.
[[nodiscard]] path::DoorPathInput place_move_input(const Cell& cell, const CellPoint& from, const PlacePoint& to,
                                                   const path::DoorPathLimits& limits);

//! The pick move of the blended door (heights.door == Blended) in the cell frame: from the
//! effector to `target` with the pick move's heights, pick_move_arch and `limits`.
[[nodiscard]] path::BlendedDoorInput pick_blended_move_input(const Cell& cell, const EffectorState& effector,
                                                             const CellPoint& target,
                                                             const path::DoorPathLimits& limits);
//! The place move of the blended door: from `from` (on the belt) to place point `to` with
//! place_move_heights, place_move_arch and `limits`.
[[nodiscard]] path::BlendedDoorInput place_blended_move_input(const Cell& cell, const CellPoint& from,
                                                              const PlacePoint& to, const path::DoorPathLimits& limits);

}  // namespace pickline::cell
