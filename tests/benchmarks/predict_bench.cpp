// ns per prediction for each method on the seeded random case set of the property tests
// (ranges of the paper's Tables 1 and 2). Target: proposed <= 2 us median and faster than ni.
// Each benchmark iteration predicts one case, cycling through the set; the reported time is the
// mean per prediction, and the `median_ns` counter is the median over the cases (each timed as the
// mean of a few back-to-back repetitions).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "../core/pick/random_cases.hpp"
#include "pickline/pick/prediction.hpp"

namespace {

using pickline::pick::Method;

const std::vector<pickline::pick::PredictionInput>& cases() {
  static const auto set = pickline::pick::testing::random_cases(
      pickline::pick::testing::env_u64("PICKLINE_SEED", 20240601),
      static_cast<std::size_t>(pickline::pick::testing::env_u64("PICKLINE_CASES", 10000)));
  return set;
}

double median_case_ns(Method method) {
  std::vector<double> ns;
  const auto& set = cases();
  ns.reserve(set.size());
  for (const auto& in : set) {
    constexpr int kReps = 5;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kReps; ++i) benchmark::DoNotOptimize(pickline::pick::predict(in, method));
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / kReps);
  }
  std::nth_element(ns.begin(), ns.begin() + static_cast<std::ptrdiff_t>(ns.size() / 2), ns.end());
  return ns[ns.size() / 2];
}

void BM_Predict(benchmark::State& state, Method method) {
  const auto& set = cases();
  std::size_t i = 0, reachable = 0, n = 0;
  for (auto _ : state) {
    const auto r = pickline::pick::predict(set[i], method);
    benchmark::DoNotOptimize(r);
    reachable += r.reachable ? 1 : 0;
    ++n;
    if (++i == set.size()) i = 0;
  }
  state.counters["median_ns"] = median_case_ns(method);
  state.counters["reachable_pct"] = 100.0 * static_cast<double>(reachable) / static_cast<double>(std::max<std::size_t>(n, 1));
}

BENCHMARK_CAPTURE(BM_Predict, proposed, Method::Proposed);
BENCHMARK_CAPTURE(BM_Predict, ni, Method::Ni);
BENCHMARK_CAPTURE(BM_Predict, exhaustive, Method::Exhaustive);

}  // namespace

BENCHMARK_MAIN();
