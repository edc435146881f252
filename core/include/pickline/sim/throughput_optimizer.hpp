#pragma once
//! \file Building blocks of the throughput optimizer (issue 12 section 5, docs/optimizer.md):
//! the search box of the level-move limits (F, a_max, J_max) derived from the robot's joint
//! limits, a normalized wear index, the zero-miss rate of one design by bisection on a rate grid,
//! the coordinate bisection that lowers the limits while a rate is still reached with no miss, and
//! the Pareto front of (wear, rate). Every evaluation is one run of the existing line simulation
//! (sim::simulate); nothing here simulates on its own. `pickline-cli optimize` puts them together
//! (grid, refinement, verification).
//!
//! Units: mm/s, mm/s^2, mm/s^3; rates in workpieces per minute [1/min].

#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::sim {

//! Door-path model of a design: the cell's /heights/door (path::DoorKind), with the cell's arch
//! heights for the blended one.
enum class DoorModel {
  Sequential,  //!< up, then level, then down (paper Figure 3)
  Blended,     //!< the blended door path (Jump with the cell's arch heights, docs/blended-door-path.md)
};

//! "sequential" or "blended".
[[nodiscard]] std::string_view to_string(DoorModel door) noexcept;
//! Parses "sequential" or "blended".
[[nodiscard]] std::optional<DoorModel> door_model_from_string(std::string_view name) noexcept;
//! The door models the cell model supports, in search order: {Sequential, Blended}.
[[nodiscard]] std::vector<DoorModel> door_models(const cell::Cell& cell);

//! The box the optimizer searches the level-move limits in.
struct LimitBox {
  motion::MotionLimits lower{110.0, 600.0, 6000.0};       //!< smallest F [mm/s], a_max [mm/s^2], J_max [mm/s^3]
  motion::MotionLimits upper{1100.0, 12000.0, 1.2e6};     //!< largest F [mm/s], a_max [mm/s^2], J_max [mm/s^3]
  //! Each bound finite and >= motion::kMinLimit, lower <= upper per quantity.
  [[nodiscard]] Validation validate() const;
  bool operator==(const LimitBox&) const = default;
};

//! Default ratio of the upper to the lower bound of F and a_max [-].
inline constexpr double kBoxRatio = 20.0;
//! F is kept at least 11/10 of the belt speed v_c (the cell requires v_c < F): see lowest_velocity().
inline constexpr double kMinVelocityOverBelt = 1.1;
//! Shortest jerk phase a_max / J_max at the upper bounds, in joint-check sample periods [-].
inline constexpr double kMinJerkPhaseSamples = 10.0;
//! Longest jerk phase a_max / J_max at the lower bounds [s].
inline constexpr double kMaxJerkPhase = 0.1;

//! Where the upper bounds of the box come from (docs/optimizer.md, "Search box").
struct JointBoundReason {
  double horizontal_velocity{0.0};      //!< qd1_max (a1 + a2) + qd2_max a2 [mm/s]
  double horizontal_acceleration{0.0};  //!< qdd1_max (a1 + a2) + qdd2_max a2 [mm/s^2]
  bool vertical_uses_level{true};       //!< /heights/vertical_limits is empty: F, a_max drive q3 too
  double vertical_velocity{0.0};        //!< q3's velocity limit [mm/s]
  double vertical_acceleration{0.0};    //!< q3's acceleration limit [mm/s^2]
  double sample_period{0.001};          //!< /strategy/sample_period [s]
};

//! The default search box of `cell`:
//!  - F_hi = qd1_max (a1 + a2) + qd2_max a2 (no tool speed above it can come out of the two arm
//!    joints anywhere), and also <= q3's velocity limit when the vertical moves use the level limits;
//!  - a_hi = qdd1_max (a1 + a2) + qdd2_max a2 (the tool acceleration from rest, where every move's
//!    acceleration phase starts), likewise <= q3's acceleration limit;
//!  - J_hi = a_hi / (kMinJerkPhaseSamples * sample_period) (no joint jerk limit in the model: the
//!    jerk phase keeps at least 10 samples of the joint check);
//!  - F_lo = max(F_hi / kBoxRatio, lowest_velocity(cell)), a_lo = a_hi / kBoxRatio,
//!    J_lo = a_lo / kMaxJerkPhase.
[[nodiscard]] LimitBox joint_limit_box(const cell::Cell& cell);
//! The lowest F the optimizer considers: 11 v_c / 10 (= kMinVelocityOverBelt v_c, computed so that a
//! round belt speed gives a round bound: 100 mm/s -> 110 mm/s) [mm/s].
[[nodiscard]] double lowest_velocity(const cell::Cell& cell) noexcept;
//! The figures behind joint_limit_box().
[[nodiscard]] JointBoundReason joint_bound_reason(const cell::Cell& cell);

//! Normalized wear index: (F / F_hi + a_max / a_hi + J_max / J_hi) / 3, the mean share of the
//! box's upper bounds (the robot's capability) the limits use [-]; 1 at the box's top corner.
[[nodiscard]] double wear_index(const motion::MotionLimits& limits, const LimitBox& box) noexcept;

