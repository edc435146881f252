// Closed-form rest-to-rest (v_s = v_e = 0) duration and its inverse: the inner loop of pick
// prediction, which evaluates T_up, T_level and T_down many times per workpiece.
//
// With a = a_max, J = J_max, F and v1 = min(a^2/J, F):
//   R2 = 2 v1 sqrt(v1/J)          (both sides triangular with peak v1; paper's end of part I)
//   R3 = F (a/J + F/a) if F > a^2/J, else 2 F sqrt(F/J)
//   L <= R2:  T = 4 (L/(2J))^(1/3)                       (eq. (5)-(6) with v_s = v_e = 0)
//   R2 < L <= R3: v_p = (sqrt((a^2/J)^2 + 4 a L) - a^2/J)/2,  T = 2 (a/J + v_p/a)  (eqs. (6),(7))
//   L > R3:   T = T(R3) + (L - R3)/F                      (eqs. (8),(9))
#include <algorithm>
#include <cmath>

#include "pickline/motion/scurve.hpp"

namespace pickline::motion {

namespace {
struct RestThresholds {
  double v1, r2, r3, t_r2, t_r3;
};
RestThresholds rest_thresholds(const MotionLimits& lim) noexcept {
  const double a = lim.max_acceleration, j = lim.max_jerk, f = lim.max_velocity;
  const double thr = a * a / j;
  RestThresholds r{};
  r.v1 = std::min(thr, f);
  const double half1 = std::sqrt(r.v1 / j);
  r.r2 = 2.0 * r.v1 * half1;
  r.t_r2 = 4.0 * half1;
  if (f > thr) {
    r.r3 = f * (a / j + f / a);
    r.t_r3 = 2.0 * (a / j + f / a);
  } else {
    r.r3 = r.r2;
    r.t_r3 = r.t_r2;
  }
  return r;
}
}  // namespace

double rest_to_rest_duration(double distance, const MotionLimits& lim) noexcept {
  if (!(distance > 0.0)) return 0.0;
  const RestThresholds r = rest_thresholds(lim);
  const double a = lim.max_acceleration, j = lim.max_jerk;
  if (distance >= r.r3) return r.t_r3 + (distance - r.r3) / lim.max_velocity;
  if (distance > r.r2) {
    const double thr = a * a / j;
    const double v = 2.0 * a * distance / (thr + std::sqrt(thr * thr + 4.0 * a * distance));
    return 2.0 * (a / j + v / a);
  }
  return 4.0 * std::cbrt(distance / (2.0 * j));
}

double rest_to_rest_distance(double duration, const MotionLimits& lim) noexcept {
  if (!(duration > 0.0)) return 0.0;
  const RestThresholds r = rest_thresholds(lim);
  const double a = lim.max_acceleration, j = lim.max_jerk;
  if (duration >= r.t_r3) return r.r3 + lim.max_velocity * (duration - r.t_r3);
  if (duration > r.t_r2) {
    const double v = a * (0.5 * duration - a / j);
    return v * (a / j + v / a);
  }
  const double u = 0.25 * duration;
  return 2.0 * j * u * u * u;
}

}  // namespace pickline::motion
