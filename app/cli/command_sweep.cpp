// `pickline-cli sweep`: evaluates a grid of (F, a_max, J_max, v_c) on the cell with the line
// simulation and writes picks per minute and miss rate per grid point as CSV. The points are
// shared out to --threads std::threads through an atomic counter; the output is in grid order
// and the same for any thread count (each point is its own deterministic simulation).
// `--shard K/N` evaluates only shard K's contiguous rows and writes a part file that `sweep-merge`
// joins into the single run's output, byte for byte (shard_parts.hpp, docs/sharding.md).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <system_error>
#include <string>
#include <thread>
#include <vector>

#include "cli_limits.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "csv_table.hpp"
#include "option_values.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/pick/prediction_input.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/parameter_sweep.hpp"
#include "shard_parts.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

struct SweepOptions {
  SimOptions sim;
  // Lists as typed (each text may hold several comma-separated values); empty: the default.
  std::vector<std::string> F_text, a_max_text, J_max_text, v_c_text;
  std::optional<std::string> threads_text, out_path, shard_text;
  bool timing{false};
};

struct Point {
  double F, a, J, vc;
};

// A list option: the default when absent, else every value parsed and in [lo, hi] (the range the
// core accepts for the quantity; whether a cell takes it, e.g. v_c < F, is decided per grid point).
std::vector<double> list_values(const std::vector<std::string>& texts, bool given, std::vector<double> fallback,
                                const char* option, double lo, double hi, const char* unit) {
  if (!given) return fallback;
  std::vector<double> values;
  for (const std::string& t : texts) {
    for (double v : real_list_option(option, t, limits::kMaxSweepListValues - values.size())) {
      if (!(v >= lo && v <= hi))
        throw UsageError{fmt::format("{}: values must be in [{:g}, {:g}] {}, got {:g} (in {})", option, lo, hi, unit, v,
                                     quote_value(t))};
      values.push_back(v);
    }
  }
  if (values.empty()) throw UsageError{fmt::format("{}: needs at least one value", option)};
  return values;
}

// What a worker thread caught, with the grid point it was working on. `fixed` is used when the
// cause must not allocate (out of memory), `text` otherwise.
struct WorkerFailure {
  std::size_t point{0};
  const char* fixed{nullptr};
  std::string text;
  [[nodiscard]] std::string cause() const { return fixed ? fixed : text; }
};

