// Line simulation benchmarks (issue 4, section 5): 10,000 workpieces on the default cell (target
// <= 2 s), sampling the move timeline, the joint-feasibility check per 1 ms sample, and the `sweep`
// command with 1 vs 2 threads (real binary, wall time).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/joint_feasibility.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace {

void BM_Simulate10000Workpieces(benchmark::State& state) {
  const pickline::cell::Cell cell;
  pickline::sim::SimulationConfig config;
  config.count = 10'000;
  config.seed = 1;
  config.stream.rate = static_cast<double>(state.range(0));
  config.record_events = false;
  std::size_t picked = 0;
  for (auto _ : state) {
    const auto r = pickline::sim::simulate(cell, config);
    picked = r.stats.picked;
    benchmark::DoNotOptimize(picked);
  }
  state.counters["picked"] = static_cast<double>(picked);
  state.counters["workpieces_per_s"] =
      benchmark::Counter(10'000.0, benchmark::Counter::kIsIterationInvariantRate);
}
// Rates: below capacity (every piece planned and picked) and overloaded (many drops).
BENCHMARK(BM_Simulate10000Workpieces)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond)->Iterations(3);

// Sampling the move timeline (issue 8: playback, the controller simulator and the GUI sample it):
// one robot state (TCP from the door path, joints by the continuous IK) per sample, 1 ms period.
void BM_TimelineSampling(benchmark::State& state) {
  const pickline::cell::Cell cell;
  pickline::sim::SimulationConfig config;
  config.count = 100;
  config.stream.rate = 10.0;
  config.record_events = false;
  config.record_timeline = true;
  pickline::sim::LineSimulation sim(cell, config);
  sim.run_to_end();
  const auto& timeline = sim.timeline();
  const double t0 = timeline.start_time();
  const auto samples = static_cast<std::size_t>((timeline.end_time() - t0) / 1e-3);
  for (auto _ : state) {
    // Streaming (as `simulate --trace` does): no vector of samples, so this is the evaluation.
    pickline::sim::TimelineSampler sampler(timeline);
    double sum = 0.0;
    for (std::size_t k = 0; k < samples; ++k) {
      const auto r = sampler.at(t0 + static_cast<double>(k) * 1e-3);
      sum += r.tcp.x + r.q[0];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["ns_per_sample"] = benchmark::Counter(static_cast<double>(samples),
                                                       benchmark::Counter::kIsIterationInvariantRate |
                                                           benchmark::Counter::kInvert);
}
BENCHMARK(BM_TimelineSampling)->Unit(benchmark::kMillisecond);

void BM_JointFeasibility1000Samples(benchmark::State& state) {
  const pickline::cell::Cell cell;
  pickline::kinematics::SampledTrajectory traj;
  for (int i = 0; i <= 1000; ++i) {
    const double s = 0.5 - 0.5 * std::cos(M_PI * i / 1000.0);
    traj.push_back({i * 1e-3, -150.0 + 400.0 * s, 200.0 + 200.0 * s, 80.0, 0.0});
  }
  for (auto _ : state) {
    auto rep = pickline::kinematics::check_joint_feasibility(cell.robot, traj);
    benchmark::DoNotOptimize(rep);
  }
  state.counters["ns_per_sample"] =
      benchmark::Counter(1001.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_JointFeasibility1000Samples)->Unit(benchmark::kMicrosecond);

void BM_SweepThreads(benchmark::State& state) {
  // 16 grid points x 300 workpieces through the real command; output discarded.
  const std::string cmd = std::string("'") + PICKLINE_CLI +
                          "' sweep --count 300 --F 450,600 --amax 1000,2000 --jmax 15000,30000 --vc 100,150"
                          " --threads " +
                          std::to_string(state.range(0)) + " >/dev/null";
  for (auto _ : state) {
    const int rc = std::system(cmd.c_str());
    if (rc != 0) state.SkipWithError("sweep failed");
  }
  state.counters["threads"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_SweepThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
