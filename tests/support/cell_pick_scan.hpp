#pragma once
// An independent pick expectation for tests: the earliest feasible pick found by scanning time in
// the CELL frame, without any belt frame, mirror or mapping. The workpiece at D moves along the
// cell's x axis in the belt's direction of travel; a pick at time t is feasible when the piece is
// in the pick area (the workspace annulus around the base, from the link lengths and symmetric q2
// limits, intersected with the pick window) and the door move from E reaches it in time:
// t >= T_total(|E P(t)|) with the pick move's heights up = L_down + surface_z - z_E, down = L_down
// (paper eq. (1), path::door_times). The first feasible sample of a dense scan is refined by
// bisection on the same predicate.
#include <algorithm>
#include <cmath>
#include <optional>

#include "pickline/cell/cell.hpp"
#include "pickline/path/door_path.hpp"

namespace pickline::testing {

struct ScannedPick {
  double t{0.0};  // pick time [s]
  double x{0.0};  // pick point, cell frame [mm]
  double y{0.0};
};

// Workspace radii of an arm whose q2 limits are [-q, q] with 0 < q < pi (the test cells' arms).
inline std::pair<double, double> symmetric_annulus(const cell::Cell& c) {
  const double a1 = c.robot.link_lengths[0], a2 = c.robot.link_lengths[1];
  const double q = std::min(std::abs(c.robot.joint_limits[1].min), std::abs(c.robot.joint_limits[1].max));
  return {std::sqrt(a1 * a1 + a2 * a2 + 2.0 * a1 * a2 * std::cos(q)), a1 + a2};
}

inline std::optional<ScannedPick> scan_pick_in_cell(const cell::Cell& c, double ex, double ey, double ez, double dx,
                                                    double dy, int samples = 200000) {
  const double dir = c.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  const double vc = c.conveyor.speed;
  const double up = c.heights.down_height + c.conveyor.surface_z - ez;
  const double down = c.heights.down_height;
  path::DoorPathLimits limits;
  limits.level = c.motion;
  limits.vertical = c.heights.vertical_limits;
  const auto [r_min, r_max] = symmetric_annulus(c);
  const double bx = c.robot.base.x, by = c.robot.base.y;
  const auto at = [&](double t) { return dx + dir * vc * t; };
  const auto feasible = [&](double t) {
    const double x = at(t);
    if (x < c.pick_window.x_min || x > c.pick_window.x_max) return false;
    const double r = std::hypot(x - bx, dy - by);
    if (r < r_min || r > r_max) return false;
    const double level = std::hypot(x - ex, dy - ey);
    return t >= path::door_times(level, up, down, c.heights.arc_radius, limits).t_total;
  };
  // Until the piece leaves the window downstream.
  const double t_end = dir > 0 ? (c.pick_window.x_max - dx) / vc : (dx - c.pick_window.x_min) / vc;
  if (!(t_end > 0.0)) return std::nullopt;
  double prev = 0.0;
  if (feasible(0.0)) return ScannedPick{0.0, at(0.0), dy};
  for (int k = 1; k <= samples; ++k) {
    const double t = t_end * static_cast<double>(k) / samples;
    if (feasible(t)) {
      double lo = prev, hi = t;  // infeasible at lo, feasible at hi
      for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, hi); ++i) {
        const double mid = 0.5 * (lo + hi);
        (feasible(mid) ? hi : lo) = mid;
      }
      return ScannedPick{hi, at(hi), dy};
    }
    prev = t;
  }
  return std::nullopt;
}

}  // namespace pickline::testing
