// The baseline of Ni et al. as we interpret it (their paper is not at hand; docs/prediction.md):
// one Newton-Raphson iteration on the intercept equation (10) in the pick time T, without any
// interval segmentation, started from the workpiece's current position (initial guess F_0 = D,
// i.e. T_0 = T_total(L_DE)):
//   f(T) = L_DE^2 + (v_c T)^2 - 2 (x_e - x_d) v_c T - L(T)^2 = |E F(T)|^2 - L(T)^2 = 0
// where L(T) is the horizontal distance the door path covers in T: the level S-curve gets
// T - T_up - T_down (L = 0 before that), inverted in closed form (motion::RestToRestLaw::reach).
// After convergence: a root inside a pick stretch (the area where the level move is feasible) is
// the pick (whether or not it is the earliest); a root upstream of a pick stretch (outside the
// area, or where the level move is blocked) means the robot waits at the stretch's start if it
// can be there first, else the iteration restarts from there; a root downstream of the last
// stretch is "too late" (or, when a root was blocked by the level-move rule, that rule's status).
// With a corner radius r > 0, L(T) uses the full radius (valid for |EF| >= 2r) and the pick is
// re-checked with the exact time model. Blended door: L(T) is the level-bound law of
// path/blended_door_path.hpp (T - t_offset for the level S-curve); see the vertical-bound rule below.
#include <cmath>
#include <numbers>

#include "result_assembly.hpp"

namespace pickline::pick {

namespace {

struct Reach {
  double L, dL;  // reach [mm] and its derivative dL/dT [mm/s]
};

Reach reach(const detail::DoorModel& m, double T) noexcept {
  const double tl = T - m.t_ud_full;
  if (!(tl > 0.0)) return {0.0, 0.0};
  const motion::RestToRestLaw::Reach lr = m.level.reach(tl);  // the level S-curve, inverted
  const double L = m.h_of_s(lr.distance);
  const double dLds = (m.r > 0.0 && lr.distance < std::numbers::pi * m.r) ? 2.0 / std::numbers::pi : 1.0;
  return {L, lr.rate * dLds};
}

}  // namespace

PredictionResult predict_ni(const PredictionInput& in) noexcept {
  return detail::predict_ni(in, detail::LevelMoveModel(in.area, in.arm, in.effector));
}

PredictionResult detail::predict_ni(const PredictionInput& in, const LevelMoveModel& level) noexcept {
  const detail::DoorModel m(in);
  CriticalPoints& cp = detail::scratch_points();
  detail::build_critical_points(cp, in, m, &level);
  if (cp.stretches.empty()) return detail::no_pick(cp, Method::Ni, detail::empty_status(cp), 0);
  int iterations = 0;
  const double dx0 = m.xe - m.xd;
  const double l_de2 = dx0 * dx0 + m.dy * m.dy;
  auto f = [&](double T, double& df) {
    const Reach r = reach(m, T);
    const double ldf = m.vc * T;
    df = 2.0 * m.vc * (ldf - dx0) - 2.0 * r.L * r.dL;
    return l_de2 + ldf * ldf - 2.0 * dx0 * ldf - r.L * r.L;  // eq. (10)
  };
  // Why the picks were given up: the level-move rule blocking the first root found in the area.
  PredictionStatus give_up = PredictionStatus::TooLate;
  auto too_late = [&] { return detail::no_pick(cp, Method::Ni, give_up, iterations); };
  double T = m.t_total(std::sqrt(l_de2));  // F_0 = D
  const double t_limit = m.time_at(cp.stretches.items[cp.stretches.count - 1].x_end);
  std::size_t restarts = 0;
  bool flat_restarted = false;
  while (true) {
    bool converged = false;
    for (int k = 0; k < kNiMaxIterations; ++k) {
      ++iterations;
      double df = 0.0;
      const double fv = f(T, df);
      if (!std::isfinite(fv) || !std::isfinite(df) || df == 0.0) break;
      const double next = T - fv / df;
      if (!std::isfinite(next)) break;
      const double step = next - T;
      T = next;
      if (std::abs(step) <= 1e-13 * (1.0 + std::abs(T))) {
        converged = true;
        break;
      }
    }
    if (!converged || T < 0.0)
      return detail::no_pick(cp, Method::Ni, PredictionStatus::NoConvergence, iterations);
    // Blended door: L(T) above is the level-bound law (T_total = t_offset + T_level). A root before
    // T_up + T_down lies in the vertical-bound regime, where no move is shorter than T_up + T_down:
    // the pick moves to T = T_up + T_down if the workpiece is then within L*, else the iteration
    // restarts from there (once).
    if (m.blended && T < m.t_vertical) {
      T = m.t_vertical;
      if (m.slack(m.x_at(T)) < 0.0 && !flat_restarted) {
        flat_restarted = true;
        continue;
      }
    }
    const double x = m.x_at(T);
    const PickStretch* next_start = nullptr;
    for (std::size_t k = 0; k < cp.pick_stretch_count; ++k) {
      const PickStretch& st = cp.pick_stretches[k];
      if (x >= st.x_begin && x <= st.x_end) {
        if (m.slack(x) >= -1e-9) return detail::pick_at(in, m, cp, Method::Ni, x, false, iterations);
        return detail::no_pick(cp, Method::Ni, PredictionStatus::NoConvergence, iterations);
      }
      if (x < st.x_begin) {
        next_start = &st;
        break;
      }
    }
    if (give_up == PredictionStatus::TooLate && in.area.contains({x, m.yd}))
      give_up = detail::blocked_status(level.block({x, m.yd}));  // a root in the area, blocked
    if (next_start == nullptr || T > t_limit) return too_late();
    if (m.slack(next_start->x_begin) >= 0.0)
      return detail::pick_at(in, m, cp, Method::Ni, next_start->x_begin, true, iterations);
    if (++restarts > cp.pick_stretch_count)
      return detail::no_pick(cp, Method::Ni, PredictionStatus::NoConvergence, iterations);
    T = m.time_at(next_start->x_begin);  // restart from the stretch's start
  }
}

}  // namespace pickline::pick
