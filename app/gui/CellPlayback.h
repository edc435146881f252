#pragma once
//! \file What the playback shows at a time: the frames of one pick cycle of the workbench plan
//! and of a finished line-simulation run, built from core results (widgets::CellFrame). The
//! widgets draw frames; this file evaluates them (the door path, the inverse kinematics, the run
//! replay). No Qt.
//!
//! Pick cycle (PickCyclePlayback): t runs from E's start to the pick instant T = T_total + wait
//! (the prediction's pick time). When the robot is early (a pick at an area entry, wait > 0) it
//! holds above the pick point, at P8 (the start of the straight descent), for `wait` seconds, as
//! the line simulation does: the door path's time is tau(t) = t before T_up + T_level, then
//! T_up + T_level for `wait`, then t - wait. The tool point is the door path at tau(t) (planned in
//! the cell frame by cell::pick_move_input, z included); the joints are its inverse kinematics with the elbow the nearest rule gives at E (kept along the move, so the arm
//! never flips), the tool rotation 0. Workpiece D rides the belt: D + (+-v_c t, 0); when the path
//! is a pick cycle it is in the gripper from T on.
//!
//! Run (RunPlayback): t is the simulation time, [0, end]; the robot and every workpiece are
//! sim::RunReplay's states at t; the door move drawn is the timeline entry executed at t.
//!
//! Units: mm, s, rad.

#include <memory>
#include <optional>
#include <string>

#include "WorkbenchPlan.h"
#include "pickline/sim/run_replay.hpp"
#include "pickline/widgets/CellFrame.h"

namespace pickline::gui {

//! Frames on one time axis.
class PlaybackSource {
 public:
  virtual ~PlaybackSource() = default;
  [[nodiscard]] virtual double startTime() const = 0;
  [[nodiscard]] virtual double endTime() const = 0;
  [[nodiscard]] virtual widgets::CellFrame frameAt(double t) const = 0;
  //! The time on the profile plots' door-path axis for playback time t, or nullopt when the
  //! plots do not show what is played (a run).
  [[nodiscard]] virtual std::optional<double> plotTime(double t) const = 0;
  //! One line describing the source (for the playback bar).
  [[nodiscard]] virtual std::string description() const = 0;
};

//! The workbench's pick cycle: the door path to the selected pick (with the wait above the pick
//! point), or in tracking mode the plan's tracking pick (rise, intercept, follow, leave back to E;
//! plotTime = the plan's time, the tracking plots' axis; no door move drawn).
class PickCyclePlayback final : public PlaybackSource {
 public:
  explicit PickCyclePlayback(std::shared_ptr<const WorkbenchPlan> plan);
  [[nodiscard]] double startTime() const override { return 0.0; }
  [[nodiscard]] double endTime() const override;
  [[nodiscard]] widgets::CellFrame frameAt(double t) const override;
  [[nodiscard]] std::optional<double> plotTime(double t) const override;
  [[nodiscard]] std::string description() const override;
  //! The elbow used along the move, or nullopt when E has no inverse kinematics.
  [[nodiscard]] std::optional<kinematics::Elbow> elbow() const { return m_elbow; }
  //! The hold above the pick point [s] (0 without a wait) and where it starts on the path [s].
  [[nodiscard]] double waitTime() const { return m_wait; }
  [[nodiscard]] double holdAt() const { return m_holdAt; }
  //! The door path's time at playback time t [s] (the hold removed).
  [[nodiscard]] double pathTime(double t) const;

 private:
  std::shared_ptr<const WorkbenchPlan> m_plan;
  std::shared_ptr<const path::DoorPath> m_path;
  std::optional<kinematics::Elbow> m_elbow;
  kinematics::JointVector m_start{kinematics::JointVector::Zero()};
  double m_wait{0.0};
  double m_holdAt{0.0};
  bool m_tracking{false};  // the plan's tracking pick is played (tracking mode, planned)
};

class RunPlayback final : public PlaybackSource {
 public:
  explicit RunPlayback(std::shared_ptr<const sim::RunReplay> replay);
  [[nodiscard]] double startTime() const override;
  [[nodiscard]] double endTime() const override;
  [[nodiscard]] widgets::CellFrame frameAt(double t) const override;
  [[nodiscard]] std::optional<double> plotTime(double) const override { return std::nullopt; }
  [[nodiscard]] std::string description() const override;
  [[nodiscard]] const sim::RunReplay& replay() const { return *m_replay; }
  //! Placed workpieces stay drawn at their place point this long after the release [s].
  static constexpr double kPlacedVisible = 3.0;

 private:
  std::shared_ptr<const sim::RunReplay> m_replay;
};

}  // namespace pickline::gui
