#pragma once
// Shared by `simulate` and `sweep`: loading the cell for --cell, parsing the simulation's
// option values, and the JSON form of simulation statistics.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "pickline/cell/cell.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::cli {

//! The cell of --cell FILE, or the built-in default cell when the option is absent. Throws
//! UsageError ("--cell: <file>: <JSON pointer message>") for a bad file or an empty name.
cell::Cell load_cell_option(const std::optional<std::string>& path);

//! Options shared by simulate and sweep. Numbers are kept as typed (nullopt: not given) and
//! converted by parse_sim_numbers() with the strict parser of option_values.hpp; the names are
//! checked by CLI11 (IsMember).
struct SimOptions {
  std::optional<std::string> cell_path;
  std::optional<std::string> count_text, seed_text, rate_text, burst_size_text, burst_spacing_text, horizon_text;
  std::string method;
  std::string policy;
  std::string stream{"regular"};
  std::string handling;
  std::string pick_mode;  //!< --pick-mode static|tracking (empty: the cell's)
  std::string kind;
  std::string door;  // --door sequential|blended (empty: the cell's /heights/door)
  // Converted values (parse_sim_numbers); the defaults apply when a text is absent.
  std::size_t count{1000};
  std::uint64_t seed{1};
  double rate{10.0};
  int burst_size{5};
  double burst_spacing{0.2};
  int horizon{0};  // --horizon (0: the cell's /strategy/horizon)
};

//! Converts the numeric texts of `o` (--count in [1, max_count], --seed any 64-bit unsigned,
//! --rate in (0, 60000], --burst-size in [1, 1000], --burst-spacing in [0, 60], --horizon in [1, 10]). Throws UsageError
//! naming the option.
void parse_sim_numbers(SimOptions& o, std::uint64_t max_count);

//! Applies method / policy / handling overrides to the cell and builds the config (after
//! parse_sim_numbers). Throws UsageError naming the option for a bad value.
void apply_sim_options(const SimOptions& o, cell::Cell& cell, sim::SimulationConfig& config);

//! Registers the shared flags on a sub-command.
void add_sim_flags(CLI::App* cmd, SimOptions& o);

//! A canonical text of everything a simulation's result depends on: the program version, the
//! cell (its JSON form) and the config (count, seed, stream). Part files fingerprint it
//! (shard_parts.hpp), so parts of runs with another cell or other options are refused.
std::string canonical_run_text(const cell::Cell& cell, const sim::SimulationConfig& config);

//! One JSON object with the statistics (generated, picked, missed, miss_causes, picks_per_min,
//! cycle_mean_s, cycle_p95_s, utilization, ...).
nlohmann::ordered_json statistics_json(const sim::Statistics& s);

}  // namespace pickline::cli
