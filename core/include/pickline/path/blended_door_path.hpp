#pragma once
//! \file The blended door path ("Jump" with arch parameters) and its time model.
//!
//! The paper's door path (Figure 3, eq. (1)) moves up, then level, then down, one after the other.
//! A controller's Jump (Dobot Arch: StartHeight, zLimit, EndHeight; Epson JUMP) overlaps them:
//!   - z rises from the start P1 to the top (L_up above P1) with a rest-to-rest S-curve
//!     (vertical limits);
//!   - the level (horizontal) S-curve starts when z passes the start height h_s above P1
//!     (t_h0 = the instant z(t) = z1 + h_s), along the straight line to the target (level limits);
//!   - z descends from the top to the target P4 (L_down below the top) with a rest-to-rest S-curve
//!     that starts as early as possible but no earlier than the arrival at the top, such that z
//!     stays at or above the end height h_e over P4 until the level motion has ended.
//! The top is always reached (it is the cell's clearance height, like zLimit; a path that turns
//! early would pass lower than the cell designer asked for).
//!
//! Clearance (held by construction, tested): while the tool is horizontally between P1 and P4
//! (it has left P1 and not yet arrived over P4) z >= z1 + h_s and z >= z4 + h_e. When P1 and P4
//! are at different heights the higher of the two planes governs both ends: the heights actually
//! used are h_s' = P - z1 and h_e' = P - z4 with P = max(z1 + h_s, z4 + h_e) (a controller that
//! only lifts h_s at the start could otherwise cross the edge of a raised target fixture).
//!
//! Time model (closed form, docs/blended-door-path.md derives it):
//!   T_total(L) = max(T_up + T_down,  t_up_to_start + T_level(L) + t_end_to_surface)
//! with t_up_to_start the rise's time to the start height and t_end_to_surface the descent's time
//! from the end height to the target. For L >= level_breakpoint, T_total = T_level(L) + t_offset
//! (the paper's structure with T_up + T_down replaced by a constant: the interval method applies);
//! below it T_total = T_up + T_down does not depend on L at all.
//! With h_s = L_up and h_e = L_down the model is eq. (1) exactly.
//!
//! Units: mm, s, mm/s, mm/s^2, mm/s^3.

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/common/validation.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/path/door_path.hpp"

namespace pickline::path {

//! Which door-path model a move (and the prediction's time model) uses.
enum class DoorKind {
  Sequential,  //!< the paper's door path (Figure 3, eq. (1)): up, then level, then down
  Blended,     //!< the blended door path of this file (Jump with arch heights)
};

//! "sequential", "blended".
[[nodiscard]] const char* to_string(DoorKind kind) noexcept;
//! Inverse of to_string(DoorKind); nullopt for an unknown name.
[[nodiscard]] std::optional<DoorKind> door_kind_from_string(std::string_view name) noexcept;

//! The arch parameters of one move kind (Dobot Arch: StartHeight, EndHeight; the top is the door
//! path's up_height / down_height, Dobot's zLimit).
struct ArchHeights {
  double start_height{20.0};  //!< h_s, vertical rise above the start before the level motion may begin [mm], in [0, up_height]
  double end_height{20.0};    //!< h_e, vertical descent above the target after the level motion has ended [mm], in [0, down_height]

