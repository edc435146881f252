// `pickline-cli optimize --target-rate R | --maximize-rate`: the throughput optimizer (issue 12
// section 5, docs/optimizer.md). It searches the level-move limits (F, a_max, J_max) inside the box
// the robot's joints allow, the scheduling policy and the door model, with the existing line
// simulation as the only model:
//   1. grid: every design of (door x policy x the cell's own limits + levels^3 limits) gets its
//      zero-miss rate by bisection on the rate grid k * --rate-step (parallel over --threads; split
//      into deterministic shards with --shard K/N, merged by sweep-merge, read back with --grid);
//   2. choice: (a) --target-rate R: the designs whose zero-miss rate is >= R, lowest wear first;
//      (b) --maximize-rate: the designs with the highest zero-miss rate R*, lowest wear first;
//   3. refinement: from each of the 3 lowest-wear candidates, coordinate bisection lowers the
//      limits one at a time while R (or R*) is still run with no miss; the lowest wear wins;
//   4. verification: the chosen cell (read back from --out-cell when given) is simulated once
//      more at the rate, and that run's figures are printed.
// Everything is deterministic (the stream is seeded, the search has no randomness) and bounded
// (--max-evaluations caps the simulations; the grid's need is checked before it starts).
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
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "cli_limits.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/sim/throughput_optimizer.hpp"
#include "shard_parts.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

struct OptimizeOptions {
  SimOptions sim;
  std::optional<std::string> target_text, out_cell_text, out_text, levels_text, rate_step_text, max_rate_text,
      tolerance_text, max_evaluations_text, threads_text, shard_text, grid_out_text, grid_text, range_F_text,
      range_a_text, range_J_text;
  bool maximize{false};
  bool timing{false};
};

constexpr int kDefaultLevels = 4;
constexpr int kMaxLevels = 8;
constexpr double kDefaultRateStep = 0.25;
constexpr double kDefaultMaxRate = 240.0;
constexpr double kDefaultTolerance = 0.01;
constexpr int kRefineRounds = 3;
//! Candidates the refinement starts from (the lowest-wear ones; a candidate whose grid rate is
//! >= R but that misses at R itself, possible when misses are not monotone in the rate, is skipped).
constexpr std::size_t kMaxStarts = 3;

constexpr const char* kGridMagic = "# pickline-optimize-grid format=1";
constexpr const char* kGridHeader =
    "index,source,door,policy,F,a_max,J_max,zero_miss_rate,k,saturated,runs,picked,picks_per_min,cycle_mean_s,"
    "utilization";

const cell::SchedulingPolicy kAllPolicies[] = {cell::SchedulingPolicy::Fifo, cell::SchedulingPolicy::EarliestDeadline,
                                               cell::SchedulingPolicy::ShortestTime, cell::SchedulingPolicy::Horizon};

// A file name in a message, whole (up to 1024 characters, control characters escaped).
std::string shown_path(const std::string& path) { return "'" + escape_text(path, 1024) + "'"; }

std::optional<cell::SchedulingPolicy> policy_from_text(std::string_view name) {
  for (const auto p : kAllPolicies)
    if (cell::to_string(p) == name) return p;
  return std::nullopt;
}

// One design of the grid and what its bisection found.
struct GridRow {
  std::size_t index{0};
  bool from_cell{false};  // the cell's own limits (else a grid point)
  sim::Design design;
  double rate{0.0};
  std::size_t k{0};
  bool saturated{false};
  std::size_t runs{0};
  std::size_t picked{0};
  double picks_per_min{0.0}, cycle_mean{0.0}, utilization{0.0};
};

std::string row_text(const GridRow& r) {
  const auto& m = r.design.limits;
  const std::string where = fmt::format("design {}", r.index + 1);
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.index, r.from_cell ? "cell" : "grid",
                     sim::to_string(r.design.door), cell::to_string(r.design.policy),
                     finite_text(m.max_velocity, where + " F"), finite_text(m.max_acceleration, where + " a_max"),
                     finite_text(m.max_jerk, where + " J_max"), finite_text(r.rate, where + " rate"), r.k,
                     r.saturated ? 1 : 0, r.runs, r.picked, finite_text(r.picks_per_min, where + " picks_per_min"),
                     finite_text(r.cycle_mean, where + " cycle_mean_s"),
                     finite_text(r.utilization, where + " utilization"));
}

