// A parameter sweep's grid point: the cell with the point's level-move limits and belt speed,
// simulated (the CLI's `sweep` and the GUI's sweep view share it).
#include "pickline/sim/parameter_sweep.hpp"

namespace pickline::sim {

SweepPoint sweep_point_of(const cell::Cell& cell) noexcept {
  return {cell.motion.max_velocity, cell.motion.max_acceleration, cell.motion.max_jerk, cell.conveyor.speed};
}

cell::Cell apply_sweep_point(const cell::Cell& cell, const SweepPoint& point) {
  cell::Cell c = cell;
  c.motion = {point.max_velocity, point.max_acceleration, point.max_jerk};
  c.conveyor.speed = point.conveyor_speed;
  return c;
}

SimulationResult simulate_sweep_point(const cell::Cell& cell, const SimulationConfig& config,
                                      const SweepPoint& point) {
  return simulate(apply_sweep_point(cell, point), config);
}

}  // namespace pickline::sim