  //! Checks that both are finite and in [0, 1e6] mm (the relation to the heights is checked by
  //! BlendedDoorInput::validate).
  [[nodiscard]] Validation validate() const;
  bool operator==(const ArchHeights&) const = default;
};

//! Which constraint sets the duration of a blended door path.
enum class BlendedRegime {
  VerticalBound,  //!< L < level_breakpoint: T_total = T_up + T_down, the level motion has slack
  LevelBound,     //!< L >= level_breakpoint: T_total = T_level(L) + t_offset (descent waits for the level motion)
};

//! The parts of the time model that do not depend on the level distance (precompute once per
//! move kind; t_total(L) is then one closed-form rest-to-rest duration and a max).
struct BlendedDoorModel {
  double start_height_used{0.0};  //!< h_s' = P - z1, the start height the schedule uses (>= h_s) [mm]
  double end_height_used{0.0};    //!< h_e' = P - z4, the end height the schedule uses (>= h_e) [mm]
  double t_up{0.0};               //!< T_up, rest-to-rest rise of L_up (vertical limits) [s]
  double t_down{0.0};             //!< T_down, rest-to-rest descent of L_down (vertical limits) [s]
  double t_up_to_start{0.0};      //!< time of the rise to the start height h_s' = start of the level motion [s]
  double t_end_to_surface{0.0};   //!< time of the descent from the end height h_e' to the target [s]
  double t_vertical{0.0};         //!< T_up + T_down: the duration whenever the vertical motion dominates [s]
  double t_offset{0.0};           //!< t_up_to_start + t_end_to_surface: T_total - T_level(L) in the level-bound regime [s]
  double level_time_breakpoint{0.0};  //!< T_level at which the regimes meet: t_vertical - t_offset [s]
  double level_breakpoint{0.0};   //!< level distance L* at which the regimes meet [mm]
  motion::MotionLimits level;     //!< the level limits the breakpoint was computed with

