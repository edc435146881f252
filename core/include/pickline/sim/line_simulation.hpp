#pragma once
//! \file Line simulation: workpieces arrive on conveyor I, pass the camera, wait in a pick queue
//! and are picked by the SCARA (pick move = door path from the last place point onto the moving
//! workpiece, predicted by pickline::pick; place move = door path to the next place point).
//! Deterministic for a seed: the workpieces come from generate_workpieces() (workpiece_stream.hpp),
//! independent of the robot's decisions. docs/simulation.md has the model.
//!
//! Two ways to run it: LineSimulation, an object with an explicit clock (advance to a time or to
//! the next event, query every workpiece and the robot at the present time, the executed moves as
//! a MoveTimeline), and simulate(), the batch run, which is a loop over LineSimulation.
//!
//! Frame: cell frame. Units: mm, s, rad (arrival rates in workpieces per minute, as on the CLI).

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/sim/move_timeline.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace pickline::sim {

//! Most samples of the joint-space check of one door move (its level segment sampled at the
//! cell's /strategy/sample_period). LineSimulation (and simulate()) refuses a cell whose slowest
//! possible level move (across the workspace diameter, rest to rest at the cell's limits) would
//! exceed it, before any sampling: with limits of 1e-3 a move lasts days and its samples would
//! need gigabytes.
inline constexpr std::size_t kMaxMoveSamples = 1'000'000;

//! One simulation run. Method, policy and joint-limit handling come from cell.strategy.
struct SimulationConfig {
  std::size_t count{1000};   //!< workpieces generated, in [1, 10'000'000] (kMaxWorkpieces)
  std::uint64_t seed{1};     //!< random seed (same seed, same result)
  StreamConfig stream;       //!< arrival process
  bool record_events{true};  //!< keep the per-workpiece event log in SimulationResult
  //! LineSimulation keeps every timeline entry (true) or only those from the present cycle on
  //! (false: memory stays bounded; the robot's state at the present time is always available).
  bool record_timeline{false};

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
  //! The pick instant [s] (picked only): the end of the final descent, tool at the pick point on
  //! the belt surface, workpiece under it; the grip dwell starts here.
  double pick_time{0.0};
  double pick_x{0.0};                       //!< pick point x [mm] (picked only)
  double pick_y{0.0};                       //!< pick point y [mm] (picked only)
  double pick_rotation{0.0};  //!< tool rotation at the grip, cell frame [rad] (picked only)
  double place_rotation{0.0};  //!< tool rotation at the release, cell frame [rad] (picked only)
  double wait_time{0.0};  //!< robot hold above the pick point before the final descent [s]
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

//! Where a workpiece is at an instant.
enum class WorkpieceStatus {
  Upstream,     //!< its position has not reached the controller yet (before detection_time)
  Queued,       //!< detected, waiting for the robot (in the controller's queue)
  BeingPicked,  //!< the robot has committed to it and is on its way (decision <= t < pick instant)
  Held,         //!< in the gripper (pick instant <= t < end of the release)
  Placed,       //!< released at its place point
  Missed,       //!< dropped; see WorkpieceState::cause
};

//! "upstream", "queued", "being_picked", "held", "placed", "missed".
[[nodiscard]] std::string_view to_string(WorkpieceStatus status) noexcept;

//! State of one workpiece at an instant.
struct WorkpieceState {
  std::size_t id{0};                                 //!< workpiece id
  WorkpieceStatus status{WorkpieceStatus::Upstream};  //!< where it is
  std::optional<MissCause> cause;  //!< why it was missed (status Missed only)
  //! Centre, cell frame [mm]: on the belt (carried on, also when missed; z = the belt surface)
  //! unless Held (at the tool point) or Placed (at its place point).
  path::Point3 position;
  double orientation{0.0};  //!< rotation about the vertical, cell frame [rad] (turns with the tool when held)
  bool operator==(const WorkpieceState&) const = default;
};

//! The line simulation with an explicit clock. Construct it (the cell and config are validated;
//! on error ok() is false and nothing runs), then advance the clock; the state queries describe
//! the present time(). Decisions are taken when the clock reaches them, from what the controller
//! knows then, so stepping in any increments gives the same state as one jump, and
//! run_to_end() gives exactly the result of simulate().
//!
//! Events (next_event_time()): arrivals at the belt entry, detections, robot decisions, and the
//! robot's phase changes (start of the descent, pick instant, end of the grip, end of the rise,
//! start of the release, end of the release). Between two events every workpiece keeps its
//! status and moves continuously.
class LineSimulation {
 public:
  //! Validates (cell errors named by the cell file's pointer, as simulate() reports them) and
  //! generates the workpieces. The clock starts at 0, the first arrival.
  LineSimulation(const cell::Cell& cell, const SimulationConfig& config);
  //! Runs on the given workpieces instead of generating them (config.count, seed and stream are
  //! not used for the stream): e.g. the generated stream with `detected` and `detection_time` set by
  //! the vision pipeline (vision::observe_stream), so that vision's misses are "not detected".
  //! The workpieces must be in id order with id = index, finite times, arrival times
  //! non-decreasing, detection_time >= 0, at most kMaxWorkpieces; otherwise ok() is false and the
  //! error names "workpieces[i].<field>".
  LineSimulation(const cell::Cell& cell, const SimulationConfig& config, std::vector<Workpiece> workpieces);
  ~LineSimulation();
  LineSimulation(LineSimulation&&) noexcept;
  LineSimulation& operator=(LineSimulation&&) noexcept;
  LineSimulation(const LineSimulation&) = delete;
  LineSimulation& operator=(const LineSimulation&) = delete;

  //! The validation result; not ok: every query returns empty or default values.
  [[nodiscard]] const Validation& error() const noexcept;
  [[nodiscard]] bool ok() const noexcept;

  //! The present time [s].
  [[nodiscard]] double time() const noexcept;
  //! The first event after time() [s]; nullopt when nothing happens any more.
  [[nodiscard]] std::optional<double> next_event_time() const noexcept;
  //! True when no event lies after time().
  [[nodiscard]] bool finished() const noexcept;
  //! Time of the last event [s] once every decision is taken (finished or run_to_end), else nullopt.
  [[nodiscard]] std::optional<double> end_time() const noexcept;

  //! Moves the clock to t [s], taking every decision due at or before t. False (and nothing
  //! happens) when t is not finite or earlier than time().
  bool advance_to(double t);
  //! Moves the clock to next_event_time(); false when finished.
  bool advance_to_next_event();
  //! Takes every remaining decision and moves the clock to the last event.
  void run_to_end();

  //! The workpieces of the run (generate_workpieces() of the config), in id order.
  [[nodiscard]] const std::vector<Workpiece>& workpieces() const noexcept;
  //! State of workpiece `id` at time() (id < workpieces().size(); otherwise a default state).
  [[nodiscard]] WorkpieceState workpiece_state(std::size_t id) const;
  //! States of every workpiece at time(), in id order.
  [[nodiscard]] std::vector<WorkpieceState> workpiece_states() const;
  //! The robot at time(): current move, phase, TCP and joints.
  [[nodiscard]] RobotSample robot() const;
  //! The timeline entry the robot executes at time() (its door path, start, duration, workpiece);
  //! null while it is idle after its last entry or before its first. Valid until the next advance.
  [[nodiscard]] const TimelineEntry* current_move() const noexcept;
  //! The executed moves (those committed so far; the present cycle may end after time()).
  [[nodiscard]] const MoveTimeline& timeline() const noexcept;
  //! The event log so far, in id order. An entry is final once its workpiece is Missed or
  //! Placed; for a workpiece the camera never reports, the miss is known in advance.
  [[nodiscard]] const std::vector<WorkpieceEvent>& events() const noexcept;
  //! Statistics over the whole run once finished (before: over what is decided so far), with
  //! the events when config.record_events.
  [[nodiscard]] SimulationResult result() const&;
  [[nodiscard]] SimulationResult result() &&;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Runs the line simulation to the end (LineSimulation::run_to_end() then result()). Validates
//! the cell and config first; never throws for bad input.
[[nodiscard]] SimulationResult simulate(const cell::Cell& cell, const SimulationConfig& config);
//! simulate() on the given workpieces (see the LineSimulation constructor that takes them).
[[nodiscard]] SimulationResult simulate(const cell::Cell& cell, const SimulationConfig& config,
                                        std::vector<Workpiece> workpieces);

//! Nearest-rank percentile q in [0, 1] of values (copied and sorted); 0 for an empty list.
[[nodiscard]] double percentile(std::vector<double> values, double q);

}  // namespace pickline::sim
