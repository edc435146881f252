// Step 2 of the proposed method: the paper's equations (15)-(17), interval by interval from the
// upstream end (Figure 8), each solved in its single unknown (v_max in parts I and II, t_con in
// part III) by a bracketed, safeguarded Newton iteration (falling back to Boost.Math TOMS 748).
//
// The residual. Eq. (10) is the law of cosines in triangle D E F:
//   L_DE^2 + L_DF^2 - L_EF^2 - 2 (x_e - x_d) L_DF = 0,   L_DF = v_c T,  L_EF = L (level distance)
// (the sign is right as printed: |EF|^2 = (x_d + v_c T - x_e)^2 + (y_d - y_e)^2). Written in the
// unknown u, T(u) = T_up + T_down + t_acc + t_dec (+ t_con) and L(u) from eq. (6) / (9). The
// left side factors as (x_f - x_r)(x_f + x_r - 2 x_e), with x_f = x_d + v_c T(u) where the
// workpiece is at T(u) and x_r the point at distance L(u) from E on this interval's side of G:
// the squared form also vanishes at the mirror image of F about G, a root outside the interval.
// We therefore solve the linear factor, in time units:
//   G(u) = (x_r(u) - x_d) / v_c - T(u)     (>= 0: the robot is there first; root: intercept)
//
// Appendix 1's one-root claim, checked (g(T) = T - T_total(|E F(T)|)):
//   * upper part (before G): |EF| decreases, T_total decreases, g increases: one root at most. OK.
//   * lower part (after G): g' = 1 - T_total'(L) dL/dT with dL/dT < v_c. dT_level/dL is 1/F in
//     part III (g' > 1 - v_c/F > 0: one root), 2/(2 v_max + a^2/J) in part II and 2/(3 v_max) in
//     part I, which exceed 1/v_c for small v_max: near E, g can fall and rise again and an
//     interval can hold 0, 1, 2 or 3 roots. The claim fails there.
//   Handling: in the lower part we split each interval where v_c dT_level/dL = 1 (v_max =
//   2 v_c / 3 in part I, v_c - a^2/(2J) in part II); beyond that point g is monotone and the
//   bracketed solve is used. Before it we march T <- T_total(|E F(T)|) from below: because
//   g' <= 1 there, each step -g(T) is safe (no root is skipped), and Aitken extrapolation
//   supplies a bracket for TOMS 748.
//   * with a corner radius r > 0 and |EF| < 2 r the radius shrinks with |EF| and T_up + T_down
//     decrease with it, so neither argument holds: those pieces are scanned (kScanSamples) and
//     the first sign change is bracketed.
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "result_assembly.hpp"

namespace pickline::pick {

namespace {

using motion::Part;
constexpr int kScanSamples = 64;
constexpr int kMarchSteps = 400;
constexpr std::uintmax_t kRootIterations = 60;

struct Solver {
  const PredictionInput& in;
  const detail::DoorModel& m;
  int evals{0};

  // g(x) with a one-entry memo: interval ends are evaluated by neighbouring steps.
  double memo_x{std::numeric_limits<double>::quiet_NaN()}, memo_g{0.0};
  double g(double x) {
    if (x == memo_x) return memo_g;
    ++evals;
    memo_x = x;
    memo_g = m.slack(x);
    return memo_g;
  }

  // No pick in time anywhere on the interval: the workpiece leaves it before the robot could be
  // at its point nearest E (G is never inside an interval, so that is one of its ends). T_up +
  // T_down is smallest with the full corner radius and T_level grows with the distance, so
  // T_total(h) >= t_ud_full + T_level(h_min) bounds g = t - T_total from above by its value at the
  // interval's end. One law evaluation instead of the solve.
  [[nodiscard]] bool hopeless(const PickInterval& iv) const noexcept {
    const double h_min = std::min(iv.distance_begin, iv.distance_end);
    return m.time_at(iv.x_end) < m.t_total_at_least(h_min);
  }