// The grid file's rows back (the single run goes through this too, so that a run from a merged
// grid file and a single run choose from bit-identical numbers).
std::vector<GridRow> parse_grid(const std::string& text, const std::string& preamble, const std::vector<sim::Design>& designs,
                                const std::string& source) {
  const auto bad = [&](std::size_t line, const std::string& why) {
    return UsageError{fmt::format("--grid: {} line {}: {}", shown_path(source), line, why)};
  };
  if (text.compare(0, preamble.size(), preamble) != 0) {
    if (text.rfind("# pickline-part ", 0) == 0)
      throw UsageError{fmt::format("--grid: {} is one part of a sharded grid: join the parts with "
                                   "`pickline-cli sweep-merge part_*.csv --out grid.csv` first",
                                   shown_path(source))};
    if (text.rfind(kGridMagic, 0) == 0)
      throw UsageError{fmt::format("--grid: {} was made with another cell, other options or another version "
                                   "(its fingerprint differs from this run's: {})",
                                   shown_path(source), preamble.substr(0, preamble.find('\n')))};
    throw UsageError{fmt::format("--grid: {} is not a grid file of `optimize --grid-out` (line 1 must start with '{}')",
                                 shown_path(source), kGridMagic)};
  }
  std::vector<GridRow> rows;
  rows.reserve(designs.size());
  std::size_t pos = preamble.size();
  std::size_t line = 3;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) throw bad(line, "the last line has no end (the file is cut short)");
    const std::string_view l = std::string_view(text).substr(pos, eol - pos);
    pos = eol + 1;
    std::vector<std::string_view> f;
    for (std::size_t at = 0;;) {
      const std::size_t c = l.find(',', at);
      f.push_back(l.substr(at, c == std::string_view::npos ? std::string_view::npos : c - at));
      if (c == std::string_view::npos) break;
      at = c + 1;
    }
    if (f.size() != 15) throw bad(line, fmt::format("{} fields, 15 expected", f.size()));
    const std::size_t i = rows.size();
    if (i >= designs.size()) throw bad(line, fmt::format("more rows than the {} designs of this run", designs.size()));
    auto integer = [&](std::string_view v, const char* what) {
      const UnsignedParse p = parse_unsigned(v);
      if (!p.value) throw bad(line, fmt::format("{} {} {}", what, quote_value(v), p.problem));
      return static_cast<std::size_t>(*p.value);
    };
    auto real = [&](std::string_view v, const char* what) {
      const RealParse p = parse_real(v);
      if (!p.value) throw bad(line, fmt::format("{} {} {}", what, quote_value(v), p.problem));
      return *p.value;
    };
    GridRow r;
    r.index = integer(f[0], "index");
    if (r.index != i) throw bad(line, fmt::format("index {} where {} belongs (rows out of order)", r.index, i));
    r.from_cell = f[1] == "cell";
    const auto door = sim::door_model_from_string(f[2]);
    const auto policy = policy_from_text(f[3]);
    if (!door || !policy) throw bad(line, "unknown door model or policy");
    r.design = {{real(f[4], "F"), real(f[5], "a_max"), real(f[6], "J_max")}, *policy, *door};
    if (!(r.design == designs[i]))
      throw bad(line, "the design differs from this run's design of the same index");
    r.rate = real(f[7], "zero_miss_rate");
    r.k = integer(f[8], "k");
    r.saturated = integer(f[9], "saturated") != 0;
    r.runs = integer(f[10], "runs");
    r.picked = integer(f[11], "picked");
    r.picks_per_min = real(f[12], "picks_per_min");
    r.cycle_mean = real(f[13], "cycle_mean_s");
    r.utilization = real(f[14], "utilization");
    rows.push_back(r);
    ++line;
  }
  if (rows.size() != designs.size())
    throw UsageError{fmt::format("--grid: {} has {} rows, this run has {} designs (the file is cut short)",
                                 shown_path(source), rows.size(), designs.size())};
  return rows;
}

