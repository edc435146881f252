// Timing inside a rest-to-rest S-curve (when does it pass a position?) and the minimum-time
// bounds from rest used by the blended door path's lower bound (docs/blended-door-path.md).
//
// One rising side (velocity 0 -> v_p, a = 0 at both ends; paper Figure 2, segments t1..t3):
//   t1 jerk +J (a: 0 -> a_p = J t1), t2 hold a_p, t3 = t1 jerk -J (a: a_p -> 0)
//   end of t1: v1 = J t1^2 / 2,          s1 = J t1^3 / 6
//   end of t2: v2 = v1 + a_p t2,         s2 = s1 + v1 t2 + a_p t2^2 / 2
//   end of t3: v_p = v2 + a_p t1 / 2,    s3 = v_p (2 t1 + t2) / 2   (point symmetry, eq. (6))
// Triangular (eq. (5)): t1 = sqrt(v_p/J), t2 = 0. Trapezoidal (eq. (7)): t1 = a/J, t2 = v_p/a - a/J.
// Inverting s(t) on the side: phase 1 is a pure cube, phase 2 a quadratic, phase 3 the cubic
//   J w^3 / 6 - v_p w + (s3 - s) = 0  in w = (end of t3) - t,  w in [0, t1],
// which is decreasing and convex there (f' = J w^2/2 - v_p < 0 because v_p >= J t1^2): Newton
// from w = 0 increases monotonically to the root (the tangent of a convex function lies below it).
#include <algorithm>
#include <cmath>

#include "pickline/motion/rest_to_rest_timing.hpp"