  //! T_total [s] for level distance L [mm] (L <= 0 gives t_vertical). No allocation.
  [[nodiscard]] double t_total(double level_distance) const noexcept;
  //! Regime of level distance L [mm].
  [[nodiscard]] BlendedRegime regime(double level_distance) const noexcept {
    return level_distance >= level_breakpoint ? BlendedRegime::LevelBound : BlendedRegime::VerticalBound;
  }
  bool operator==(const BlendedDoorModel&) const = default;
};

//! The L-independent part of the blended time model for heights L_up, L_down [mm], arch heights
//! and limits. Heights are clamped to their ranges (h_s to [0, L_up], h_e to [0, L_down]) before
//! the common plane P is formed; inputs must be finite and the limits valid. Closed form, no
//! allocation.
[[nodiscard]] BlendedDoorModel make_blended_door_model(double up_height, double down_height, const ArchHeights& arch,
                                                       const DoorPathLimits& limits) noexcept;

//! Every time of a blended door path for one level distance.
struct BlendedDoorTimes {
  double start_height_used{0.0};  //!< h_s' (see BlendedDoorModel) [mm]
  double end_height_used{0.0};    //!< h_e' [mm]
  double t_up{0.0};               //!< T_up [s] (rise duration, starts at 0)
  double t_level{0.0};            //!< T_level, rest-to-rest level move of L (level limits) [s]
  double t_down{0.0};             //!< T_down [s] (descent duration)
  double t_up_to_start{0.0};      //!< rise time to the start height [s]
  double t_end_to_surface{0.0};   //!< descent time from the end height to the target [s]
  double t_level_start{0.0};      //!< t_h0, start of the level motion (= t_up_to_start) [s]
  double t_level_end{0.0};        //!< t_h1 = t_h0 + T_level [s]
  double t_descent_start{0.0};    //!< start of the descent: max(T_up, t_h1 - (T_down - t_end_to_surface)) [s]
  double t_total{0.0};            //!< T_total = t_descent_start + T_down [s]
  double t_sequential{0.0};       //!< eq. (1) for the same heights and limits, r = 0: T_up + T_level + T_down [s]
  double t_offset{0.0};           //!< t_up_to_start + t_end_to_surface [s]
  double level_breakpoint{0.0};   //!< L* [mm]: LevelBound for L >= L*
  BlendedRegime regime{BlendedRegime::LevelBound};  //!< which constraint sets T_total
  bool operator==(const BlendedDoorTimes&) const = default;
};

//! The blended time model for level distance L [mm]. Closed form, no allocation (the inner loop
//! of prediction; <= 200 ns, see tests/benchmarks/blended_door_bench.cpp).
[[nodiscard]] BlendedDoorTimes blended_door_times(double level_distance, double up_height, double down_height,
                                                  const ArchHeights& arch, const DoorPathLimits& limits) noexcept;
//! The same from a precomputed model.
[[nodiscard]] BlendedDoorTimes blended_door_times(double level_distance, const BlendedDoorModel& model) noexcept;

//! A lower bound on the duration of ANY motion that satisfies the blended door's constraints
//! (rest at both ends, per-axis limits, the level motion only at or above the start height at its
//! start and only ends before z drops below the end height, the top reached with z never above
//! it), and the gap of the blended construction to it. docs/blended-door-path.md proves each term.
struct BlendedDoorBound {
  double t_free_to_start{0.0};   //!< shortest time from rest to rise h_s, end state free (full throttle) [s]
  double t_free_from_end{0.0};   //!< shortest time to descend h_e and stop, start state free [s]
  double t_level{0.0};           //!< T_level(L): shortest rest-to-rest level move [s]
  double level_chain{0.0};       //!< t_free_to_start + T_level + t_free_from_end [s]
  double t_apex_up{0.0};         //!< shortest rise of L_up from rest to v = 0 at the top (acceleration free) [s]
  double t_apex_down{0.0};       //!< shortest descent of L_down from v = 0 at the top to rest [s]
  double vertical_apex{0.0};     //!< t_apex_up + t_apex_down [s]
  double t_lower_bound{0.0};     //!< max(level_chain, vertical_apex) [s]
  double t_blended{0.0};         //!< T_total of the blended construction [s]
  double gap{0.0};               //!< t_blended - t_lower_bound >= 0 [s]
  bool operator==(const BlendedDoorBound&) const = default;
};

//! The lower bound for level distance L [mm] (bisection for the apex terms: not for inner loops).
[[nodiscard]] BlendedDoorBound blended_door_lower_bound(double level_distance, double up_height, double down_height,
                                                        const ArchHeights& arch, const DoorPathLimits& limits) noexcept;

//! One blended door-path planning problem.
struct BlendedDoorInput {
  Point3 start;              //!< P1, current effector position (at rest) [mm]
  double target_x{0.0};      //!< x of the target P4 [mm]
  double target_y{0.0};      //!< y of the target P4 [mm]
  double up_height{80.0};    //!< L_up, top above P1 [mm], in (0, 1e6]
  double down_height{80.0};  //!< L_down, top above P4 [mm], in (0, 1e6]; P4.z = P1.z + L_up - L_down
  ArchHeights arch;          //!< start height h_s <= L_up, end height h_e <= L_down
  DoorPathLimits limits;     //!< level limits (horizontal motion) and vertical limits (z)

  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const BlendedDoorInput&) const = default;
};

//! What the vertical axis is doing.
enum class VerticalPhase {
  Rising,      //!< on the rise S-curve (or resting at P1 before it, t = 0)
  AtTop,       //!< resting at the top (rise done, descent not started)
  Descending,  //!< on the descent S-curve (or resting at P4 at the end)
};

//! What the level (horizontal) motion is doing.
enum class LevelPhase {
  Waiting,  //!< still over the start point (t < t_h0)
  Moving,   //!< on the level S-curve
  Arrived,  //!< over the target point (t >= t_h1)
};

