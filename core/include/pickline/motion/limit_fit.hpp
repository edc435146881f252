#pragma once
//! \file Planned versus executed motion (issue 10, section 4): a controller's real-time feedback
//! (time, TCP position) cut into rest-to-rest moves, each move measured and compared with the
//! planned S-curve, and the controller's effective limits (F, a_max, J_max) identified from many
//! moves by least squares on the samples. docs/limit-fit.md describes the method.
//!
//! Steps (sources named after them):
//!   1. fit_step1_move_segmentation.cpp: the stream per axis (level = horizontal x, y along a
//!      straight line; vertical = z) into moves: rest -> motion -> rest;
//!   2. fit_step2_move_comparison.cpp: a move against the planned rest-to-rest profile (start,
//!      duration by exact time scaling, velocity difference);
//!   3. fit_step3_limit_search.cpp: (F, a_max, J_max) by Levenberg-Marquardt on the position
//!      samples (per-move start instants eliminated by bracketed 1-D searches), identifiability.
//!
//! Units: mm, s, mm/s, mm/s^2, mm/s^3.
#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

#include "pickline/common/validation.hpp"
#include "pickline/motion/scurve.hpp"

namespace pickline::motion {

//! One feedback sample: the controller's time stamp and the TCP position (any Cartesian frame
//! with z along the vertical axis, e.g. the Dobot base frame).
struct FeedbackSample {
  double t{0.0};              //!< controller time [s], strictly increasing along a stream
  double x{0.0};              //!< TCP x [mm]
  double y{0.0};              //!< TCP y [mm]
  double z{0.0};              //!< TCP z [mm]
  double speed_scaling{1.0};  //!< the controller's trajectory slow-down factor [-] (1 = none, Dobot offset 64)
  bool operator==(const FeedbackSample&) const = default;
};

//! Which component of the motion a move is.
enum class MoveAxis {
  Level,     //!< horizontal motion (x, y) along a straight line: the /motion limits
  Vertical,  //!< z: the /heights/vertical_limits (or the level ones)
};
//! "level" or "vertical".
[[nodiscard]] std::string_view to_string(MoveAxis axis) noexcept;

//! How the stream is cut into moves.
struct SegmentationOptions {
  double rest_tolerance{1e-3};     //!< a sample step shorter than this is rest [mm], in [0, 100]
  double min_distance{1.0};        //!< moves shorter than this are ignored [mm], in (0, 1e6]
  std::size_t pad_samples{8};      //!< rest samples kept on each side of a move for the fit [-], in [1, 1000]
  double max_gap_factor{1.5};      //!< a step longer than this x the median period breaks the stream [-], in (1, 1000]
  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const SegmentationOptions&) const = default;
};

//! One sample of a move projected on its own axis.
struct MoveSample {
  double t{0.0};  //!< controller time [s]
  double s{0.0};  //!< displacement from the rest position before the move, along the move [mm]
  bool operator==(const MoveSample&) const = default;
};

//! One executed move as measured from the feedback.
struct MeasuredMove {
  MoveAxis axis{MoveAxis::Level};   //!< level or vertical
  double distance{0.0};             //!< L: rest position after minus before, along the move [mm]
  double t_last_rest{0.0};          //!< the last rest sample before the motion [s]
  double t_first_rest{0.0};         //!< the first rest sample after the motion [s]
  double sample_period{0.0};        //!< median sample period of the move [s]
  double peak_speed{0.0};           //!< largest sample-to-sample speed [mm/s]
  double peak_acceleration{0.0};    //!< largest |second difference| over 4-sample spans [mm/s^2]
  bool slowed{false};               //!< the controller reported speed_scaling < 1 during the move
  std::array<double, 3> start{};    //!< rest position before the move (x, y, z) [mm]
  std::array<double, 3> direction{};  //!< unit vector of the motion (x, y, z) [-]
  std::vector<MoveSample> samples;  //!< the move's samples with pad_samples of rest on each side
  //! Duration bracket from the samples alone: t_first_rest - t_last_rest - one period [s] (+- one period).
  [[nodiscard]] double sampled_duration() const noexcept { return t_first_rest - t_last_rest - sample_period; }
};

//! Result of segment_moves().
enum class SegmentStatus {
  Ok,            //!< moves found (possibly none)
  InvalidInput,  //!< options invalid, or the stream is not time-ordered / not finite (see error)
};

//! The moves of a feedback stream.
struct MoveSegmentation {
  SegmentStatus status{SegmentStatus::InvalidInput};  //!< Ok or why not
  Validation error;                                   //!< when status != Ok
  std::vector<MeasuredMove> moves;                    //!< level and vertical moves, in order of start
  std::size_t streams{0};                             //!< pieces of the stream between gaps [-]
  [[nodiscard]] bool ok() const noexcept { return status == SegmentStatus::Ok; }
};

//! Step 1: cuts `samples` into moves (rest -> motion -> rest) per axis. A level move must keep z
//! at rest and move x, y along one straight line; a vertical move keeps x, y at rest. Motion of
//! both at once over the same interval (a 3D straight MovL) is not a move of either axis.
[[nodiscard]] MoveSegmentation segment_moves(const std::vector<FeedbackSample>& samples,
                                                const SegmentationOptions& options = {});

