// Step 3 of the limit fit (docs/limit-fit.md, section 4): (F, a_max, J_max) by least squares on
// the position samples of many rest-to-rest moves.
//
// Model: move k with measured distance L_k follows s(t) = S(t - t0_k; L_k, theta), the
// time-optimal rest-to-rest S-curve (plan_scurve, paper eqs. (5)-(9), (14)) of the limits theta.
// Unknowns: theta (3, in log space: relative steps, positive by construction) and one start t0_k
// per move. The starts are eliminated (variable projection): for a given theta each t0_k is the
// minimiser of its move's squared position residuals, found by a time-domain estimate and
// Gauss-Newton steps in t0 (one unknown, dr/dt0 = v). The outer problem is Levenberg-Marquardt
// with a forward-difference Jacobian (relative step 1e-6).
//
// Start values: F0 = the largest sample-to-sample speed, a0 = the largest second difference
// (2-period spans), J0 by a bracketed 1-D search (Brent) over a0 / J in [1 ms, 1 s].
// Stopping rule: every relative parameter step below step_tolerance, or no step that lowers the
// cost for a damping up to 1e12 (a minimum to the precision of the cost); max_iterations ends it
// with NotConverged.
//
// Identifiability: a limit that no move holds does not change any profile, so its Jacobian
// column is zero. Such a column is frozen (not stepped) and, after the fit, a limit no move holds
// for min_phase_time is reported NotReached with its lower bound (the highest value the moves
// reach), never as a fitted value.
#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <fmt/format.h>

#include "pickline/motion/limit_fit.hpp"