// Called in a catch block: the message of the exception being handled.
std::string current_exception_text() {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    return "out of memory (std::bad_alloc)";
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

std::string design_text(const sim::Design& d) {
  return fmt::format("F={} a_max={} J_max={} policy={} door={}", d.limits.max_velocity, d.limits.max_acceleration,
                     d.limits.max_jerk, cell::to_string(d.policy), sim::to_string(d.door));
}

// Evaluates the designs [first, first + count) with `threads` workers; rows[i].index etc. set.
void evaluate_grid(const cell::Cell& cell, const sim::SimulationConfig& config, const sim::RateGrid& grid,
                   const std::vector<sim::Design>& designs, const std::vector<bool>& from_cell, std::size_t first,
                   std::size_t count, unsigned threads, std::vector<std::string>& lines) {
  std::atomic<std::size_t> next{first};
  std::atomic<bool> stop{false};
  std::mutex failure_mutex;
  std::optional<std::pair<std::size_t, std::string>> failure;
  const std::size_t end = first + count;
  auto worker = [&]() noexcept {
    std::size_t i = first;
    try {
      for (i = next.fetch_add(1); i < end && !stop.load(); i = next.fetch_add(1)) {
        const sim::ZeroMissBisection z = sim::zero_miss_rate_bisection(sim::apply_design(cell, designs[i]), config, grid);
        if (!z.ok()) throw UsageError{"--cell: " + z.error.message};
        GridRow r;
        r.index = i;
        r.from_cell = from_cell[i];
        r.design = designs[i];
        r.rate = z.rate;
        r.k = z.k;
        r.saturated = z.saturated;
        r.runs = z.runs;
        r.picked = z.at_rate.picked;
        r.picks_per_min = z.at_rate.picks_per_minute;
        r.cycle_mean = z.at_rate.cycle_mean;
        r.utilization = z.at_rate.utilization;
        lines[i] = row_text(r);
      }
    } catch (...) {
      std::string text;
      try {
        text = current_exception_text();
      } catch (...) {
        text = "an exception whose message could not be stored";
      }
      stop.store(true);
      try {
        const std::lock_guard lock(failure_mutex);
        if (!failure || i < failure->first) failure.emplace(i, std::move(text));
      } catch (...) {
      }
    }
  };
  threads = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, count)));
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error&) {
      break;
    }
  }
  worker();
  for (auto& t : pool) t.join();
  if (failure)
    throw CommandFailure{fmt::format("optimize: design {} ({}) failed: {}", failure->first + 1,
                                     design_text(designs[std::min(failure->first, designs.size() - 1)]),
                                     failure->second)};
}

// "LO,HI" of a --range-* option, inside [floor, ceiling] (ceiling: the joint bound).
std::pair<double, double> range_option(const char* option, const std::string& text, double floor, double ceiling,
                                       const char* unit, const char* floor_reason) {
  const std::vector<double> v = real_list_option(option, text, 2);
  if (v.size() != 2) throw UsageError{fmt::format("{}: expected LO,HI (two numbers) in {}, got {}", option, unit, quote_value(text))};
  if (!(v[0] <= v[1])) throw UsageError{fmt::format("{}: LO must be <= HI, got {}", option, quote_value(text))};
  if (!(v[0] >= floor))
    throw UsageError{fmt::format("{}: LO must be >= {:g} {} ({}), got {:g}", option, floor, unit, floor_reason, v[0])};
  if (!(v[1] <= ceiling))
    throw UsageError{fmt::format("{}: HI must be <= {:g} {} (the bound the robot's joints allow, docs/optimizer.md), "
                                 "got {:g}",
                                 option, ceiling, unit, v[1])};
  return {v[0], v[1]};
}

nlohmann::ordered_json design_json(const sim::Design& d, const sim::LimitBox& box) {
  nlohmann::ordered_json j;
  j["F"] = d.limits.max_velocity;
  j["a_max"] = d.limits.max_acceleration;
  j["J_max"] = d.limits.max_jerk;
  j["policy"] = std::string(cell::to_string(d.policy));
  j["door"] = std::string(sim::to_string(d.door));
  j["wear"] = sim::wear_index(d.limits, box);
  return j;
}