  // Distance from E beyond which g is monotone in the lower part of an interval of part p.
  [[nodiscard]] double monotone_distance(Part p) const noexcept {
    const double vc = m.vc;
    double s_star = 0.0;
    if (p == Part::I) {
      const double v = 2.0 * vc / 3.0;
      s_star = v >= m.level.v1 ? m.level.r2 : m.level.at(Part::I, v).distance;
    } else if (p == Part::II) {
      const double v = vc - 0.5 * m.level.c;
      s_star = v <= m.level.c ? 0.0 : (v >= m.level.f ? m.level.r3 : m.level.at(Part::II, v).distance);
    }
    return m.h_of_s(s_star);
  }

  // G(u) of one part and side, with dG/du (chain rule through eqs. (5)-(9)).
  struct Residual {
    double G, dG;
  };
  Residual residual(Part p, bool approaching, double u) {
    ++evals;
    const motion::RestToRestLaw::Point lp = m.level.at(p, u);  // eqs. (5)-(9), (14)
    const double s = lp.distance, t = lp.duration, ds = lp.d_distance, dt = lp.d_duration;
    const double h = m.h_of_s(s);
    const double w = std::sqrt(std::max(h * h - m.dy * m.dy, 0.0));
    const double xr = approaching ? m.xe - w : m.xe + w;
    const double G = (xr - m.xd) / m.vc - (m.t_ud(h) + t);  // linear factor of eqs. (15)-(17)
    const double dhds = (m.r > 0.0 && s < std::numbers::pi * m.r) ? 2.0 / std::numbers::pi : 1.0;
    const double dxr = w > 0.0 ? (approaching ? -h / w : h / w) * dhds * ds : 0.0;
    return {G, dxr / m.vc - dt};
  }

  // Bracketed, safeguarded Newton on G(u) over [xa, xb] (g(xa) = ga < 0) in the paper's
  // unknown of part p. The first iterate is the downstream end: G there (= g(xb)) says whether
  // the interval holds a root at all, and its derivative gives the first Newton step.
  std::optional<double> solve_unknown(Part p, bool approaching, double xa, double xb, double ga) {
    const double ua = m.level.unknown(p, m.s_of_h(m.dist(xa)));
    const double ub = m.level.unknown(p, m.s_of_h(m.dist(xb)));
    const Residual rb = residual(p, approaching, ub);
    if (rb.G < 0.0) {
      if (g(xb) < 0.0) return std::nullopt;  // agrees with g unless rounding at a part boundary
      return solve_x(xa, xb);
    }
    double neg = ua, pos = ub;                                      // G(neg) < 0 <= G(pos)
    const double tol = p == Part::III ? 1e-13 : 1e-12 * m.level.f;  // [s] or [mm/s]
    double u = (rb.dG != 0.0 && std::isfinite(rb.dG)) ? ub - rb.G / rb.dG : 0.5 * (ua + ub);
    if (!(u > std::min(neg, pos) && u < std::max(neg, pos)))
      u = ua + (ub - ua) * (-ga / (rb.G - ga));  // regula falsi
    double root = 0.0;
    bool found = rb.G == 0.0;
    if (found) root = ub;
    for (int k = 0; k < 60 && !found; ++k) {
      if (!(u > std::min(neg, pos) && u < std::max(neg, pos))) u = 0.5 * (neg + pos);
      const Residual r = residual(p, approaching, u);
      if (r.G >= 0.0)
        pos = u;
      else
        neg = u;
      double next = (r.dG != 0.0 && std::isfinite(r.dG)) ? u - r.G / r.dG : 0.5 * (neg + pos);
      if (!(next > std::min(neg, pos) && next < std::max(neg, pos))) next = 0.5 * (neg + pos);
      if (r.G == 0.0) {
        root = u;
        found = true;
      } else if (std::abs(next - u) <= tol) {
        root = next;
        found = true;
      } else if (std::abs(pos - neg) <= tol) {
        root = pos;
        found = true;
      }
      u = next;
    }
    if (!found) return solve_x(xa, xb);
    const double h = m.h_of_s(m.level.at(p, root).distance);
    double x = std::clamp(m.x_at_distance(h, approaching), xa, xb);
    if (g(x) < 0.0) x = polish_x(x, xb);
    return x;
  }