namespace pickline::motion {

std::string_view to_string(Identifiability identifiability) noexcept {
  switch (identifiability) {
    case Identifiability::Identified: return "identified";
    case Identifiability::NotReached: return "not_reached";
  }
  return "?";
}

std::string_view to_string(FitStatus status) noexcept {
  switch (status) {
    case FitStatus::Ok: return "ok";
    case FitStatus::InvalidInput: return "invalid_input";
    case FitStatus::TooFewMoves: return "too_few_moves";
    case FitStatus::NotConverged: return "not_converged";
  }
  return "?";
}

Validation LimitFitOptions::validate() const {
  if (auto v = check_range({"min_moves", "fewest moves", ""}, static_cast<double>(min_moves), {1.0, 1e6}); !v.ok()) return v;
  if (auto v = check_range({"min_phase_time", "time a limit is held", "s"}, min_phase_time, {0.0, 10.0, true, false});
      !v.ok())
    return v;
  if (auto v = check_range({"max_iterations", "iterations", ""}, static_cast<double>(max_iterations), {1.0, 10000.0});
      !v.ok())
    return v;
  if (auto v = check_range({"step_tolerance", "step tolerance", ""}, step_tolerance, {0.0, 0.1, true, false}); !v.ok())
    return v;
  return Validation::valid();
}

namespace {

using Params = Eigen::Vector3d;  // ln F, ln a_max, ln J_max

MotionLimits limitsOf(const Params& p) {
  return {std::exp(p[0]), std::exp(p[1]), std::exp(p[2])};
}

Params clampParams(Params p) {
  const double lo = std::log(kMinLimit);
  p[0] = std::clamp(p[0], lo, std::log(kMaxVelocityLimit));
  p[1] = std::clamp(p[1], lo, std::log(kMaxAccelerationLimit));
  p[2] = std::clamp(p[2], lo, std::log(kMaxJerkLimit));
  return p;
}

// The start t0 minimising one move's squared residuals for profile P.
double fitStart(const MeasuredMove& m, const ScurveProfile& P) {
  const double L = m.distance;
  double sw = 0.0, swt = 0.0;
  for (const MoveSample& x : m.samples) {
    if (x.s < 0.05 * L || x.s > 0.95 * L) continue;
    const double tau = P.time_at_position(x.s);
    const double v = P.at(tau).v;
    sw += v * v;
    swt += v * v * (x.t - tau);
  }
  double t0 = sw > 0.0 ? swt / sw : m.t_last_rest;
  for (int it = 0; it < 8; ++it) {
    double num = 0.0, den = 0.0;
    for (const MoveSample& x : m.samples) {
      const ProfileState st = P.at(x.t - t0);
      const double v = (x.t - t0 > 0.0 && x.t - t0 < P.duration) ? st.v : 0.0;
      num += (x.s - st.s) * v;
      den += v * v;
    }
    if (!(den > 0.0)) break;
    const double step = -num / den;  // Gauss-Newton: r = s - S(t - t0), dr/dt0 = +v
    t0 += step;
    if (std::abs(step) < 1e-13) break;
  }
  return t0;
}

struct Evaluation {
  Eigen::VectorXd r;
  std::vector<double> starts;
  double cost{0.0};
};

Evaluation evaluate(const std::vector<const MeasuredMove*>& moves, std::size_t samples, const Params& p) {
  Evaluation e;
  e.r.resize(static_cast<Eigen::Index>(samples));
  e.starts.reserve(moves.size());
  const MotionLimits lim = limitsOf(p);
  Eigen::Index i = 0;
  for (const MeasuredMove* m : moves) {
    const PlanResult plan = plan_scurve({m->distance, 0.0, 0.0, lim});
    const ScurveProfile& P = plan.profile;
    const double t0 = fitStart(*m, P);
    e.starts.push_back(t0);
    for (const MoveSample& x : m->samples) e.r[i++] = x.s - P.at(x.t - t0).s;
  }
  e.cost = e.r.squaredNorm();
  return e;
}

}  // namespace

LimitFitResult fit_limits(const std::vector<MeasuredMove>& moves, const LimitFitOptions& options) {
  LimitFitResult result;
  if (auto v = options.validate(); !v.ok()) {
    result.error = with_prefix("options.", v);
    return result;
  }
  std::vector<const MeasuredMove*> used;
  std::size_t samples = 0;
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const MeasuredMove& m = moves[k];
    if (!(m.distance > 0.0) || !std::isfinite(m.distance) || m.distance > kMaxDistance) {
      result.error = Validation::invalid(fmt::format("moves[{}].distance", k),
                                         fmt::format("moves[{}].distance: L must be a finite number in (0, 1e+09] mm, "
                                                     "got {}",
                                                     k, format_value(m.distance)));
      return result;
    }
    if (m.samples.size() < 3) {
      result.error = Validation::invalid(fmt::format("moves[{}].samples", k),
                                         fmt::format("moves[{}].samples: a move needs at least 3 samples, got {}", k,
                                                     m.samples.size()));
      return result;
    }
    for (std::size_t i = 0; i < m.samples.size(); ++i) {
      if (!std::isfinite(m.samples[i].t) || !std::isfinite(m.samples[i].s) ||
          (i > 0 && !(m.samples[i].t > m.samples[i - 1].t))) {
        result.error = Validation::invalid(fmt::format("moves[{}].samples[{}]", k, i),
                                           fmt::format("moves[{}].samples[{}]: times must be finite and increase "
                                                       "strictly, positions finite, got t = {} s, s = {} mm",
                                                       k, i, format_value(m.samples[i].t), format_value(m.samples[i].s)));
        return result;
      }
    }
    if (m.slowed) {
      ++result.moves_skipped;
      continue;
    }
    used.push_back(&m);
    samples += m.samples.size();
  }
  result.moves_used = used.size();
  result.samples_used = samples;
  if (used.size() < options.min_moves) {
    result.status = FitStatus::TooFewMoves;
    result.error = Validation::invalid(
        "moves", fmt::format("moves: at least {} moves the controller did not slow down are needed to fit limits, "
                             "got {} ({} slowed ones left out)",
                             options.min_moves, used.size(), result.moves_skipped));
    return result;
  }

  // ---- start values ----
  double f0 = 0.0, a0 = 0.0;
  for (const MeasuredMove* m : used) {
    f0 = std::max(f0, m->peak_speed);
    a0 = std::max(a0, m->peak_acceleration);
  }
  f0 = std::clamp(f0, kMinLimit, kMaxVelocityLimit);
  a0 = std::clamp(a0, kMinLimit, kMaxAccelerationLimit);
  Params p{std::log(f0), std::log(a0), std::log(a0 / 0.05)};
  {
    const auto cost = [&](double lnJ) {
      Params q{p[0], p[1], lnJ};
      return evaluate(used, samples, clampParams(q)).cost;
    };
    const auto best = boost::math::tools::brent_find_minima(cost, std::log(a0 / 1.0), std::log(a0 / 1e-3), 30);
    p[2] = best.first;
  }
  p = clampParams(p);

