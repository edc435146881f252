#pragma once
//! \file One point of a parameter sweep of the line simulation: the cell with the point's
//! level-move limits (F, a_max, J_max) and conveyor speed v_c, simulated. `pickline-cli sweep`
//! and the GUI's sweep view evaluate their grids with this one function, so a heat-map cell and a
//! CSV row of the same point are the same simulation.
//!
//! Units: mm/s, mm/s^2, mm/s^3.

#include "pickline/cell/cell.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::sim {

//! The swept quantities of one grid point.
struct SweepPoint {
  double max_velocity{450.0};       //!< F, the level move's velocity limit [mm/s]
  double max_acceleration{1000.0};  //!< a_max [mm/s^2]
  double max_jerk{15000.0};         //!< J_max [mm/s^3]
  double conveyor_speed{100.0};     //!< v_c, conveyor I's speed [mm/s]
  bool operator==(const SweepPoint&) const = default;
};

//! The point of `cell` itself (its motion limits and conveyor speed).
[[nodiscard]] SweepPoint sweep_point_of(const cell::Cell& cell) noexcept;

//! `cell` with the point's values: motion = {F, a_max, J_max}, conveyor.speed = v_c. Everything
//! else (vertical limits, heights, the stream, the strategy) is kept.
[[nodiscard]] cell::Cell apply_sweep_point(const cell::Cell& cell, const SweepPoint& point);

//! simulate(apply_sweep_point(cell, point), config). An invalid point (e.g. v_c >= F, which the
//! cell rejects) comes back as a result whose error names the cell field ("cell/motion/...").
[[nodiscard]] SimulationResult simulate_sweep_point(const cell::Cell& cell, const SimulationConfig& config,
                                                    const SweepPoint& point);

}  // namespace pickline::sim