  // Bracketed solve in x on [xa, xb] with g(xa) < 0 <= g(xb).
  double solve_x(double xa, double xb) {
    if (g(xb) < 0.0) return xb;
    std::uintmax_t it = kRootIterations;
    auto fx = [&](double x) { return g(x); };
    const auto r =
        boost::math::tools::toms748_solve(fx, xa, xb, boost::math::tools::eps_tolerance<double>(52), it);
    return g(r.second) >= 0.0 ? r.second : xb;
  }

  // x slightly infeasible from rounding: step downstream to the first feasible representable x.
  double polish_x(double x, double xb) {
    double step = 1e-12 * (1.0 + std::abs(x));
    for (int k = 0; k < 40 && x < xb; ++k, step *= 2.0) {
      const double y = std::min(x + step, xb);
      if (g(y) >= 0.0) return y;
    }
    return xb;
  }

  // Lower part, non-monotone piece [xa, xb]: safeguarded fixed-point march (g' <= 1).
  std::optional<double> march(double xa, double xb) {
    double t = m.time_at(xa);
    const double tb = m.time_at(xb);
    double gt = g(xa);
    if (gt >= 0.0) return xa;
    double prev_step = 0.0;
    for (int k = 0; k < kMarchSteps; ++k) {
      const double step = -gt;
      if (t + step > tb) return std::nullopt;  // g < 0 on the whole piece
      if (prev_step > 0.0) {
        const double rho = step / prev_step;
        if (rho > 0.0 && rho < 1.0) {
          const double tp = t + step / (1.0 - rho) * (1.0 + 1e-9) + 1e-12;
          if (tp <= tb && g(m.x_at(tp)) >= 0.0) return solve_x(m.x_at(t), m.x_at(tp));
        }
      }
      t += step;
      prev_step = step;
      gt = g(m.x_at(t));
      if (gt >= 0.0) return m.x_at(t);
      if (-gt < 1e-14 * (1.0 + t)) return polish_x(m.x_at(t), xb);
    }
    return polish_x(m.x_at(t), xb);
  }

  // Blended door, vertical-bound piece (|EF| < L*): T_total = T_up + T_down does not depend on
  // the distance, g(x) = (x - x_d) / v_c - (T_up + T_down) rises through 0 at most once. The
  // interval method's structure (eqs. (15)-(17)) does not hold here; the root is bracketed by the
  // piece's ends and found by TOMS 748 (Boost.Math).
  std::optional<double> flat(double xa, double xb) {
    if (g(xa) >= 0.0) return xa;
    if (g(xb) < 0.0) return std::nullopt;
    return solve_x(xa, xb);
  }

  // Piece where the corner radius shrinks (|EF| < 2r): scan, then bracket.
  std::optional<double> scan(double xa, double xb) {
    double prev = xa;
    if (g(xa) >= 0.0) return xa;
    for (int i = 1; i <= kScanSamples; ++i) {
      const double x = i == kScanSamples ? xb : xa + (xb - xa) * i / kScanSamples;
      if (g(x) >= 0.0) return solve_x(prev, x);
      prev = x;
    }
    return std::nullopt;
  }

