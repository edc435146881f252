// Horizon sequencing (issue 12, section 4): solve time of one decision for a horizon of K
// detections on the simulation's real time model (target: <= 5 ms for K = 10), and the line's
// picks/min and misses per policy (fifo, edf, stf, horizon) on the same dense Poisson and burst
// streams (the figures of docs/horizon-sequencing.md and README). The zero-miss rates of several
// robots come from `pickline-cli simulate --zero-miss-rate --robots N` (docs/multi-robot.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/sim/horizon_sequencing.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/pick_scheduler.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace {

namespace ps = pickline::sim;
namespace pc = pickline::cell;

// A decision as the policy meets it on a dense belt: the robot free at a place point when the
// K oldest detected pieces of a 60/min Poisson stream are queued (the first one just reported).
struct Instance {
  std::vector<ps::Workpiece> pieces;
  double start{0.0};
};

std::vector<Instance> instances(const pc::Cell& cell, std::size_t k, std::size_t count) {
  std::vector<Instance> out;
  ps::StreamConfig stream;
  stream.kind = ps::StreamKind::Poisson;
  stream.rate = 60.0;
  for (std::size_t i = 0; i < count; ++i) {
    const auto ws = ps::generate_workpieces(cell, stream, k, 1000 + i);
    Instance in;
    in.pieces = ws.workpieces;
    in.start = in.pieces.back().detection_time;  // all K are available
    out.push_back(std::move(in));
  }
  return out;
}

// CPU time of this thread [ms]: the worst decision is measured in CPU time, as the mean is (wall
// time on the shared machine includes other processes' time slices).
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

void BM_HorizonDecision(benchmark::State& state) {
  const pc::Cell cell;
  const auto k = static_cast<std::size_t>(state.range(0));
  const auto set = instances(cell, k, 64);
  const ps::PickScheduler sched(cell);
  const auto& r = sched.robot();
  std::size_t i = 0;
  double worst = 0.0;
  std::size_t evaluations = 0, decisions = 0, inexact = 0, picks = 0;
  for (auto _ : state) {
    const Instance& in = set[i++ % set.size()];
    const double c0 = thread_cpu_ms();
    const ps::HorizonModel model(cell, in.pieces, r.point, r.joints, r.next_place);
    ps::HorizonOptions o;
    o.deadlines = model.deadlines();
    const auto s = ps::solve_horizon(k, in.start, model.function(), o);
    const double ms = thread_cpu_ms() - c0;
    worst = std::max(worst, ms);
    evaluations += s.evaluations;
    picks += s.sequence.size();
    inexact += s.exact ? 0 : 1;
    ++decisions;
    benchmark::DoNotOptimize(s.finish);
  }
  state.counters["worst_cpu_ms"] = worst;
  state.counters["evals_per_decision"] = static_cast<double>(evaluations) / static_cast<double>(decisions);
  state.counters["seq_picks"] = static_cast<double>(picks) / static_cast<double>(decisions);
  state.counters["beam_cut_frac"] = static_cast<double>(inexact) / static_cast<double>(decisions);
}
BENCHMARK(BM_HorizonDecision)->Arg(4)->Arg(6)->Arg(8)->Arg(10)->Unit(benchmark::kMillisecond);

// Picks/min and misses per policy. Args: policy (0 fifo, 1 edf, 2 stf, 3 horizon), stream
// (1 poisson, 2 burst), rate [1/min], horizon K.
void BM_PolicyThroughput(benchmark::State& state) {
  pc::Cell cell;
  cell.strategy.policy = static_cast<pc::SchedulingPolicy>(state.range(0));
  cell.strategy.horizon = static_cast<int>(state.range(3));
  ps::SimulationConfig config;
  config.count = 1000;
  config.seed = 1;
  config.stream.kind = static_cast<ps::StreamKind>(state.range(1));
  config.stream.rate = static_cast<double>(state.range(2));
  config.record_events = false;
  ps::SimulationResult r;
  for (auto _ : state) {
    r = ps::simulate(cell, config);
    benchmark::DoNotOptimize(r.stats.picked);
  }
  state.counters["picked"] = static_cast<double>(r.stats.picked);
  state.counters["missed"] = static_cast<double>(r.stats.missed);
  state.counters["picks_per_min"] = r.stats.picks_per_minute;
}
void policy_args(benchmark::internal::Benchmark* b) {
  for (int stream : {1, 2})
    for (int rate : {15, 20, 30})
      for (int policy : {0, 1, 2, 3}) b->Args({policy, stream, rate, 6});
  for (int k : {2, 4, 8, 10}) b->Args({3, 1, 20, k});
}
BENCHMARK(BM_PolicyThroughput)->Apply(policy_args)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
