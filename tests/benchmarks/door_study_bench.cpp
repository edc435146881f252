// Blended vs sequential door in prediction and in the line (issue 12, section 1, the figures for
// README): with start = end = 25 % of the top height (same limits, same heights),
//   1. the comparison study (resources/comparison_layout.json, 13 sets x 36 cases): the mean pick
//      time T (T_total + wait) of the proposed method, sequential vs blended (target: >= 15 %
//      shorter), and proposed == exhaustive on the blended model;
//   2. the line's zero-miss rate on a regular stream (sim::zero_miss_rate, as `simulate
//      --zero-miss-rate`: 300 workpieces, 0.25/min grid) for the default cell, sequential vs
//      blended (target: rises by at least as much);
// plus the solve time of one blended prediction (Google Benchmark).
// Run: build/tests/pickline_door_study_bench --figure-only   (the figures only, ~1 min)
//      build/tests/pickline_door_study_bench                 (figures, then the benchmarks)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/pick/comparison_study.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/sim/multi_robot.hpp"

namespace {

using namespace pickline;

const std::string kLayout = std::string(PICKLINE_SOURCE_DIR) + "/resources/comparison_layout.json";

struct StudyFigure {
  double mean_sequential{0.0}, mean_blended{0.0};  // pick time over each run's reachable cases [s]
  std::size_t reachable_sequential{0}, reachable_blended{0}, matches{0}, cases{0};
  // Over the cases reachable with both doors (the like-for-like figure) [s]:
  std::size_t common{0};
  double common_pick_sequential{0.0}, common_pick_blended{0.0};    // pick time T = T_total + wait
  double common_total_sequential{0.0}, common_total_blended{0.0};  // motion time T_total
  double common_wait_sequential{0.0}, common_wait_blended{0.0};    // wait at an entry / where the level move clears
};

StudyFigure study(const pick::ComparisonLayout& layout, bool print) {
  pick::ComparisonOptions seq;
  seq.timing_repeats = 1;
  seq.methods = {pick::Method::Proposed};
  pick::ComparisonOptions bl = seq;
  bl.door = path::DoorKind::Blended;  // arch heights: 25 % of each set's heights (the default)
  bl.methods = {pick::Method::Proposed, pick::Method::Exhaustive};
  const pick::ComparisonReport a = pick::run_comparison(layout, seq);
  const pick::ComparisonReport b = pick::run_comparison(layout, bl);
  StudyFigure f;
  if (print) {
    std::printf("Comparison study, proposed method, mean pick time T = T_total + wait over reachable cases [s]\n");
    std::printf("start = end = 25 %% of the top height; same limits and heights\n");
    std::printf("%-7s %6s %6s %6s | %10s %10s %7s\n", "set", "F", "v_c", "L", "sequential", "blended", "ratio");
  }
  for (std::size_t si = 0; si < layout.sets.size(); ++si) {
    const auto& set = layout.sets[si];
    const pick::ComparisonSummary* sa = nullptr;
    const pick::ComparisonSummary* sb = nullptr;
    for (const auto& s : a.summaries)
      if (s.set == set.name && s.method == pick::Method::Proposed) sa = &s;
    for (const auto& s : b.summaries)
      if (s.set == set.name && s.method == pick::Method::Proposed) sb = &s;
    if (print)
      std::printf("%-7s %6.0f %6.0f %6.0f | %10.4f %10.4f %7.3f\n", set.name.c_str(), set.limits.level.max_velocity,
                  set.conveyor_velocity, set.up_height, sa->mean_pick_time, sb->mean_pick_time,
                  sb->mean_pick_time / sa->mean_pick_time);
  }
  double sum_a = 0.0, sum_b = 0.0;
  for (const auto& c : a.cases)
    if (c.result.reachable) sum_a += c.result.pick_time, ++f.reachable_sequential;
  for (const auto& c : b.cases) {
    if (c.method != pick::Method::Proposed) continue;
    ++f.cases;
    f.matches += c.matches_reference ? 1 : 0;
    if (c.result.reachable) sum_b += c.result.pick_time, ++f.reachable_blended;
  }
  f.mean_sequential = sum_a / static_cast<double>(f.reachable_sequential);
  f.mean_blended = sum_b / static_cast<double>(f.reachable_blended);
  // Like for like: a.cases holds one (proposed) entry per case, b.cases two (proposed, exhaustive).
  for (std::size_t i = 0; i < a.cases.size(); ++i) {
    const pick::PredictionResult& ra = a.cases[i].result;
    const pick::PredictionResult& rb = b.cases[2 * i].result;
    if (!ra.reachable || !rb.reachable) continue;
    ++f.common;
    f.common_pick_sequential += ra.pick_time, f.common_pick_blended += rb.pick_time;
    f.common_total_sequential += ra.t_total, f.common_total_blended += rb.t_total;
    f.common_wait_sequential += ra.wait_time, f.common_wait_blended += rb.wait_time;
  }
  const double n = static_cast<double>(std::max<std::size_t>(f.common, 1));
  for (double* v : {&f.common_pick_sequential, &f.common_pick_blended, &f.common_total_sequential,
                    &f.common_total_blended, &f.common_wait_sequential, &f.common_wait_blended})
    *v /= n;
  return f;
}

void print_figures() {
  const pick::LayoutLoadResult loaded = pick::load_comparison_layout(kLayout);
  if (!loaded.ok()) {
    std::printf("layout: %s\n", loaded.error.message.c_str());
    return;
  }
  const StudyFigure f = study(loaded.layout, true);
  std::printf("all sets, each run's reachable cases: sequential %.4f s (%zu reachable), blended %.4f s (%zu "
              "reachable): %.1f %% shorter (target >= 15 %%); blended proposed == exhaustive in %zu/%zu cases\n",
              f.mean_sequential, f.reachable_sequential, f.mean_blended, f.reachable_blended,
              100.0 * (1.0 - f.mean_blended / f.mean_sequential), f.matches, f.cases);
  std::printf("the %zu cases reachable with both: pick time %.4f -> %.4f s (%.1f %% shorter), motion time "
              "T_total %.4f -> %.4f s (%.1f %% shorter), wait %.4f -> %.4f s\n\n",
              f.common, f.common_pick_sequential, f.common_pick_blended,
              100.0 * (1.0 - f.common_pick_blended / f.common_pick_sequential), f.common_total_sequential,
              f.common_total_blended, 100.0 * (1.0 - f.common_total_blended / f.common_total_sequential),
              f.common_wait_sequential, f.common_wait_blended);

  // The line: default cell (Table 1 (a) limits, 80 mm heights), regular stream.
  sim::SimulationConfig config;
  config.count = 300;
  config.seed = 1;
  config.stream.kind = sim::StreamKind::Regular;
  config.record_events = false;
  cell::Cell seq;
  cell::Cell bl = seq;
  bl.heights.door = path::DoorKind::Blended;
  bl.heights.pick_arch = {0.25 * bl.heights.down_height, 0.25 * bl.heights.down_height};
  bl.heights.place_arch = {0.25 * bl.heights.up_height, 0.25 * bl.heights.up_height};
  std::printf("Line, default cell, regular stream, 300 workpieces, 0.25/min grid (simulate --zero-miss-rate)\n");
  double rates[2]{};
  for (int k = 0; k < 2; ++k) {
    const cell::Cell& c = k == 0 ? seq : bl;
    const sim::ZeroMissRate z = sim::zero_miss_rate({c}, config, sim::ClaimStrategy::UpstreamFirst, 0.25, 120.0);
    if (!z.ok()) {
      std::printf("  %s: %s\n", k == 0 ? "sequential" : "blended", z.error.message.c_str());
      return;
    }
    rates[k] = z.rate;
    std::printf("  %-10s zero-miss rate %6.2f /min, first miss %6.2f /min (%zu runs)\n",
                k == 0 ? "sequential" : "blended", z.rate, z.first_miss, z.runs);
  }
  std::printf("  blended / sequential = %.3f (+%.1f %%; the pick time shortened by %.1f %%)\n\n", rates[1] / rates[0],
              100.0 * (rates[1] / rates[0] - 1.0), 100.0 * (1.0 - f.mean_blended / f.mean_sequential));
}

// One prediction of the comparison study's first case, Table 1 (a), each door model.
pick::PredictionInput study_case(path::DoorKind door) {
  pick::PredictionInput in;
  in.effector = {0.0, -300.0};
  in.workpiece = {-500.0, 300.0};
  in.limits.level = {450.0, 1000.0, 15000.0};
  in.area.base = {0.0, -400.0};
  in.area.r_min = 50.0;
  in.area.r_max = 800.0;
  in.area.x_min = -600.0;
  in.area.x_max = 600.0;
  in.door = door;
  in.arch = {20.0, 20.0};
  return in;
}

void BM_PredictProposed(benchmark::State& state) {
  const pick::PredictionInput in = study_case(state.range(0) ? path::DoorKind::Blended : path::DoorKind::Sequential);
  for (auto _ : state) benchmark::DoNotOptimize(pick::predict(in, pick::Method::Proposed));
  state.SetLabel(state.range(0) ? "blended" : "sequential");
}
BENCHMARK(BM_PredictProposed)->Arg(0)->Arg(1)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

int main(int argc, char** argv) {
  print_figures();
  if (argc > 1 && std::strcmp(argv[1], "--figure-only") == 0) return 0;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
