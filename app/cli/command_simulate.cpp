// `pickline-cli simulate`: one line simulation (JSON statistics, optional per-workpiece CSV), or
// `--table4`: the paper's sorting experiment (Table 4) in simulation.
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>

#include "cli_limits.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "csv_table.hpp"
#include "option_values.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

struct SimulateOptions {
  SimOptions sim;
  std::optional<std::string> events_text;  // --events as typed
  std::string events_path;                 // path_option("--events", events_text)
  bool table4{false};
  std::string format{"text"};
};

std::string number(double v) { return finite_text(v, "an event time or position", 9); }

void write_events(const std::string& path, const std::vector<sim::WorkpieceEvent>& events) {
  std::string out =
      "id,kind,arrival_time,y,orientation,detected,detection_time,outcome,cause,decision_time,pick_time,pick_"
      "x,"
      "pick_y,wait_time,place_done_time,place_index,cycle_time,time_scale,iterations\n";
  for (const auto& e : events) {
    const bool picked = e.outcome == sim::Outcome::Picked;
    out +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},", e.id, sim::shape_of(e.kind).name,
                    number(e.arrival_time), number(e.y), number(e.orientation), e.detected ? "true" : "false",
                    e.detected ? number(e.detection_time) : "", picked ? "picked" : "missed",
                    picked ? "" : std::string(sim::to_string(e.cause)), number(e.decision_time));
    if (picked)
      out += fmt::format("{},{},{},{},{},{},{},{},{}\n", number(e.pick_time), number(e.pick_x),
                         number(e.pick_y), number(e.wait_time), number(e.place_done_time), e.place_index,
                         number(e.cycle_time), number(e.time_scale), e.prediction_iterations);
    else
      out += ",,,,,,,,\n";
  }
  write_output(out, path, "--events");
}

// The paper's Table 1 parameter sets; Table 4 pairs set (a) with the first kind, (b) with the
// second, and so on.
struct Table1Set {
  const char* label;
  double F, a_max, J_max, v_c, L;
};
constexpr Table1Set kTable1[5] = {{"a", 450, 1000, 15000, 100, 80},
                                  {"b", 500, 1250, 20000, 150, 80},
                                  {"c", 550, 1500, 25000, 200, 60},
                                  {"d", 600, 1750, 30000, 150, 70},
                                  {"e", 650, 2000, 35000, 100, 70}};

void run_table4(const SimulateOptions& o, bool count_given) {
  const cell::Cell base = load_cell_option(o.sim.cell_path);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::string text =
      fmt::format("{:<4} {:<6} {:<20} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}\n", "set", "total",
                  "workpiece", "method", "missed", "not_det", "unreach", "joint", "busy", "picks/min");
  for (std::size_t i = 0; i < 5; ++i) {
    const Table1Set& t = kTable1[i];
    const auto& shape = sim::workpiece_shapes()[i];
    nlohmann::ordered_json row;
    row["set"] = t.label;
    row["workpiece"] = std::string(shape.name);
    row["F"] = t.F;
    row["a_max"] = t.a_max;
    row["J_max"] = t.J_max;
    row["v_c"] = t.v_c;
    row["L_up_down"] = t.L;
    for (const char* method : {"proposed", "ni"}) {
      cell::Cell c = base;
      c.motion = {t.F, t.a_max, t.J_max};
      c.conveyor.speed = t.v_c;
      c.heights.up_height = t.L;
      c.heights.down_height = t.L;
      c.heights.arc_radius = std::min(c.heights.arc_radius, t.L);
      SimOptions so = o.sim;
      so.method = method;
      so.kind = std::string(shape.name);
      if (!count_given) so.count = 500;
      sim::SimulationConfig config;
      apply_sim_options(so, c, config);
      config.record_events = false;
      const auto r = sim::simulate(c, config);
      if (!r.ok()) throw UsageError{fmt::format("--cell: set ({}): {}", t.label, r.error.message)};
      const auto& s = r.stats;
      row[method] = statistics_json(s);
      text += fmt::format("({})  {:<6} {:<20} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9.2f}\n", t.label,
                          s.generated, shape.label, method, s.missed, s.miss_causes[0], s.miss_causes[1],
                          s.miss_causes[2], s.miss_causes[3], s.picks_per_minute);
    }
    rows.push_back(row);
  }
  if (o.format == "json") {
    nlohmann::ordered_json j;
    j["table4"] = rows;
    write_stdout(checked_dump(j, 2) + "\n");
  } else {
    write_stdout(fmt::format(
        "Table 4 in simulation: missed picks per method and workpiece kind (stream {}, {} /min, seed {})\n{}",
        o.sim.stream, o.sim.rate, o.sim.seed, text));
  }
}

void run_simulate(const SimulateOptions& o) {
  cell::Cell c = load_cell_option(o.sim.cell_path);
  sim::SimulationConfig config;
  apply_sim_options(o.sim, c, config);
  config.record_events = !o.events_path.empty();
  const auto r = sim::simulate(c, config);
  // Every flag was checked when parsed: what simulate() refuses is the cell's.
  if (!r.ok()) throw UsageError{"--cell: " + r.error.message};
  nlohmann::ordered_json j = statistics_json(r.stats);
  j["method"] = std::string(pick::to_string(c.strategy.method));
  j["policy"] = std::string(cell::to_string(c.strategy.policy));
  j["joint_limits"] = std::string(kinematics::to_string(c.strategy.joint_limit_handling));
  j["stream"] = std::string(sim::to_string(config.stream.kind));
  j["rate_per_min"] = config.stream.rate;
  j["seed"] = config.seed;
  j["cell"] = c.name;
  const std::string text = checked_dump(j, 2) + "\n";  // checked before any file is written
  if (!o.events_path.empty()) write_events(o.events_path, r.events);
  write_stdout(text);
}

const CommandRegistration kSimulate{[](CLI::App& root) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = root.add_subcommand("simulate", "Simulate the pick line: throughput and missed picks (JSON)");
  add_sim_flags(cmd, o->sim);
  add_text_option(cmd, "--events", o->events_text, "write the per-workpiece event log to this CSV file");
  cmd->add_flag("--table4", o->table4, "run the paper's Table 4 experiment (5 kinds x 500, sets (a)-(e))");
  cmd->add_option("--format", o->format, "--table4 output: text or json")
      ->check(CLI::IsMember({"text", "json"}));
  cmd->callback([o] {
    o->events_path = path_option("--events", o->events_text);
    if (o->table4) {
      if (!o->events_path.empty()) throw UsageError{"--events: not available with --table4"};
      parse_sim_numbers(o->sim, limits::kMaxTable4Count);
      run_table4(*o, o->sim.count_text.has_value());
    } else {
      parse_sim_numbers(o->sim, limits::kMaxSimulateCount);
      run_simulate(*o);
    }
  });
}};

}  // namespace
}  // namespace pickline::cli
