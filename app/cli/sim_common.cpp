#include "sim_common.hpp"

#include <fmt/format.h>

#include <limits>

#include "cli_limits.hpp"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "pickline/cell/cell_json.hpp"

namespace pickline::cli {

cell::Cell load_cell_option(const std::optional<std::string>& path) {
  if (!path) return cell::default_cell();
  if (path->empty()) throw UsageError{"--cell: the file name is empty"};
  const auto loaded = cell::load_cell_file(*path);
  if (!loaded.ok()) throw UsageError{"--cell: " + loaded.error.message};
  return loaded.cell;
}

void add_sim_flags(CLI::App* cmd, SimOptions& o) {
  add_text_option(cmd, "--cell", o.cell_path, "cell JSON file (default: the built-in cell)");
  add_text_option(cmd, "--count", o.count_text, "workpieces to generate");
  add_text_option(cmd, "--seed", o.seed_text, "random seed (0 to 18446744073709551615)");
  cmd->add_option("--method", o.method, "prediction method (default: the cell's)")
      ->check(CLI::IsMember({"proposed", "ni", "exhaustive"}));
  cmd->add_option("--policy", o.policy, "scheduling policy (default: the cell's)")
      ->check(CLI::IsMember({"fifo", "edf", "stf", "horizon"}));
  add_text_option(cmd, "--horizon", o.horizon_text,
                  "detections the horizon policy sequences per decision, 1 to 10 (default: the cell's)");
  cmd->add_option("--door", o.door, "door-path model of the pick and place moves (default: the cell's /heights/door)")
      ->check(CLI::IsMember({"sequential", "blended"}));
  cmd->add_option("--stream", o.stream, "arrival process")
      ->check(CLI::IsMember({"regular", "poisson", "burst"}));
  add_text_option(cmd, "--rate", o.rate_text, "mean arrival rate [workpieces/min], in (0, 60000] (default 10)");
  cmd->add_option("--joint-limits", o.handling, "joint-limit handling (default: the cell's)")
      ->check(CLI::IsMember({"reject", "slow_down"}));
  cmd->add_option("--pick-mode", o.pick_mode,
                  "static (the paper's pick at rest) or tracking (meet, follow, leave: docs/tracking-pick.md); "
                  "default: the cell's")
      ->check(CLI::IsMember({"static", "tracking"}));
  cmd->add_option("--kind", o.kind, "only this workpiece kind (default: all five)")
      ->check(CLI::IsMember({"white_round", "green_round", "pcb_cable", "red_square", "blue_triangle"}));
  add_text_option(cmd, "--burst-size", o.burst_size_text, "workpieces per burst (burst stream), 1 to 1000");
  add_text_option(cmd, "--burst-spacing", o.burst_spacing_text, "gap inside a burst [s], 0 to 60");
}

void parse_sim_numbers(SimOptions& o, std::uint64_t max_count) {
  if (o.count_text) o.count = static_cast<std::size_t>(integer_option("--count", *o.count_text, 1, max_count));
  if (o.seed_text) o.seed = integer_option("--seed", *o.seed_text, 0, std::numeric_limits<std::uint64_t>::max());
  if (o.rate_text) {
    o.rate = real_option("--rate", *o.rate_text);
    if (!(o.rate > 0.0 && o.rate <= 60000.0))
      throw UsageError{fmt::format("--rate: must be a number in (0, 60000] workpieces/min, got {}", quote_value(*o.rate_text))};
  }
  if (o.burst_size_text)
    o.burst_size = static_cast<int>(integer_option("--burst-size", *o.burst_size_text, 1, limits::kMaxBurstSize));
  if (o.burst_spacing_text) o.burst_spacing = real_option("--burst-spacing", *o.burst_spacing_text, 0.0, 60.0, "s");
  if (o.horizon_text)
    o.horizon = static_cast<int>(integer_option("--horizon", *o.horizon_text, 1, cell::kMaxHorizon));
}

void apply_sim_options(const SimOptions& o, cell::Cell& cell, sim::SimulationConfig& config) {
  if (o.door == "sequential") cell.heights.door = path::DoorKind::Sequential;
  if (o.door == "blended") cell.heights.door = path::DoorKind::Blended;
  if (o.method == "proposed") cell.strategy.method = pick::Method::Proposed;
  if (o.method == "ni") cell.strategy.method = pick::Method::Ni;
  if (o.method == "exhaustive") cell.strategy.method = pick::Method::Exhaustive;
  if (o.policy == "fifo") cell.strategy.policy = cell::SchedulingPolicy::Fifo;
  if (o.policy == "edf") cell.strategy.policy = cell::SchedulingPolicy::EarliestDeadline;
  if (o.policy == "stf") cell.strategy.policy = cell::SchedulingPolicy::ShortestTime;
  if (o.policy == "horizon") cell.strategy.policy = cell::SchedulingPolicy::Horizon;
  if (o.horizon > 0) {
    if (cell.strategy.policy != cell::SchedulingPolicy::Horizon)
      throw UsageError{fmt::format("--horizon: only used by the horizon policy (--policy horizon); the policy is '{}'",
                                   cell::to_string(cell.strategy.policy))};
    cell.strategy.horizon = o.horizon;
  }
  if (const auto mode = pick::pick_mode_from_string(o.pick_mode)) cell.strategy.pick_mode = *mode;
  if (o.handling == "reject") cell.strategy.joint_limit_handling = kinematics::JointLimitHandling::Reject;
  if (o.handling == "slow_down")
    cell.strategy.joint_limit_handling = kinematics::JointLimitHandling::SlowDown;
  config.count = o.count;
  config.seed = o.seed;
  const auto stream = sim::stream_kind_from_string(o.stream);
  if (!stream) throw UsageError{"--stream: unknown stream '" + o.stream + "'"};
  config.stream.kind = *stream;
  config.stream.rate = o.rate;
  config.stream.burst_size = o.burst_size;
  config.stream.burst_spacing = o.burst_spacing;
  if (!o.kind.empty()) {
    const auto k = sim::workpiece_kind_from_string(o.kind);
    if (!k) throw UsageError{"--kind: unknown workpiece kind '" + o.kind + "'"};
    config.stream.kinds = {*k};
  }
  if (auto v = config.validate(); !v.ok()) {
    // Name the option that sets the field.
    std::string option = "--" + v.field;
    if (v.field == "stream.rate") option = "--rate";
    if (v.field == "stream.burst_size") option = "--burst-size";
    if (v.field == "stream.burst_spacing") option = "--burst-spacing";
    if (v.field == "stream.kinds") option = "--kind";
    throw UsageError{option + ": " + v.message};
  }
}

std::string canonical_run_text(const cell::Cell& cell, const sim::SimulationConfig& config) {
  std::string kinds;
  for (const auto k : config.stream.kinds) kinds += fmt::format("{},", static_cast<int>(k));
  // Doubles in the shortest text that reads back as the same value ({}), so equal values give
  // equal texts and different values different texts.
  return fmt::format("pickline-cli {}\ncell {}\ncount {} seed {} stream {} rate {} burst_size {} burst_spacing {} "
                     "kinds {}\n",
                     PICKLINE_VERSION, cell::to_json_text(cell), config.count, config.seed,
                     sim::to_string(config.stream.kind), config.stream.rate, config.stream.burst_size,
                     config.stream.burst_spacing, kinds);
}

nlohmann::ordered_json statistics_json(const sim::Statistics& s) {
  nlohmann::ordered_json j;
  j["generated"] = s.generated;
  j["picked"] = s.picked;
  j["missed"] = s.missed;
  nlohmann::ordered_json causes = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < sim::kMissCauseCount; ++c)
    causes[std::string(sim::to_string(static_cast<sim::MissCause>(c)))] = s.miss_causes[c];
  j["miss_causes"] = causes;
  j["picks_per_min"] = s.picks_per_minute;
  j["cycle_mean_s"] = s.cycle_mean;
  j["cycle_p95_s"] = s.cycle_p95;
  j["utilization"] = s.utilization;
  j["duration_s"] = s.duration;
  j["mean_wait_s"] = s.mean_wait;
  j["slowed_down"] = s.slowed_down;
  nlohmann::ordered_json kinds = nlohmann::ordered_json::object();
  for (const auto& shape : sim::workpiece_shapes()) {
    const auto k = static_cast<std::size_t>(shape.kind);
    if (s.generated_by_kind[k] == 0) continue;
    kinds[std::string(shape.name)] = {{"generated", s.generated_by_kind[k]}, {"missed", s.missed_by_kind[k]}};
  }
  j["by_kind"] = kinds;
  return j;
}

}  // namespace pickline::cli
