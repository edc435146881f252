#pragma once
//! \file The executed moves of the line simulation as a timeline that can be sampled at any time.
//!
//! One pick cycle is five entries: the pick move (door path from the last place point onto the
//! workpiece, with an optional hold above the pick point), the grip dwell, the place move (door
//! path to the next place point), the release dwell, and between cycles a wait (the robot idle at
//! its place point). Entries are contiguous in time. Each door move carries its path and the
//! joint-space data needed to evaluate the joints at any instant, exactly as the simulation's
//! joint check sees the move: the elbow of the start joints is kept, q1 and q2 follow the
//! inverse kinematics continuously from the start joints, q3 = z - base.z, and q4 is interpolated
//! linearly in joint space over the level segment (constant on the vertical segments).
//!
//! Phases (the `state` column of `pickline-cli simulate --trace`, docs/simulation.md section 3.1):
//!   idle      wait entry, or before the first / after the last entry
//!   to_pick   pick move: rise, level segment (arcs included) and the hold above the pick point
//!   down      pick move: the final straight descent P8 -> P4 onto the workpiece
//!   grip      grip dwell at the pick point (the pick instant is its start)
//!   up        place move: the straight rise P1 -> P5
//!   to_place  place move: level segment (arcs included) and the descent onto the place point
//!   release   release dwell at the place point
//! Entry i covers [start_i, start_{i+1}) (the last one [start, start + duration)): at a boundary
//! the later entry applies, and a zero-duration entry is never seen by sampling.
//!
//! Frame: cell frame. Units: mm, s, rad.

#include <algorithm>
#include <cstddef>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/kinematics/joint_feasibility.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/path/blended_door_path.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/tracking_prediction.hpp"

namespace pickline::sim {

//! What one timeline entry does.
enum class MoveKind {
  Wait,          //!< robot idle at its place point (no workpiece to serve)
  PickMove,      //!< door path from the place point onto the workpiece (hold above it included)
  GripDwell,     //!< gripping at the pick point (tool at rest)
  PlaceMove,     //!< door path from the pick point to the place point
  ReleaseDwell,  //!< releasing at the place point (tool at rest)
};

//! "wait", "pick_move", "grip_dwell", "place_move", "release_dwell".
[[nodiscard]] std::string_view to_string(MoveKind kind) noexcept;

//! Phase of the robot at an instant (finer than MoveKind: a door move has two phases).
enum class RobotPhase {
  Idle,     //!< waiting for work
  ToPick,   //!< rise + level of the pick move, including the hold above the pick point
  Down,     //!< final descent of the pick move
  Grip,     //!< grip dwell
  Up,       //!< rise of the place move
  ToPlace,  //!< level + descent of the place move
  Release,  //!< release dwell
};

//! "idle", "to_pick", "down", "grip", "up", "to_place", "release".
[[nodiscard]] std::string_view to_string(RobotPhase phase) noexcept;

//! A door path as the robot executes it, with the joint-space data to evaluate its joints.
//! Build it with make_door_move(); the anchor fields are derived from the path and the joints.
struct DoorMove {
  //! The door path (times relative to the move's start). For a blended move (`blended` set) this
  //! is the sequential door path between the same points with the same heights, kept for views
  //! that draw only the sequential door; the robot executes `blended`.
  path::DoorPath path;
  //! The executed blended door path (cell heights.door == Blended), times from the move's start.
  std::optional<path::BlendedDoorPath> blended;
  kinematics::JointVector start_joints{kinematics::JointVector::Zero()};  //!< joints at P1 [rad, mm]
  //! Joints at P4 [rad, mm]; q4 runs linearly from start_joints[3] to end_joints[3] over the
  //! level segment (RotationMode::Joint).
  kinematics::JointVector end_joints{kinematics::JointVector::Zero()};
  double elbow_sign{1.0};      //!< +1: q2 >= 0 along the move, -1: q2 < 0 (from start_joints)
  double theta_start{0.0};     //!< direction of P1 from the base axis, base frame [rad] (anchor)
  double beta_start{0.0};      //!< atan2(a2 sin q2, a1 + a2 cos q2) at P1 [rad] (anchor)
  double q2_principal_start{0.0};  //!< principal value of q2 at P1 [rad] (anchor)

