// Step 3 of the planner: the seven segment durations from the peak velocity, the boundary
// states, and plan_scurve() which runs steps 1-3.
//
// Each side changes the velocity by dv with zero acceleration at both of its ends:
//   dv >  a^2/J: t_jerk = a/J, t_const = dv/a - a/J      (trapezoidal acceleration, eq. (7))
//   dv <= a^2/J: t_jerk = sqrt(dv/J), t_const = 0         (triangular, peak J t_jerk <= a, eq. (5))
// Acceleration side: t1 = t3 = t_jerk, t2 = t_const; deceleration side: t5 = t7, t6.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "peak_velocity.hpp"
#include "pickline/motion/scurve.hpp"

namespace pickline::motion {

namespace {

struct SideDurations {
  double jerk;   // t1 (= t3) or t5 (= t7) [s]
  double hold;   // t2 or t6 [s]
};

SideDurations side_durations(double dv, double a, double inv_a, double j, double inv_j) noexcept {
  if (dv <= 0.0) return {0.0, 0.0};
  const double t_full = a * inv_j;
  if (dv * j > a * a) return {t_full, std::max(dv * inv_a - t_full, 0.0)};
  return {std::min(std::sqrt(dv * inv_j), t_full), 0.0};
}

// Exact integration of constant jerk over dt.
ProfileState advance(const ProfileState& s0, double jerk, double dt) noexcept {
  ProfileState s;
  s.t = s0.t + dt;
  s.j = jerk;
  s.a = s0.a + jerk * dt;
  s.v = s0.v + (s0.a + 0.5 * jerk * dt) * dt;
  s.s = s0.s + (s0.v + (0.5 * s0.a + jerk * dt * (1.0 / 6.0)) * dt) * dt;
  return s;
}

}  // namespace

PlanResult plan_scurve(const ScurveInput& input) {
  PlanResult result;
  if (auto v = input.validate(); !v.ok()) {
    result.status = PlanStatus::InvalidInput;
    result.error = std::move(v);
    return result;
  }
  const MotionLimits& lim = input.limits;
  const double a = lim.max_acceleration;
  const double j = lim.max_jerk;
  const double vs = input.start_velocity;
  const double ve = input.end_velocity;
  const double length = input.distance;

  const Segmentation seg = segment_displacement(vs, ve, lim);
  result.shortest_distance = seg.shortest_distance;
  // A distance short of L_min by rounding only (1e-12 relative: an absolute slack would let a
  // tiny L through with a profile of length L_min) is treated as L_min.
  const double slack = 1e-12 * seg.shortest_distance;
  if (length < seg.shortest_distance - slack) {
    result.status = PlanStatus::ShorterThanDirectChange;
    // Only the 7-segment family is ruled out: a motion that first slows down below
    // min(v_s, v_e) and then speeds up covers less than L_min and may fit L (docs/scurve.md).
    result.error = Validation::invalid(
        "distance",
        fmt::format("distance: L = {} mm is shorter than the shortest distance L_min = {:.9g} mm of the direct "
                    "change from v_s = {} to v_e = {} mm/s ({:.9g} s): no acceleration-then-deceleration "
                    "(7-segment) profile exists for it",
                    format_value(length), seg.shortest_distance, format_value(vs), format_value(ve),
                    seg.shortest_time));
    return result;
  }

  const Part part = seg.classify(length);
  const detail::PeakSolution peak = detail::solve_peak_velocity(length, seg, part, vs, ve, lim);
  const double v_peak = peak.v_peak;
  // Velocity change of each side from the rise above v_high, so a tiny rise keeps its digits.
  const double dv_acc = vs == seg.velocity_high ? peak.rise : peak.rise + (seg.velocity_high - vs);
  const double dv_dec = ve == seg.velocity_high ? peak.rise : peak.rise + (seg.velocity_high - ve);

  ScurveProfile& p = result.profile;
  p.input = input;
  p.segmentation = seg;
  p.part = part;
  p.v_peak = v_peak;
  const double inv_a = 1.0 / a;
  const double inv_j = 1.0 / j;
  const SideDurations acc = side_durations(dv_acc, a, inv_a, j, inv_j);
  const SideDurations dec = side_durations(dv_dec, a, inv_a, j, inv_j);
  const double cruise = part == Part::III ? std::max((length - seg.R3) / lim.max_velocity, 0.0) : 0.0;
  p.durations = {acc.jerk, acc.hold, acc.jerk, cruise, dec.jerk, dec.hold, dec.jerk};
  p.jerks = {j, 0.0, -j, 0.0, -j, 0.0, j};

  p.boundaries[0] = ProfileState{0.0, p.jerks[0], 0.0, vs, 0.0};
  for (int k = 0; k < 7; ++k) {
    p.boundaries[k + 1] = advance(p.boundaries[k], p.jerks[k], p.durations[k]);
    p.boundaries[k].j = p.jerks[k];
  }
  // Remove the rounding residue of the jerk-down segments: a is exactly 0 at the cruise and
  // at the end by construction.
  p.boundaries[3].a = 0.0;
  p.boundaries[4].a = 0.0;
  p.boundaries[7].a = 0.0;
  p.boundaries[7].j = 0.0;
  p.duration = p.boundaries[7].t;

  result.status = PlanStatus::Ok;
  return result;
}

}  // namespace pickline::motion
