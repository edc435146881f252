// `pickline-cli simulate`: one line simulation (JSON statistics, optional per-workpiece CSV), or
// `--table4`: the paper's sorting experiment (Table 4) in simulation.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <memory>
#include <optional>
#include <string>

#include "cli_limits.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "csv_table.hpp"
#include "option_values.hpp"
#include "pickline/common/atomic_file.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/multi_robot.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

struct SimulateOptions {
  SimOptions sim;
  std::optional<std::string> events_text;        // --events as typed
  std::string events_path;                        // path_option("--events", events_text)
  std::optional<std::string> trace_text;          // --trace as typed
  std::string trace_path;                         // path_option("--trace", trace_text)
  std::optional<std::string> trace_period_text;   // --trace-period as typed
  double trace_period{0.01};
  bool table4{false};
  std::string format{"text"};
  std::optional<std::string> robots_text;  // --robots as typed
  std::string claim;                       // --claim (empty: upstream)
  bool zero_miss{false};                   // --zero-miss-rate
  std::optional<std::string> rate_step_text, max_rate_text;
};

//! Range of --robots.
constexpr std::uint64_t kMaxRobotsOption = sim::kMaxRobots;
//! --zero-miss-rate: default grid step and top of the scan [workpieces/min].
constexpr double kDefaultRateStep = 0.25;
constexpr double kDefaultMaxRate = 120.0;

using limits::kMaxTraceRows;
//! Range of --trace-period [s].
constexpr double kMinTracePeriod = 1e-4;
constexpr double kMaxTracePeriod = 3600.0;

// Numbers in the CSV files: the shortest text that reads back as the same double (finite only:
// a NaN or inf is an internal error, never an empty or "nan" field).
std::string number(double v) { return finite_text(v, "an event time or position"); }

void write_events(const std::string& path, const cell::Cell& c, const std::vector<sim::WorkpieceEvent>& events,
                  const std::vector<int>* picked_by = nullptr) {
  std::string out =
      "id,kind,arrival_time,y,orientation,detected,detection_time,outcome,cause,decision_time,pick_time,"
      "pick_x,pick_y,wait_time,place_done_time,place_index,cycle_time,time_scale,iterations,pick_z,"
      "piece_x_at_pick,piece_y_at_pick,piece_z_at_pick";
  out += picked_by ? ",robot\n" : "\n";
  for (const auto& e : events) {
    const std::string robot =
        picked_by ? ((*picked_by)[e.id] >= 0 ? fmt::format(",{}", (*picked_by)[e.id]) : std::string(",")) : "";
    const bool picked = e.outcome == sim::Outcome::Picked;
    out +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},", e.id, sim::shape_of(e.kind).name,
                    number(e.arrival_time), number(e.y), number(e.orientation), e.detected ? "true" : "false",
                    e.detected ? number(e.detection_time) : "", picked ? "picked" : "missed",
                    picked ? "" : std::string(sim::to_string(e.cause)), number(e.decision_time));
    if (picked) {
      // Where the belt has carried the workpiece at the pick instant (it equals the pick point).
      sim::Workpiece w;
      w.arrival_time = e.arrival_time;
      w.y = e.y;
      const path::Point3 at = sim::belt_position(c.conveyor, w, e.pick_time);
      out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}{}\n", number(e.pick_time), number(e.pick_x),
                         number(e.pick_y), number(e.wait_time), number(e.place_done_time), e.place_index,
                         number(e.cycle_time), number(e.time_scale), e.prediction_iterations,
                         number(c.conveyor.surface_z), number(at.x), number(at.y), number(at.z), robot);
    } else {
      out += ",,,,,,,,,,,," + robot + "\n";
    }
  }
  write_output(out, path, "--events");
}

// The robot trace of --trace, streamed through pickline::AtomicFileWriter (temporary file next to
// the target, fsync, rename at the end), so a failure never leaves a fragment or destroys an
// existing file, and a trace of millions of rows is never held in memory.
class TraceWriter {
 public:
  explicit TraceWriter(const std::string& path) : file_(path) {
    if (!file_.status().ok()) throw UsageError{"--trace: " + file_.status().message};
    buffer_ = "t,x,y,z,q1,q2,q3,q4,state,workpiece\n";
  }

  void row(const sim::RobotSample& r) {
    // mm with 7 decimals, rad with 10: FK of the printed joints matches the printed TCP to ~1e-7 mm.
    for (double v : {r.t, r.tcp.x, r.tcp.y, r.tcp.z, r.q[0], r.q[1], r.q[2], r.q[3]})
      (void)finite_text(v, "a trace time, position or joint angle");
    fmt::format_to(std::back_inserter(buffer_), "{:.9f},{:.7f},{:.7f},{:.7f},{:.10f},{:.10f},{:.7f},{:.10f},{},",
                   r.t, r.tcp.x, r.tcp.y, r.tcp.z, r.q[0], r.q[1], r.q[2], r.q[3], sim::to_string(r.phase));
    if (r.workpiece) fmt::format_to(std::back_inserter(buffer_), "{}", *r.workpiece);
    buffer_ += '\n';
    if (buffer_.size() > (1u << 20)) flush();
  }