  //! Duration of the executed move [s]: the blended path's T_total or the door path's.
  [[nodiscard]] double duration() const noexcept {
    return blended ? blended->times.t_total : path.times.t_total;
  }
  //! Path time at which the vertical-only start ends [s]: T_up (sequential), t_h0 (blended: the
  //! level motion starts).
  [[nodiscard]] double rise_end() const noexcept {
    return blended ? blended->times.t_level_start : path.times.t_up;
  }
  //! Path time at which the final vertical-only descent starts [s]: T_up + T_level (sequential:
  //! P8), t_h1 (blended: the level motion has ended over the target).
  [[nodiscard]] double descent_start() const noexcept {
    return blended ? blended->times.t_level_end : path.times.t_up + path.times.t_level;
  }
};

//! A DoorMove for `path` started with joints `start_joints` and ending with `end_joints` (the
//! joint check's end joints, whose q4 is the interpolation target).
[[nodiscard]] DoorMove make_door_move(const kinematics::ScaraParameters& robot, path::DoorPath path,
                                      const kinematics::JointVector& start_joints,
                                      const kinematics::JointVector& end_joints);
//! The same for an executed blended path (DoorMove::blended); `path` is the sequential door path
//! between the same points (see DoorMove::path).
[[nodiscard]] DoorMove make_door_move(const kinematics::ScaraParameters& robot, path::DoorPath path,
                                      std::optional<path::BlendedDoorPath> blended,
                                      const kinematics::JointVector& start_joints,
                                      const kinematics::JointVector& end_joints);

//! Tool point and q4 at path time t [s] on the level segment, t in [T_up, T_up + T_level] (arcs
//! included): rotation = q4 = q4_start + (q4_end - q4_start) * s_level / L_level. This is the
//! sample the simulation's joint check uses (sampled at strategy.sample_period; inline because
//! it runs for every 1 ms sample of every checked move).
[[nodiscard]] inline kinematics::TrajectorySample door_level_sample(const path::DoorPath& path, double q4_start,
                                                                    double q4_end, double t) noexcept {
  const bool has_level = path.level_profile.duration > 0.0;
  const double s_level = has_level ? path.level_profile.at(t - path.times.t_up).s : 0.0;
  const path::Point3 p = path.point_at_length(path.times.up_length + s_level);
  const double level_len = std::max(path.times.level_length, 1e-300);
  const double frac = std::clamp(s_level / level_len, 0.0, 1.0);
  return {t, p.x, p.y, p.z, q4_start + (q4_end - q4_start) * frac};
}

//! Tool point and q4 at any path time t [s] (clamped to [0, T_total]): q4_start on the rise,
//! door_level_sample() on the level segment, q4_end on the descent.
[[nodiscard]] kinematics::TrajectorySample door_move_sample(const path::DoorPath& path, double q4_start,
                                                            double q4_end, double t) noexcept;

//! Tool point and q4 of a blended door path at path time t [s] (clamped to [0, T_total]):
//! q4 = q4_start + (q4_end - q4_start) * s_level / L (linear in the level motion's progress, as
//! on the sequential level segment; q4_start before the level motion, q4_end after it).
[[nodiscard]] kinematics::TrajectorySample blended_move_sample(const path::BlendedDoorPath& path, double q4_start,
                                                               double q4_end, double t) noexcept;

//! The executed move's tool point and q4 at path time t [s]: blended_move_sample() of
//! move.blended, or door_move_sample() of move.path.
[[nodiscard]] kinematics::TrajectorySample door_move_sample(const DoorMove& move, double t) noexcept;

//! Joints of `move` at path time t [s] (clamped): the tool point of door_move_sample() through
//! inverse kinematics with the move's elbow; q1 and q2 continue from start_joints without a turn
//! jump (the horizontal projection of a door path is a straight segment, which sees the base
//! axis under less than pi), q3 = z - base.z, q4 from door_move_sample().
[[nodiscard]] kinematics::JointVector door_move_joints(const kinematics::ScaraParameters& robot,
                                                       const DoorMove& move, double t) noexcept;

//! A tracking pick as the robot executes it (cell setting /strategy/pick_mode = tracking;
//! docs/tracking-pick.md): the plan (rise, intercept, follow, leave; belt frame, times from the
//! decision), then the vertical descent onto the place point. Its PickMove, GripDwell and PlaceMove
//! entries all point at it: the tool moves during the grip dwell (it follows the workpiece).
struct TrackingMotion {
  pick::TrackingPickPlan plan;           //!< the checked plan (belt frame, t = 0 at the decision)
  double belt_sign{1.0};                 //!< cell::BeltFrame::sign: +1 belt frame = cell frame, -1 turned by pi
  motion::ScurveProfile place_descent;   //!< from the leave's end (lift height) down to the place point
  kinematics::JointVector start_joints{kinematics::JointVector::Zero()};  //!< joints at the decision; elbow and q4 held