  // Part III in closed form. With u = t_con, eq. (9) gives the level length R3 + F u and so the
  // horizontal distance h = h0 + F u (h0 = R3 - (pi - 2) r, |EF| >= 2r), and T = K + u with
  // K = T_up + T_down + 2 t_acc. Eq. (17) is then a quadratic in u:
  //   (F^2 - v_c^2) u^2 + 2 (h0 F - q v_c) u + h0^2 - q^2 - dy^2 = 0,   q = x_d - x_e + v_c K,
  // (its two roots are F and the mirror image of F about G). Returns x of the root on this
  // interval's side of G inside [xa, xb], if any.
  std::optional<double> part3_closed_form(bool approaching, double xa, double xb) {
    const double F = m.level.f, vc = m.vc;
    const double h0 = m.level.r3 - (m.r > 0.0 ? (std::numbers::pi - 2.0) * m.r : 0.0);
    const double K = m.t_ud_full + 2.0 * m.level.t_acc3;
    const double q = m.xd - m.xe + vc * K;
    const double A = F * F - vc * vc;
    const double B = h0 * F - q * vc;
    const double C = h0 * h0 - q * q - m.dy * m.dy;
    const double D = B * B - A * C;
    if (!(D >= 0.0)) return std::nullopt;
    const double sq = std::sqrt(D);
    // Numerically stable pair of roots.
    const double t = -(B + std::copysign(sq, B));
    std::array<double, 2> roots{t / A, t != 0.0 ? C / t : -B / A};
    std::optional<double> best;
    const double slack = 1e-9 * (1.0 + std::abs(xb - xa));
    for (const double u : roots) {
      if (!(u >= -1e-12) || !(h0 + F * u >= 0.0)) continue;
      const double rel = q + vc * u;                           // x_f - x_e
      if (approaching ? rel > slack : rel < -slack) continue;  // mirror root
      const double x = m.xd + vc * (K + u);
      if (x < xa - slack || x > xb + slack) continue;
      if (!best || x < *best) best = x;
    }
    return best;
  }

  // One monotone piece in the paper's unknown.
  std::optional<double> monotone(Part p, bool approaching, double xa, double xb) {
    const double ga = g(xa);  // usually memoised from the previous step
    if (ga >= 0.0) return xa;
    if (p == Part::III) {
      if (const std::optional<double> xc = part3_closed_form(approaching, xa, xb)) {
        double x = std::clamp(*xc, xa, xb);
        if (g(x) < 0.0) x = polish_x(x, xb);
        if (g(x) >= 0.0) return x;
      } else if (g(xb) < 0.0) {
        return std::nullopt;  // no root on this piece (monotone: g < 0 throughout)
      }
    }
    return solve_unknown(p, approaching, xa, xb, ga);
  }

  // Solves one interval; returns the earliest feasible x in it.
  std::optional<double> interval(const PickInterval& iv) {
    // Split points inside the interval, in x order.
    std::array<double, 4> cuts{};
    std::size_t n = 0;
    cuts[n++] = iv.x_begin;
    auto add_cut_at_distance = [&](double h) {
      if (!(h > m.dy)) return;
      const double x = m.x_at_distance(h, iv.approaching);
      if (x > cuts[n - 1] && x < iv.x_end) cuts[n++] = x;
    };
    const double h_mono = iv.approaching ? 0.0 : monotone_distance(iv.part);
    // Sequential: the corner radius shrinks below 2r. Blended (r = 0): the switch between the
    // vertical-bound and the level-bound regime at L* (T_total has a kink there).
    const double h_blend = m.blended ? m.l_star : (m.r > 0.0 ? 2.0 * m.r : 0.0);
    if (iv.approaching) {
      add_cut_at_distance(h_blend);  // distance decreases along x
    } else {
      const double first = std::min(h_blend, h_mono), second = std::max(h_blend, h_mono);
      add_cut_at_distance(first);
      add_cut_at_distance(second);
    }
    cuts[n++] = iv.x_end;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double xa = cuts[k], xb = cuts[k + 1];
      const double xm = 0.5 * (xa + xb);
      const double hm = m.dist(xm);
      std::optional<double> x;
      if (m.blended && hm < h_blend)
        x = flat(xa, xb);
      else if (hm < h_blend)
        x = scan(xa, xb);
      else if (iv.approaching || hm >= h_mono)
        x = monotone(iv.part, iv.approaching, xa, xb);
      else
        x = march(xa, xb);
      if (x) return x;
    }
    return std::nullopt;
  }
};

}  // namespace