  // ---- Levenberg-Marquardt ----
  Evaluation cur = evaluate(used, samples, p);
  double lambda = 1e-3;
  bool converged = false;
  Eigen::MatrixXd J(static_cast<Eigen::Index>(samples), 3);
  std::array<bool, 3> frozen{};
  std::size_t it = 0;
  const auto jacobian = [&](const Params& at, const Evaluation& base) {
    for (int c = 0; c < 3; ++c) {
      Params q = at;
      const double h = 1e-6;
      q[c] += h;
      J.col(c) = (evaluate(used, samples, q).r - base.r) / h;
    }
    const double maxNorm = std::max({J.col(0).norm(), J.col(1).norm(), J.col(2).norm()});
    for (int c = 0; c < 3; ++c) frozen[static_cast<std::size_t>(c)] = !(J.col(c).norm() > 1e-9 * maxNorm);
  };
  for (; it < options.max_iterations && !converged; ++it) {
    jacobian(p, cur);
    Eigen::Matrix3d A = J.transpose() * J;
    Eigen::Vector3d g = J.transpose() * cur.r;
    for (int c = 0; c < 3; ++c) {
      if (!frozen[static_cast<std::size_t>(c)]) continue;
      A.row(c).setZero();
      A.col(c).setZero();
      A(c, c) = 1.0;
      g[c] = 0.0;
    }
    bool accepted = false;
    while (!accepted) {
      Eigen::Matrix3d D = A;
      for (int c = 0; c < 3; ++c) D(c, c) += lambda * A(c, c);
      const Eigen::Vector3d step = D.ldlt().solve(-g);
      const Params next = clampParams(p + step);
      Evaluation e = evaluate(used, samples, next);
      if (e.cost < cur.cost) {
        accepted = true;
        const double moved = (next - p).cwiseAbs().maxCoeff();
        p = next;
        cur = std::move(e);
        lambda = std::max(lambda / 10.0, 1e-12);
        if (moved < options.step_tolerance) converged = true;
      } else {
        lambda *= 10.0;
        if (lambda > 1e12) {
          converged = true;  // no step lowers the cost: a minimum to the cost's precision
          break;
        }
      }
    }
  }
  result.iterations = it;
  result.limits = limitsOf(p);
  result.move_starts = cur.starts;
  result.rms_residual = std::sqrt(cur.cost / static_cast<double>(samples));
  result.max_residual = cur.r.cwiseAbs().maxCoeff();

  // ---- uncertainty (Gauss-Newton covariance over the free parameters) ----
  jacobian(p, cur);
  Eigen::Matrix3d A = J.transpose() * J;
  for (int c = 0; c < 3; ++c) {
    if (!frozen[static_cast<std::size_t>(c)]) continue;
    A.row(c).setZero();
    A.col(c).setZero();
    A(c, c) = 1.0;
  }
  const double dof = std::max(1.0, static_cast<double>(samples) - 3.0 - static_cast<double>(used.size()));
  const Eigen::Matrix3d cov = (cur.cost / dof) * A.inverse();

  // ---- identifiability ----
  const MotionLimits lim = result.limits;
  double vPeak = 0.0, aPeak = 0.0;
  std::size_t atF = 0, atA = 0, atJ = 0;
  for (const MeasuredMove* m : used) {
    const PlanResult plan = plan_scurve({m->distance, 0.0, 0.0, lim});
    const ScurveProfile& P = plan.profile;
    vPeak = std::max(vPeak, P.v_peak);
    for (const ProfileState& b : P.boundaries) aPeak = std::max(aPeak, std::abs(b.a));
    if (P.durations[3] >= options.min_phase_time) ++atF;
    if (P.durations[1] >= options.min_phase_time) ++atA;
    if (P.durations[0] >= options.min_phase_time) ++atJ;
  }
  const auto fill = [&](FittedLimit& f, double value, double bound, std::size_t count, int c) {
    f.moves_at_limit = count;
    f.lower_bound = bound;
    if (count > 0 && !frozen[static_cast<std::size_t>(c)]) {
      f.identifiability = Identifiability::Identified;
      f.value = value;
      f.standard_error = value * std::sqrt(std::max(0.0, cov(c, c)));
    } else {
      f.identifiability = Identifiability::NotReached;
      f.value = bound;
      f.standard_error = 0.0;
    }
  };
  fill(result.velocity, lim.max_velocity, vPeak, atF, 0);
  fill(result.acceleration, lim.max_acceleration, aPeak, atA, 1);
  fill(result.jerk, lim.max_jerk, lim.max_jerk, atJ, 2);
  result.status = converged ? FitStatus::Ok : FitStatus::NotConverged;
  return result;
}

MergedLimits merge_fitted_limits(const MotionLimits& current, const LimitFitResult& fit) noexcept {
  MergedLimits m{current, {}};
  const auto take = [&](const FittedLimit& f, double& into, std::size_t i) {
    if (f.identifiability == Identifiability::Identified)
      into = f.value;
    else
      m.kept[i] = true;
  };
  take(fit.velocity, m.limits.max_velocity, 0);
  take(fit.acceleration, m.limits.max_acceleration, 1);
  take(fit.jerk, m.limits.max_jerk, 2);
  return m;
}

}  // namespace pickline::motion