  void commit() {
    flush();
    if (const auto done = file_.commit(); !done.ok()) throw CommandFailure{"--trace: " + done.message};
  }

 private:
  void flush() {
    if (!file_.write(buffer_)) throw CommandFailure{"--trace: " + file_.status().message};
    buffer_.clear();
  }
  AtomicFileWriter file_;
  std::string buffer_;
};

[[noreturn]] void too_many_rows(double duration, double period) {
  // The smallest period that fits, rounded up to 3 significant digits.
  const double need = duration / static_cast<double>(kMaxTraceRows - 1);
  const double unit = std::pow(10.0, std::floor(std::log10(need)) - 2.0);
  throw UsageError{fmt::format(
      "--trace-period: a trace of {:g} s (or more) at {:g} s per row needs more than {} rows, the limit; "
      "use --trace-period >= {:g} or fewer workpieces (--count)",
      duration, period, kMaxTraceRows, std::ceil(need / unit) * unit)};
}

// Runs the simulation while sampling the robot every `period` seconds into the trace file; the
// result is the same as simulate()'s. The trace covers t = 0, period, 2 period, ... up to the
// last event.
sim::SimulationResult simulate_with_trace(const cell::Cell& c, const sim::SimulationConfig& config,
                                          const std::string& path, double period) {
  sim::LineSimulation s(c, config);
  if (!s.ok()) throw UsageError{"--cell: " + s.error().message};
  // Up front: the run lasts at least until the last arrival and the last camera report.
  double lower = 0.0;
  for (const auto& w : s.workpieces()) lower = std::max({lower, w.arrival_time, w.detection_time});
  if (lower / period >= static_cast<double>(kMaxTraceRows)) too_many_rows(lower, period);
  TraceWriter trace(path);
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * period;
    s.advance_to(t);
    if (const auto end = s.end_time(); end && t > *end) break;
    if (k >= kMaxTraceRows) too_many_rows(t, period);
    trace.row(s.robot());
  }
  s.run_to_end();
  trace.commit();
  return std::move(s).result();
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

// The robots of --robots N (or of the cell file's /line/robots), in the cell's strategy.
std::vector<cell::Cell> line_robots(const SimulateOptions& o, const cell::Cell& c) {
  const std::size_t listed = c.line.robots.size();
  std::size_t n = listed > 0 ? listed : 1;
  if (o.robots_text) n = static_cast<std::size_t>(integer_option("--robots", *o.robots_text, 1, kMaxRobotsOption));
  const sim::LineCells cells = sim::line_cells(c, n);
  if (!cells.error.ok()) throw UsageError{"--robots: " + cells.error.message};
  return cells.cells;
}

nlohmann::ordered_json run_json(const cell::Cell& c, const sim::SimulationConfig& config) {
  nlohmann::ordered_json j;
  j["method"] = std::string(pick::to_string(c.strategy.method));
  j["policy"] = std::string(cell::to_string(c.strategy.policy));
  if (c.strategy.policy == cell::SchedulingPolicy::Horizon) j["horizon"] = c.strategy.horizon;
  if (c.strategy.pick_mode != pick::PickMode::Static) j["pick_mode"] = std::string(pick::to_string(c.strategy.pick_mode));
  j["joint_limits"] = std::string(kinematics::to_string(c.strategy.joint_limit_handling));
  j["stream"] = std::string(sim::to_string(config.stream.kind));
  j["rate_per_min"] = config.stream.rate;
  j["seed"] = config.seed;
  j["cell"] = c.name;
  return j;
}

// Several robots (--robots, --claim, a cell that lists robots) or the zero-miss scan.
void run_line(const SimulateOptions& o, const cell::Cell& c, const sim::SimulationConfig& config) {
  const std::vector<cell::Cell> robots = line_robots(o, c);
  const auto claim = o.claim.empty() ? sim::ClaimStrategy::UpstreamFirst : *sim::claim_from_string(o.claim);
  if (o.zero_miss) {
    const double step = o.rate_step_text ? real_option("--rate-step", *o.rate_step_text, 1e-3, 1000.0, "/min")
                                         : kDefaultRateStep;
    const double top = o.max_rate_text ? real_option("--max-rate", *o.max_rate_text, step, 60000.0, "/min")
                                       : std::max(kDefaultMaxRate, step);
    if (top / step > 100000.0)
      throw UsageError{fmt::format("--rate-step: --max-rate / --rate-step must be at most 100000 grid rates, got {:g}",
                                   top / step)};
    const sim::ZeroMissRate z = sim::zero_miss_rate(robots, config, claim, step, top);
    if (!z.ok()) throw UsageError{"--cell: " + z.error.message};
    nlohmann::ordered_json j;
    j["zero_miss_rate_per_min"] = z.rate;
    j["first_miss_rate_per_min"] = z.first_miss;
    j["rate_step_per_min"] = step;
    j["max_rate_per_min"] = top;
    j["count"] = config.count;
    j["runs"] = z.runs;
    j["robots"] = robots.size();
    j["claim"] = std::string(sim::to_string(claim));
    nlohmann::ordered_json rest = run_json(c, config);
    rest.erase("rate_per_min");
    j.update(rest);
    write_stdout(checked_dump(j, 2) + "\n");
    return;
  }
  sim::SimulationConfig cfg = config;
  const sim::LineResult r = sim::simulate_line(robots, cfg, claim);
  if (!r.ok()) throw UsageError{"--cell: " + r.error.message};
  nlohmann::ordered_json j = statistics_json(r.stats);
  j.update(run_json(c, config));
  j["robots"] = robots.size();
  j["claim"] = std::string(sim::to_string(claim));
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < r.robots.size(); ++k) {
    const auto& s = r.robots[k];
    per.push_back({{"robot", k},
                   {"base_x", r.cells[k].robot.base.x},
                   {"picked", s.picked},
                   {"picks_per_min", s.picks_per_minute},
                   {"utilization", s.utilization},
                   {"cycle_mean_s", s.cycle_mean},
                   {"handed_on", s.handed_on}});
  }
  j["per_robot"] = per;
  const std::string text = checked_dump(j, 2) + "\n";
  if (!o.events_path.empty()) write_events(o.events_path, c, r.events, &r.picked_by);
  write_stdout(text);
}