  //! plan.duration + place_descent.duration [s].
  [[nodiscard]] double duration() const noexcept { return plan.duration + place_descent.duration; }
  //! Tool point (cell frame) and q4 at time t since the decision [s] (clamped to [0, duration()]).
  [[nodiscard]] kinematics::TrajectorySample at(double t) const noexcept;
};

//! One entry of the timeline.
struct TimelineEntry {
  MoveKind kind{MoveKind::Wait};         //!< what the robot does
  double start{0.0};                     //!< start time [s] (simulation time)
  double duration{0.0};                  //!< duration [s], >= 0 (a zero dwell is kept as an entry)
  std::optional<std::size_t> workpiece;  //!< id of the workpiece handled (none for Wait)
  path::Point3 point;                    //!< tool point of a resting entry (Wait, dwells) [mm]
  kinematics::JointVector joints{kinematics::JointVector::Zero()};  //!< joints of a resting entry [rad, mm]
  //! PickMove / PlaceMove: the door path and its joint data (shared, immutable); null otherwise.
  std::shared_ptr<const DoorMove> move;
  //! PickMove: path time at which the robot stops and holds [s]. Sequential door: T_up + T_level
  //! (P8, the start of the straight descent, L_down - r_eff above the belt). Blended door: 0 (the
  //! tool is never at rest inside a blended path: it holds at its start, i.e. the move starts later,
  //! as a controller's Jump does).
  double hold_at{0.0};
  double hold_duration{0.0};  //!< PickMove: how long it holds there (the prediction's wait) [s]
  //! Tracking pick mode: the motion of the PickMove, GripDwell and PlaceMove entries (then `move`
  //! is null); the tool point comes from it, the joints by inverse kinematics with its elbow.
  std::shared_ptr<const TrackingMotion> tracking;
  double tracking_time{0.0};  //!< time of `tracking` at the entry's start [s]

  [[nodiscard]] double end() const noexcept { return start + duration; }
  //! Path time of the door move at entry time tau = t - start [s] (the hold removed).
  [[nodiscard]] double path_time(double tau) const noexcept;
  //! Time of the phase change inside the entry [s]: PickMove to_pick -> down (the descent start,
  //! DoorMove::descent_start(), shifted by the hold when it is at or after hold_at; tracking: the
  //! meet instant), PlaceMove up -> to_place (start + DoorMove::rise_end(); tracking: the end of the
  //! lift); end() for the other kinds.
  [[nodiscard]] double phase_change() const noexcept;
};

//! State of the robot at one instant.
struct RobotSample {
  double t{0.0};             //!< time [s]
  kinematics::Pose tcp;      //!< tool point (x, y, z) [mm] and tool rotation [rad], cell frame
  kinematics::JointVector q{kinematics::JointVector::Zero()};  //!< q1 [rad], q2 [rad], q3 [mm], q4 [rad]
  RobotPhase phase{RobotPhase::Idle};    //!< phase (see the file comment)
  MoveKind move{MoveKind::Wait};         //!< kind of the entry at t
  std::optional<std::size_t> workpiece;  //!< workpiece being handled (none when idle)
  bool operator==(const RobotSample&) const = default;
};

//! The state of `entry` at time t [s] (clamped to the entry's span). TCP position from the door
//! path (not from the joints), tool rotation from the joints (q4 is the interpolated variable).
[[nodiscard]] RobotSample evaluate(const kinematics::ScaraParameters& robot, const TimelineEntry& entry,
                                   double t) noexcept;

//! The executed moves, contiguous in time.
struct MoveTimeline {
  kinematics::ScaraParameters robot;  //!< the arm (link lengths, base) the joints belong to
  path::Point3 initial_point;         //!< tool point before the first entry [mm]
  kinematics::JointVector initial_joints{kinematics::JointVector::Zero()};  //!< joints before it
  double initial_time{0.0};           //!< time at which the timeline starts [s]
  //! The entries in time order, entries[i].end() == entries[i + 1].start up to rounding (the next
  //! start is the boundary). The line simulation
  //! may drop entries that lie wholly in the past (SimulationConfig::record_timeline).
  std::vector<TimelineEntry> entries;

  //! Start of the first entry (initial_time when empty) [s].
  [[nodiscard]] double start_time() const noexcept;
  //! End of the last entry (initial_time when empty) [s].
  [[nodiscard]] double end_time() const noexcept;
  //! State at time t [s]: the last entry with start <= t (binary search); before the first entry
  //! its start state; at or after the last entry's end, idle at its end pose.
  [[nodiscard]] RobotSample at(double t) const noexcept;
  //! Samples at start_time() + k period for k = 0, 1, ... while <= end_time(). Empty when the
  //! period is not valid for the span (see motion::validate_sampling: finite, > 0, at most
  //! motion::kMaxSamples samples).
  [[nodiscard]] std::vector<RobotSample> sample(double period) const;
};

//! Sequential sampler of a timeline: at(t) for non-decreasing t costs O(1) amortized (no search).
//! The timeline must outlive the sampler and may grow at its end meanwhile.
class TimelineSampler {
 public:
  explicit TimelineSampler(const MoveTimeline& timeline) noexcept : timeline_(&timeline) {}
  //! Same result as MoveTimeline::at(t); t should not decrease between calls (it may: then it
  //! searches back).
  [[nodiscard]] RobotSample at(double t) noexcept;

 private:
  const MoveTimeline* timeline_;
  std::size_t index_{0};
};

}  // namespace pickline::sim
