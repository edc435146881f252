// The rest-to-rest (v_s = v_e = 0) time law in closed form: the one implementation behind
// motion::rest_to_rest_duration / rest_to_rest_distance, path::door_times and the pick
// prediction (pickline/motion/rest_to_rest.hpp lists the equations).
//
// With a = a_max, J = J_max, F and c = a^2/J, v1 = min(c, F):
//   R2 = 2 v1 sqrt(v1/J)          (both sides triangular with peak v1; paper's end of part I)
//   R3 = F (a/J + F/a) if F > c, else R2
//   L <= R2:  T = 4 (L/(2J))^(1/3)                       (eq. (5)-(6) with v_s = v_e = 0)
//   R2 < L <= R3: v_p = (sqrt(c^2 + 4 a L) - c)/2,  T = 2 (a/J + v_p/a)  (eqs. (6),(7))
//   L > R3:   T = T(R3) + (L - R3)/F                      (eqs. (8),(9))
#include "pickline/motion/rest_to_rest.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pickline::motion {

RestToRestLaw::RestToRestLaw(const MotionLimits& lim) noexcept
    : a(lim.max_acceleration), j(lim.max_jerk), f(lim.max_velocity) {
  c = a * a / j;
  v1 = std::min(c, f);
  const double half1 = std::sqrt(v1 / j);
  r2 = 2.0 * v1 * half1;
  t_r2 = 4.0 * half1;
  has_part2 = f > c;
  if (has_part2) {
    t_acc3 = a / j + f / a;
    r3 = f * t_acc3;
    t_r3 = 2.0 * t_acc3;
  } else {
    t_acc3 = 2.0 * std::sqrt(f / j);
    r3 = r2;
    t_r3 = t_r2;
  }
}

Part RestToRestLaw::part(double s) const noexcept {
  if (s <= r2) return Part::I;
  if (s <= r3) return Part::II;
  return Part::III;
}

double RestToRestLaw::duration(double s) const noexcept {
  if (!(s > 0.0)) return 0.0;
  if (s >= r3) return t_r3 + (s - r3) / f;
  if (s > r2) {
    const double v = 2.0 * a * s / (c + std::sqrt(c * c + 4.0 * a * s));
    return 2.0 * (a / j + v / a);
  }
  return 4.0 * std::cbrt(s / (2.0 * j));
}

double RestToRestLaw::distance(double t) const noexcept { return reach(t).distance; }

RestToRestLaw::Reach RestToRestLaw::reach(double t) const noexcept {
  if (!(t > 0.0)) return {};
  if (t >= t_r3) return {r3 + f * (t - t_r3), f};
  if (t > t_r2) {
    const double v = a * (0.5 * t - a / j);
    return {v * (a / j + v / a), 0.5 * (c + 2.0 * v)};
  }
  const double u = 0.25 * t;
  return {2.0 * j * u * u * u, 1.5 * j * u * u};
}

double RestToRestLaw::unknown(Part p, double s) const noexcept {
  s = std::max(s, 0.0);
  switch (p) {
    case Part::I:
      return std::cbrt(j * s * s / 4.0);
    case Part::I_II:
    case Part::II:
      return 2.0 * a * s / (c + std::sqrt(c * c + 4.0 * a * s));
    case Part::III:
      break;
  }
  return (s - r3) / f;
}

RestToRestLaw::Point RestToRestLaw::at(Part p, double u) const noexcept {
  switch (p) {
    case Part::I: {
      const double t_acc = 2.0 * std::sqrt(std::max(u, 0.0) / j);  // eq. (5)
      return {u * t_acc, 2.0 * t_acc, 1.5 * t_acc,                 // eqs. (6), (14)
              u > 0.0 ? t_acc / u : std::numeric_limits<double>::infinity()};
    }
    case Part::I_II:
    case Part::II: {
      const double t_acc = a / j + u / a;                             // eq. (7)
      return {u * t_acc, 2.0 * t_acc, a / j + 2.0 * u / a, 2.0 / a};  // eqs. (6), (14)
    }
    case Part::III:
      break;
  }
  const double tc = std::max(u, 0.0);
  return {f * t_acc3 + f * tc, 2.0 * t_acc3 + tc, f, 1.0};  // eqs. (9), (14)
}

double rest_to_rest_duration(double distance, const MotionLimits& lim) noexcept {
  return RestToRestLaw(lim).duration(distance);
}

double rest_to_rest_distance(double duration, const MotionLimits& lim) noexcept {
  return RestToRestLaw(lim).distance(duration);
}

}  // namespace pickline::motion