void run_simulate(const SimulateOptions& o) {
  cell::Cell c = load_cell_option(o.sim.cell_path);
  if (o.robots_text || !o.claim.empty() || o.zero_miss || !c.line.robots.empty()) {
    if (!o.trace_path.empty()) throw UsageError{"--trace: not available with several robots or --zero-miss-rate"};
    sim::SimulationConfig config;
    apply_sim_options(o.sim, c, config);
    config.record_events = !o.events_path.empty() && !o.zero_miss;
    if (o.zero_miss && !o.events_path.empty()) throw UsageError{"--events: not available with --zero-miss-rate"};
    run_line(o, c, config);
    return;
  }
  sim::SimulationConfig config;
  apply_sim_options(o.sim, c, config);
  config.record_events = !o.events_path.empty();
  const auto r = o.trace_path.empty() ? sim::simulate(c, config)
                                      : simulate_with_trace(c, config, o.trace_path, o.trace_period);
  // Every flag was checked when parsed: what simulate() refuses is the cell's.
  if (!r.ok()) throw UsageError{"--cell: " + r.error.message};
  nlohmann::ordered_json j = statistics_json(r.stats);
  j.update(run_json(c, config));
  const std::string text = checked_dump(j, 2) + "\n";  // checked before any file is written
  if (!o.events_path.empty()) write_events(o.events_path, c, r.events);
  write_stdout(text);
}

const CommandRegistration kSimulate{[](CLI::App& root) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = root.add_subcommand("simulate", "Simulate the pick line: throughput and missed picks (JSON)");
  add_sim_flags(cmd, o->sim);
  add_text_option(cmd, "--events", o->events_text, "write the per-workpiece event log to this CSV file");
  auto* trace = add_text_option(cmd, "--trace", o->trace_text,
                                "write the robot trace (t,x,y,z,q1..q4,state,workpiece) to this CSV file");
  add_text_option(cmd, "--trace-period", o->trace_period_text, "sampling period of --trace [s], in [0.0001, 3600]")
      ->needs(trace);
  cmd->add_flag("--table4", o->table4, "run the paper's Table 4 experiment (5 kinds x 500, sets (a)-(e))");
  cmd->add_option("--format", o->format, "--table4 output: text or json")
      ->check(CLI::IsMember({"text", "json"}));
  add_text_option(cmd, "--robots", o->robots_text,
                  "robots along the belt, 1 to 4 (spaced by the cell's /line/pitch, or as /line/robots lists them)");
  cmd->add_option("--claim", o->claim, "which robot takes a workpiece: upstream (default) or balanced")
      ->check(CLI::IsMember({"upstream", "balanced"}));
  auto* zero = cmd->add_flag("--zero-miss-rate", o->zero_miss,
                             "scan regular rates step, 2 step, ... and print the highest with no miss (JSON)");
  add_text_option(cmd, "--rate-step", o->rate_step_text, "grid step of --zero-miss-rate [1/min], in [0.001, 1000] (default 0.25)")
      ->needs(zero);
  add_text_option(cmd, "--max-rate", o->max_rate_text, "top of the --zero-miss-rate scan [1/min] (default 120)")
      ->needs(zero);
  cmd->callback([o] {
    o->events_path = path_option("--events", o->events_text);
    o->trace_path = path_option("--trace", o->trace_text);
    if (o->trace_period_text)
      o->trace_period = real_option("--trace-period", *o->trace_period_text, kMinTracePeriod, kMaxTracePeriod, "s");
    if (o->table4) {
      if (!o->events_path.empty()) throw UsageError{"--events: not available with --table4"};
      if (o->robots_text || !o->claim.empty() || o->zero_miss)
        throw UsageError{"--robots: --robots, --claim and --zero-miss-rate are not available with --table4"};
      if (!o->trace_path.empty()) throw UsageError{"--trace: not available with --table4"};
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