//! n >= 2 values from lo to hi (both included) with a constant ratio, each rounded to 3
//! significant digits except the two ends; n == 1 gives {hi}.
[[nodiscard]] std::vector<double> geometric_levels(double lo, double hi, int n);

//! `value` rounded to 3 significant digits (for the refinement's probes: values a cell file shows
//! plainly, e.g. 523 or 1.23e+04).
[[nodiscard]] double round_3_digits(double value) noexcept;

//! One candidate: level-move limits, scheduling policy and door model.
struct Design {
  motion::MotionLimits limits;                            //!< F [mm/s], a_max [mm/s^2], J_max [mm/s^3]
  cell::SchedulingPolicy policy{cell::SchedulingPolicy::Fifo};  //!< scheduling policy
  DoorModel door{DoorModel::Sequential};                  //!< door-path model
  bool operator==(const Design&) const = default;
};

//! `cell` with the design's level limits, policy and door model (everything else kept; explicit
//! /heights/vertical_limits stay as they are).
[[nodiscard]] cell::Cell apply_design(const cell::Cell& cell, const Design& design);

//! The rate grid of the zero-miss search: rates k * step, k = 1 .. top().
struct RateGrid {
  double step{0.25};       //!< grid step [1/min], in [1e-3, 1000]
  double max_rate{240.0};  //!< highest rate tried [1/min], in [step, 60000], at most 1e6 steps
  [[nodiscard]] Validation validate() const;
  //! floor(max_rate / step) (with a 1e-9 relative margin).
  [[nodiscard]] std::size_t top() const noexcept;
  //! Most simulations zero_miss_rate_bisection() runs: ceil(log2(top() + 1)).
  [[nodiscard]] std::size_t bisection_runs() const noexcept;
  bool operator==(const RateGrid&) const = default;
};

//! One simulation at one rate.
struct RateProbe {
  Validation error;  //!< the cell / config was refused
  bool zero_miss{false};  //!< every generated workpiece was picked
  Statistics stats;   //!< the run's figures
  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};
//! simulate(cell, config with stream.rate = rate and no event log).
[[nodiscard]] RateProbe run_at_rate(const cell::Cell& cell, const SimulationConfig& config, double rate);

//! The zero-miss rate of one cell by bisection on the rate grid: the largest k found with
//! zero misses at k * step while (k + 1) * step misses, assuming the zero-miss property is monotone
//! in the rate. It is never below the rate of the upward scan sim::zero_miss_rate() with the same
//! grid (every rate the scan passes is zero-miss, so the bisection's missing upper end lies above it).
struct ZeroMissBisection {
  Validation error;        //!< bad grid or cell
  std::size_t k{0};        //!< grid index of the zero-miss rate (0: even `step` misses)
  double rate{0.0};        //!< k * step [1/min]
  bool saturated{false};   //!< k == top(): no miss up to max_rate (the rate is a lower bound)
  std::size_t runs{0};     //!< simulations run
  Statistics at_rate;      //!< figures of the zero-miss run at `rate` (empty when k == 0)
  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};
[[nodiscard]] ZeroMissBisection zero_miss_rate_bisection(const cell::Cell& cell, const SimulationConfig& config,
                                                         const RateGrid& grid);

//! Settings of the coordinate bisection.
struct RefineOptions {
  double relative_tolerance{0.01};  //!< stop a coordinate when hi / lo <= 1 + this [-], in [1e-3, 0.5]
  int max_rounds{3};                //!< passes over the three limits, in [1, 20]
  std::size_t max_runs{1000};       //!< simulations allowed; the search stops (capped) when used up
};

//! Result of lower_limits_at_rate().
struct Refinement {
  Validation error;               //!< a simulation refused the cell
  motion::MotionLimits limits;    //!< the lowest limits found that reach the rate with no miss
  Statistics stats;               //!< figures of the zero-miss run at the rate with `limits`
  std::size_t runs{0};            //!< simulations run
  int rounds{0};                  //!< passes made
  bool capped{false};             //!< stopped because max_runs was used up
  bool start_feasible{false};     //!< the start design itself had no miss at the rate
  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

//! Coordinate bisection: starting from `start` (which must reach `rate` with no miss; checked
//! with the first run), lowers the three limits one after the other, the one with the largest
//! share of its upper bound (x / x_hi) first (ties: F, a_max, J_max), each to the smallest value in
//! [box.lower, current] that still gives zero misses at `rate` with the others held (box.lower is
//! tried first, then bisection on a log scale over 3-significant-digit values), and repeats the
//! pass until no limit moves or max_rounds. Assumes fewer misses with higher limits (monotone);
//! every accepted value is a simulation with zero misses, so the result is feasible whether or
//! not the assumption holds. When the start misses, the result is the start with start_feasible false.
[[nodiscard]] Refinement lower_limits_at_rate(const cell::Cell& cell, const SimulationConfig& config,
                                              const Design& start, const LimitBox& box, double rate,
                                              const RefineOptions& options);

//! Indices of the Pareto front of (wear, rate) points: a point is on the front when no other point
//! has wear <= and rate >= with one of them strict; equal points keep the first. Sorted by wear
//! ascending (so the rates ascend strictly).
[[nodiscard]] std::vector<std::size_t> pareto_front(const std::vector<std::pair<double, double>>& wear_rate);

}  // namespace pickline::sim
