#pragma once
// The simulated controller's own motion model: what it does with MovL, MovJ and Jump. Plain C++
// (no Qt): the cell's SCARA, jerk-limited 7-segment S-curves (core/motion), the blended door path
// (core/path) for Jump, inverse kinematics and the 1 ms joint-space check (core/kinematics).
// Every pose here is in the cell frame (mm, rad); the protocol frames are converted at the edge
// (DobotFrames.h). docs/robot-sim.md, section 5, is the contract.

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <variant>

#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/joint_feasibility.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/path/blended_door_path.hpp"

namespace pickline::robotsim {

//! Factors between the cell's limits and the controller's maximums (--speed-scale, ...).
struct ModelScales {
  double speed{1.0};  //!< velocity limits x speed [-]
  double accel{1.0};  //!< acceleration limits x accel [-]
  double jerk{1.0};   //!< jerk limits x jerk [-]
};

//! The controller's maximums, from the cell and the scales.
struct ControllerLimits {
  motion::MotionLimits cartesian;                //!< MovL and the level part of Jump [mm/s, mm/s^2, mm/s^3]
  motion::MotionLimits vertical;                 //!< the vertical part of Jump
  std::array<motion::MotionLimits, 4> joints{};  //!< MovJ, per joint [rad/s.. or mm/s..]
};

//! The controller's maximums of `cell` scaled by `scales` (docs/robot-sim.md, section 5).
[[nodiscard]] ControllerLimits controllerLimits(const cell::Cell& cell, const ModelScales& scales);

//! `q` with q4 turned by whole turns so that the tool rotation equals `rotation` [rad] exactly,
//! when that stays within q4's limits (otherwise `q`).
[[nodiscard]] kinematics::JointVector literalRotation(const kinematics::ScaraParameters& robot,
                                                     const kinematics::JointVector& q, double rotation);

//! One Jump arch (Dobot Arch index): relative start and end heights, absolute zLimit.
struct ArchParameters {
  double startHeight{1000.0};  //!< StartHeight [mm], relative to the start, clamped to the rise
  double zLimit{0.0};          //!< zLimit [mm], CELL frame z of the top (the table stores the cell z)
  double endHeight{1000.0};    //!< EndHeight [mm], relative to the target, clamped to the descent
};

//! Ratios in effect for one move [%].
struct MoveRatios {
  int speedFactor{100};  //!< SpeedFactor
  int speed{100};        //!< SpeedL (MovL, Jump) or SpeedJ (MovJ)
  int acc{100};          //!< AccL or AccJ
};

enum class MoveKind { MovL, MovJ, Jump };
[[nodiscard]] const char* moveKindName(MoveKind kind) noexcept;

//! The state the interpolator commands at one instant (no servo lag: actual = target).
struct Setpoint {
  kinematics::Pose pose;                                    //!< tool pose, cell frame [mm, rad]
  kinematics::JointVector q{kinematics::JointVector::Zero()};   //!< joints [rad, mm]
  kinematics::JointVector qd{kinematics::JointVector::Zero()};  //!< joint velocities [rad/s, mm/s]
  std::array<double, 4> velocity{0.0, 0.0, 0.0, 0.0};  //!< vx, vy, vz [mm/s], d(phi)/dt [rad/s], cell frame
};

//! A planned move, ready to execute: at(t) for t in [0, duration()].
class PlannedMove {
 public:
  [[nodiscard]] MoveKind kind() const noexcept { return m_kind; }
  [[nodiscard]] double duration() const noexcept { return m_duration; }
  //! Slow-down factor applied for joint velocity / acceleration limits (1 = none).
  [[nodiscard]] double speedScaling() const noexcept { return m_scale; }
  [[nodiscard]] const kinematics::Pose& start() const noexcept { return m_start; }
  [[nodiscard]] const kinematics::Pose& target() const noexcept { return m_target; }
  [[nodiscard]] const kinematics::JointVector& targetJoints() const noexcept { return m_targetJoints; }
  //! The setpoint at time t [s] (clamped). `hint`: the joints of the previous step (turns of q1, q4).
  [[nodiscard]] Setpoint at(double t, const kinematics::JointVector& hint) const;
  //! The path length of a MovL [mm] (0 for the others).
  [[nodiscard]] double pathLength() const noexcept { return m_length; }
  //! The planned S-curve of a MovL (along the path, or in r for a pure rotation).
  [[nodiscard]] const motion::ScurveProfile& lineProfile() const noexcept { return m_line; }
  //! The blended door path of a Jump.
  [[nodiscard]] const path::BlendedDoorPath& doorPath() const noexcept { return m_door; }