namespace {

struct Found {
  double x;
  bool at_entry;
};

// The earliest x with g >= 0, interval by interval from upstream (Figure 8). Intervals inside
// one of `skip` (where g < 0 is already known) are passed over.
std::optional<Found> solve_intervals(Solver& s, const CriticalPoints& cp, const PickStretch* skip = nullptr,
                                     std::size_t skip_count = 0) {
  for (std::size_t k = 0; k < cp.interval_count; ++k) {
    const PickInterval& iv = cp.intervals[k];
    bool known = false;
    for (std::size_t i = 0; i < skip_count && !known; ++i)
      known = iv.x_begin >= skip[i].x_begin && iv.x_end <= skip[i].x_end;
    if (known || s.hopeless(iv)) continue;
    const bool stretch_start =
        k == 0 || cp.intervals[k - 1].stretch != iv.stretch || cp.intervals[k - 1].x_end < iv.x_begin;
    if (stretch_start && s.g(iv.x_begin) >= 0.0) return Found{iv.x_begin, true};  // robot waits
    if (const std::optional<double> x = s.interval(iv)) return Found{*x, false};
  }
  return std::nullopt;
}

}  // namespace

PredictionResult predict_proposed(const PredictionInput& in) noexcept {
  return detail::predict_proposed(in, detail::LevelMoveModel(in.area, in.arm, in.effector));
}

PredictionResult detail::predict_proposed(const PredictionInput& in, const LevelMoveModel& level) noexcept {
  const detail::DoorModel m(in);
  CriticalPoints& cp = detail::scratch_points();
  detail::build_critical_points(cp, in, m, &level);
  if (cp.stretches.empty()) return detail::no_pick(cp, Method::Proposed, detail::empty_status(cp), 0);
  Solver s{in, m};
  if (const std::optional<Found> f = solve_intervals(s, cp))
    return detail::pick_at(in, m, cp, Method::Proposed, f->x, f->at_entry, s.evals);
  // No feasible pick. Why: the earliest pick in time without the level-move rule, if there is
  // one, is blocked (and so is every later one in time).
  PredictionStatus status = PredictionStatus::TooLate;
  // Only the blocked pieces of the area can hold it. A piece [a, b] holds no pick in time if the
  // workpiece leaves it before the robot could be at its point nearest E:
  // t(b) < T_total(h_min) <= T_total(h) for every h in it (T_up + T_down is smallest with the full
  // corner radius, T_level grows with h).
  auto may_be_in_time = [&](double a, double b) {
    const double h_min = (m.xe > a && m.xe < b) ? m.dy : std::min(m.dist(a), m.dist(b));
    return m.time_at(b) >= m.t_total_at_least(h_min);
  };
  bool rule_bit = false;
  for (std::size_t k = 0; k < cp.stretches.count && !rule_bit; ++k) {
    double cursor = cp.stretches.items[k].x_begin;
    bool started = false;  // a pick stretch of this area stretch has been passed
    for (std::size_t i = 0; i < cp.pick_stretch_count && !rule_bit; ++i) {
      const PickStretch& ps = cp.pick_stretches[i];
      if (ps.area_stretch != k) continue;
      if (ps.x_begin > cursor && may_be_in_time(cursor, ps.x_begin)) rule_bit = true;  // blocked gap
      cursor = ps.x_end;
      started = true;
    }
    const double end = cp.stretches.items[k].x_end;
    if (!rule_bit && (!started || end > cursor) && may_be_in_time(cursor, end)) rule_bit = true;
  }
  if (rule_bit) {
    // g < 0 on every pick stretch: only the blocked pieces can hold the earliest pick in time.
    // The points without the rule are built into the same object (the result keeps only the
    // trajectory case of the rule's points).
    const TrajectoryCase tc = cp.trajectory_case;
    const std::array<PickStretch, kMaxPickStretches> known = cp.pick_stretches;
    const std::size_t known_count = cp.pick_stretch_count;
    detail::build_critical_points(cp, in, m, nullptr);
    if (const std::optional<Found> f = solve_intervals(s, cp, known.data(), known_count))
      status = detail::blocked_status(level.block({f->x, m.yd}));
    cp.trajectory_case = tc;
  }
  return detail::no_pick(cp, Method::Proposed, status, s.evals);
}

}  // namespace pickline::pick
