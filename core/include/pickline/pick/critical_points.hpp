#pragma once
//! \file Critical points along a workpiece's future path (paper Figures 5 and 7): where the path
//! enters / leaves the pick area and crosses the circles of radius R2 and R3 around the effector
//! E (ends of the S-curve parts I and II of the level motion), plus the foot point G of
//! Appendix 1 (closest approach to E), which splits the path into the "upper" part (distance to E
//! decreasing) and the "lower" part (increasing). The level-move rule (pickline/pick/level_move.hpp)
//! removes the pieces of the area from which no feasible level move leads to E; what is left are
//! the pick stretches, bounded by area entries / exits and by the points where the level move
//! becomes clear / blocked. Consecutive points bound intervals; each interval lies in one pick
//! stretch, one S-curve part and one side of G.
//!
//! The paper's cases: alpha = the path meets parts I, II and III; beta = II and III; gamma = III.

#include <array>
#include <cstddef>
#include <string_view>

#include "pickline/motion/scurve.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::pick {

//! What a critical point is.
enum class CriticalKind {
  AreaEntry,  //!< the path enters the pick area (upstream boundary of a stretch)
  AreaExit,   //!< the path leaves the pick area (downstream boundary of a stretch)
  CircleR2,   //!< crossing of the circle around E where the level distance is R2 (part I|II)
  CircleR3,   //!< crossing of the circle around E where the level distance is R3 (part II|III)
  Closest,    //!< G: closest approach of the path to E (Appendix 1)
  LevelMoveClear,    //!< the level move from E becomes feasible: a pick stretch starts (inside the area)
  LevelMoveBlocked,  //!< the level move from E becomes infeasible: a pick stretch ends (inside the area)
};

//! "entry", "exit", "R2", "R3", "G", "clear", "blocked".
[[nodiscard]] std::string_view to_string(CriticalKind kind) noexcept;

//! The paper's trajectory cases of Figure 7.
enum class TrajectoryCase {
  None,   //!< the future path does not meet the pick area
  Alpha,  //!< the path inside the area meets parts I, II and III
  Beta,   //!< ... meets parts II and III (not I)
  Gamma,  //!< ... meets part III only
};

//! "none", "alpha", "beta", "gamma".
[[nodiscard]] std::string_view to_string(TrajectoryCase c) noexcept;

//! One critical point.
struct CriticalPoint {
  CriticalKind kind{CriticalKind::AreaEntry};  //!< what it is
  char label{'A'};       //!< 'A', 'B', ... in path order (the foot point is always 'G' and
                         //!< the other points skip that letter; after 'Z' come 'a', 'b', ...)
  double x{0.0};         //!< position on the path [mm]
  double y{0.0};         //!< = y_d [mm]
  double time{0.0};      //!< time at which the workpiece gets there, (x - x_d) / v_c [s]
  double distance{0.0};  //!< horizontal distance to E [mm]
};

//! One interval between two consecutive critical points, inside the pick area.
struct PickInterval {
  double x_begin{0.0};   //!< upstream end [mm]
  double x_end{0.0};     //!< downstream end [mm]
  double t_begin{0.0};   //!< workpiece time at x_begin [s]
  double t_end{0.0};     //!< workpiece time at x_end [s]
  double distance_begin{0.0};  //!< horizontal distance to E at x_begin [mm]
  double distance_end{0.0};    //!< horizontal distance to E at x_end [mm]
  motion::Part part{motion::Part::I};  //!< S-curve part of the level motion (I, II or III)
  bool approaching{true};  //!< true: upstream of G (distance to E decreasing, "upper part")
  std::size_t stretch{0};  //!< index of the pick stretch (CriticalPoints::pick_stretches)
  char from{'A'};          //!< label of the critical point at x_begin
  char to{'B'};            //!< label of the critical point at x_end
};

//! One stretch of the path where a pick is allowed: inside the pick area, and the level move
//! from E to every point of it feasible.
struct PickStretch {
  double x_begin{0.0};  //!< upstream end [mm]
  double x_end{0.0};    //!< downstream end [mm], >= x_begin
  CriticalKind begin{CriticalKind::AreaEntry};  //!< AreaEntry or LevelMoveClear
  CriticalKind end{CriticalKind::AreaExit};     //!< AreaExit or LevelMoveBlocked
  std::size_t area_stretch{0};                  //!< index into CriticalPoints::stretches
};

//! Largest number of pick stretches. The level-move rule adds at most 20 candidate points on a
//! path (for each of up to 5 circles: 2 path crossings, 2 tangents from E, and the tangent at E
//! when E lies on the circle), which cut the at most 2 area stretches into at most 11 feasible
//! pieces.
inline constexpr std::size_t kMaxPickStretches = 12;
//! Largest number of critical points (2 ends per pick stretch, 2 x 2 circle crossings, G).
inline constexpr std::size_t kMaxCriticalPoints = 2 * kMaxPickStretches + 5;
//! Largest number of intervals.
inline constexpr std::size_t kMaxIntervals = kMaxCriticalPoints - 1;

//! Critical points and intervals of one prediction problem, upstream first. Only the future
//! path (x >= x_d) is considered. Fixed capacity, no allocation.
struct CriticalPoints {
  std::array<CriticalPoint, kMaxCriticalPoints> points{};  //!< first point_count are valid
  std::size_t point_count{0};                              //!< number of points
  std::array<PickInterval, kMaxIntervals> intervals{};     //!< first interval_count are valid
  std::size_t interval_count{0};                           //!< number of intervals
  AreaStretches stretches;       //!< future part of the path inside the area
  std::array<PickStretch, kMaxPickStretches> pick_stretches{};  //!< first pick_stretch_count are valid
  std::size_t pick_stretch_count{0};  //!< number of pick stretches (0: every level move is blocked)
  double R2{0.0};                //!< level S-curve distance ending part I (eq. (2)) [mm]
  double R3{0.0};                //!< level S-curve distance ending part II (eq. (4)) [mm]
  double R2_radius{0.0};         //!< horizontal radius of the R2 circle around E [mm] (= R2 if r = 0)
  double R3_radius{0.0};         //!< horizontal radius of the R3 circle around E [mm] (= R3 if r = 0)
  double closest_x{0.0};         //!< x of G (= x_e) [mm]
  double closest_distance{0.0};  //!< |y_e - y_d| [mm]
  TrajectoryCase trajectory_case{TrajectoryCase::None};  //!< alpha / beta / gamma
  bool workpiece_passed{false};  //!< true when the workpiece is already downstream of the area
};

//! Computes the critical points, with the level-move rule (input must be valid: see
//! PredictionInput::validate()).
[[nodiscard]] CriticalPoints find_critical_points(const PredictionInput& input) noexcept;

//! Index of the interval containing x [mm], or -1.
[[nodiscard]] int interval_index_at(const CriticalPoints& points, double x) noexcept;

}  // namespace pickline::pick
