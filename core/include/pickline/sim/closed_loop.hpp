#pragma once
//! \file The Qt-free parts of closed-loop picking (`pickline-cli run`, docs/closed-loop.md):
//! what happened to each workpiece (RunRecord), the run's summary (summarize(), one JSON form
//! for `run` and for issue 10's `replay`), and the measurements taken from the controller's
//! feedback: when a door move started and when its final descent reached the bottom, from tool
//! samples and the planned path.
//!
//! Times are the controller's clock (the feedback's TimeStamp, simulated seconds against the
//! simulator) [s]; positions in the cell frame [mm]; angles [rad].

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/path/door_path.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::sim {

//! Why a workpiece of a closed-loop run was not picked.
enum class RunMissCause {
  NotDetected,    //!< a gap in the camera's ids: generated but never reported
  Unreachable,    //!< the scheduler's MissCause::UnreachableInTime
  JointLimit,     //!< the scheduler's MissCause::JointLimit
  LeftWhileBusy,  //!< the scheduler's MissCause::LeftWhileBusy
  GripMissed,     //!< the vacuum came on at the pick instant but the "held" input stayed low
  Refused,        //!< the controller refused a command of its cycle (RunRecord::error_id)
  LinkLost,       //!< the robot link was lost before its cycle was complete (or while it waited)
  Alarm,          //!< the line stopped on an alarm (or an emergency stop) before it was picked
  Unfinished,     //!< still undecided or in its cycle when the run ended (timeout, signal)
};

//! Number of RunMissCause values.
inline constexpr std::size_t kRunMissCauseCount = 9;

//! "not_detected", "unreachable", "joint_limit", "left_while_busy", "grip_missed", "refused",
//! "link_lost", "alarm", "unfinished".
[[nodiscard]] std::string_view to_string(RunMissCause cause) noexcept;
//! The run cause of a scheduler cause (NotDetected maps to NotDetected).
[[nodiscard]] RunMissCause run_cause(MissCause cause) noexcept;

//! One workpiece of a closed-loop run, as the client accounted for it.
struct RunRecord {
  std::uint64_t id{0};       //!< the camera's id
  std::string kind;          //!< kind token of the detection ("" for a gap)
  std::size_t epoch{0};      //!< connection epoch of the controller link (0, 1, ... after reconnects)
  bool detected{false};      //!< false: an id gap, never reported (cause NotDetected)
  double detection_time{0.0};  //!< when its detection reached the client [s]
  double arrival_time{0.0};    //!< when its centre passed the belt entry, from detection + encoder [s]
  double detection_x{0.0};     //!< its centre in the camera image, cell frame [mm]
  double detection_y{0.0};     //!< [mm]
  bool decided{false};         //!< picked or missed for good
  bool picked{false};          //!< picked and placed
  RunMissCause cause{RunMissCause::Unfinished};  //!< when not picked
  double decision_time{0.0};      //!< committed to it or dropped it [s]
  double planned_pick_time{0.0};  //!< planned pick instant [s] (committed only)
  double pick_x{0.0};             //!< planned pick point x [mm]
  double pick_y{0.0};             //!< planned pick point y [mm]
  double release_end{0.0};        //!< planned end of its release [s] (committed only)
  int place_index{-1};            //!< place point of its cycle (committed only)
  bool measured{false};           //!< the pick instant was measured from the feedback
  double measured_pick_time{0.0};  //!< end of the final descent from the feedback [s]
  double tool_x{0.0};   //!< tool x in the final descent (feedback) [mm]
  double tool_y{0.0};   //!< tool y in the final descent (feedback) [mm]
  double piece_x{0.0};  //!< workpiece x at the measured pick instant (detection + encoder) [mm]
  double piece_y{0.0};  //!< workpiece y at the measured pick instant [mm]
  double timing_error{0.0};    //!< measured - planned pick instant [s]
  double position_error{0.0};  //!< |tool - workpiece| in the plane at the measured instant [mm]
  int error_id{0};             //!< Refused: the controller's protocol error id
  std::string message;         //!< Refused / LinkLost / Alarm: what happened
};

//! An alarm the controller raised during the run.
struct RunAlarm {
  double time{0.0};     //!< controller time when it was seen [s]
  std::size_t epoch{0};  //!< connection epoch
  int id{0};             //!< alarm id
  int servo{0};          //!< servo 1..6, 0 = controller list
  std::string text;      //!< the alarm's text (Dobot tables or the built-in ones)
};

//! A command the controller refused.
struct RunRefusal {
  double time{0.0};                      //!< controller time of the reply [s]
  std::optional<std::uint64_t> workpiece;  //!< workpiece of the cycle, if any
  std::string command;                   //!< the request text
  int error_id{0};                       //!< protocol error id
  std::string message;                   //!< its meaning
};

//! mean / 95th percentile (nearest rank) / max of a non-negative figure over `count` values.
struct ErrorStatistics {
  std::size_t count{0};  //!< values
  double mean{0.0};      //!< mean
  double p95{0.0};       //!< 95th percentile, nearest rank
  double max{0.0};       //!< largest
};

//! Everything a run reports besides the per-workpiece records.
struct RunContext {
  std::vector<RunAlarm> alarms;      //!< alarms in the order seen
  std::vector<RunRefusal> refusals;  //!< refused commands in order
  std::size_t reconnects{0};         //!< times the controller link came back after a loss
  std::size_t malformed_detections{0};  //!< detection lines rejected by the decoder
  std::size_t duplicate_detections{0};  //!< detection lines repeating a known id (ignored)
  std::size_t chain_slips{0};  //!< queued moves measured to start off their planned instant
  double belt_speed{0.0};      //!< belt speed measured from the encoder [mm/s] (0 = unknown)
  std::string end;             //!< "completed", "link_failed", "alarm", "timeout", "stopped"
};

//! The summary of a run (docs/closed-loop.md defines each field).
struct RunSummary {
  std::size_t generated{0};  //!< records: detected + id gaps
  std::size_t detected{0};   //!< records with a detection
  std::size_t picked{0};     //!< picked and placed
  std::size_t missed{0};     //!< generated - picked
  std::array<std::size_t, kRunMissCauseCount> miss_causes{};  //!< per RunMissCause
  double duration{0.0};          //!< per epoch: first arrival to last event, summed [s]
  double picks_per_minute{0.0};  //!< picked / duration * 60
  ErrorStatistics timing_error_ms;    //!< |measured - planned pick instant| [ms]
  double timing_bias_ms{0.0};         //!< mean of measured - planned (signed) [ms]
  ErrorStatistics position_error_mm;  //!< |tool - workpiece| at the measured pick instant [mm]
  std::size_t unmeasured_picks{0};    //!< picks whose instant the feedback did not resolve
  RunContext context;                 //!< alarms, refusals, reconnects, ...
};

//! The summary of `records` (any order) and `context`.
[[nodiscard]] RunSummary summarize(const std::vector<RunRecord>& records, RunContext context);

//! The summary as one JSON object (pretty-printed, 2 spaces, trailing newline): the text that
//! `pickline-cli run` prints. Non-finite numbers are written as null.
[[nodiscard]] std::string run_summary_json(const RunSummary& summary);

//! One JSON object per record (a single line, no newline): the `--events` rows of `run`.
[[nodiscard]] std::string run_record_json(const RunRecord& record);

//! A tool sample from the controller's feedback, cell frame.
struct ToolSample {
  double t{0.0};  //!< controller time [s]
  double x{0.0};  //!< [mm]
  double y{0.0};  //!< [mm]
  double z{0.0};  //!< [mm]
};

//! A measured instant of a door move.
struct MeasuredInstant {
  double time{0.0};       //!< the instant [s]
  double x{0.0};          //!< mean tool x of the samples used [mm]
  double y{0.0};          //!< mean tool y of the samples used [mm]
  std::size_t samples{0};  //!< samples that gave an estimate
  double spread{0.0};      //!< largest deviation of a sample's estimate from `time` [s]
};

//! Start instant of `door` (planned to start at `planned_start`) from tool samples in time order:
//! every rising sample (z above the previous sample's) over P1 (within 0.5 mm in the plane) with
//! z - P1.z in [margin, L_up' - margin] gives
//! t - tau(z - P1.z) with tau the inverse of the rise's S-curve; the median of those. Samples
//! outside [planned_start - window, planned_start + T_up + window] are ignored. nullopt without
//! a usable sample.
[[nodiscard]] std::optional<MeasuredInstant> measure_door_start(const path::DoorPath& door, double planned_start,
                                                                std::span<const ToolSample> samples,
                                                                double window = 0.5, double margin = 0.5);

//! End instant of `door`'s final descent (the pick instant of a pick move) from tool samples:
//! every falling sample (z below the previous sample's) over P4 (within 0.5 mm in the plane) with
//! P8.z - z in [margin, L_down' - margin] gives t + T_down - tau(P8.z - z); the median. Samples outside [planned_end - T_down -
//! window, planned_end + window] are ignored. x, y: the mean tool position of those samples.
[[nodiscard]] std::optional<MeasuredInstant> measure_door_arrival(const path::DoorPath& door, double planned_end,
                                                                  std::span<const ToolSample> samples,
                                                                  double window = 0.5, double margin = 0.5);

}  // namespace pickline::sim
