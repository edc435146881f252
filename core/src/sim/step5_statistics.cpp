// Step 5 of the line simulation: the figures of a run from its event log, and the batch run
// simulate(), which is LineSimulation run to its end.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "sim_internal.hpp"

namespace pickline::sim {

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  q = std::clamp(q, 0.0, 1.0);
  // Nearest rank: the smallest value with at least q of the values at or below it.
  auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  rank = std::clamp<std::size_t>(rank, 1, values.size());
  return values[rank - 1];
}

namespace detail {

Statistics statistics(const std::vector<WorkpieceEvent>& events, const std::vector<char>& decided,
                      double busy_time) {
  Statistics s;
  s.generated = events.size();
  std::vector<double> cycles;
  cycles.reserve(events.size());
  double end = 0.0;
  double wait_sum = 0.0;
  std::size_t missed = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto& e = events[i];
    const auto kind = static_cast<std::size_t>(e.kind);
    ++s.generated_by_kind[kind];
    end = std::max(end, e.arrival_time);
    if (!decided[i]) continue;
    if (e.outcome == Outcome::Picked) {
      ++s.picked;
      cycles.push_back(e.cycle_time);
      wait_sum += e.wait_time;
      if (e.time_scale < 1.0) ++s.slowed_down;
      end = std::max(end, e.place_done_time);
    } else {
      ++missed;
      ++s.missed_by_kind[kind];
      ++s.miss_causes[static_cast<std::size_t>(e.cause)];
      end = std::max(end, e.decision_time);
    }
  }
  s.missed = missed;
  s.duration = end;
  s.picks_per_minute = end > 0.0 ? static_cast<double>(s.picked) * 60.0 / end : 0.0;
  if (!cycles.empty()) {
    s.cycle_mean = std::accumulate(cycles.begin(), cycles.end(), 0.0) / static_cast<double>(cycles.size());
    s.cycle_p95 = percentile(cycles, 0.95);
    s.mean_wait = wait_sum / static_cast<double>(cycles.size());
  }
  s.utilization = end > 0.0 ? std::min(1.0, busy_time / end) : 0.0;
  return s;
}

}  // namespace detail

SimulationResult simulate(const cell::Cell& cell, const SimulationConfig& config) {
  LineSimulation sim(cell, config);
  if (!sim.ok()) {
    SimulationResult r;
    r.error = sim.error();
    return r;
  }
  sim.run_to_end();
  return std::move(sim).result();
}

SimulationResult simulate(const cell::Cell& cell, const SimulationConfig& config, std::vector<Workpiece> workpieces) {
  LineSimulation sim(cell, config, std::move(workpieces));
  if (!sim.ok()) {
    SimulationResult r;
    r.error = sim.error();
    return r;
  }
  sim.run_to_end();
  return std::move(sim).result();
}

}  // namespace pickline::sim
