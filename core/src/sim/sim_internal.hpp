#pragma once
// Private pieces of the line simulation shared by its steps (not installed, not public API).
#include <cstdint>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/cell/frames.hpp"
#include "pickline/cell/pick_problem.hpp"
#include "pickline/kinematics/joint_feasibility.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/pick_planning.hpp"

namespace pickline::sim {
struct PickCycle;
}

namespace pickline::sim::detail {

// The event-log entry of an executed pick cycle (outcome Picked, its times, point, rotations,
// place point, cycle time and slow-down): one writer for the single- and the multi-robot line.
void record_pick(WorkpieceEvent& e, const PickCycle& c) noexcept;

// Counter-based random numbers: value k of stream `stream` for seed `seed` (splitmix64 of a
// combined key). Independent of the order in which the simulation consumes them.
[[nodiscard]] std::uint64_t random_bits(std::uint64_t seed, std::uint64_t stream, std::uint64_t k) noexcept;
// Uniform in [0, 1) with 53 random bits.
[[nodiscard]] double random_unit(std::uint64_t seed, std::uint64_t stream, std::uint64_t k) noexcept;

// A generated workpiece (the public one of workpiece_stream.hpp).
using Workpiece = sim::Workpiece;

// A generated workpiece's first event-log entry (id, kind, arrival, y, orientation, detection);
// the outcome is decided later.
void init_event(WorkpieceEvent& e, std::size_t id, const Workpiece& w) noexcept;

// Conveyor I as the simulation moves workpieces on it. Geometry comes from the one belt frame
// (cell/frames.hpp): in it the belt always moves towards +x.
struct BeltFrame {
  cell::BeltFrame frame;  // cell <-> belt
  double entry_x{0.0};    // belt-frame x of the entry [mm]
  double speed{0.0};      // v_c [mm/s]
  double surface_z{0.0};  // [mm]
  // Belt-frame x of the workpiece's centre at time t [mm].
  [[nodiscard]] double u_at(const Workpiece& w, double t) const noexcept {
    return entry_x + speed * (t - w.arrival_time);
  }
  // The workpiece's centre at time t in the cell frame [mm] (on the belt surface).
  [[nodiscard]] cell::CellPoint position_in_cell(const Workpiece& w, double t) const noexcept {
    return {frame.x_to_cell(u_at(w, t)), w.y, surface_z};
  }
};

[[nodiscard]] BeltFrame belt_frame(const cell::Cell& cell) noexcept;

// Tool state of the robot between moves.
struct RobotState {
  double x{0.0}, y{0.0}, z{0.0};  // tool point, cell frame [mm]
  double rotation{0.0};           // tool rotation [rad]
  kinematics::JointVector q{kinematics::JointVector::Zero()};
  std::size_t place_index{0};  // place point the robot is at / used last
};

// The robot at rest at place point `index`: joints by the cell's elbow rule, q4 in mid-range
// (the state the simulation starts in).
[[nodiscard]] RobotState robot_at_place(const cell::Cell& cell, std::size_t index);

// Result of checking one door move in joint space.
struct MoveCheck {
  kinematics::FeasibilityReport report;
  kinematics::JointVector end_joints{kinematics::JointVector::Zero()};
};

// Checks a planned door path in joint space: the level segment (arcs included) sampled at
// `period`, the vertical segments (pure z moves) in closed form. The tool turns from its present
// rotation to rot_end [rad] with q4 interpolated linearly over the level segment.
[[nodiscard]] MoveCheck check_door_move(const cell::Cell& cell, const path::DoorPath& door, double rot_start,
                                        double rot_end, const kinematics::JointVector& start_joints);
// The same for a blended door path: the whole move sampled at `period` (the level and the
// vertical motion overlap), plus joint 3's rates on the rise and the descent in closed form.
[[nodiscard]] MoveCheck check_blended_move(const cell::Cell& cell, const path::BlendedDoorPath& door, double rot_end,
                                           const kinematics::JointVector& start_joints);

// The work bound of check_door_move, checked once per run before anything is sampled: the
// longest level move of the cell (the workspace diameter, rest to rest, at the cell's limits)
// sampled at the cell's period must fit in kMaxMoveSamples. Field "/motion". A slowed-down move
// beyond the bound is not sampled either: check_door_move reports InvalidInput, which plan_pick
// treats like a slow-down below its smallest scale (the pick is a joint_limit miss).
[[nodiscard]] Validation check_move_sampling(const cell::Cell& cell);

// Step 3: one pick plan (prediction + pick move + place move, with the joint-limit handling).
enum class PlanOutcome { Planned, Unreachable, JointLimit };
struct PickPlan {
  PlanOutcome outcome{PlanOutcome::Unreachable};
  pick::PredictionResult prediction;
  double pick_x{0.0}, pick_y{0.0};  // cell frame [mm]
  double pick_rotation{0.0};        // tool rotation at the grip [rad]
  double place_rotation{0.0};       // tool rotation at the release [rad]
  double place_duration{0.0};       // T_total of the place move [s]
  double time_scale{1.0};           // slow-down of the pick move (place move: place_scale)
  double place_scale{1.0};
  kinematics::JointVector pick_joints{kinematics::JointVector::Zero()};
  kinematics::JointVector place_joints{kinematics::JointVector::Zero()};
  pick::LevelMoveBlock place_blocked{pick::LevelMoveBlock::None};  // the place move's level line
  path::DoorPath pick_path;   // the checked pick move (Planned only); blended: the sequential twin
  path::DoorPath place_path;  // the checked place move (Planned only); blended: the sequential twin
  std::optional<path::BlendedDoorPath> pick_blended;   // blended door: the checked, executed pick move
  std::optional<path::BlendedDoorPath> place_blended;  // blended door: the checked, executed place move
  double pick_duration{0.0};  // T_total of the executed pick move [s]
  // Tracking pick mode: the checked motion (Planned only; the door paths are then empty).
  std::shared_ptr<const TrackingMotion> tracking;
};

[[nodiscard]] PickPlan plan_pick(const cell::Cell& cell, const BeltFrame& frame, const RobotState& robot,
                                 const Workpiece& w, double now, std::size_t place_index);
// The same for piece w whose centre is now at `position` (cell frame): the plan above with
// position = frame.position_in_cell(w, now).
[[nodiscard]] PickPlan plan_pick(const cell::Cell& cell, const RobotState& robot, const Workpiece& w,
                                 const cell::CellPoint& position, std::size_t place_index);

// The tracking pick of piece w now at `position` (cell frame) from the robot's present state,
// leaving to place point `place_index` (step3_tracking_pick_planning.cpp, docs/tracking-pick.md):
// pick::plan_tracking_pick on the one mapping, the descent onto the place point checked for q3.
// prediction carries the plan's times (pick_time = start of the grip, wait_time = the meeting's
// delay after the limits' earliest, t_total = pick_time - wait_time, iterations = joint checks).
[[nodiscard]] PickPlan plan_tracking(const cell::Cell& cell, const RobotState& robot, const Workpiece& w,
                                     const cell::CellPoint& position, std::size_t place_index);

// The prediction problem for piece w from the robot's present point at time `now` (unscaled
// limits; cell::prediction_input, the one mapping, with the robot's present joints for the arm of
// the level-move rule), and its prediction with the cell's method.
[[nodiscard]] pick::PredictionInput prediction_input(const cell::Cell& cell, const BeltFrame& frame,
                                                     const RobotState& robot, const Workpiece& w, double now);
[[nodiscard]] pick::PredictionResult predict_pick(const cell::Cell& cell, const BeltFrame& frame,
                                                  const RobotState& robot, const Workpiece& w, double now);

// The level-move rule for a place move from (from_x, from_y) at the joints `pick_joints` to
// (to_x, to_y), cell frame [mm]: the inner circle of the workspace and the joint limits with the
// elbow of `pick_joints` held.
[[nodiscard]] pick::LevelMoveBlock check_place_level_move(const cell::Cell& cell,
                                                          const kinematics::JointVector& pick_joints, double from_x,
                                                          double from_y, double to_x, double to_y);

// The pick area of the cell in the belt frame (the one mapping's area).
[[nodiscard]] pick::PickArea pick_area(const cell::Cell& cell, const BeltFrame& frame) noexcept;

// Time at which the workpiece leaves the pick area (end of its last stretch) [s]; -inf if its
// path misses the area.
[[nodiscard]] double area_exit_time(const pick::PickArea& area, const BeltFrame& frame,
                                    const Workpiece& w) noexcept;

// Step 5: the figures of a run from the event log (only the decided workpieces count as picked
// or missed; all of them as generated) and the robot's busy time [s].
[[nodiscard]] Statistics statistics(const std::vector<WorkpieceEvent>& events, const std::vector<char>& decided,
                                    double busy_time);

}  // namespace pickline::sim::detail
