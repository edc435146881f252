// Throughput optimizer, step 2: one design's zero-miss rate by bisection on the rate grid
// k * step (docs/optimizer.md, "Zero-miss rate"). Each probe is one run of sim::simulate.
#include <fmt/format.h>

#include <cmath>

#include "pickline/sim/throughput_optimizer.hpp"

namespace pickline::sim {

Validation RateGrid::validate() const {
  if (!(std::isfinite(step) && step >= 1e-3 && step <= 1000.0))
    return Validation::invalid("rate_step", fmt::format("rate_step: the rate grid step must be in [0.001, 1000] "
                                                        "workpieces/min, got {}",
                                                        step));
  if (!(std::isfinite(max_rate) && max_rate >= step && max_rate <= 60000.0 && max_rate / step <= 1e6))
    return Validation::invalid("max_rate", fmt::format("max_rate: the highest rate must be in [step, 60000] "
                                                       "workpieces/min with at most 1e6 grid steps, got {} (step {})",
                                                       max_rate, step));
  return Validation::valid();
}

std::size_t RateGrid::top() const noexcept {
  return static_cast<std::size_t>(std::floor(max_rate / step * (1.0 + 1e-9)));
}

std::size_t RateGrid::bisection_runs() const noexcept {
  // The bisection keeps lo (no miss) and hi (a miss) with lo = 0, hi = top + 1 at the start; each
  // run halves hi - lo (rounded up at worst), so ceil(log2(top + 1)) runs bring it to 1.
  std::size_t runs = 0;
  for (std::size_t span = top() + 1; span > 1; span = (span + 1) / 2) ++runs;
  return runs;
}

RateProbe run_at_rate(const cell::Cell& cell, const SimulationConfig& config, double rate) {
  SimulationConfig c = config;
  c.stream.rate = rate;
  c.record_events = false;
  const SimulationResult r = simulate(cell, c);
  RateProbe p;
  p.error = r.error;
  p.stats = r.stats;
  p.zero_miss = r.ok() && r.stats.missed == 0 && r.stats.generated > 0;
  return p;
}

ZeroMissBisection zero_miss_rate_bisection(const cell::Cell& cell, const SimulationConfig& config,
                                           const RateGrid& grid) {
  ZeroMissBisection out;
  if (auto v = grid.validate(); !v.ok()) {
    out.error = v;
    return out;
  }
  // Invariant: k = lo has no miss (k = 0 by definition), k = hi misses (top + 1 by definition).
  std::size_t lo = 0, hi = grid.top() + 1;
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    const RateProbe p = run_at_rate(cell, config, grid.step * static_cast<double>(mid));
    ++out.runs;
    if (!p.ok()) {
      out.error = p.error;
      return out;
    }
    if (p.zero_miss) {
      lo = mid;
      out.at_rate = p.stats;
    } else {
      hi = mid;
    }
  }
  out.k = lo;
  out.rate = grid.step * static_cast<double>(lo);
  out.saturated = lo == grid.top();
  return out;
}

}  // namespace pickline::sim
