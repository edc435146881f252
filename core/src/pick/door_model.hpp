#pragma once
// Private: the quantities every prediction method evaluates many times, precomputed once per
// input. The level move is a rest-to-rest S-curve (v_s = v_e = 0); its displacement
// segmentation (paper eqs. (2)-(4), corrected: v_max1 = a_max^2 / J_max, not a_max / J_max):
//   part I   (0 < v_max <= v1 = min(a^2/J, F)): t_acc = t_dec = 2 sqrt(v_max/J)       eq. (5)
//   part II  (v1 < v_max <= F):                  t_acc = t_dec = a/J + v_max/a         eq. (7)
//            both: L = v_max t_acc   (eq. (6) with v_s = v_e = 0; the paper swaps v_s, v_e)
//   part III (t_con >= 0): t_acc = t_dec = a/J + F/a (or 2 sqrt(F/J) if F <= a^2/J)   eq. (8)
//            L = F t_acc + F t_con                                                    eq. (9)
//   T_level = t_acc + t_dec + t_con                                                   eq. (14)
// With a corner radius r the level S-curve runs along s = h + (pi - 2) r_eff(h) (door_path.hpp),
// h the horizontal distance, r_eff = min(r, h / 2).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "pickline/motion/scurve.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::pick::detail {

struct DoorModel {
  // problem
  double xe, ye, xd, yd, vc, dy;
  double up, down, r;
  motion::MotionLimits vertical;
  // level S-curve constants
  double a, j, f, c, v1, R2, R3, t_acc3;
  bool has_part2;
  double t_ud_full;  // T_up + T_down when r_eff = r (h >= 2r)

  explicit DoorModel(const PredictionInput& in) noexcept
      : xe(in.effector.x), ye(in.effector.y), xd(in.workpiece.x), yd(in.workpiece.y),
        vc(in.conveyor_velocity), dy(std::abs(in.workpiece.y - in.effector.y)), up(in.up_height),
        down(in.down_height), r(in.blend_radius), vertical(in.limits.vertical_limits()),
        a(in.limits.level.max_acceleration), j(in.limits.level.max_jerk), f(in.limits.level.max_velocity) {
    c = a * a / j;
    v1 = std::min(c, f);
    R2 = 2.0 * v1 * std::sqrt(v1 / j);
    has_part2 = f > c;
    t_acc3 = has_part2 ? a / j + f / a : 2.0 * std::sqrt(f / j);
    R3 = f * t_acc3;
    if (!has_part2) R3 = R2;
    t_ud_full = motion::rest_to_rest_duration(up - r, vertical) + motion::rest_to_rest_duration(down - r, vertical);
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
    if (r <= 0.0 || h >= 2.0 * r) return t_ud_full;
    const double re = 0.5 * h;
    return motion::rest_to_rest_duration(up - re, vertical) + motion::rest_to_rest_duration(down - re, vertical);
  }

  [[nodiscard]] motion::Part part_of_s(double s) const noexcept {
    if (s <= R2) return motion::Part::I;
    if (s <= R3) return motion::Part::II;
    return motion::Part::III;
  }

  // The paper's single unknown for a level length s: v_max (parts I, II) or t_con (part III).
  [[nodiscard]] double unknown_of_s(motion::Part p, double s) const noexcept {
    s = std::max(s, 0.0);
    switch (p) {
      case motion::Part::I:
        return std::cbrt(j * s * s / 4.0);
      case motion::Part::II:
        return 2.0 * a * s / (c + std::sqrt(c * c + 4.0 * a * s));
      default:
        return (s - R3) / f;
    }
  }
  // Level length and T_level for the unknown (eqs. (5)-(9), (14)).
  struct Level {
    double s, t;
  };
  [[nodiscard]] Level level_of_unknown(motion::Part p, double u) const noexcept {
    switch (p) {
      case motion::Part::I: {
        const double t_acc = 2.0 * std::sqrt(std::max(u, 0.0) / j);  // eq. (5)
        return {u * t_acc, 2.0 * t_acc};                              // eq. (6), (14)
      }
      case motion::Part::II: {
        const double t_acc = a / j + u / a;  // eq. (7)
        return {u * t_acc, 2.0 * t_acc};     // eq. (6), (14)
      }
      default: {
        const double tc = std::max(u, 0.0);
        return {f * t_acc3 + f * tc, 2.0 * t_acc3 + tc};  // eq. (9), (14)
      }
    }
  }
  [[nodiscard]] double level_time(double s) const noexcept {
    const motion::Part p = part_of_s(s);
    return level_of_unknown(p, unknown_of_s(p, s)).t;
  }
  // T_total of eq. (1) for a horizontal distance h (own closed forms of eqs. (5)-(9)).
  [[nodiscard]] double t_total(double h) const noexcept { return t_ud(h) + level_time(s_of_h(h)); }

  // Geometry along the workpiece path.
  [[nodiscard]] double dist(double x) const noexcept { return std::sqrt((x - xe) * (x - xe) + dy * dy); }
  [[nodiscard]] double time_at(double x) const noexcept { return (x - xd) / vc; }
  [[nodiscard]] double x_at(double t) const noexcept { return xd + vc * t; }
  // Point on the path at distance h from E, upstream (approaching) or downstream of G.
  [[nodiscard]] double x_at_distance(double h, bool approaching) const noexcept {
    const double w = std::sqrt(std::max(h * h - dy * dy, 0.0));
    return approaching ? xe - w : xe + w;
  }
  // g(x) = T_wp(x) - T_total(|E x|): >= 0 iff a pick at x is feasible.
  [[nodiscard]] double slack(double x) const noexcept { return time_at(x) - t_total(dist(x)); }
};

}  // namespace pickline::pick::detail
