#pragma once
//! \file The vision pipeline run against simulated ground truth: a seeded stream of one kind on the
//! belt (the line simulation's generator), frames rendered by BeltRenderer at the camera's rate,
//! calibration from a rendered checkerboard, detection, tracking, and every result compared with
//! the truth. This is what `pickline-cli detect-bench` reports (README figures) and what the line
//! simulation can use to replace its camera model.

#include <cstdint>
#include <optional>
#include <vector>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/scene.hpp"
#include "pickline/camera/tracker.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/vision/detector.hpp"
#include "pickline/vision/renderer.hpp"

namespace pickline::vision {

struct StreamEvaluationConfig {
  sim::WorkpieceKind kind{sim::WorkpieceKind::WhiteRound};  //!< the stream's only kind
  std::size_t frames{2000};       //!< frames rendered and processed, in [1, 10'000'000]
  std::uint64_t seed{1};          //!< stream, texture and noise seed
  RenderConfig render;            //!< camera model, format, look
  double belt_speed{100.0};       //!< [mm/s], in (0, 5000]
  double gap{25.0};               //!< spacing between neighbouring pieces' enclosing circles [mm], in [0, 1e4]
  bool calibrate{true};           //!< calibrate from a rendered checkerboard (false: the camera model's exact calibration)
  camera::CheckerboardPattern pattern{9, 7, 20.0};  //!< the board for calibrate
  DetectorConfig detector;        //!< detector settings
  camera::TrackerConfig tracker;  //!< tracker settings (counts_per_mm is the simulated encoder's)
  double match_radius{5.0};       //!< a detection this close to a truth piece is that piece [mm], (0, 100]

  [[nodiscard]] Validation validate() const;
};

struct StreamEvaluation {
  Validation error;                  //!< bad config or a failed calibration
  camera::Calibration calibration;   //!< the calibration used
  std::size_t frames{0};             //!< frames processed
  std::size_t instances{0};          //!< truth pieces wholly inside a frame, 3 px + half the blur from the edges (summed over frames)
  std::size_t detected{0};           //!< of these, matched by a whole (not partial) detection
  std::size_t classified{0};         //!< of the detected, with the right kind
  std::size_t false_positives{0};    //!< whole detections matching no truth piece
  std::vector<double> position_errors;  //!< per matched detection [mm]
  std::vector<double> angle_errors;     //!< per matched detection, modulo the symmetry [rad] (not for round kinds)
  std::vector<double> wall_ms;          //!< detection time per frame, wall clock [ms]
  std::vector<double> cpu_ms;           //!< detection time per frame, thread CPU time [ms]
  std::size_t pieces{0};             //!< pieces wholly visible in >= min_observations frames (must be reported)
  std::size_t missed_pieces{0};      //!< of these, never reported
  std::size_t reported{0};           //!< tracker reports
  std::size_t reported_pieces{0};    //!< distinct truth pieces reported
  std::size_t duplicates{0};         //!< reports of a piece already reported
  std::size_t unmatched_reports{0};  //!< reports matching no truth piece
  std::size_t wrong_kind_reports{0};  //!< reports with the wrong kind
  std::vector<double> report_errors;  //!< position error of each matched report at its exposure [mm]
};

//! Runs the evaluation (single-threaded; set OpenCV's thread count outside for a one-core figure).
[[nodiscard]] StreamEvaluation evaluate_stream(const StreamEvaluationConfig& config);

//! The camera over a whole stream, for the line simulation: what vision reports for each piece.
struct StreamObservationConfig {
  RenderConfig render;            //!< camera model and look (frame rate, exposure from render.camera)
  DetectorConfig detector;        //!< detector settings
  camera::TrackerConfig tracker;  //!< tracker settings (counts_per_mm of the encoder model)
  double t_begin{0.0};            //!< first exposure [s] (line-simulation time)
  double t_end{60.0};             //!< last exposure [s], > t_begin, at most 1e6 frames later
  double match_radius{5.0};       //!< a report this close to a piece is that piece [mm]
  [[nodiscard]] Validation validate() const;
};

//! One piece of the stream as vision saw it.
struct PieceObservation {
  std::uint64_t id{0};                     //!< stream id
  bool reported{false};                    //!< reported by the tracker (else: "not detected")
  std::optional<sim::WorkpieceKind> kind;  //!< the reported kind (nullopt: unknown)
  camera::BeltPoint position;              //!< reported position at exposure [mm]
  double exposure_time{0.0};               //!< exposure instant of the reporting frame [s]
  std::int64_t encoder_count{0};           //!< encoder count latched then
};

//! Renders, detects and tracks every frame of [t_begin, t_end] in which a piece is in view (frames
//! without one are skipped: nothing to see), with the camera model's exact calibration, and matches
//! each report to the nearest piece. One entry per piece of the scene entering the view, by id.
[[nodiscard]] std::vector<PieceObservation> observe_stream(const camera::StreamScene& scene,
                                                           const StreamObservationConfig& config,
                                                           Validation* error = nullptr);

}  // namespace pickline::vision
