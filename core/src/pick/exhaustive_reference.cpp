// The reference method: a dense scan of the pick time over every future area stretch, then
// bisection on the first sample that is feasible. Independent of the interval machinery and of
// the level-move rule's critical points: it uses only g(T) = T - T_total(|E F(T)|) with T_total
// from path::door_times (eq. (1) on the motion library's rest-to-rest law) and the rule's
// verdict for the one move E -> F(T) (LevelMoveModel::block).
#include <cmath>

#include "result_assembly.hpp"

namespace pickline::pick {

namespace {

// First feasible time on [ta, tb] by kExhaustiveSamples samples + bisection, or < 0.
template <class Feasible>
double first_feasible(double ta, double tb, Feasible&& feasible) {
  double lo = ta;
  for (int i = 1; i <= kExhaustiveSamples; ++i) {
    const double t = i == kExhaustiveSamples ? tb : ta + (tb - ta) * i / kExhaustiveSamples;
    if (!feasible(t)) {
      lo = t;
      continue;
    }
    double hi = t;
    for (int k = 0; k < 200 && hi - lo > 1e-13 * (1.0 + std::abs(hi)); ++k) {
      const double mid = 0.5 * (lo + hi);
      if (feasible(mid)) hi = mid;
      else lo = mid;
    }
    return hi;
  }
  return -1.0;
}

}  // namespace

PredictionResult predict_exhaustive(const PredictionInput& in) noexcept {
  return detail::predict_exhaustive(in, detail::LevelMoveModel(in.area, in.arm, in.effector));
}

PredictionResult detail::predict_exhaustive(const PredictionInput& in, const LevelMoveModel& level) noexcept {
  const detail::DoorModel m(in);
  CriticalPoints& cp = detail::scratch_points();
  detail::build_critical_points(cp, in, m, &level);
  if (cp.stretches.empty()) return detail::no_pick(cp, Method::Exhaustive, detail::empty_status(cp), 0);
  int evals = 0;
  auto g = [&](double t) {
    ++evals;
    const double h = m.dist(m.x_at(t));
    return t - path::door_times(h, in.up_height, in.down_height, in.blend_radius, in.limits).t_total;
  };
  auto clear = [&](double t) { return level.block({m.x_at(t), m.yd}) == LevelMoveBlock::None; };
  auto feasible = [&](double t) { return g(t) >= 0.0 && clear(t); };
  for (const AreaStretch& st : cp.stretches) {
    const double ta = m.time_at(st.x_begin);
    const double tb = m.time_at(st.x_end);
    if (feasible(ta)) return detail::pick_at(in, m, cp, Method::Exhaustive, st.x_begin, true, evals);
    const double t = first_feasible(ta, tb, feasible);
    if (t >= 0.0) {
      // Limited by the level-move rule rather than by time: the robot waits there.
      const bool waits = g(t) > 1e-9;
      return detail::pick_at(in, m, cp, Method::Exhaustive, m.x_at(t), waits, evals);
    }
  }
  // No feasible pick. Why: the earliest pick in time, ignoring the level-move rule.
  PredictionStatus status = PredictionStatus::TooLate;
  auto in_time = [&](double t) { return g(t) >= 0.0; };
  for (const AreaStretch& st : cp.stretches) {
    const double ta = m.time_at(st.x_begin);
    const double t = in_time(ta) ? ta : first_feasible(ta, m.time_at(st.x_end), in_time);
    if (t >= 0.0) {
      status = detail::blocked_status(level.block({m.x_at(t), m.yd}));
      break;
    }
  }
  return detail::no_pick(cp, Method::Exhaustive, status, evals);
}

}  // namespace pickline::pick
