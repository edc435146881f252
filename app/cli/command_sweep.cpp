// `pickline-cli sweep`: evaluates a grid of (F, a_max, J_max, v_c) on the cell with the line
// simulation and writes picks per minute and miss rate per grid point as CSV. The points are
// shared out to --threads std::threads through an atomic counter; the output is in grid order
// and the same for any thread count (each point is its own deterministic simulation).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "command_registry.hpp"
#include "csv_table.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/parameter_sweep.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

struct SweepOptions {
  SimOptions sim;
  std::vector<double> F{400, 450, 500, 550, 600, 650, 700};
  std::vector<double> a_max{1000, 1500, 2000};
  std::vector<double> J_max{15000, 30000};
  std::vector<double> v_c{100, 150, 200};
  unsigned threads{0};
  std::string out_path;
  bool timing{false};
};

struct Point {
  double F, a, J, vc;
};

void check_values(const std::vector<double>& values, const char* option) {
  if (values.empty()) throw UsageError{fmt::format("{}: needs at least one value", option)};
  for (double v : values)
    if (!(v > 0.0) || !std::isfinite(v))
      throw UsageError{fmt::format("{}: values must be finite and > 0, got {}", option, v)};
}

void run_sweep(SweepOptions o) {
  check_values(o.F, "--F");
  check_values(o.a_max, "--amax");
  check_values(o.J_max, "--jmax");
  check_values(o.v_c, "--vc");
  const cell::Cell base = load_cell_option(o.sim.cell_path);
  cell::Cell probe = base;
  sim::SimulationConfig config;
  apply_sim_options(o.sim, probe, config);  // validates the shared flags once
  config.record_events = false;

  std::vector<Point> grid;
  for (double F : o.F)
    for (double a : o.a_max)
      for (double J : o.J_max)
        for (double vc : o.v_c) grid.push_back({F, a, J, vc});
  if (grid.size() > 1'000'000)
    throw UsageError{"--F/--amax/--jmax/--vc: the grid has more than 1000000 points"};

  std::vector<std::string> lines(grid.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next.fetch_add(1); i < grid.size(); i = next.fetch_add(1)) {
      const Point& p = grid[i];
      // The same point evaluation as the GUI's sweep view (core/sim/parameter_sweep.hpp).
      const auto r = sim::simulate_sweep_point(probe, config, {p.F, p.a, p.J, p.vc});
      std::string line = fmt::format("{},{},{},{},", p.F, p.a, p.J, p.vc);
      if (!r.ok()) {
        std::string msg = r.error.message;
        for (char& ch : msg)
          if (ch == ',' || ch == '"' || ch == '\n') ch = ' ';
        line += fmt::format(",,,,,,,{}", msg);
      } else {
        const auto& s = r.stats;
        line += fmt::format("{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},", s.generated, s.picked, s.missed,
                            static_cast<double>(s.missed) / static_cast<double>(s.generated),
                            s.picks_per_minute, s.cycle_mean, s.utilization);
      }
      lines[i] = std::move(line);
    }
  };
  unsigned threads = o.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.threads;
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, grid.size()));
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::string out =
      "F,a_max,J_max,v_c,generated,picked,missed,miss_rate,picks_per_min,cycle_mean_s,utilization,error\n";
  for (const auto& l : lines) out += l + "\n";
  write_output(out, o.out_path, "--out");
  if (o.timing) fmt::print(stderr, "sweep: {} points, {} threads, {:.3f} s\n", grid.size(), threads, elapsed);
}

const CommandRegistration kSweep{[](CLI::App& root) {
  auto o = std::make_shared<SweepOptions>();
  o->sim.count = 300;
  auto* cmd = root.add_subcommand("sweep",
                                  "Simulate a grid of (F, a_max, J_max, v_c): picks/min and miss rate (CSV)");
  add_sim_flags(cmd, o->sim);
  cmd->add_option("--F", o->F, "command velocities F [mm/s], comma separated")->delimiter(',');
  cmd->add_option("--amax", o->a_max, "accelerations a_max [mm/s^2], comma separated")->delimiter(',');
  cmd->add_option("--jmax", o->J_max, "jerks J_max [mm/s^3], comma separated")->delimiter(',');
  cmd->add_option("--vc", o->v_c, "conveyor speeds v_c [mm/s], comma separated")->delimiter(',');
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1u, 256u));
  cmd->add_option("--out", o->out_path, "output CSV (default: standard output)");
  cmd->add_flag("--timing", o->timing, "print the elapsed time on standard error");
  cmd->callback([o] { run_sweep(*o); });
}};

}  // namespace
}  // namespace pickline::cli
