#pragma once
//! \file One replan of the workbench, as core results: the level S-curve and its samples, the
//! prediction problem with its critical points and the three methods' picks, the door path of the
//! pick cycle and its samples. Plain data and pure functions (no Qt): computePlan() runs on the
//! GUI thread when it is cheap and on the planning thread otherwise (WorkbenchModel decides by
//! estimatedSamples()). The widgets build their plot data and scenes from these structs.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/kinematics/joint_feasibility.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/pick/tracking_prediction.hpp"
#include "pickline/widgets/ParameterSet.h"
#include "pickline/widgets/PredictionTable.h"

namespace pickline::gui {

//! Sampled states of a profile on its time axis (shared, never modified once computed).
using SampleSeries = std::shared_ptr<const std::vector<motion::ProfileState>>;

//! Most samples per plotted profile the GUI accepts (a 3 s profile at 1 ms has 3,001).
inline constexpr double kMaxPlotSamples = 2.0e6;

//! What to plan: the state of the workbench at one moment.
struct PlanRequest {
  std::uint64_t generation{0};                  //!< increases with every request: a newer one supersedes
  cell::Cell cell;                              //!< the cell with the panel's numbers applied
  widgets::ParameterSet parameters;             //!< the panel's numbers (the level move is not in the cell)
  pick::Point2 effector;                        //!< E [mm], cell frame (at the first place point's height)
  pick::Point2 workpiece;                       //!< D [mm], cell frame (on conveyor I)
  pick::Method method{pick::Method::Proposed};  //!< the method whose pick the door path executes
  motion::PlanResult levelPlan;                 //!< the level S-curve (planned by validateRequest)
  SampleSeries reuseLevelSamples;               //!< samples of an identical level move and T_s, or null
};

//! The result of one replan.
struct WorkbenchPlan {
  std::uint64_t generation{0};       //!< of the request it answers
  cell::Cell cell;                   //!< as planned
  widgets::ParameterSet parameters;  //!< as planned
  pick::Point2 effector;             //!< E [mm]
  pick::Point2 workpiece;            //!< D [mm]
  pick::Method method{pick::Method::Proposed};
  motion::PlanResult levelPlan;                     //!< level S-curve v_s -> v_e over L
  SampleSeries levelSamples;                        //!< levelPlan.profile sampled at T_s
  //! The prediction problem of the cell for E and D: cell::prediction_input, in the belt frame.
  pick::PredictionInput input;
  Validation inputValidation;  //!< input.validate()
  //! Of `input`, mapped to the cell frame (meaningful when inputValidation.ok()).
  pick::CriticalPoints critical;
  //! Proposed, ni, exhaustive for `input`; pick points in the cell frame (cell::in_cell_frame).
  std::vector<pick::PredictionResult> predictions;
  //! Cell frame (cell::pick_move_input): E -> pick of `method`, or E -> E + (L, 0) without one.
  path::DoorPath doorPath;
  bool doorPathValid{false};                        //!< doorPath was planned
  bool doorIsPickCycle{false};                      //!< doorPath executes a pick
  SampleSeries doorSamples;                         //!< doorPath's three S-curves on one time axis at T_s
  //! The joints of the door path at T_s (inverse kinematics of every sample, q', q'' by finite
  //! differences) and the 1 ms check's report against the robot's joint limits.
  std::shared_ptr<const kinematics::JointTrajectory> joints;
  //! parameters.pickMode (the cell's /strategy/pick_mode). With Tracking the pick shown is the
  //! tracking pick below; the static predictions and door path stay, for comparison.
  pick::PickMode pickMode{pick::PickMode::Static};
  //! Tracking mode: the tracking pick's input (trackingInput(): belt frame, leaving back to E) and
  //! pick::plan_tracking_pick of it; default (InvalidInput, not planned) in static mode.
  pick::TrackingPickInput trackingInput;
  pick::TrackingPickPlan tracking;
  //! Tracking mode: the tracking pick's figures beside the selected static pick's (the table's rows).
  widgets::TrackingFigures trackingFigures;
  //! Tracking mode: the joints of the tracking pick at T_s (cell frame, q4 held) for the
  //! joint-space plot; null when it is not planned.
  std::shared_ptr<const kinematics::JointTrajectory> trackingJoints;
  //! Why what is shown cannot be executed, one sentence each (empty: feasible): D off the belt, a
  //! level move through the base column, the first joint-limit violation of the door path.
  std::vector<std::string> problems;
  double computeMicroseconds{0.0};                  //!< wall time of computePlan() [us]

  //! Tracking mode is on (pickMode == Tracking).
  [[nodiscard]] bool isTracking() const noexcept { return pickMode == pick::PickMode::Tracking; }
  //! The prediction of `method` (an InvalidInput result when there is none).
  [[nodiscard]] const pick::PredictionResult& selectedPrediction() const;
};

//! The GUI's checks of a request, cheapest first: the cell, the level S-curve (planned into
//! request.levelPlan), its sampling at T_s within kMaxPlotSamples, and, when `checkPickProblem`,
//! the prediction problem of the cell for E and D, and in tracking mode the tracking pick's input
//! (trackingInput(): v_c below the x axis' F / sqrt(2), "problem.conveyor_velocity"). The message
//! names the field.
[[nodiscard]] Validation validateRequest(PlanRequest& request, bool checkPickProblem = true);

//! The tracking pick's input of a request: sim::tracking_pick_input (the one mapping
//! cell::prediction_input, lift = L_up, grip dwell, the robot and E's joints, T_s clamped to the
//! core's [1e-4, 0.1] s), leaving back to E (at the lift height; x, y of E), hold_norm on.
[[nodiscard]] pick::TrackingPickInput trackingInput(const cell::Cell& cell, pick::Point2 effector,
                                                    pick::Point2 workpiece);

//! Upper bound of the samples computePlan() will compute: the level move (unless reused) and the
//! longest door path the pick area allows (closed-form rest-to-rest times).
[[nodiscard]] std::size_t estimatedSamples(const PlanRequest& request);

//! The door path as a timed tool trajectory for the joint check: every sample at T_s, tool
//! rotation 0 (RotationMode::Tool).
[[nodiscard]] kinematics::SampledTrajectory doorTrajectory(const path::DoorPath& path, double period);

//! "q2 (elbow) velocity 5.8 rad/s exceeds its limit 5 rad/s at t = 0.412 s" (degrees in the text
//! for angles: the UI's unit), or the unreachable sample.
[[nodiscard]] std::string describeViolation(const kinematics::JointViolation& violation);

//! Plans everything for a request that passed validateRequest(). Thread-safe (core calls only).
[[nodiscard]] WorkbenchPlan computePlan(const PlanRequest& request);

}  // namespace pickline::gui
