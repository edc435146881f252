#pragma once
//! \file What the 2D workspace view and the 3D cell view draw for one instant of a playback (one
//! pick cycle, or a line-simulation run) and for the live robot: the arm's joints, the workpieces
//! on the belt, in the gripper and at the place points, the door move being executed. Plain data
//! built by the app layer from core results (no Qt); the views draw it, they compute nothing but
//! the arm's forward kinematics.
//!
//! Frame: cell frame. Units: mm, s, rad.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace pickline::widgets {

//! One workpiece as drawn.
struct FrameWorkpiece {
  std::size_t id{0};                                       //!< workpiece id
  sim::WorkpieceKind kind{sim::WorkpieceKind::WhiteRound};  //!< shape and colour (Table 3)
  path::Point3 position;                                   //!< centre, cell frame [mm]
  double orientation{0.0};                                 //!< rotation about the vertical [rad]
  sim::WorkpieceStatus status{sim::WorkpieceStatus::Queued};  //!< drawn greyed when Missed
  bool operator==(const FrameWorkpiece&) const = default;
};

//! The door move the robot executes at the frame's time, in the cell frame (its path z = cell z).
struct FrameMove {
  std::shared_ptr<const path::DoorPath> path;  //!< the door path (drawn as a tube)
  double zOffset{0.0};  //!< added to the path's z to get cell z [mm] (the workbench plans E at z = 0)
  bool operator==(const FrameMove&) const = default;
};

//! One instant of the cell.
struct CellFrame {
  double time{0.0};  //!< playback time [s] (pick cycle: the door path's time; a run: simulation time)
  //! Joints of the drawn arm: q1, q2 [rad], q3 [mm], q4 [rad]; empty = no arm pose (the arm is
  //! drawn at its rest pose, greyed).
  std::optional<kinematics::JointVector> joints;
  std::vector<FrameWorkpiece> workpieces;  //!< every workpiece to draw
  std::optional<FrameMove> move;           //!< the door move being executed, if any
  //! Text for the views' status line (e.g. "t = 1.234 s  to_pick  workpiece 12").
  std::string caption;
};

}  // namespace pickline::widgets