//! State of the effector at one instant: position, per-axis velocity, acceleration and jerk
//! (cell frame), along-line level state, 3D speed and phase. Jerk is the value of the piece that
//! contains t (right-continuous).
struct BlendedSample {
  double t{0.0};          //!< time since the start [s]
  double x{0.0};          //!< x [mm]
  double y{0.0};          //!< y [mm]
  double z{0.0};          //!< z [mm]
  double vx{0.0};         //!< velocity x [mm/s]
  double vy{0.0};         //!< velocity y [mm/s]
  double vz{0.0};         //!< velocity z [mm/s]
  double ax{0.0};         //!< acceleration x [mm/s^2]
  double ay{0.0};         //!< acceleration y [mm/s^2]
  double az{0.0};         //!< acceleration z [mm/s^2]
  double jx{0.0};         //!< jerk x [mm/s^3]
  double jy{0.0};         //!< jerk y [mm/s^3]
  double jz{0.0};         //!< jerk z [mm/s^3]
  double level_s{0.0};    //!< horizontal distance travelled from P1 towards P4 [mm]
  double level_v{0.0};    //!< horizontal speed along the line [mm/s]
  double level_a{0.0};    //!< horizontal acceleration along the line [mm/s^2]
  double level_j{0.0};    //!< horizontal jerk along the line [mm/s^3]
  double speed{0.0};      //!< 3D speed |(vx, vy, vz)| [mm/s]
  VerticalPhase vertical{VerticalPhase::Rising};  //!< vertical phase
  LevelPhase level{LevelPhase::Waiting};          //!< level phase
};

//! A planned blended door path: geometry, the three S-curves, their schedule, evaluation, sampling.
struct BlendedDoorPath {
  BlendedDoorInput input;          //!< the problem this path solves
  Point3 p1;                       //!< start [mm]
  Point3 p4;                       //!< target [mm]
  double top_z{0.0};               //!< z of the top, P1.z + L_up [mm]
  double level_distance{0.0};      //!< horizontal distance |P1P4| [mm]
  double direction_x{1.0};         //!< horizontal unit direction P1 -> P4, x (+x when P1 = P4)
  double direction_y{0.0};         //!< horizontal unit direction P1 -> P4, y
  BlendedDoorTimes times;          //!< the schedule (durations from the profiles below)
  BlendedDoorBound bound;          //!< lower bound and gap
  motion::ScurveProfile rise;      //!< z: P1.z -> top, starts at 0
  motion::ScurveProfile level;     //!< horizontal: 0 -> L along the line, starts at t_level_start
  motion::ScurveProfile descent;   //!< z: top -> P4.z (distance down), starts at t_descent_start

  //! State at time t [s] (clamped to [0, T_total]).
  [[nodiscard]] BlendedSample at(double t) const noexcept;
  //! Samples at 0, T_s, 2 T_s, ... and at the exact end. Empty when the period is not valid
  //! (see motion::validate_sampling).
  [[nodiscard]] std::vector<BlendedSample> sample(double period) const;
  //! Every instant [s] at which one axis changes its jerk (the segment ends of all three
  //! S-curves on the common clock, sorted, duplicates kept): 24 values.
  [[nodiscard]] std::array<double, 24> segment_ends() const noexcept;
};

//! Outcome of plan_blended_door_path().
enum class BlendedDoorStatus {
  Ok,            //!< path is valid
  InvalidInput,  //!< a field is out of range (see error)
};

//! Result of blended door-path planning.
struct BlendedDoorResult {
  BlendedDoorStatus status{BlendedDoorStatus::InvalidInput};
  Validation error;      //!< field and message when status != Ok
  BlendedDoorPath path;  //!< valid only when status == Ok

  [[nodiscard]] bool ok() const noexcept { return status == BlendedDoorStatus::Ok; }
};

//! Plans the blended door path. Never throws for bad input.
[[nodiscard]] BlendedDoorResult plan_blended_door_path(const BlendedDoorInput& input);

//! "Rising", "at top", "descending".
[[nodiscard]] const char* to_string(VerticalPhase phase) noexcept;
//! "waiting", "moving", "arrived".
[[nodiscard]] const char* to_string(LevelPhase phase) noexcept;
//! "vertical-bound", "level-bound".
[[nodiscard]] const char* to_string(BlendedRegime regime) noexcept;

}  // namespace pickline::path
