// Tracking pick building blocks (issue 12, section 2): cost of the per-axis synchronization.
// Run: build/tests/pickline_tracking_bench
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "pickline/motion/synchronized_profile.hpp"
#include "pickline/path/tracking_pick.hpp"

namespace {

using namespace pickline;

std::vector<motion::AxisMoveInput> random_axes(std::size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<motion::AxisMoveInput> v;
  for (std::size_t i = 0; i < n; ++i) {
    motion::AxisMoveInput a;
    a.limits = {400 + 300 * u(rng), 1000 + 1000 * u(rng), 15000 + 35000 * u(rng)};
    a.target_position = 600 * (2 * u(rng) - 1);
    a.target_velocity = i % 2 ? 200 * u(rng) : 0.0;  // intercept-like (0 -> v_c) and rest to rest
    v.push_back(a);
  }
  return v;
}

void BM_AxisMinimumTime(benchmark::State& state) {
  const auto axes = random_axes(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(motion::axis_durations(axes[i++ & 1023]).minimum());
}
BENCHMARK(BM_AxisMinimumTime);

void BM_InterceptEarliest(benchmark::State& state) {
  path::DoorPathLimits d;
  d.level = {450, 1000, 15000};
  path::InterceptInput in;
  in.start = {0, -380, 40};
  in.meeting = {-120, 260, 20};
  in.belt_velocity = 150;
  in.limits = path::TrackingLimits::from_door_limits(d);
  for (auto _ : state) benchmark::DoNotOptimize(path::plan_intercept(in));
}
BENCHMARK(BM_InterceptEarliest);

void BM_EarliestMeetingSearch(benchmark::State& state) {
  path::DoorPathLimits d;
  d.level = {450, 1000, 15000};
  const auto lim = path::TrackingLimits::from_door_limits(d);
  for (auto _ : state)
    benchmark::DoNotOptimize(path::earliest_intercept({0, -380, 40}, {-500, 260, 150}, 20, lim, 10.0, 5e-3));
}
BENCHMARK(BM_EarliestMeetingSearch);

}  // namespace

BENCHMARK_MAIN();
