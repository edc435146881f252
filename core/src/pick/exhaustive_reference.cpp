// The reference method: a dense scan of the pick time over every future area stretch, then
// bisection on the first sample that is feasible (and on each transition where a window between
// two infeasible samples is possible, see below). Independent of the interval machinery and of
// the level-move rule's critical points: it uses only g(T) = T - T_total(|E F(T)|) with T_total
// from path::door_times (eq. (1) on the motion library's rest-to-rest law), or for the blended door
// from path::blended_door_times, and the rule's
// verdict for the one move E -> F(T) (LevelMoveModel::block).
#include <cmath>

#include "result_assembly.hpp"

namespace pickline::pick {

namespace {

// Bisection to 1e-13 s on [lo, hi] with pred(lo) false and pred(hi) true: the smallest true time.
template <class Pred>
double bisect(double lo, double hi, Pred&& pred) {
  for (int k = 0; k < 200 && hi - lo > 1e-13 * (1.0 + std::abs(hi)); ++k) {
    const double mid = 0.5 * (lo + hi);
    if (pred(mid))
      hi = mid;
    else
      lo = mid;
  }
  return hi;
}

// First time on [ta, tb] with pred true by kExhaustiveSamples samples + bisection, or < 0.
template <class Pred>
double first_true(double ta, double tb, Pred&& pred) {
  double lo = ta;
  for (int i = 1; i <= kExhaustiveSamples; ++i) {
    const double t = i == kExhaustiveSamples ? tb : ta + (tb - ta) * i / kExhaustiveSamples;
    if (pred(t)) return bisect(lo, t, pred);
    lo = t;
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
  // T_total straight from the path library: eq. (1) (door_times) or the blended door's closed form
  // (blended_door_times from scratch, not the prediction's DoorModel).
  const bool blended = in.door == path::DoorKind::Blended;
  auto g = [&](double t) {
    ++evals;
    const double h = m.dist(m.x_at(t));
    if (blended) return t - path::blended_door_times(h, in.up_height, in.down_height, in.arch, in.limits).t_total;
    return t - path::door_times(h, in.up_height, in.down_height, in.blend_radius, in.limits).t_total;
  };
  auto clear = [&](double t) { return level.block({m.x_at(t), m.yd}) == LevelMoveBlock::None; };
  auto feasible = [&](double t) { return g(t) >= 0.0 && clear(t); };
  auto pick = [&](double t, bool waits) {
    return detail::pick_at(in, m, cp, Method::Exhaustive, m.x_at(t), waits, evals);
  };
  // The scan. Between two samples where the pick is infeasible at both, a window can still hide
  // where g rises through 0 just before the level move becomes blocked (or the move becomes clear
  // just before g falls below 0): then each transition is bisected on its own and the window's
  // start checked.
  for (const AreaStretch& st : cp.stretches) {
    const double ta = m.time_at(st.x_begin);
    const double tb = m.time_at(st.x_end);
    double t0 = ta, g0 = g(ta);
    int c0 = -1;  // clear(t0): -1 unknown, 0 no, 1 yes
    auto clear0 = [&] {
      if (c0 < 0) c0 = clear(t0) ? 1 : 0;
      return c0 == 1;
    };
    if (g0 >= 0.0 && clear0()) return detail::pick_at(in, m, cp, Method::Exhaustive, st.x_begin, true, evals);
    for (int i = 1; i <= kExhaustiveSamples; ++i) {
      const double t1 = i == kExhaustiveSamples ? tb : ta + (tb - ta) * i / kExhaustiveSamples;
      const double g1 = g(t1);
      int c1 = -1;
      if (g1 >= 0.0) {
        c1 = clear(t1) ? 1 : 0;
        if (c1 == 1) {
          const double t = bisect(t0, t1, feasible);
          return pick(t, g(t) > 1e-9);  // limited by the rule rather than by time: the robot waits
        }
        if (g0 < 0.0 && clear0()) {  // in time from inside the step on, blocked at its end
          const double t = bisect(t0, t1, [&](double x) { return g(x) >= 0.0; });
          if (clear(t)) return pick(t, false);
        }
      } else if (g0 >= 0.0 && !clear0()) {  // blocked while in time, then too late
        c1 = clear(t1) ? 1 : 0;
        if (c1 == 1) {
          const double t = bisect(t0, t1, clear);
          if (g(t) >= 0.0) return pick(t, true);
        }
      }
      t0 = t1;
      g0 = g1;
      c0 = c1;
    }
  }
  // No feasible pick. Why: the earliest pick in time, ignoring the level-move rule.
  PredictionStatus status = PredictionStatus::TooLate;
  auto in_time = [&](double t) { return g(t) >= 0.0; };
  for (const AreaStretch& st : cp.stretches) {
    const double ta = m.time_at(st.x_begin);
    const double t = in_time(ta) ? ta : first_true(ta, m.time_at(st.x_end), in_time);
    if (t >= 0.0) {
      status = detail::blocked_status(level.block({m.x_at(t), m.yd}));
      break;
    }
  }
  return detail::no_pick(cp, Method::Exhaustive, status, evals);
}

}  // namespace pickline::pick