//! One move against a planned rest-to-rest profile.
struct MoveComparison {
  double planned_duration{0.0};      //!< T of plan_scurve(L, planned limits) [s]
  double measured_duration{0.0};     //!< stretch x T of the reference profile fitted to the samples [s]
  double duration_difference{0.0};   //!< measured - planned [s]
  double measured_start{0.0};        //!< fitted start instant of the motion [s]
  double time_stretch{1.0};          //!< measured / reference duration [-]
  double max_velocity_difference{0.0};  //!< largest |v_measured - v_planned| over the move, plan started at measured_start [mm/s]
  double rms_residual{0.0};          //!< RMS of position minus the stretched reference [mm]
};

//! Result of compare_with_plan().
enum class CompareStatus {
  Ok,            //!< compared
  InvalidInput,  //!< limits invalid or the move has fewer than 3 samples (see error)
};

//! One comparison with its status.
struct CompareResult {
  CompareStatus status{CompareStatus::InvalidInput};  //!< Ok or why not
  Validation error;                                   //!< when status != Ok
  MoveComparison comparison;                          //!< valid when Ok
  [[nodiscard]] bool ok() const noexcept { return status == CompareStatus::Ok; }
};

//! Step 2: `move` against the plan with `planned` limits. The measured duration comes from the
//! profile of `reference` limits (the fitted ones when known, else the planned ones) fitted to
//! the samples with a free start and an exact time scaling (the way a controller slows a move).
[[nodiscard]] CompareResult compare_with_plan(const MeasuredMove& move, const MotionLimits& planned,
                                              const MotionLimits& reference);

//! How the fit runs and when it stops.
struct LimitFitOptions {
  std::size_t min_moves{3};          //!< fewest usable moves [-], in [1, 1e6]
  double min_phase_time{0.016};      //!< a limit counts as reached when a move holds it this long [s], in (0, 10]
  std::size_t max_iterations{60};    //!< Levenberg-Marquardt iterations at most [-], in [1, 10000]
  double step_tolerance{1e-9};       //!< stop when every relative parameter step is below this [-], in (0, 0.1]
  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const LimitFitOptions&) const = default;
};

//! Whether a limit can be told from the moves.
enum class Identifiability {
  Identified,  //!< at least one move holds the limit for min_phase_time: value and error are meaningful
  NotReached,  //!< no move reaches the limit: only a lower bound is known, no value is claimed
};
//! "identified" or "not_reached".
[[nodiscard]] std::string_view to_string(Identifiability identifiability) noexcept;

//! One fitted limit.
struct FittedLimit {
  Identifiability identifiability{Identifiability::NotReached};  //!< identified or only bounded
  double value{0.0};           //!< the fitted limit when identified, else the lower bound [unit of the limit]
  double standard_error{0.0};  //!< 1-sigma from the Gauss-Newton covariance (0 when not reached) [unit of the limit]
  double lower_bound{0.0};     //!< the highest value the moves reach under the fit [unit of the limit]
  std::size_t moves_at_limit{0};  //!< moves holding it for at least min_phase_time [-]
};

//! Result of fit_limits().
enum class FitStatus {
  Ok,              //!< fitted (see each limit's identifiability)
  InvalidInput,    //!< options invalid or a move is invalid (see error)
  TooFewMoves,     //!< fewer usable (not slowed) moves than min_moves
  NotConverged,    //!< max_iterations ran out before the step tolerance was met (values are the last iterate)
};
//! "ok", "invalid_input", "too_few_moves", "not_converged".
[[nodiscard]] std::string_view to_string(FitStatus status) noexcept;

//! The identified limits and how well they explain the samples.
struct LimitFitResult {
  FitStatus status{FitStatus::InvalidInput};  //!< Ok or why not
  Validation error;                           //!< when status is InvalidInput or TooFewMoves
  FittedLimit velocity;                       //!< F [mm/s]
  FittedLimit acceleration;                   //!< a_max [mm/s^2]
  FittedLimit jerk;                           //!< J_max [mm/s^3]
  MotionLimits limits;                        //!< the fitted (F, a_max, J_max) the residuals are for
  std::size_t moves_used{0};                  //!< moves in the fit [-]
  std::size_t moves_skipped{0};               //!< slowed moves left out [-]
  std::size_t samples_used{0};                //!< samples in the fit [-]
  std::size_t iterations{0};                  //!< Levenberg-Marquardt iterations [-]
  double rms_residual{0.0};                   //!< RMS of position residuals [mm]
  double max_residual{0.0};                   //!< largest |position residual| [mm]
  std::vector<double> move_starts;            //!< fitted start of each used move, in input order [s]
  [[nodiscard]] bool ok() const noexcept { return status == FitStatus::Ok; }
};

//! Step 3: the limits (F, a_max, J_max) whose rest-to-rest profiles best explain the samples of
//! `moves` (least squares on the positions, one free start per move). Slowed moves are skipped.
[[nodiscard]] LimitFitResult fit_limits(const std::vector<MeasuredMove>& moves, const LimitFitOptions& options = {});

//! The limits to write back: the identified ones of `fit` replace those of `current`.
struct MergedLimits {
  MotionLimits limits;            //!< current with the identified limits replaced
  std::array<bool, 3> kept{};     //!< F, a_max, J_max: true when the current value was kept (not reached)
};
//! Merges a fit into the limits in use; a NotReached limit keeps its current value (nothing invented).
[[nodiscard]] MergedLimits merge_fitted_limits(const MotionLimits& current, const LimitFitResult& fit) noexcept;

}  // namespace pickline::motion
