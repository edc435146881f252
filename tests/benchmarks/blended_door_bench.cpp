// Blended door path (issue 12, section 1): speed of the closed-form time model (target <= 200 ns
// per call, it is the inner loop of prediction) and the figure for README: how much shorter a
// pick move is with start = end = 25 % of the top height than with the paper's sequential
// eq. (1), same limits and heights.
// Run: build/tests/pickline_blended_door_bench   (or cmake --build build --target bench)
//      build/tests/pickline_blended_door_bench --figure-only   (just the ratio tables)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "pickline/path/blended_door_path.hpp"
#include "pickline/path/door_path.hpp"

namespace {

using namespace pickline::path;

struct Case {
  double level, up, down;
  ArchHeights arch;
  DoorPathLimits limits;
};

std::vector<Case> random_cases(std::size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Case> v;
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Case c;
    c.limits.level = {400 + 300 * u(rng), 1000 + 1000 * u(rng), 15000 + 35000 * u(rng)};
    c.up = 60 + 90 * u(rng);
    c.down = 60 + 90 * u(rng);
    c.arch = {0.25 * c.up * (0.5 + u(rng)), 0.25 * c.down * (0.5 + u(rng))};
    c.level = 700 * u(rng);
    v.push_back(c);
  }
  return v;
}

void BM_BlendedDoorTimes(benchmark::State& state) {
  const auto cases = random_cases(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ & 4095];
    benchmark::DoNotOptimize(blended_door_times(c.level, c.up, c.down, c.arch, c.limits));
  }
}
BENCHMARK(BM_BlendedDoorTimes)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_BlendedModelTotal(benchmark::State& state) {
  // Prediction's use: heights fixed per move kind, the model precomputed, L varies.
  const auto cases = random_cases(4096);
  std::vector<BlendedDoorModel> models;
  for (const Case& c : cases) models.push_back(make_blended_door_model(c.up, c.down, c.arch, c.limits));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 4095;
    benchmark::DoNotOptimize(models[k].t_total(cases[k].level));
  }
}
BENCHMARK(BM_BlendedModelTotal)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_SequentialDoorTimes(benchmark::State& state) {
  const auto cases = random_cases(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ & 4095];
    benchmark::DoNotOptimize(door_times(c.level, c.up, c.down, 0.0, c.limits));
  }
}
BENCHMARK(BM_SequentialDoorTimes)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_PlanBlendedDoorPath(benchmark::State& state) {
  BlendedDoorInput in;
  in.start = {0.0, -350.0, 0.0};
  in.target_x = -300.0;
  in.target_y = 260.0;
  in.arch = {20.0, 20.0};
  in.limits.level = {450.0, 1000.0, 15000.0};
  for (auto _ : state) benchmark::DoNotOptimize(plan_blended_door_path(in));
}
BENCHMARK(BM_PlanBlendedDoorPath);

// The README figure: Table 1 sets (a)-(e) with their own heights, start = end = 25 % of the top.
void print_figure() {
  struct Set {
    const char* name;
    double f, a, j, height;
  };
  const Set sets[] = {{"(a)", 450, 1000, 15000, 80}, {"(b)", 500, 1250, 20000, 80}, {"(c)", 550, 1500, 25000, 60},
                      {"(d)", 600, 1750, 30000, 70}, {"(e)", 650, 2000, 35000, 70}};
  std::printf("Blended / sequential door time, start = end = 25 %% of the top height, L_up = L_down\n");
  std::printf("set  L_up   L*[mm]  ");
  for (int l = 100; l <= 600; l += 100) std::printf("  L=%d", l);
  std::printf("   mean   (T_seq -> T_blend [s] at L = 100 / 600)\n");
  for (const Set& s : sets) {
    DoorPathLimits lim;
    lim.level = {s.f, s.a, s.j};
    const ArchHeights arch{0.25 * s.height, 0.25 * s.height};
    const BlendedDoorModel m = make_blended_door_model(s.height, s.height, arch, lim);
    std::printf("%-4s %5.0f  %7.1f  ", s.name, s.height, m.level_breakpoint);
    double sum = 0;
    int n = 0;
    for (int l = 100; l <= 600; l += 100) {
      const BlendedDoorTimes t = blended_door_times(l, s.height, s.height, arch, lim);
      std::printf(" %5.3f", t.t_total / t.t_sequential);
    }
    for (int l = 100; l <= 600; l += 10) {
      const BlendedDoorTimes t = blended_door_times(l, s.height, s.height, arch, lim);
      sum += t.t_total / t.t_sequential;
      ++n;
    }
    const BlendedDoorTimes t100 = blended_door_times(100, s.height, s.height, arch, lim);
    const BlendedDoorTimes t600 = blended_door_times(600, s.height, s.height, arch, lim);
    std::printf("  %5.3f   (%.3f -> %.3f / %.3f -> %.3f)\n", sum / n, t100.t_sequential, t100.t_total,
                t600.t_sequential, t600.t_total);
  }
  // Gap to the lower bound for set (a).
  DoorPathLimits lim;
  lim.level = {450, 1000, 15000};
  std::printf("\nSet (a), L_up = L_down = 80, h = 20: gap of the construction to the lower bound [s]\n");
  for (int l : {0, 50, 100, 150, 200, 300, 600}) {
    const BlendedDoorBound b = blended_door_lower_bound(l, 80, 80, ArchHeights{20, 20}, lim);
    std::printf("  L=%3d  T_blend %.4f  T_lb %.4f  gap %.4f (%s)\n", l, b.t_blended, b.t_lower_bound, b.gap,
                to_string(blended_door_times(l, 80, 80, ArchHeights{20, 20}, lim).regime));
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  print_figure();
  if (argc > 1 && std::strcmp(argv[1], "--figure-only") == 0) return 0;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
