#pragma once
//! \file The pick decision of the line: the queue of detected workpieces, the scheduling policy
//! (fifo / edf / stf), the pick plan (prediction with the cell's method, pick and place moves as
//! door paths checked in joint space, the cell's joint-limit handling) and the robot's state
//! between cycles. One implementation, two drivers: the offline LineSimulation calls step() with
//! its simulated clock, `pickline-cli run` with the controller's live clock (docs/closed-loop.md).
//!
//! The scheduler is a passive object: the caller adds workpieces as they become known (their
//! detection_time is when their position reached the controller) and calls step(t) whenever the
//! robot is free at time t. A step admits every piece available at t, drops those that can no
//! longer be picked (with their cause), orders the rest by the policy and commits the robot to the
//! first one with a feasible plan: the returned PickCycle says what the robot does from t on.
//!
//! Frame: cell frame. Units: mm, s, rad.

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/move_timeline.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace pickline::sim {

//! The robot between two cycles: at rest at a place point.
struct SchedulerRobot {
  path::Point3 point;    //!< tool point, cell frame [mm]
  double rotation{0.0};  //!< tool rotation, cell frame [rad]
  kinematics::JointVector joints{kinematics::JointVector::Zero()};  //!< q1 [rad], q2 [rad], q3 [mm], q4 [rad]
  std::size_t place_index{0};  //!< the place point it is at (used last)
  std::size_t next_place{0};   //!< the place point of the next cycle (round-robin)
};

//! One committed pick cycle: pick move (with a hold above the pick point when the robot is
//! early), grip dwell, place move, release dwell. Times are absolute, in the caller's clock [s].
struct PickCycle {
  std::size_t workpiece{0};  //!< id of the workpiece
  double decision_time{0.0};  //!< the robot was free and committed to it; the pick move starts here [s]
  //! Hold before the final descent (the prediction's wait) [s]: the offline simulation holds at P8
  //! above the pick point; a controller that executes the pick move as one Jump starts it this much
  //! later instead (same path, same pick instant).
  double hold{0.0};
  double pick_time{0.0};     //!< the pick instant: the tool reaches the workpiece on the belt [s]
  double grip_end{0.0};      //!< end of the grip dwell = start of the place move [s]
  double place_end{0.0};     //!< the tool reaches the place point [s]
  double release_end{0.0};   //!< end of the release dwell: the robot is free again [s]
  std::size_t from_place{0};   //!< place point the pick move starts from
  std::size_t place_index{0};  //!< place point of the place move
  path::Point3 start;          //!< tool point at the decision [mm]
  double start_rotation{0.0};  //!< tool rotation at the decision [rad]
  path::Point3 pick_point;     //!< tool point at the pick instant (on the belt surface) [mm]
  double pick_rotation{0.0};   //!< tool rotation at the grip [rad]
  path::Point3 place_point;    //!< tool point at the release [mm]
  double place_rotation{0.0};  //!< tool rotation at the release [rad]
  kinematics::JointVector start_joints{kinematics::JointVector::Zero()};  //!< joints at the decision
  kinematics::JointVector pick_joints{kinematics::JointVector::Zero()};   //!< joints at the pick point
  kinematics::JointVector place_joints{kinematics::JointVector::Zero()};  //!< joints at the place point
  path::DoorPath pick_path;   //!< the checked pick move (without the hold; times from its start)
  path::DoorPath place_path;  //!< the checked place move
  //! Blended door (cell heights.door == Blended): the executed pick move; pick_path then is the
  //! sequential door path between the same points (for views that draw only that door).
  std::optional<path::BlendedDoorPath> pick_blended;
  //! Blended door: the executed place move (place_path: the sequential one, as above).
  std::optional<path::BlendedDoorPath> place_blended;
  double time_scale{1.0};     //!< slow-down factor of the pick move's limits (1 = none)
  double place_scale{1.0};    //!< slow-down factor of the place move's limits (1 = none)
  pick::PredictionResult prediction;  //!< the prediction that was executed (times relative to decision_time)
  //! Tracking pick mode (/strategy/pick_mode): the executed motion from the decision to the place
  //! point (pick_path and place_path are then empty; pick_time is the start of the grip, while the
  //! tool follows the workpiece); null for a static pick.
  std::shared_ptr<const TrackingMotion> tracking;
  //! Motion and dwell time of the cycle [s] (the robot's busy time; the prediction's wait excluded):
  //! static T_total + grip + place T_total + release.
  double busy{0.0};
};

//! A workpiece the scheduler gave up.
struct SchedulerDrop {
  std::size_t workpiece{0};                       //!< id
  MissCause cause{MissCause::UnreachableInTime};  //!< why
  double time{0.0};                               //!< when it was dropped [s]
};

//! Result of one PickScheduler::step().
struct SchedulerStep {
  std::vector<SchedulerDrop> dropped;  //!< given up in this step, in decision order
  std::optional<PickCycle> cycle;      //!< the committed cycle, if any
};

//! The pick decision (see the file comment).
class PickScheduler {
 public:
  //! `cell` must be valid (else error() says why and step() does nothing). The robot starts at
  //! the first place point, elbow by the cell's rule, q4 in the middle of its range; the first
  //! cycle places at the second place point (round-robin).
  explicit PickScheduler(const cell::Cell& cell);

  [[nodiscard]] const Validation& error() const noexcept { return error_; }
  [[nodiscard]] bool ok() const noexcept { return error_.ok(); }
  [[nodiscard]] const cell::Cell& cell() const noexcept { return cell_; }

  //! The robot's state after the last committed cycle (or the start state).
  [[nodiscard]] const SchedulerRobot& robot() const noexcept { return robot_; }
  //! The start state: the robot at rest at place point `index` (clamped), elbow by the cell's
  //! rule, q4 in the middle of its range; the next cycle places at `next` (clamped; default: the
  //! place point after `index`). For a controller that was reset or moved to a place point
  //! outside a cycle (a refused move, a reconnection).
  void reset_robot(std::size_t index, std::optional<std::size_t> next = std::nullopt);

  //! A workpiece becomes known. It is available to step(t) for t >= w.detection_time; its
  //! position at time t is belt_position(cell.conveyor, w, t). `w.detected` is ignored (a piece
  //! the caller never adds is never picked). Ids must be unique among undecided pieces.
  void add(const Workpiece& w);
  //! Earliest detection_time of the pieces added but not yet admitted by a step; nullopt if none.
  [[nodiscard]] std::optional<double> next_available() const noexcept;
  //! Pieces added and not yet decided (queued or not yet available).
  [[nodiscard]] std::size_t undecided() const noexcept { return queue_.size() + pending_.size(); }
  //! Pieces admitted to the queue and not yet decided.
  [[nodiscard]] std::size_t queued() const noexcept { return queue_.size(); }

  //! The robot is free at time t: admit, drop, plan by policy, commit to the first feasible
  //! candidate (the robot's state moves to the cycle's place point). With an empty queue nothing
  //! happens: call it again at next_available() (or when a piece is added).
  SchedulerStep step(double t);

  //! Gives up every undecided piece (queued or not yet available) with `cause` at time t.
  std::vector<SchedulerDrop> drop_all(MissCause cause, double t);
  //! Forgets an undecided piece (queued or not yet available) without a decision, e.g. because
  //! another robot of the line took it (multi_robot.hpp). False if it is not held.
  bool withdraw(std::size_t id);

 private:
  struct Entry {
    Workpiece piece;
    double deadline{0.0};       // time the piece leaves the pick area [s]
    bool admitted_idle{false};  // the robot was free when the piece became available
    bool evaluated{false};      // a plan was attempted at least once
  };

  cell::Cell cell_;
  Validation error_;
  SchedulerRobot robot_;
  std::vector<Entry> queue_;    // admitted, undecided
  std::vector<Entry> pending_;  // added, not yet available; sorted by detection_time (stable)
  double free_since_{-std::numeric_limits<double>::infinity()};  // end of the last cycle [s]
};

}  // namespace pickline::sim