void run_optimize(const OptimizeOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  SimOptions so = o.sim;
  parse_sim_numbers(so, limits::kMaxOptimizeCount);
  if (so.rate_text)
    throw UsageError{"--rate: not used by optimize (the rate is what it searches: --target-rate R or --maximize-rate)"};
  const std::optional<ShardSpec> shard =
      o.shard_text ? std::optional<ShardSpec>(shard_option("--shard", *o.shard_text)) : std::nullopt;
  const std::string grid_out = path_option("--grid-out", o.grid_out_text);
  const std::string grid_in = path_option("--grid", o.grid_text);
  const std::string out_cell = path_option("--out-cell", o.out_cell_text);
  const std::string out_json = path_option("--out", o.out_text);
  if (shard) {
    if (grid_out.empty()) throw UsageError{"--shard: needs --grid-out FILE (the part file that sweep-merge joins)"};
    if (o.target_text || o.maximize)
      throw UsageError{"--shard: a shard only evaluates its grid designs; leave out --target-rate / --maximize-rate "
                       "and run `optimize --grid MERGED.csv --target-rate R` (or --maximize-rate) after sweep-merge"};
    if (!grid_in.empty()) throw UsageError{"--shard: not available with --grid (the grid is already evaluated)"};
    if (!out_cell.empty()) throw UsageError{"--out-cell: not available with --shard (a shard chooses nothing)"};
  } else if (o.target_text.has_value() == o.maximize) {
    throw UsageError{"--target-rate/--maximize-rate: give exactly one: --target-rate R (lowest limits that reach R "
                     "with no miss) or --maximize-rate (highest zero-miss rate)"};
  }
  if (!grid_in.empty() && !grid_out.empty()) throw UsageError{"--grid-out: not available with --grid"};

  cell::Cell base = load_cell_option(so.cell_path);
  sim::SimulationConfig config;
  apply_sim_options(so, base, config);
  config.record_events = false;
  if (auto v = base.validate(); !v.ok()) throw UsageError{"--cell: " + v.message};

  const int levels =
      o.levels_text ? static_cast<int>(integer_option("--levels", *o.levels_text, 1, kMaxLevels)) : kDefaultLevels;
  sim::RateGrid grid;
  grid.step = o.rate_step_text ? real_option("--rate-step", *o.rate_step_text, 1e-3, 1000.0, "/min") : kDefaultRateStep;
  grid.max_rate = o.max_rate_text ? real_option("--max-rate", *o.max_rate_text, grid.step, 60000.0, "/min")
                                  : std::max(kDefaultMaxRate, grid.step);
  if (grid.max_rate / grid.step > 1e6)
    throw UsageError{fmt::format("--rate-step: --max-rate / --rate-step must be at most 1e6 grid rates, got {:g}",
                                 grid.max_rate / grid.step)};
  const double tolerance =
      o.tolerance_text ? real_option("--tolerance", *o.tolerance_text, 1e-3, 0.5, "(relative)") : kDefaultTolerance;
  const std::size_t cap = o.max_evaluations_text
                              ? static_cast<std::size_t>(integer_option("--max-evaluations", *o.max_evaluations_text, 1,
                                                                        limits::kMaxOptimizeEvaluations))
                              : limits::kDefaultOptimizeEvaluations;
  const unsigned threads =
      o.threads_text ? static_cast<unsigned>(integer_option("--threads", *o.threads_text, 1, limits::kMaxSweepThreads))
                     : std::max(1u, std::thread::hardware_concurrency());
  double target = 0.0;
  if (o.target_text) {
    target = real_option("--target-rate", *o.target_text, 1e-3, 60000.0, "/min");
    if (target > grid.max_rate)
      throw UsageError{fmt::format("--target-rate: must be at most --max-rate ({:g} /min: the highest rate the grid "
                                   "tries), got {:g}",
                                   grid.max_rate, target)};
  }

  // The search box: the joint-derived bounds, narrowed by --range-* (never widened beyond them).
  const sim::LimitBox joint_box = sim::joint_limit_box(base);
  sim::LimitBox box = joint_box;
  if (o.range_F_text) {
    const auto [lo, hi] = range_option("--range-F", *o.range_F_text, sim::lowest_velocity(base),
                                       joint_box.upper.max_velocity, "mm/s", "1.1 x the belt speed v_c");
    box.lower.max_velocity = lo;
    box.upper.max_velocity = hi;
  }
  if (o.range_a_text) {
    const auto [lo, hi] = range_option("--range-amax", *o.range_a_text, motion::kMinLimit,
                                       joint_box.upper.max_acceleration, "mm/s^2", "the smallest limit");
    box.lower.max_acceleration = lo;
    box.upper.max_acceleration = hi;
  }
  if (o.range_J_text) {
    const auto [lo, hi] = range_option("--range-jmax", *o.range_J_text, motion::kMinLimit, joint_box.upper.max_jerk,
                                       "mm/s^3", "the smallest limit");
    box.lower.max_jerk = lo;
    box.upper.max_jerk = hi;
  }
  if (auto v = box.validate(); !v.ok()) throw UsageError{"--range: " + v.message};

  // The designs, in a fixed order: door, policy, then the cell's own limits and the grid.
  std::vector<cell::SchedulingPolicy> policies;
  if (so.policy.empty()) policies.assign(std::begin(kAllPolicies), std::end(kAllPolicies));
  else policies.push_back(base.strategy.policy);
  // --door restricts the search to that model (as --policy does for the policy).
  const sim::DoorModel base_door =
      base.heights.door == path::DoorKind::Blended ? sim::DoorModel::Blended : sim::DoorModel::Sequential;
  const std::vector<sim::DoorModel> doors =
      so.door.empty() ? sim::door_models(base) : std::vector<sim::DoorModel>{base_door};
  const auto F_levels = sim::geometric_levels(box.lower.max_velocity, box.upper.max_velocity, levels);
  const auto a_levels = sim::geometric_levels(box.lower.max_acceleration, box.upper.max_acceleration, levels);
  const auto J_levels = sim::geometric_levels(box.lower.max_jerk, box.upper.max_jerk, levels);
  std::vector<sim::Design> designs;
  std::vector<bool> from_cell;
  for (const auto door : doors)
    for (const auto policy : policies) {
      designs.push_back({base.motion, policy, door});
      from_cell.push_back(true);
      for (double F : F_levels)
        for (double a : a_levels)
          for (double J : J_levels) {
            designs.push_back({{F, a, J}, policy, door});
            from_cell.push_back(false);
          }
    }

  // Bounded work, checked before anything runs.
  const RowRange rows_here = shard ? shard_rows(*shard, designs.size()) : RowRange{0, designs.size()};
  const std::size_t grid_bound = (grid_in.empty() ? rows_here.count : 0) * grid.bisection_runs();
  const std::size_t final_bound = shard ? 0 : grid.bisection_runs() + 1;
  if (grid_bound + final_bound > cap)
    throw UsageError{fmt::format(
        "--max-evaluations: the grid needs up to {} simulations ({} designs x {} bisection runs){}, more than the cap "
        "of {}; raise --max-evaluations or lower --levels (now {}), the policies (--policy) or the rate grid "
        "(--rate-step, --max-rate)",
        grid_bound + final_bound, grid_in.empty() ? rows_here.count : 0, grid.bisection_runs(),
        final_bound ? fmt::format(" + {} for the result", final_bound) : std::string(), cap, levels)};

  // The grid file's preamble carries the fingerprint of everything its rows depend on.
  std::string canonical = "optimize-grid\n" + canonical_run_text(base, config);
  canonical += fmt::format("box {} {} {} {} {} {}\nlevels {}\nrate_grid {} {}\n", box.lower.max_velocity,
                           box.upper.max_velocity, box.lower.max_acceleration, box.upper.max_acceleration,
                           box.lower.max_jerk, box.upper.max_jerk, levels, grid.step, grid.max_rate);
  for (const auto& d : designs) canonical += design_text(d) + "\n";
  const std::string fp = fingerprint(canonical);
  const std::string preamble =
      fmt::format("{} fingerprint={} designs={}\n{}\n", kGridMagic, fp, designs.size(), kGridHeader);

  std::string grid_text;
  std::string grid_source = "(this run)";
  if (!grid_in.empty()) {
    grid_text = read_input_file(grid_in, "--grid", limits::kMaxInputBytes);
    grid_source = grid_in;
  } else {
    std::vector<std::string> lines(designs.size());
    evaluate_grid(base, config, grid, designs, from_cell, rows_here.first, rows_here.count, threads, lines);
    std::string body;
    for (std::size_t i = rows_here.first; i < rows_here.first + rows_here.count; ++i) body += lines[i] + "\n";
    if (shard) {
      write_output(part_line("optimize", fp, *shard, rows_here, designs.size(), 2) + preamble + body, grid_out,
                   "--grid-out");
      nlohmann::ordered_json j;
      j["shard"] = fmt::format("{}/{}", shard->k, shard->n);
      j["designs"] = rows_here.count;
      j["first_design"] = rows_here.first + 1;
      j["of_designs"] = designs.size();
      j["fingerprint"] = fp;
      j["grid_out"] = grid_out;
      write_output(checked_dump(j, 2) + "\n", out_json, "--out");
      if (o.timing)
        fmt::print(stderr, "optimize: shard {}/{}: {} designs, {:.3f} s\n", shard->k, shard->n, rows_here.count,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      return;
    }
    grid_text = preamble + body;
    if (!grid_out.empty()) write_output(grid_text, grid_out, "--grid-out");
  }
  const std::vector<GridRow> rows = parse_grid(grid_text, preamble, designs, grid_source);
  std::size_t grid_runs = 0;
  for (const auto& r : rows) grid_runs += r.runs;

  // Choice: candidates in order of wear (then index).
  const bool maximize = o.maximize;
  double rate = target;
  if (maximize) {
    rate = 0.0;
    for (const auto& r : rows) rate = std::max(rate, r.rate);
    if (rate <= 0.0)
      throw CommandFailure{fmt::format("--maximize-rate: no design has zero misses even at {:g} /min (the lowest grid "
                                       "rate); lower --rate-step or check the cell",
                                       grid.step)};
  }
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].rate >= rate) candidates.push_back(i);
  if (candidates.empty()) {
    const auto best = std::max_element(rows.begin(), rows.end(),
                                       [](const GridRow& a, const GridRow& b) { return a.rate < b.rate; });
    throw CommandFailure{fmt::format(
        "--target-rate: {:g} /min is not reached with zero misses by any of the {} designs searched; the highest "
        "zero-miss rate found is {:g} /min ({}); ask for at most that, or widen the box (--range-F, --range-amax, "
        "--range-jmax)",
        target, rows.size(), best->rate, design_text(best->design))};
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
    return sim::wear_index(rows[a].design.limits, box) < sim::wear_index(rows[b].design.limits, box);
  });

  // Refinement from each of the kMaxStarts lowest-wear candidates (multi-start: the coordinate
  // bisection ends in the corner its start leads to); the lowest wear wins, ties the earlier start.
  std::size_t runs_used = grid_runs;
  const std::size_t reserve = grid.bisection_runs() + 1;  // the result's zero-miss rate + verification
  std::size_t refine_runs = 0;
  std::optional<sim::Refinement> refined;
  std::size_t start_index = candidates.front();
  std::size_t starts = 0;
  bool capped = false;
  for (std::size_t c = 0; c < std::min(kMaxStarts, candidates.size()); ++c) {
    const std::size_t budget = cap > runs_used + refine_runs + reserve ? cap - runs_used - refine_runs - reserve : 0;
    if (budget == 0) {
      capped = true;
      break;
    }
    sim::RefineOptions ro;
    ro.relative_tolerance = tolerance;
    ro.max_rounds = kRefineRounds;
    ro.max_runs = budget;
    sim::Refinement r = sim::lower_limits_at_rate(base, config, rows[candidates[c]].design, box, rate, ro);
    refine_runs += r.runs;
    ++starts;
    if (!r.ok()) throw UsageError{"--cell: " + r.error.message};
    capped = capped || r.capped;
    if (r.start_feasible &&
        (!refined || sim::wear_index(r.limits, box) < sim::wear_index(refined->limits, box))) {
      refined = std::move(r);
      start_index = candidates[c];
    }
    if (capped) break;
  }
  if (!refined)
    throw CommandFailure{fmt::format(
        "optimize: none of the {} lowest-wear designs with a grid zero-miss rate >= {:g} /min ran {:g} /min itself "
        "with no miss{}; try another --rate-step or --count",
        starts, rate, rate, capped ? " (stopped at --max-evaluations)" : "")};
  runs_used += refine_runs;

  sim::Design chosen = rows[start_index].design;
  chosen.limits = refined->limits;
  const cell::Cell chosen_cell = sim::apply_design(base, chosen);
  // The result's own zero-miss rate (for the front), within the reserved runs.
  const sim::ZeroMissBisection result_rate = sim::zero_miss_rate_bisection(chosen_cell, config, grid);
  if (!result_rate.ok()) throw UsageError{"--cell: " + result_rate.error.message};
  runs_used += result_rate.runs;

  // The chosen values into a cell file, read back for the verification run.
  cell::Cell verify_cell = chosen_cell;
  if (!out_cell.empty()) {
    write_output(cell::to_json_text(chosen_cell), out_cell, "--out-cell");
    const auto loaded = cell::load_cell_file(out_cell);
    if (!loaded.ok()) throw CommandFailure{"--out-cell: the written file does not read back: " + loaded.error.message};
    verify_cell = loaded.cell;
  }
  const sim::RateProbe verification = sim::run_at_rate(verify_cell, config, rate);
  ++runs_used;
  if (!verification.ok()) throw UsageError{"--cell: " + verification.error.message};
  if (!verification.zero_miss)
    throw CommandFailure{fmt::format("optimize: the verification run at {:g} /min ({}) missed {} of {} workpieces",
                                     rate, design_text(chosen), verification.stats.missed,
                                     verification.stats.generated)};

  // The Pareto front over every evaluated design and the result.
  std::vector<std::pair<double, double>> points;
  for (const auto& r : rows) points.emplace_back(sim::wear_index(r.design.limits, box), r.rate);
  points.emplace_back(sim::wear_index(chosen.limits, box), result_rate.rate);
  const std::vector<std::size_t> front = sim::pareto_front(points);

  nlohmann::ordered_json j;
  j["mode"] = maximize ? "maximize_rate" : "target_rate";
  if (maximize) j["max_zero_miss_rate_per_min"] = rate;
  else j["target_rate_per_min"] = target;
  j["cell"] = base.name;
  nlohmann::ordered_json result = design_json(chosen, box);
  result["zero_miss_rate_per_min"] = result_rate.rate;
  result["zero_miss_rate_saturated"] = result_rate.saturated;
  result["refined_from"] = design_json(rows[start_index].design, box);
  result["refined_from"]["zero_miss_rate_per_min"] = rows[start_index].rate;
  result["refinement_rounds"] = refined->rounds;
  result["refinement_starts"] = starts;
  j["result"] = result;
  nlohmann::ordered_json ver = statistics_json(verification.stats);
  ver["rate_per_min"] = rate;
  if (!out_cell.empty()) ver["cell_file"] = out_cell;
  j["verification"] = ver;
  // The cell's own limits (its policy as loaded or given).
  for (const auto& r : rows)
    if (r.from_cell && r.design.policy == base.strategy.policy && r.design.door == base_door) {
      nlohmann::ordered_json own = design_json(r.design, box);
      own["zero_miss_rate_per_min"] = r.rate;
      j["cell_limits"] = own;
      break;
    }
  nlohmann::ordered_json fr = nlohmann::ordered_json::array();
  for (const std::size_t i : front) {
    const bool is_result = i == rows.size();
    const sim::Design& d = is_result ? chosen : rows[i].design;
    nlohmann::ordered_json p = design_json(d, box);
    p["zero_miss_rate_per_min"] = points[i].second;
    p["saturated"] = is_result ? result_rate.saturated : rows[i].saturated;
    p["source"] = is_result ? "result" : (rows[i].from_cell ? "cell" : "grid");
    // The zero-miss run behind the rate (the bisection's last run without a miss).
    p["picks_per_min"] = is_result ? result_rate.at_rate.picks_per_minute : rows[i].picks_per_min;
    p["picked"] = is_result ? result_rate.at_rate.picked : rows[i].picked;
    fr.push_back(p);
  }
  j["pareto_front"] = fr;
  nlohmann::ordered_json search;
  search["box"] = {{"F", {box.lower.max_velocity, box.upper.max_velocity}},
                   {"a_max", {box.lower.max_acceleration, box.upper.max_acceleration}},
                   {"J_max", {box.lower.max_jerk, box.upper.max_jerk}}};
  const sim::JointBoundReason why = sim::joint_bound_reason(base);
  search["joint_bounds"] = {{"horizontal_velocity", why.horizontal_velocity},
                            {"horizontal_acceleration", why.horizontal_acceleration},
                            {"vertical_uses_level_limits", why.vertical_uses_level},
                            {"vertical_velocity", why.vertical_velocity},
                            {"vertical_acceleration", why.vertical_acceleration},
                            {"sample_period_s", why.sample_period}};
  search["levels"] = levels;
  nlohmann::ordered_json pol = nlohmann::ordered_json::array();
  for (const auto p : policies) pol.push_back(std::string(cell::to_string(p)));
  search["policies"] = pol;
  nlohmann::ordered_json door_list = nlohmann::ordered_json::array();
  for (const auto d : doors) door_list.push_back(std::string(sim::to_string(d)));
  search["doors"] = door_list;
  search["designs"] = designs.size();
  search["rate_step_per_min"] = grid.step;
  search["max_rate_per_min"] = grid.max_rate;
  search["tolerance"] = tolerance;
  search["count"] = config.count;
  search["seed"] = config.seed;
  search["stream"] = std::string(sim::to_string(config.stream.kind));
  search["wear"] = "(F/F_hi + a_max/a_hi + J_max/J_hi)/3 with the box's upper bounds";
  search["fingerprint"] = fp;
  j["search"] = search;
  j["evaluations"] = {{"grid", grid_runs},
                      {"refinement", refine_runs},
                      {"result_rate", result_rate.runs},
                      {"verification", 1},
                      {"total", runs_used},
                      {"cap", cap},
                      {"stopped_at_cap", capped}};
  if (result_rate.saturated || (maximize && rows[start_index].saturated))
    j["saturated_note"] = fmt::format("no miss up to --max-rate {:g} /min: the rate is a lower bound; raise --max-rate",
                                      grid.max_rate);
  if (capped)
    j["note"] = fmt::format("the refinement stopped at --max-evaluations {}: the result is the lowest found so far, "
                            "not a coordinate-wise minimum",
                            cap);
  write_output(checked_dump(j, 2) + "\n", out_json, "--out");
  if (o.timing)
    fmt::print(stderr, "optimize: {} simulations, {:.3f} s\n", runs_used,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

const CommandRegistration kOptimize{[](CLI::App& root) {
  auto o = std::make_shared<OptimizeOptions>();
  o->sim.count = 300;
  auto* cmd = root.add_subcommand(
      "optimize",
      "Search F, a_max, J_max, the policy and the door model for the lowest limits that reach a rate with no miss "
      "(--target-rate) or the highest zero-miss rate (--maximize-rate); Pareto front as JSON");
  add_sim_flags(cmd, o->sim);
  add_text_option(cmd, "--target-rate", o->target_text, "required rate [workpieces/min]: find the lowest limits that reach it with no miss");
  cmd->add_flag("--maximize-rate", o->maximize, "find the highest zero-miss rate (then the lowest limits that reach it)");
  add_text_option(cmd, "--out-cell", o->out_cell_text, "write the cell with the chosen values to this file");
  add_text_option(cmd, "--out", o->out_text, "write the JSON result to this file (default: standard output)");
  add_text_option(cmd, "--levels", o->levels_text, "grid levels per limit, 1 to 8 (default 4)");
  add_text_option(cmd, "--rate-step", o->rate_step_text, "rate grid step [1/min], in [0.001, 1000] (default 0.25)");
  add_text_option(cmd, "--max-rate", o->max_rate_text, "highest rate tried [1/min], in [step, 60000] (default 240)");
  add_text_option(cmd, "--tolerance", o->tolerance_text, "relative resolution of the refinement, in [0.001, 0.5] (default 0.01)");
  add_text_option(cmd, "--max-evaluations", o->max_evaluations_text, "cap on simulations, 1 to 1000000 (default 12000)");
  add_text_option(cmd, "--threads", o->threads_text, "worker threads of the grid, 1 to 256 (default: all cores)");
  add_text_option(cmd, "--range-F", o->range_F_text, "search F in LO,HI [mm/s] (default: from the joint limits)");
  add_text_option(cmd, "--range-amax", o->range_a_text, "search a_max in LO,HI [mm/s^2] (default: from the joint limits)");
  add_text_option(cmd, "--range-jmax", o->range_J_text, "search J_max in LO,HI [mm/s^3] (default: from the joint limits)");
  add_text_option(cmd, "--shard", o->shard_text, "evaluate only shard K/N of the grid into --grid-out (a part for sweep-merge)");
  add_text_option(cmd, "--grid-out", o->grid_out_text, "write the evaluated grid (or the shard's part) to this CSV file");
  add_text_option(cmd, "--grid", o->grid_text, "read the evaluated grid from this file (sweep-merge of the shards)");
  cmd->add_flag("--timing", o->timing, "print the simulations and the elapsed time on standard error");
  cmd->callback([o] { run_optimize(*o); });
}};

}  // namespace
}  // namespace pickline::cli
