// The reference method: a dense scan of the pick time over every future area stretch, then
// bisection on the first sample that is feasible. Independent of the interval machinery: it uses
// only g(T) = T - T_total(|E F(T)|) with T_total from path::door_times (eq. (1) on the motion
// library's closed-form rest-to-rest durations).
#include <cmath>

#include "result_assembly.hpp"

namespace pickline::pick {

PredictionResult predict_exhaustive(const PredictionInput& in) noexcept {
  const detail::DoorModel m(in);
  const CriticalPoints cp = detail::find_critical_points(in, m);
  if (cp.stretches.empty()) return detail::no_pick(cp, Method::Exhaustive, detail::empty_status(cp), 0);
  int evals = 0;
  auto g = [&](double t) {
    ++evals;
    const double h = m.dist(m.x_at(t));
    return t - path::door_times(h, in.up_height, in.down_height, in.blend_radius, in.limits).t_total;
  };
  for (const AreaStretch& st : cp.stretches) {
    const double ta = m.time_at(st.x_begin);
    const double tb = m.time_at(st.x_end);
    if (g(ta) >= 0.0) return detail::pick_at(in, m, cp, Method::Exhaustive, st.x_begin, true, evals);
    double lo = ta;
    for (int i = 1; i <= kExhaustiveSamples; ++i) {
      const double t = i == kExhaustiveSamples ? tb : ta + (tb - ta) * i / kExhaustiveSamples;
      if (g(t) < 0.0) {
        lo = t;
        continue;
      }
      double hi = t;
      for (int k = 0; k < 200 && hi - lo > 1e-13 * (1.0 + std::abs(hi)); ++k) {
        const double mid = 0.5 * (lo + hi);
        if (g(mid) >= 0.0) hi = mid;
        else lo = mid;
      }
      return detail::pick_at(in, m, cp, Method::Exhaustive, m.x_at(hi), false, evals);
    }
  }
  return detail::no_pick(cp, Method::Exhaustive, PredictionStatus::TooLate, evals);
}

}  // namespace pickline::pick
