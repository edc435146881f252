#pragma once
//! \file Line simulation: workpieces arrive on conveyor I, pass the camera, wait in a pick queue
//! and are picked by the SCARA (pick move = door path from the last place point onto the moving
//! workpiece, predicted by pickline::pick; place move = door path to the next place point).
//! Deterministic for a seed: every random draw comes from one counter-based generator in a fixed
//! order per workpiece, independent of the robot's decisions. docs/simulation.md has the model.
//!
//! Units: mm, s, rad (arrival rates in workpieces per minute, as on the CLI).

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::sim {

//! The paper's five workpiece kinds (Table 3).
enum class WorkpieceKind {
  WhiteRound,    //!< white round sheet, diameter 70 mm
  GreenRound,    //!< green round sheet, diameter 20 mm
  PcbCable,      //!< soft PCB cable, 100 mm x 12 mm
  RedSquare,     //!< red square sheet, side 20 mm
  BlueTriangle,  //!< blue triangle sheet, side 35 mm
};

//! Number of workpiece kinds.
inline constexpr std::size_t kWorkpieceKindCount = 5;

//! Size and symmetry of one kind.
struct WorkpieceShape {
  WorkpieceKind kind{WorkpieceKind::WhiteRound};  //!< the kind
  std::string_view name;     //!< "white_round", "green_round", "pcb_cable", "red_square", "blue_triangle"
  std::string_view label;    //!< Table 3's name, e.g. "White round sheet"
  double length{0.0};        //!< largest dimension [mm] (diameter, cable length, side)
  double width{0.0};         //!< smaller dimension [mm] (= length for round and square sheets)
  double circumradius{0.0};  //!< radius of the circle around the centre enclosing the piece [mm]
  double symmetry{0.0};      //!< rotation that maps the piece onto itself [rad]; 0 = any (round)
};

//! Table 3 of the paper, in enum order.
[[nodiscard]] const std::array<WorkpieceShape, kWorkpieceKindCount>& workpiece_shapes() noexcept;
//! Shape of one kind.
[[nodiscard]] const WorkpieceShape& shape_of(WorkpieceKind kind) noexcept;
//! Kind from its name (WorkpieceShape::name); nullopt if unknown.
[[nodiscard]] std::optional<WorkpieceKind> workpiece_kind_from_string(std::string_view name) noexcept;

//! Arrival process at the belt's entry.
enum class StreamKind {
  Regular,  //!< constant spacing 60 / rate seconds
  Poisson,  //!< exponential gaps with mean 60 / rate seconds
  Burst,    //!< bursts of burst_size workpieces burst_spacing apart; bursts arrive as a Poisson
            //!< process with rate / burst_size bursts per minute (same mean rate)
};

//! "regular", "poisson", "burst".
[[nodiscard]] std::string_view to_string(StreamKind kind) noexcept;
//! Inverse of to_string(StreamKind); nullopt for an unknown name.
[[nodiscard]] std::optional<StreamKind> stream_kind_from_string(std::string_view name) noexcept;

//! The workpiece stream.
struct StreamConfig {
  StreamKind kind{StreamKind::Regular};  //!< arrival process
  double rate{10.0};                     //!< mean arrival rate [workpieces/min], in (0, 60000]
  int burst_size{5};                     //!< workpieces per burst (Burst only), in [1, 1000]
  double burst_spacing{0.2};             //!< gap inside a burst [s] (Burst only), in [0, 60]
  //! Kinds drawn uniformly for each workpiece; non-empty. Default: all five.
  std::vector<WorkpieceKind> kinds{WorkpieceKind::WhiteRound, WorkpieceKind::GreenRound,
                                   WorkpieceKind::PcbCable, WorkpieceKind::RedSquare,
                                   WorkpieceKind::BlueTriangle};

  //! Checks every field; the message names the field and its range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const StreamConfig&) const = default;
};

//! Most samples of the joint-space check of one door move (its level segment sampled at the
//! cell's /strategy/sample_period). simulate() refuses a cell whose slowest possible level move
//! (across the workspace diameter, at the slowest slow-down scale) would exceed it, before any
//! sampling: with limits of 1e-3 a move lasts days and its samples would need gigabytes.
inline constexpr std::size_t kMaxMoveSamples = 1'000'000;

//! One simulation run. Method, policy and joint-limit handling come from cell.strategy.
struct SimulationConfig {
  std::size_t count{1000};   //!< workpieces generated, in [1, 10'000'000]
  std::uint64_t seed{1};     //!< random seed (same seed, same result)
  StreamConfig stream;       //!< arrival process
  bool record_events{true};  //!< keep the per-workpiece event log

  [[nodiscard]] Validation validate() const;
  bool operator==(const SimulationConfig&) const = default;
};

//! Fate of a workpiece.
enum class Outcome {
  Picked,  //!< picked and placed
  Missed,  //!< not picked, see MissCause
};

//! Why a workpiece was missed.
enum class MissCause {
  NotDetected,        //!< the camera never reported it (miss probability, or it passed between frames)
  UnreachableInTime,  //!< the robot was free for it but could not reach it before it left the pick area
  JointLimit,         //!< every plan for it violated a joint limit (reject, or slow-down too slow)
  LeftWhileBusy,      //!< it left the pick area while the robot was busy with other workpieces
};

//! Number of miss causes.
inline constexpr std::size_t kMissCauseCount = 4;

//! "not_detected", "unreachable", "joint_limit", "left_while_busy".
[[nodiscard]] std::string_view to_string(MissCause cause) noexcept;

//! Event log entry of one workpiece. Times are simulation times [s]; the first arrival is at t = 0.
struct WorkpieceEvent {
  std::size_t id{0};                              //!< 0-based, in arrival order
  WorkpieceKind kind{WorkpieceKind::WhiteRound};  //!< kind
  double arrival_time{0.0};                       //!< time its centre passes conveyor.entry_x [s]
  double y{0.0};                                  //!< its y on the belt [mm]
  double orientation{0.0};                        //!< rotation on the belt [rad], in [-pi, pi)
  bool detected{false};                           //!< the camera reported it
  double detection_time{0.0};        //!< when its position reached the controller (frame + latency) [s]
  Outcome outcome{Outcome::Missed};  //!< picked or missed
  MissCause cause{MissCause::NotDetected};  //!< when missed
  double decision_time{0.0};                //!< when the robot committed to it or dropped it [s]
  double pick_time{0.0};                    //!< instant of the grip [s] (picked only)
  double pick_x{0.0};                       //!< pick point x [mm] (picked only)
  double pick_y{0.0};                       //!< pick point y [mm] (picked only)
  double wait_time{0.0};                    //!< robot wait above the area entry before the grip [s]
  double place_done_time{0.0};              //!< end of the release at the place point [s] (picked only)
  int place_index{-1};                      //!< index of the place point used (picked only)
  double cycle_time{0.0};                   //!< decision -> release done [s] (picked only)
  double time_scale{1.0};                   //!< slow-down factor s applied to the limits (1 = none)
  int prediction_iterations{0};             //!< iterations of the prediction that was executed
};

//! Aggregate figures of a run.
struct Statistics {
  std::size_t generated{0};                                          //!< workpieces generated
  std::size_t picked{0};                                             //!< picked and placed
  std::size_t missed{0};                                             //!< generated - picked
  std::array<std::size_t, kMissCauseCount> miss_causes{};            //!< missed per MissCause (enum order)
  std::array<std::size_t, kWorkpieceKindCount> generated_by_kind{};  //!< per WorkpieceKind
  std::array<std::size_t, kWorkpieceKindCount> missed_by_kind{};     //!< per WorkpieceKind
  std::size_t slowed_down{0};    //!< picks executed with a slow-down scale < 1
  double duration{0.0};          //!< simulated time: first arrival to the last event [s]
  double picks_per_minute{0.0};  //!< picked / duration * 60 [1/min]
  double cycle_mean{0.0};        //!< mean cycle time of the picks [s]
  double cycle_p95{0.0};         //!< 95th percentile of the cycle time (nearest rank) [s]
  double utilization{0.0};       //!< fraction of `duration` the robot was moving or dwelling [-]
  double mean_wait{0.0};         //!< mean robot wait above an area entry per pick [s]
};

//! Result of simulate().
struct SimulationResult {
  Validation error;                    //!< invalid cell/config (field + message), else empty
  Statistics stats;                    //!< the figures
  std::vector<WorkpieceEvent> events;  //!< per workpiece, in id order (when record_events)

  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

//! Runs the line simulation. Validates the cell and config first; never throws for bad input.
[[nodiscard]] SimulationResult simulate(const cell::Cell& cell, const SimulationConfig& config);

//! Nearest-rank percentile q in [0, 1] of values (copied and sorted); 0 for an empty list.
[[nodiscard]] double percentile(std::vector<double> values, double q);

}  // namespace pickline::sim
