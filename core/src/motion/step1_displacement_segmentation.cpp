// Step 1 of the planner: the paper's displacement segmentation by assumed maximum velocity.
//
// One side of the profile (acceleration v_s -> v_p, or deceleration v_p -> v_e) changes the
// velocity by dv. With zero acceleration at both of its ends, the fastest such change is
//   dv <= a_max^2/J_max : triangular acceleration, T = 2 sqrt(dv/J)          (paper eq. (5))
//   dv >  a_max^2/J_max : trapezoidal,            T = a/J + dv/a             (paper eq. (7))
// The acceleration profile is symmetric about the side's midpoint, so v(t) is point-symmetric
// there and the mean velocity is (v_start + v_end)/2: the side covers (v_start + v_end)/2 * T.
//
// Corrections to the paper (checked by units and by the hand values in docs/scurve.md):
//  - eqs. (2), (3): the assumed maximum velocity is v + a_max^2/J_max, not v + a_max/J_max
//    (a/J is a time [s]; a^2/J is the velocity [mm/s] gained by a full jerk-up + jerk-down).
//  - eq. (6): L = (v_max + v_s)/2 * t_acc + (v_max + v_e)/2 * t_dec (the printed equation swaps
//    v_s and v_e).
//  - eq. (9): L = (F + v_s)/2 * t_acc + (F + v_e)/2 * t_dec + F * t_con (same swap).
// The paper orders v_s > v_e "for discussion"; here the thresholds use min/max of the two, so
// both orders are handled.
#include <algorithm>
#include <cmath>

#include "pickline/motion/scurve.hpp"

namespace pickline::motion {

namespace {
// Precomputed quotients of the limits: the segmentation evaluates up to eight sides, and
// divisions dominate its cost.
struct SideModel {
  double a_over_j;   // a/J: duration of a full jerk ramp [s]
  double inv_a;      // 1/a [s^2/mm]
  double inv_j;      // 1/J [s^3/mm]
  double threshold;  // a^2/J [mm/s]

  explicit SideModel(const MotionLimits& l) noexcept
      : a_over_j(l.max_acceleration / l.max_jerk),
        inv_a(1.0 / l.max_acceleration),
        inv_j(1.0 / l.max_jerk),
        threshold(l.max_acceleration * l.max_acceleration / l.max_jerk) {}

  // Fastest change by dv >= 0 with zero acceleration at both ends [s].
  [[nodiscard]] double time(double dv) const noexcept {
    if (dv <= 0.0) return 0.0;
    return dv <= threshold ? 2.0 * std::sqrt(dv * inv_j) : a_over_j + dv * inv_a;
  }
  // Distance of that change from v_from to v_from + dv [mm].
  [[nodiscard]] double distance(double v_from, double dv) const noexcept {
    return (v_from + 0.5 * dv) * time(dv);
  }
};
}  // namespace

std::string_view to_string(Part part) noexcept {
  switch (part) {
    case Part::I: return "I";
    case Part::I_II: return "I-II";
    case Part::II: return "II";
    case Part::III: return "III";
  }
  return "?";
}

double distance_for_peak(double v_peak, double start_velocity, double end_velocity,
                         const MotionLimits& limits) noexcept {
  // Corrected eq. (6) (and eq. (9) without its cruise term).
  const SideModel m(limits);
  return m.distance(start_velocity, v_peak - start_velocity) + m.distance(end_velocity, v_peak - end_velocity);
}

Segmentation segment_displacement(double start_velocity, double end_velocity,
                                  const MotionLimits& limits) noexcept {
  const double f = limits.max_velocity;
  const SideModel m(limits);
  const double v_low = std::min(start_velocity, end_velocity);
  const double v_high = std::max(start_velocity, end_velocity);
  const double dv_threshold = m.threshold;
  auto clip = [&](double v) { return std::clamp(v, v_high, f); };
  auto peak_distance = [&](double vp) {
    return m.distance(start_velocity, vp - start_velocity) + m.distance(end_velocity, vp - end_velocity);
  };

  Segmentation seg;
  // Corrected eqs. (2)-(4): the side starting at v_low gets its constant-acceleration segment
  // first (it has the larger velocity change), then the side starting at v_high, then cruise.
  seg.v_max1 = clip(v_low + dv_threshold);
  seg.v_max2 = clip(v_high + dv_threshold);
  seg.v_max3 = f;
  seg.R1 = peak_distance(seg.v_max1);
  seg.R2 = seg.v_max2 == seg.v_max1 ? seg.R1 : peak_distance(seg.v_max2);
  seg.R3 = seg.v_max3 == seg.v_max2 ? seg.R2 : peak_distance(seg.v_max3);
  // Shortest monotone motion: no peak above max(v_s, v_e); only the side from v_low to v_high.
  seg.shortest_time = m.time(v_high - v_low);
  seg.shortest_distance = 0.5 * (v_low + v_high) * seg.shortest_time;
  seg.velocity_low = v_low;
  seg.velocity_high = v_high;
  seg.velocity_threshold = dv_threshold;
  return seg;
}

Part Segmentation::classify(double distance) const noexcept {
  if (distance <= R1) {
    // Part I has zero width when v_max1 was clipped to max(v_s, v_e): then the only motion of
    // length R1 = L_min is the single change v_low -> v_high, whose shape decides the part.
    if (R1 > shortest_distance) return Part::I;
    const double dv = velocity_high - velocity_low;
    return dv > velocity_threshold ? Part::I_II : Part::I;
  }
  if (distance <= R2) return Part::I_II;
  if (distance <= R3) return Part::II;
  return Part::III;
}

}  // namespace pickline::motion
