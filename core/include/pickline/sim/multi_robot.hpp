#pragma once
//! \file Several robots on one belt (issue 12 section 3): 1 to 4 robots along conveyor I, each with
//! its own cell geometry (robot, pick window, place points), one shared stream of workpieces (belt
//! and camera of the first robot's cell; the others must have the same conveyor I and camera), one
//! PickScheduler per robot (its policy, prediction and joint checks as in the one-robot line), and a
//! claiming strategy that decides which robot may take which workpiece. docs/multi-robot.md.
//!
//! Frame: cell frame. Units: mm, s, rad.

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::sim {

//! Most robots on one belt.
inline constexpr std::size_t kMaxRobots = 4;

//! Which robot may take a workpiece.
enum class ClaimStrategy {
  //! Every piece is offered to the most upstream robot first; robot k gets it once it has left
  //! robot k-1's pick area unpicked (or robot k-1 gave it up earlier).
  UpstreamFirst,
  //! When a piece is detected it is assigned to the robot predicted to finish it first (its free
  //! time plus the cycles of the pieces already assigned to it, then the pick prediction and the
  //! place move); robots downstream of it get it as in UpstreamFirst if it passes unpicked.
  Balanced,
};

//! "upstream" or "balanced".
[[nodiscard]] std::string_view to_string(ClaimStrategy claim) noexcept;
//! Parses "upstream" / "balanced".
[[nodiscard]] std::optional<ClaimStrategy> claim_from_string(std::string_view name) noexcept;

//! Figures of one robot of the line.
struct RobotStatistics {
  std::size_t picked{0};         //!< workpieces this robot picked and placed
  double picks_per_minute{0.0};  //!< picked / line duration * 60 [1/min]
  double utilization{0.0};       //!< moving or dwelling time / line duration [-]
  double cycle_mean{0.0};        //!< mean cycle time of its picks [s]
  std::size_t handed_on{0};      //!< pieces it gave up that a robot downstream still had a chance at
};

//! Result of simulate_line().
struct LineResult {
  Validation error;                     //!< invalid robots / config, else empty
  Statistics stats;                     //!< the line: picks, misses by cause (the last robot's), ...
  std::vector<RobotStatistics> robots;  //!< per robot, in upstream order
  std::vector<WorkpieceEvent> events;   //!< per workpiece (when record_events)
  std::vector<int> picked_by;           //!< robot index (upstream order) per workpiece; -1 = missed
  std::vector<cell::Cell> cells;        //!< the robots' cells in upstream order

  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

//! The robots' cells for `count` robots of `cell`: the robots listed in cell.line (when it lists
//! exactly `count`), else copies shifted by k * cell.line.pitch downstream (robot k = 0 is the cell).
//! Error (field "robots" or "/line/robots") when count is outside [1, kMaxRobots].
struct LineCells {
  Validation error;               //!< count out of range
  std::vector<cell::Cell> cells;  //!< one per robot
};
[[nodiscard]] LineCells line_cells(const cell::Cell& cell, std::size_t count);

//! `cell` with its robot base, pick window and place points moved by dx along cell x [mm]
//! (belt, camera and strategy unchanged).
[[nodiscard]] cell::Cell shifted_cell(const cell::Cell& cell, double dx);

//! Runs the line: the stream of robots[0]'s cell (config.count, seed, stream), each robot's own
//! scheduler, the claiming strategy. Robots are sorted into upstream order (by the upstream end of
//! their pick window along the belt; ties keep the given order). With one robot the result equals
//! simulate(robots[0], config). Errors: 0 or more than kMaxRobots robots (field "robots"), an
//! invalid cell ("robots[k]/json/pointer"), a conveyor I or camera that differs from robot 0's.
[[nodiscard]] LineResult simulate_line(const std::vector<cell::Cell>& robots, const SimulationConfig& config,
                                       ClaimStrategy claim = ClaimStrategy::UpstreamFirst);

//! The zero-miss rate of a line: the highest rate r = k * step (k = 1, 2, ...) such that at r and
//! at every grid rate below it all config.count workpieces of the stream (config.stream with its
//! rate replaced) are picked. The scan goes up from `step` and stops at the first rate with a miss
//! (or at max_rate). docs/multi-robot.md, "Zero-miss rate".
struct ZeroMissRate {
  Validation error;            //!< bad robots / config / step
  double rate{0.0};            //!< the zero-miss rate [workpieces/min]; 0 when `step` already misses
  double first_miss{0.0};      //!< the first grid rate with a miss [1/min]; 0 when none up to max_rate
  std::size_t runs{0};         //!< simulations run

  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};
[[nodiscard]] ZeroMissRate zero_miss_rate(const std::vector<cell::Cell>& robots, const SimulationConfig& config,
                                          ClaimStrategy claim, double step, double max_rate);

}  // namespace pickline::sim
