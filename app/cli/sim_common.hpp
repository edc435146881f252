#pragma once
// Shared by `simulate` and `sweep`: loading the cell for --cell, parsing the simulation's
// option values, and the JSON form of simulation statistics.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "pickline/cell/cell.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::cli {

//! The cell of --cell FILE, or the built-in default cell when path is empty. Throws UsageError
//! ("--cell: <file>: <JSON pointer message>") for a bad file.
cell::Cell load_cell_option(const std::string& path);

//! Options shared by simulate and sweep (strings as typed; empty = the cell's / default value).
struct SimOptions {
  std::string cell_path;
  std::size_t count{1000};
  std::uint64_t seed{1};
  std::string method;
  std::string policy;
  std::string stream{"regular"};
  double rate{10.0};
  std::string handling;
  std::string kind;
  int burst_size{5};
  double burst_spacing{0.2};
};

//! Applies method / policy / handling overrides to the cell and builds the config. Throws
//! UsageError naming the option for a bad value.
void apply_sim_options(const SimOptions& o, cell::Cell& cell, sim::SimulationConfig& config);

//! Registers the shared flags on a sub-command.
void add_sim_flags(CLI::App* cmd, SimOptions& o);

//! One JSON object with the statistics (generated, picked, missed, miss_causes, picks_per_min,
//! cycle_mean_s, cycle_p95_s, utilization, ...).
nlohmann::ordered_json statistics_json(const sim::Statistics& s);

}  // namespace pickline::cli