// Called in a catch block: the message of the exception being handled.
std::string describe_current_exception() {
  try {
    throw;
  } catch (const UsageError& e) {
    return e.message;
  } catch (const CommandFailure& e) {
    return e.message;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

void run_sweep(const SweepOptions& o, const CLI::App& cmd) {
  SimOptions sim = o.sim;
  parse_sim_numbers(sim, limits::kMaxSweepWorkpieces);
  const std::string out_path = path_option("--out", o.out_path);
  const std::vector<double> F = list_values(o.F_text, cmd.count("--F") > 0, {400, 450, 500, 550, 600, 650, 700}, "--F",
                                            motion::kMinLimit, motion::kMaxVelocityLimit, "mm/s");
  const std::vector<double> a_max = list_values(o.a_max_text, cmd.count("--amax") > 0, {1000, 1500, 2000}, "--amax",
                                                motion::kMinLimit, motion::kMaxAccelerationLimit, "mm/s^2");
  const std::vector<double> J_max = list_values(o.J_max_text, cmd.count("--jmax") > 0, {15000, 30000}, "--jmax",
                                                motion::kMinLimit, motion::kMaxJerkLimit, "mm/s^3");
  const std::vector<double> v_c = list_values(o.v_c_text, cmd.count("--vc") > 0, {100, 150, 200}, "--vc",
                                              pick::kMinConveyorVelocity, pick::kMaxConveyorVelocity, "mm/s");
  const unsigned requested_threads =
      o.threads_text ? static_cast<unsigned>(integer_option("--threads", *o.threads_text, 1, limits::kMaxSweepThreads))
                     : 0;

  // The size of the work is known before anything is allocated: each list has at most 1,000
  // values, so the product fits in 64 bits.
  const std::uint64_t points = static_cast<std::uint64_t>(F.size()) * a_max.size() * J_max.size() * v_c.size();
  if (points > limits::kMaxSweepPoints)
    throw UsageError{fmt::format("--F/--amax/--jmax/--vc: the grid has {} x {} x {} x {} = {} points, more than the "
                                 "limit of {}",
                                 F.size(), a_max.size(), J_max.size(), v_c.size(), points, limits::kMaxSweepPoints)};
  if (points * sim.count > limits::kMaxSweepWorkpieces)
    throw UsageError{fmt::format("--count: {} workpieces x {} grid points = {} simulated workpieces, more than the "
                                 "limit of {} (use --count <= {} or a smaller grid)",
                                 sim.count, points, points * sim.count, limits::kMaxSweepWorkpieces,
                                 limits::kMaxSweepWorkpieces / points)};

  const std::optional<ShardSpec> shard =
      o.shard_text ? std::optional<ShardSpec>(shard_option("--shard", *o.shard_text)) : std::nullopt;
  if (shard && out_path.empty())
    throw UsageError{"--shard: needs --out FILE (the part file that sweep-merge joins)"};
  const cell::Cell base = load_cell_option(sim.cell_path);
  cell::Cell probe = base;
  sim::SimulationConfig config;
  apply_sim_options(sim, probe, config);  // validates the shared flags once
  config.record_events = false;

  std::vector<Point> grid;
  grid.reserve(static_cast<std::size_t>(points));
  for (double f : F)
    for (double a : a_max)
      for (double j : J_max)
        for (double vc : v_c) grid.push_back({f, a, j, vc});

  // The rows this run evaluates: all, or shard K's contiguous block.
  const RowRange rows = shard ? shard_rows(*shard, grid.size()) : RowRange{0, grid.size()};
  std::vector<std::string> lines(grid.size());
  std::atomic<std::size_t> next{rows.first};
  const std::size_t row_end = rows.first + rows.count;
  std::atomic<bool> stop{false};
  std::mutex failure_mutex;
  std::optional<WorkerFailure> failure;
  // Every exception stays inside its thread (one escaping a std::thread calls std::terminate):
  // the first one is kept with its grid point, the other workers stop at their next point.
  auto worker = [&]() noexcept {
    std::size_t i = 0;
    try {
      for (i = next.fetch_add(1); i < row_end && !stop.load(); i = next.fetch_add(1)) {
        const Point& p = grid[i];
        // The same point evaluation as the GUI's sweep view (core/sim/parameter_sweep.hpp).
        const auto r = sim::simulate_sweep_point(probe, config, {p.F, p.a, p.J, p.vc});
        std::string line = fmt::format("{},{},{},{},", p.F, p.a, p.J, p.vc);
        if (!r.ok()) {
          std::string msg = r.error.message;
          for (char& ch : msg)
            if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') ch = ' ';
          line += fmt::format(",,,,,,,{}", msg);
        } else {
          const auto& s = r.stats;
          const std::string where = fmt::format("grid point {}", i + 1);
          line += fmt::format("{},{},{},{},{},{},{},", s.generated, s.picked, s.missed,
                              finite_text(static_cast<double>(s.missed) / static_cast<double>(s.generated),
                                          where + " miss_rate", 9),
                              finite_text(s.picks_per_minute, where + " picks_per_min", 9),
                              finite_text(s.cycle_mean, where + " cycle_mean_s", 9),
                              finite_text(s.utilization, where + " utilization", 9));
        }
        lines[i] = std::move(line);
      }
    } catch (...) {
      // Nothing may escape (std::terminate): not even a bad_alloc while describing the failure.
      WorkerFailure f{i, nullptr, {}};
      try {
        throw;
      } catch (const std::bad_alloc&) {
        f.fixed = "out of memory (std::bad_alloc)";
      } catch (...) {
        try {
          f.text = describe_current_exception();
        } catch (...) {
          f.fixed = "an exception whose message could not be stored";
        }
      }
      stop.store(true);
      const std::lock_guard lock(failure_mutex);
      if (!failure || i < failure->point) failure = std::move(f);
    }
  };
  unsigned threads = requested_threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : requested_threads;
  threads = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, rows.count)));
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error&) {
      break;  // no more threads available: the ones running (and this one) share the grid
    }
  }
  worker();
  for (auto& t : pool) t.join();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (failure) {
    const Point& p = grid[std::min(failure->point, grid.size() - 1)];
    throw CommandFailure{fmt::format("sweep: grid point {} (F={}, a_max={}, J_max={}, v_c={}) failed: {}",
                                     failure->point + 1, p.F, p.a, p.J, p.vc, failure->cause())};
  }

  const std::string header =
      "F,a_max,J_max,v_c,generated,picked,missed,miss_rate,picks_per_min,cycle_mean_s,utilization,error\n";
  std::string out;
  if (shard) {
    // Everything the rows depend on: the cell and config as applied, and the four lists.
    std::string canonical = "sweep\n" + canonical_run_text(probe, config);
    for (const auto* list : {&F, &a_max, &J_max, &v_c}) {
      canonical += "list";
      for (double v : *list) canonical += fmt::format(" {}", v);
      canonical += "\n";
    }
    out = part_line("sweep", fingerprint(canonical), *shard, rows, grid.size(), 1);
  }
  out += header;
  out.reserve(out.size() + rows.count * 96);
  for (std::size_t i = rows.first; i < row_end; ++i) out += lines[i] + "\n";
  write_output(out, out_path, "--out");
  if (o.timing)
    fmt::print(stderr, "sweep: {} points, {} threads, {:.3f} s\n", rows.count, pool.size() + 1, elapsed);
}

const CommandRegistration kSweep{[](CLI::App& root) {
  auto o = std::make_shared<SweepOptions>();
  o->sim.count = 300;
  auto* cmd = root.add_subcommand("sweep",
                                  "Simulate a grid of (F, a_max, J_max, v_c): picks/min and miss rate (CSV)");
  add_sim_flags(cmd, o->sim);
  cmd->add_option("--F", o->F_text, "command velocities F [mm/s], comma separated");
  cmd->add_option("--amax", o->a_max_text, "accelerations a_max [mm/s^2], comma separated");
  cmd->add_option("--jmax", o->J_max_text, "jerks J_max [mm/s^3], comma separated");
  cmd->add_option("--vc", o->v_c_text, "conveyor speeds v_c [mm/s], comma separated");
  add_text_option(cmd, "--threads", o->threads_text, "worker threads, 1 to 256 (default: all cores)");
  add_text_option(cmd, "--out", o->out_path, "output CSV (default: standard output)");
  add_text_option(cmd, "--shard", o->shard_text,
                  "evaluate only shard K of N (K/N, 1 <= K <= N <= 10000) and write a part file for sweep-merge to --out");
  cmd->add_flag("--timing", o->timing, "print the elapsed time on standard error");
  cmd->callback([o, cmd] { run_sweep(*o, *cmd); });
}};

}  // namespace
}  // namespace pickline::cli
