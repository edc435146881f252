// S-curve benchmarks (issue: plan() <= 100 ns median; 100,000-row profile-batch <= 1 s end to end).
// Run: cmake --build build --target bench   (or build/tests/pickline_scurve_bench)
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "pickline/motion/scurve.hpp"

namespace {

using namespace pickline::motion;

std::vector<ScurveInput> random_inputs(bool nonzero_ends, std::size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ScurveInput> v;
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    ScurveInput in;
    in.limits = {400 + 300 * u(rng), 1000 + 1000 * u(rng), 15000 + 35000 * u(rng)};
    if (nonzero_ends) {
      in.start_velocity = in.limits.max_velocity * u(rng);
      in.end_velocity = in.limits.max_velocity * u(rng);
    }
    const auto seg = segment_displacement(in.start_velocity, in.end_velocity, in.limits);
    in.distance = seg.shortest_distance + 600.0 * u(rng) * u(rng);
    v.push_back(in);
  }
  return v;
}

void BM_PlanRestToRest(benchmark::State& state) {
  const auto inputs = random_inputs(false, 4096);
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = plan_scurve(inputs[i++ & 4095]);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_PlanRestToRest)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_PlanNonzeroEnds(benchmark::State& state) {
  const auto inputs = random_inputs(true, 4096);
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = plan_scurve(inputs[i++ & 4095]);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_PlanNonzeroEnds)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_RestToRestDurationClosedForm(benchmark::State& state) {
  const auto inputs = random_inputs(false, 4096);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& in = inputs[i++ & 4095];
    benchmark::DoNotOptimize(rest_to_rest_duration(in.distance, in.limits));
  }
}
BENCHMARK(BM_RestToRestDurationClosedForm)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_Sample2sProfileAt1ms(benchmark::State& state) {
  // A 2 s profile: (a) limits, L chosen so T = 2 s (cruise part).
  ScurveInput in;
  in.limits = {450, 1000, 15000};
  in.distance = 232.5 + 450.0 * (2.0 - 2.0 * (1000.0 / 15000.0 + 450.0 / 1000.0));
  const auto plan = plan_scurve(in);
  for (auto _ : state) {
    auto samples = plan.profile.sample(0.001);
    benchmark::DoNotOptimize(samples.data());
  }
  state.counters["samples"] = static_cast<double>(plan.profile.sample(0.001).size());
  state.counters["duration_s"] = plan.profile.duration;
}
BENCHMARK(BM_Sample2sProfileAt1ms)->Unit(benchmark::kMicrosecond);

void BM_ProfileBatch100kRowsEndToEnd(benchmark::State& state) {
  // Runs the real CLI on a 100,000-row file: parse, plan, write.
  const auto dir = std::filesystem::temp_directory_path() / "pickline-bench";
  std::filesystem::create_directories(dir);
  const auto in_path = dir / "batch100k.csv";
  const auto out_path = dir / "batch100k.out.csv";
  {
    std::ofstream out(in_path);
    out << "p0,pf,v0,vf,vmax,amax,jmax\n";
    for (const auto& in : random_inputs(true, 100000))
      out << "0," << in.distance << ',' << in.start_velocity << ',' << in.end_velocity << ','
          << in.limits.max_velocity << ',' << in.limits.max_acceleration << ',' << in.limits.max_jerk << '\n';
  }
  const std::string cmd = std::string("'") + PICKLINE_CLI + "' profile-batch --in '" + in_path.string() +
                          "' --out '" + out_path.string() + "'";
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("profile-batch failed");
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
  }
  state.counters["rows"] = 100000;
}
BENCHMARK(BM_ProfileBatch100kRowsEndToEnd)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
