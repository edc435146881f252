#pragma once
//! \file Dynamic prediction of the picking position: the paper's interval method (`proposed`),
//! the Newton-Raphson baseline of Ni et al. (`ni`) and an exhaustive reference (`exhaustive`).
//!
//! Semantics shared by all methods: the earliest feasible pick wins. A pick at time T (workpiece
//! at F(T) = (x_d + v_c T, y_d), inside the pick area) is feasible iff T >= T_total(|E F(T)|)
//! and the level move E -> F(T) is feasible (pickline/pick/level_move.hpp). If the robot can be
//! at the start of a pick stretch (an area entry, or where the level move becomes clear) before
//! the workpiece arrives, the pick is there and the robot waits (wait_time > 0). No feasible pick
//! before the workpiece leaves the area: unreachable, with the reason. docs/prediction.md derives
//! the equations and documents the `ni` interpretation.

#include <optional>
#include <string_view>

#include "pickline/common/validation.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::pick {

//! Prediction method.
enum class Method {
  Proposed,    //!< the paper's interval method: eqs. (15)-(17) interval by interval
  Ni,          //!< Newton-Raphson on the intercept equation from the current position
  Exhaustive,  //!< dense scan of the pick time + bisection (reference)
};

//! "proposed", "ni", "exhaustive".
[[nodiscard]] std::string_view to_string(Method method) noexcept;
//! Inverse of to_string(Method); nullopt for an unknown name.
[[nodiscard]] std::optional<Method> method_from_string(std::string_view name) noexcept;

//! Outcome of a prediction.
enum class PredictionStatus {
  Reachable,       //!< a pick point was found
  InvalidInput,    //!< a field is out of range (see error)
  NoIntersection,  //!< the workpiece's path y = y_d does not meet the pick area
  AlreadyPassed,   //!< the workpiece is already downstream of the pick area
  TooLate,         //!< the robot cannot catch the workpiece before it leaves the area
  NoConvergence,   //!< `ni` only: the iteration diverged or stalled
  //! The robot could be there in time, but the level move to the earliest such pick (and to every
  //! later one in time) is blocked; the reason is the one blocking that earliest pick:
  LevelMoveEntersInnerCircle,  //!< ... its line enters the inner workspace circle (area.r_min)
  LevelMoveBreaksQ2Limit,      //!< ... q2 leaves its limits with the elbow held (arm given)
  LevelMoveBreaksQ1Limit,      //!< ... q1 leaves its limits along the line (arm given)
};

//! "reachable", "invalid input", "path misses the pick area", "workpiece has left the pick
//! area", "robot cannot reach the workpiece before it leaves the pick area", "no convergence",
//! "level move to every pick in time enters the inner workspace circle (r_min)",
//! "level move to every pick in time breaks joint q2's limit (elbow held)",
//! "level move to every pick in time breaks joint q1's limit (elbow held)".
[[nodiscard]] std::string_view to_string(PredictionStatus status) noexcept;

//! Result of one prediction.
struct PredictionResult {
  PredictionStatus status{PredictionStatus::InvalidInput};  //!< reachable or why not
  Validation error;           //!< field and message when status == InvalidInput
  Method method{Method::Proposed};  //!< method that produced the result
  bool reachable{false};      //!< status == Reachable
  Point2 pick_point;          //!< F, where the effector meets the workpiece [mm]
  double pick_time{0.0};      //!< T, time until the workpiece is at F [s] (= t_total + wait)
  double wait_time{0.0};      //!< T - T_total >= 0, robot idle time (pick at an area entry) [s]
  double t_total{0.0};        //!< T_total, robot motion time [s]: T_up + T_level + T_down (eq. (1)), blended:
                              //!< max(T_up + T_down, t_up_to_start + T_level + t_end_to_surface)
  double t_up{0.0};           //!< T_up [s]
  double t_level{0.0};        //!< T_level [s]
  double t_down{0.0};         //!< T_down [s]
  path::DoorKind door{path::DoorKind::Sequential};  //!< door model of the prediction (input.door)
  //! Blended: which constraint sets T_total at the pick (vertical-bound: |EF| < L*); LevelBound for
  //! the sequential door.
  path::BlendedRegime regime{path::BlendedRegime::LevelBound};
  double level_breakpoint{0.0};  //!< Blended: L*, the level distance where the regimes meet [mm]; 0 otherwise
  double level_distance{0.0};  //!< |EF|, horizontal distance E -> F [mm]
  motion::Part part{motion::Part::I};  //!< S-curve part of the level motion (I, II, III)
  int interval{-1};           //!< index into CriticalPoints::intervals of the pick, -1 if none
  bool at_entry{false};       //!< true: the pick is at the start of a pick stretch (an area entry
                              //!< or where the level move becomes clear) and the robot waits
  int iterations{0};          //!< root-finder iterations / function evaluations used
  TrajectoryCase trajectory_case{TrajectoryCase::None};  //!< alpha / beta / gamma

  //! Human-readable reason: to_string(status), or the validation message.
  [[nodiscard]] std::string_view reason() const noexcept {
    return status == PredictionStatus::InvalidInput ? std::string_view(error.message)
                                                    : to_string(status);
  }
};

//! Predicts the pick with `method`. Validates the input first; never throws, never hangs.
[[nodiscard]] PredictionResult predict(const PredictionInput& input,
                                       Method method = Method::Proposed);

//! The individual methods (input must already be valid; `predict` validates and dispatches).
[[nodiscard]] PredictionResult predict_proposed(const PredictionInput& input) noexcept;
[[nodiscard]] PredictionResult predict_ni(const PredictionInput& input) noexcept;
[[nodiscard]] PredictionResult predict_exhaustive(const PredictionInput& input) noexcept;

//! Number of pick-time samples per area stretch used by `exhaustive`.
inline constexpr int kExhaustiveSamples = 4000;
//! Iteration cap of `ni`.
inline constexpr int kNiMaxIterations = 60;

//! The door-path input that executes a reachable prediction: from E at height `start_z` [mm]
//! to the pick point, with the prediction's heights, radius (shrunk to fit) and limits.
[[nodiscard]] path::DoorPathInput door_path_for(const PredictionInput& input,
                                                const PredictionResult& result, double start_z = 0.0);
//! The blended door-path input that executes a reachable prediction of a Blended input: from E at
//! height `start_z` [mm] to the pick point with the prediction's heights, arch heights and limits.
[[nodiscard]] path::BlendedDoorInput blended_door_path_for(const PredictionInput& input,
                                                           const PredictionResult& result, double start_z = 0.0);

}  // namespace pickline::pick