namespace pickline::motion {

namespace {

struct RisingSide {
  double j{0.0};    // J [mm/s^3]
  double t1{0.0};   // jerk ramp [s]
  double t2{0.0};   // constant acceleration [s]
  double a_p{0.0};  // peak acceleration J t1 [mm/s^2]
  double v1{0.0}, s1{0.0}, v2{0.0}, s2{0.0};
  double v_p{0.0};  // velocity at the end of the side [mm/s]
  double s3{0.0};   // distance of the whole side [mm]
  double time{0.0}; // 2 t1 + t2 [s]
};

RisingSide make_side(double t1, double t2, double v_p, double j) noexcept {
  RisingSide s;
  s.j = j;
  s.t1 = t1;
  s.t2 = t2;
  s.a_p = j * t1;
  s.v1 = 0.5 * j * t1 * t1;
  s.s1 = j * t1 * t1 * t1 / 6.0;
  s.v2 = s.v1 + s.a_p * t2;
  s.s2 = s.s1 + s.v1 * t2 + 0.5 * s.a_p * t2 * t2;
  s.v_p = v_p;
  s.time = 2.0 * t1 + t2;
  s.s3 = 0.5 * v_p * s.time;
  return s;
}

// Fastest side from rest to v_p (0 < v_p <= F).
RisingSide side_to(double v_p, const MotionLimits& lim) noexcept {
  const double a = lim.max_acceleration, j = lim.max_jerk;
  if (v_p * j <= a * a) return make_side(std::sqrt(v_p / j), 0.0, v_p, j);
  return make_side(a / j, std::max(v_p / a - a / j, 0.0), v_p, j);
}

// Position on the side at time t in [0, side.time].
double side_position(const RisingSide& s, double t) noexcept {
  if (t <= s.t1) return s.j * t * t * t / 6.0;
  if (t <= s.t1 + s.t2) {
    const double tau = t - s.t1;
    return s.s1 + (s.v1 + 0.5 * s.a_p * tau) * tau;
  }
  const double w = std::max(s.time - t, 0.0);
  return s.s3 - s.v_p * w + s.j * w * w * w / 6.0;
}

// Time at which the side reaches position p in [0, s3].
double side_time(const RisingSide& s, double p) noexcept {
  if (!(p > 0.0)) return 0.0;
  if (p >= s.s3) return s.time;
  if (p <= s.s1) return std::cbrt(6.0 * p / s.j);
  if (p <= s.s2) {
    const double dp = p - s.s1;
    // a_p tau^2 / 2 + v1 tau - dp = 0, positive root without cancellation.
    return s.t1 + 2.0 * dp / (s.v1 + std::sqrt(s.v1 * s.v1 + 2.0 * s.a_p * dp));
  }
  const double c = s.s3 - p;  // > 0
  // First Newton step from w = 0 is c / v_p; then Newton (monotone from the left) until the
  // step is below rounding: quadratic convergence, typically 2-4 steps.
  const double k = s.j / 6.0;
  double w = c / s.v_p;
  for (int it = 0; it < 40; ++it) {
    const double w2 = w * w;
    const double f = (k * w2 - s.v_p) * w + c;
    const double df = 3.0 * k * w2 - s.v_p;
    const double step = -f / df;  // >= 0 up to rounding (f >= 0, df < 0)
    w += step;
    if (!(std::abs(step) > 1e-15 * w)) break;
  }
  return s.time - std::clamp(w, 0.0, s.t1);
}

// The rising half of the time-optimal rest-to-rest profile of length L, and its cruise [s].
struct RestToRestHalf {
  RisingSide side;
  double cruise{0.0};
};

RestToRestHalf rest_to_rest_half(double distance, const MotionLimits& lim) noexcept {
  const double a = lim.max_acceleration, j = lim.max_jerk, f = lim.max_velocity;
  const double thr = a * a / j;
  const double v1 = std::min(thr, f);
  const double r2 = 2.0 * v1 * std::sqrt(v1 / j);
  const double r3 = f > thr ? f * (a / j + f / a) : r2;
  RestToRestHalf h;
  if (distance >= r3) {
    h.side = side_to(f, lim);
    h.cruise = (distance - r3) / f;
  } else if (distance > r2) {
    const double v = 2.0 * a * distance / (thr + std::sqrt(thr * thr + 4.0 * a * distance));
    h.side = make_side(a / j, std::max(v / a - a / j, 0.0), v, j);
  } else {
    const double t1 = std::cbrt(distance / (2.0 * j));
    h.side = make_side(t1, 0.0, j * t1 * t1, j);
  }
  return h;
}

// Hardest stop from (v, a = 0) with free end acceleration: jerk -J to -a_max, hold until v = 0.
struct Stop {
  double time;
  double distance;
};

Stop hardest_stop(double v, const MotionLimits& lim) noexcept {
  const double a = lim.max_acceleration, j = lim.max_jerk;
  if (!(v > 0.0)) return {0.0, 0.0};
  const double ramp_dv = 0.5 * a * a / j;
  if (v <= ramp_dv) {
    const double tr = std::sqrt(2.0 * v / j);
    return {tr, v * tr - j * tr * tr * tr / 6.0};
  }
  const double tr = a / j;
  const double v5 = v - ramp_dv;
  return {tr + v5 / a, v * tr - j * tr * tr * tr / 6.0 + v5 * v5 / (2.0 * a)};
}

}  // namespace

double rest_to_rest_time_at_position(double distance, double position, const MotionLimits& limits) noexcept {
  if (!(distance > 0.0) || !(position > 0.0)) return 0.0;
  if (position >= distance) return rest_to_rest_duration(distance, limits);
  const RestToRestHalf h = rest_to_rest_half(distance, limits);
  // Point symmetry of the rest-to-rest profile: s(T - t) = L - s(t), T = 2 side + cruise.
  const bool second_half = position > 0.5 * distance;
  const double p = second_half ? distance - position : position;
  const double t = p <= h.side.s3 ? side_time(h.side, p) : h.side.time + (p - h.side.s3) / limits.max_velocity;
  return second_half ? (2.0 * h.side.time + h.cruise) - t : t;
}

double full_throttle_distance(double time, const MotionLimits& limits) noexcept {
  if (!(time > 0.0)) return 0.0;
  const RisingSide s = side_to(limits.max_velocity, limits);
  if (time >= s.time) return s.s3 + limits.max_velocity * (time - s.time);
  return side_position(s, time);
}

double full_throttle_time(double distance, const MotionLimits& limits) noexcept {
  if (!(distance > 0.0)) return 0.0;
  const RisingSide s = side_to(limits.max_velocity, limits);
  if (distance >= s.s3) return s.time + (distance - s.s3) / limits.max_velocity;
  return side_time(s, distance);
}

double apex_arrival_time(double distance, const MotionLimits& limits) noexcept {
  if (!(distance > 0.0)) return 0.0;
  const double f = limits.max_velocity;
  // Covered distance of "side to v, then hardest stop" grows strictly with v (both parts do).
  auto covered = [&](double v) { return side_to(v, limits).s3 + hardest_stop(v, limits).distance; };
  const double d_max = covered(f);
  if (distance >= d_max) return side_to(f, limits).time + (distance - d_max) / f + hardest_stop(f, limits).time;
  double lo = 0.0, hi = f;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (covered(mid) < distance) lo = mid; else hi = mid;
  }
  const double v = 0.5 * (lo + hi);
  return side_to(v, limits).time + hardest_stop(v, limits).time;
}

}  // namespace pickline::motion
