// Step 2 of the limit fit (docs/limit-fit.md, section 3): one measured move against the planned
// rest-to-rest S-curve.
//
// The measured start and duration come from the reference profile fitted to the samples with an
// exact time scaling, t = t0 + sigma * tau(s): the way a controller slows a whole move (speed
// scaling) and, when the reference limits are the fitted ones, the model the samples follow. It
// is a weighted linear regression of the sample times on tau(s_i) = the reference's time at the
// sample's position, over the samples between 5 % and 95 % of L (where the inverse is well
// conditioned); weights v_ref(tau)^2 turn position noise into time noise (dt = ds / v).
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "pickline/motion/limit_fit.hpp"

namespace pickline::motion {

CompareResult compare_with_plan(const MeasuredMove& move, const MotionLimits& planned, const MotionLimits& reference) {
  CompareResult result;
  if (auto v = planned.validate(); !v.ok()) {
    result.error = with_prefix("planned.", v);
    return result;
  }
  if (auto v = reference.validate(); !v.ok()) {
    result.error = with_prefix("reference.", v);
    return result;
  }
  if (!(move.distance > 0.0) || !std::isfinite(move.distance) || move.distance > kMaxDistance) {
    result.error = Validation::invalid("move.distance", fmt::format("move.distance: L must be a finite number in "
                                                                    "(0, 1e+09] mm, got {}",
                                                                    format_value(move.distance)));
    return result;
  }
  const PlanResult plan = plan_scurve({move.distance, 0.0, 0.0, planned});
  const PlanResult ref = plan_scurve({move.distance, 0.0, 0.0, reference});
  if (!plan.ok() || !ref.ok()) {
    result.error = plan.ok() ? ref.error : plan.error;
    return result;
  }
  const ScurveProfile& P = ref.profile;
  const double L = move.distance;
  double sw = 0.0, st = 0.0, sx = 0.0, sxx = 0.0, sxt = 0.0;
  std::size_t interior = 0;
  for (const MoveSample& m : move.samples) {
    if (m.s < 0.05 * L || m.s > 0.95 * L) continue;
    const double tau = P.time_at_position(m.s);
    const double v = P.at(tau).v;
    const double w = v * v;
    sw += w;
    sx += w * tau;
    st += w * m.t;
    sxx += w * tau * tau;
    sxt += w * tau * m.t;
    ++interior;
  }
  const double det = sw * sxx - sx * sx;
  if (interior < 3 || !(det > 0.0)) {
    result.error = Validation::invalid(
        "move.samples", fmt::format("move.samples: at least 3 samples between 5 % and 95 % of the move's {} mm are "
                                    "needed, got {}",
                                    format_value(L), interior));
    return result;
  }
  const double sigma = (sw * sxt - sx * st) / det;
  const double t0 = (st - sigma * sx) / sw;
  if (!(sigma > 0.0)) {
    result.error = Validation::invalid("move.samples", "move.samples: the positions do not increase with time");
    return result;
  }
  MoveComparison& c = result.comparison;
  c.planned_duration = plan.profile.duration;
  c.time_stretch = sigma;
  c.measured_duration = sigma * P.duration;
  c.duration_difference = c.measured_duration - c.planned_duration;
  c.measured_start = t0;
  double sq = 0.0;
  for (const MoveSample& m : move.samples) {
    const double r = m.s - P.at((m.t - t0) / sigma).s;
    sq += r * r;
  }
  c.rms_residual = std::sqrt(sq / static_cast<double>(move.samples.size()));
  // Velocity: both as the mean over each sample interval (the same average for both, no bias of
  // a finite difference against an instantaneous value), the plan started at the measured start.
  const double end = t0 + std::max(c.measured_duration, c.planned_duration);
  for (std::size_t i = 1; i < move.samples.size(); ++i) {
    const MoveSample& a = move.samples[i - 1];
    const MoveSample& b = move.samples[i];
    if (b.t < t0 || a.t > end) continue;
    const double dt = b.t - a.t;
    const double measured = (b.s - a.s) / dt;
    const double plannedV = (plan.profile.at(b.t - t0).s - plan.profile.at(a.t - t0).s) / dt;
    c.max_velocity_difference = std::max(c.max_velocity_difference, std::abs(measured - plannedV));
  }
  result.status = CompareStatus::Ok;
  return result;
}

}  // namespace pickline::motion
