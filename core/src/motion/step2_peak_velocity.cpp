// Step 2 of the planner: the peak velocity v_p that makes the profile exactly L long, by part.
//
//   Part III (L > R3):  v_p = F, cruise t4 = (L - R3)/F                    (corrected eq. (9))
//   Part II  (R2 < L <= R3): both sides trapezoidal; eq. (6) with eq. (7) is quadratic in v_p:
//        L = (2 v_p^2 - v_s^2 - v_e^2)/(2a) + a (2 v_p + v_s + v_e)/(2J)
//     => v_p^2 + (a^2/J) v_p + a c = 0, c = a (v_s + v_e)/(2J) - (v_s^2 + v_e^2)/(2a) - L
//   Part I with v_s = v_e = v0 (door path, rest-to-rest): eq. (6) with eq. (5) and
//     u = sqrt((v_p - v0)/J) gives the depressed cubic  u^3 + (2 v0/J) u - L/(2J) = 0, one real
//     root (Cardano, in a cancellation-free form), then one Newton polish step.
//   Part I with v_s != v_e (sum of two square roots, degree 6 after squaring) and the transition
//     part I-II (quartic in q = sqrt(v_p - max(v_s,v_e))): no usable closed form; L(q) is smooth
//     and strictly increasing in q, so a bracketed Newton (Boost.Math newton_raphson_iterate,
//     which falls back to bisection) converges in a handful of steps.
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "peak_velocity.hpp"

namespace pickline::motion::detail {

namespace {

// Depressed cubic u^3 + p u - q = 0 with p >= 0, q >= 0: the unique real root u >= 0.
double cubic_root_positive(double p, double q) noexcept {
  if (q <= 0.0) return 0.0;
  if (p <= 0.0) return std::cbrt(q);
  const double m = p / 3.0;
  const double d = std::sqrt(0.25 * q * q + m * m * m);
  const double w = std::cbrt(0.5 * q + d);
  const double w2 = w * w;
  // u = w - m/w, rewritten as q w^2 / (w^4 + m w^2 + m^2) to avoid cancellation when p >> q.
  double u = q * w2 / (w2 * w2 + m * w2 + m * m);
  // One Newton polish step.
  const double f = (u * u + p) * u - q;
  const double df = 3.0 * u * u + p;
  if (df > 0.0) u -= f / df;
  return std::max(u, 0.0);
}

}  // namespace

PeakSolution solve_peak_velocity(double distance, const Segmentation& seg, Part part, double start_velocity,
                                 double end_velocity, const MotionLimits& limits) noexcept {
  const double f = limits.max_velocity;
  const double a = limits.max_acceleration;
  const double j = limits.max_jerk;
  const double v_low = seg.velocity_low;
  const double v_high = seg.velocity_high;
  const double thr = seg.velocity_threshold;

  switch (part) {
    case Part::III:
      return {f, f - v_high};
    case Part::II: {
      const double c = a * (start_velocity + end_velocity) / (2.0 * j) -
                       (start_velocity * start_velocity + end_velocity * end_velocity) / (2.0 * a) -
                       distance;
      // v^2 + thr v + a c = 0, c < 0 here: the positive root, written without cancellation.
      const double disc = thr * thr - 4.0 * a * c;
      const double v = (-2.0 * a * c) / (thr + std::sqrt(std::max(disc, 0.0)));
      const double vp = std::clamp(v, seg.v_max2, f);
      return {vp, vp - v_high};
    }
    case Part::I:
    case Part::I_II:
      break;
  }

  if (distance <= seg.shortest_distance) return {v_high, 0.0};

  if (part == Part::I && v_low == v_high) {
    const double u = cubic_root_positive(2.0 * v_low / j, distance / (2.0 * j));
    const double rise = std::min(j * u * u, seg.v_max1 - v_high);
    return {v_high + rise, rise};
  }

  // Bracketed Newton in q = sqrt(v_p - v_high): the side starting at v_high becomes a
  // polynomial in q and the derivative stays finite at q = 0.
  const double v_lo_bracket = part == Part::I ? v_high : seg.v_max1;
  const double v_hi_bracket = part == Part::I ? seg.v_max1 : seg.v_max2;
  const double q_lo = std::sqrt(std::max(v_lo_bracket - v_high, 0.0));
  const double q_hi = std::sqrt(std::max(v_hi_bracket - v_high, 0.0));
  if (q_hi <= q_lo) return {v_hi_bracket, v_hi_bracket - v_high};
  // Quotients hoisted out of the iteration (divisions dominate its cost).
  const double inv_j = 1.0 / j;
  const double inv_a = 1.0 / a;
  const double inv_sqrt_j = std::sqrt(inv_j);
  const double a_over_j = a * inv_j;
  auto residual = [&](double q) {
    const double q2 = q * q;
    const double v = v_high + q2;
    // Side from v_low: triangular in part I, trapezoidal in part I-II (it has the larger change).
    const double dv = v - v_low;
    const double sum = v_low + v;
    double low_distance = 0.0;
    double low_derivative_v = 0.0;
    if (dv > 0.0) {
      if (dv <= thr) {
        const double r = std::sqrt(dv * inv_j);  // half the side time
        low_distance = sum * r;
        low_derivative_v = r + 0.5 * sum * inv_j / r;
      } else {
        const double t = a_over_j + dv * inv_a;
        low_distance = 0.5 * sum * t;
        low_derivative_v = 0.5 * t + 0.5 * sum * inv_a;
      }
    }
    // Side from v_high, triangular in both parts: (2 v_high + q^2) q / sqrt(J).
    const double high_distance = (2.0 * v_high + q2) * q * inv_sqrt_j;
    const double high_derivative_q = (2.0 * v_high + 3.0 * q2) * inv_sqrt_j;
    return std::make_pair(low_distance + high_distance - distance, low_derivative_v * 2.0 * q + high_derivative_q);
  };
  // Initial guess: linear interpolation of the residual between the bracket ends.
  // (The residuals at the bracket ends are the segmentation's own displacements.)
  const double r_lo = (part == Part::I ? seg.shortest_distance : seg.R1) - distance;
  const double r_hi = (part == Part::I ? seg.R1 : seg.R2) - distance;
  double guess = q_lo + (q_hi - q_lo) * (-r_lo) / (r_hi - r_lo);
  if (!(guess > q_lo && guess < q_hi)) guess = 0.5 * (q_lo + q_hi);
  std::uintmax_t max_iter = 60;
  const double q = boost::math::tools::newton_raphson_iterate(residual, guess, q_lo, q_hi, 40, max_iter);
  return {v_high + q * q, q * q};
}

}  // namespace pickline::motion::detail