 private:
  friend struct MovePlanner;
  struct CartesianState {
    kinematics::Pose pose;
    std::array<double, 4> velocity{0.0, 0.0, 0.0, 0.0};
  };
  [[nodiscard]] CartesianState cartesianAt(double t) const;

  MoveKind m_kind{MoveKind::MovL};
  double m_duration{0.0};
  double m_scale{1.0};
  kinematics::Pose m_start;
  kinematics::Pose m_target;
  kinematics::JointVector m_startJoints{kinematics::JointVector::Zero()};
  kinematics::JointVector m_targetJoints{kinematics::JointVector::Zero()};
  kinematics::Elbow m_elbow{kinematics::Elbow::Positive};
  const kinematics::ScaraParameters* m_robot{nullptr};
  // MovL
  double m_length{0.0};
  bool m_rotationOnly{false};
  motion::ScurveProfile m_line;
  // MovJ: per joint, its own profile and the ratio T_i / T of the exact time scaling
  std::array<motion::ScurveProfile, 4> m_jointProfiles{};
  std::array<double, 4> m_jointRatio{0.0, 0.0, 0.0, 0.0};
  std::array<double, 4> m_jointSign{1.0, 1.0, 1.0, 1.0};
  // Jump
  path::BlendedDoorPath m_door;
  double m_rotationBasis{0.0};  // level distance, or the vertical distance when it is 0
};

//! Why a move is refused, with the protocol's error id (docs/robot-sim.md, "Refusals").
struct MoveRefusal {
  int errorId{-1};     //!< -40001, -40003, -40004 or -1
  std::string reason;  //!< sentence for the log
};

//! The result of planning: a move, or a refusal.
struct PlanOutcome {
  std::optional<PlannedMove> move;
  std::optional<MoveRefusal> refusal;
};

//! Plans the controller's moves for one cell.
struct MovePlanner {
  const cell::Cell* cell{nullptr};
  ControllerLimits limits;
  double samplePeriod{0.001};  //!< joint-check sampling [s]

  //! A move from `startJoints` (at rest) to the cell-frame `target`; `arch` for Jump.
  [[nodiscard]] PlanOutcome plan(MoveKind kind, const kinematics::JointVector& startJoints,
                                 const kinematics::Pose& target, const MoveRatios& ratios,
                                 const ArchParameters& arch) const;

 private:
  [[nodiscard]] std::optional<MoveRefusal> checkTarget(const kinematics::JointVector& startJoints,
                                                       const kinematics::Pose& target, bool keepElbow,
                                                       kinematics::JointVector& targetJoints) const;
  [[nodiscard]] PlanOutcome planLine(const kinematics::JointVector& startJoints, const kinematics::Pose& target,
                                     const MoveRatios& ratios) const;
  [[nodiscard]] PlanOutcome planJoint(const kinematics::JointVector& startJoints, const kinematics::Pose& target,
                                      const MoveRatios& ratios) const;
  [[nodiscard]] PlanOutcome planJump(const kinematics::JointVector& startJoints, const kinematics::Pose& target,
                                     const MoveRatios& ratios, const ArchParameters& arch) const;
  //! Joint check at the sample period with slow-down for rate limits; sets the move's scale.
  [[nodiscard]] std::optional<MoveRefusal> checkPath(
      const kinematics::JointVector& startJoints,
      const std::function<std::optional<PlannedMove>(double scale)>& build, PlannedMove& result) const;
};

}  // namespace pickline::robotsim
