#pragma once
// Private: the quantities every prediction method evaluates many times, precomputed once per
// input. The time law itself (paper eqs. (2)-(9), (14): T of a rest-to-rest S-curve, its parts
// and the paper's unknowns v_max / t_con) is motion::RestToRestLaw, the one implementation that
// path::door_times also uses; this model adds the door-path geometry around it.
// With a corner radius r the level S-curve runs along s = h + (pi - 2) r_eff(h) (door_path.hpp),
// h the horizontal distance, r_eff = min(r, h / 2).
//
// Blended door (input.door == Blended, path/blended_door_path.hpp): r = 0 and
//   T_total(h) = max(T_up + T_down, t_offset + T_level(h)),  t_offset = t_up_to_start + t_end_to_surface,
// i.e. the constant t_vertical below the breakpoint L* (vertical-bound) and the paper's structure
// with T_up + T_down replaced by t_offset at and above it (level-bound). t_ud(h) / t_ud_full are then
// t_offset: the methods use them only on level-bound pieces (h >= L*).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "pickline/motion/rest_to_rest.hpp"
#include "pickline/path/blended_door_path.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::pick::detail {

struct DoorModel {
  // problem
  double xe, ye, xd, yd, vc, dy;
  double up, down, r;
  // the rest-to-rest laws of the level and the vertical moves
  motion::RestToRestLaw level, vertical;
  double t_ud_full;  // T_up + T_down when r_eff = r (h >= 2r); blended: t_offset
  // blended door
  bool blended{false};
  path::BlendedDoorModel bm;  // the L-independent part of the blended time model
  double l_star{0.0};         // L*: level-bound for h >= L* (0 for the sequential door)
  double t_vertical{0.0};     // blended: T_up + T_down, the duration for h <= L*

  explicit DoorModel(const PredictionInput& in) noexcept
      : xe(in.effector.x),
        ye(in.effector.y),
        xd(in.workpiece.x),
        yd(in.workpiece.y),
        vc(in.conveyor_velocity),
        dy(std::abs(in.workpiece.y - in.effector.y)),
        up(in.up_height),
        down(in.down_height),
        r(in.door == path::DoorKind::Blended ? 0.0 : in.blend_radius),
        level(in.limits.level),
        vertical(in.limits.vertical_limits()),
        blended(in.door == path::DoorKind::Blended) {
    if (blended) {
      bm = path::make_blended_door_model(up, down, in.arch, in.limits);
      t_ud_full = bm.t_offset;
      l_star = bm.level_breakpoint;
      t_vertical = bm.t_vertical;
    } else {
      t_ud_full = vertical.duration(up - r) + vertical.duration(down - r);
    }
  }

  // Level path length for a horizontal distance h and its inverse.
  [[nodiscard]] double s_of_h(double h) const noexcept {
    if (r <= 0.0) return h;
    if (h >= 2.0 * r) return h + (std::numbers::pi - 2.0) * r;
    return 0.5 * std::numbers::pi * h;
  }
  [[nodiscard]] double h_of_s(double s) const noexcept {
    if (r <= 0.0) return s;
    if (s >= std::numbers::pi * r) return s - (std::numbers::pi - 2.0) * r;
    return 2.0 * s / std::numbers::pi;
  }
  // T_up + T_down for a horizontal distance h.
  [[nodiscard]] double t_ud(double h) const noexcept {
    if (blended || r <= 0.0 || h >= 2.0 * r) return t_ud_full;
    const double re = 0.5 * h;
    return vertical.duration(up - re) + vertical.duration(down - re);
  }

  // T_total of eq. (1) for a horizontal distance h (blended: the max above; with h_s = L_up and
  // h_e = L_down, t_offset = T_up + T_down and L* = 0, so this is eq. (1) bit for bit).
  [[nodiscard]] double t_total(double h) const noexcept {
    if (blended) return std::max(t_vertical, t_ud_full + level.duration(h));
    return t_ud(h) + level.duration(s_of_h(h));
  }
  // A lower bound of T_total over every distance >= h (exact for the blended door, which is
  // non-decreasing in h; with a corner radius T_up + T_down is smallest at the full radius).
  [[nodiscard]] double t_total_at_least(double h) const noexcept {
    return blended ? t_total(h) : t_ud_full + level.duration(s_of_h(h));
  }
  // Blended: the piece around distance h is vertical-bound (T_total constant there).
  [[nodiscard]] bool flat(double h) const noexcept { return blended && h < l_star; }

  // Geometry along the workpiece path.
  [[nodiscard]] double dist(double x) const noexcept { return std::sqrt((x - xe) * (x - xe) + dy * dy); }
  [[nodiscard]] double time_at(double x) const noexcept { return (x - xd) / vc; }
  [[nodiscard]] double x_at(double t) const noexcept { return xd + vc * t; }
  // Point on the path at distance h from E, upstream (approaching) or downstream of G.
  [[nodiscard]] double x_at_distance(double h, bool approaching) const noexcept {
    const double w = std::sqrt(std::max(h * h - dy * dy, 0.0));
    return approaching ? xe - w : xe + w;
  }
  // g(x) = T_wp(x) - T_total(|E x|): >= 0 iff a pick at x is in time.
  [[nodiscard]] double slack(double x) const noexcept { return time_at(x) - t_total(dist(x)); }
};

}  // namespace pickline::pick::detail
