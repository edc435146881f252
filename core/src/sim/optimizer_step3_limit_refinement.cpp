// Throughput optimizer, step 3: coordinate bisection that lowers F, a_max and J_max one at a time
// while the rate is still reached with no miss (docs/optimizer.md, "Refinement").
#include <algorithm>
#include <array>
#include <cmath>

#include "pickline/sim/throughput_optimizer.hpp"

namespace pickline::sim {
namespace {

double& coordinate(motion::MotionLimits& m, int i) {
  return i == 0 ? m.max_jerk : (i == 1 ? m.max_acceleration : m.max_velocity);
}

// The coordinates in the order of the pass: the largest share of its upper bound first (the limit
// that uses most of the robot's capability is lowered first), ties in the order F, a_max, J_max.
std::array<int, 3> pass_order(const motion::MotionLimits& m, const LimitBox& box) {
  motion::MotionLimits v = m;
  motion::MotionLimits hi = box.upper;
  std::array<int, 3> order{2, 1, 0};
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return coordinate(v, a) / coordinate(hi, a) > coordinate(v, b) / coordinate(hi, b); });
  return order;
}

}  // namespace

Refinement lower_limits_at_rate(const cell::Cell& cell, const SimulationConfig& config, const Design& start,
                                const LimitBox& box, double rate, const RefineOptions& options) {
  Refinement out;
  out.limits = start.limits;
  Design d = start;
  // One probe: zero misses at `rate` with limits `m`? Counts the run; an error ends the search.
  bool failed = false;
  auto feasible = [&](const motion::MotionLimits& m, Statistics* stats) {
    d.limits = m;
    const RateProbe p = run_at_rate(apply_design(cell, d), config, rate);
    ++out.runs;
    if (!p.ok()) {
      out.error = p.error;
      failed = true;
      return false;
    }
    if (p.zero_miss && stats) *stats = p.stats;
    return p.zero_miss;
  };
  auto budget_left = [&] { return out.runs < options.max_runs; };

  if (!budget_left()) {
    out.capped = true;
    return out;
  }
  out.start_feasible = feasible(out.limits, &out.stats);
  if (failed || !out.start_feasible) return out;

  const double tol = 1.0 + options.relative_tolerance;
  for (int round = 0; round < options.max_rounds; ++round) {
    ++out.rounds;
    bool moved = false;
    for (const int i : pass_order(out.limits, box)) {
      motion::MotionLimits m = out.limits;
      motion::MotionLimits lower = box.lower;
      const double floor_value = coordinate(lower, i);
      double hi = coordinate(m, i);  // feasible
      if (!(hi > floor_value)) continue;
      if (!budget_left()) {
        out.capped = true;
        return out;
      }
      // The box's lower bound first: if it suffices, the coordinate is done in one run.
      coordinate(m, i) = floor_value;
      Statistics s;
      if (feasible(m, &s)) {
        out.limits = m;
        out.stats = s;
        moved = true;
        continue;
      }
      if (failed) return out;
      double lo = floor_value;  // misses
      while (hi / lo > tol) {
        const double mid = round_3_digits(std::sqrt(lo * hi));
        if (!(mid > lo && mid < hi)) break;  // no 3-digit value strictly between
        if (!budget_left()) {
          out.capped = true;
          break;
        }
        coordinate(m, i) = mid;
        if (feasible(m, &s)) {
          hi = mid;
          out.stats = s;
        } else {
          if (failed) return out;
          lo = mid;
        }
      }
      if (hi < coordinate(out.limits, i)) {
        coordinate(out.limits, i) = hi;
        moved = true;
      }
      if (out.capped) return out;
    }
    if (!moved) break;
  }
  return out;
}

}  // namespace pickline::sim
