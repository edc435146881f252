// `pickline-cli simulate`: one line simulation (JSON statistics, optional per-workpiece CSV), or
// `--table4`: the paper's sorting experiment (Table 4) in simulation.
#include <fmt/format.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "csv_table.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

struct SimulateOptions {
  SimOptions sim;
  std::string events_path;
  std::string trace_path;
  double trace_period{0.01};
  bool table4{false};
  std::string format{"text"};
};

//! Most rows `--trace` writes (about 100 bytes each: ~0.5 GB).
constexpr std::size_t kMaxTraceRows = 5'000'000;
//! Range of --trace-period [s].
constexpr double kMinTracePeriod = 1e-4;
constexpr double kMaxTracePeriod = 3600.0;

// Numbers in the CSV files: the shortest text that reads back as the same double.
std::string number(double v) { return fmt::format("{}", v); }

void write_events(const std::string& path, const cell::Cell& c, const std::vector<sim::WorkpieceEvent>& events) {
  std::string out =
      "id,kind,arrival_time,y,orientation,detected,detection_time,outcome,cause,decision_time,pick_time,"
      "pick_x,pick_y,wait_time,place_done_time,place_index,cycle_time,time_scale,iterations,pick_z,"
      "piece_x_at_pick,piece_y_at_pick,piece_z_at_pick\n";
  for (const auto& e : events) {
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
      out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", number(e.pick_time), number(e.pick_x),
                         number(e.pick_y), number(e.wait_time), number(e.place_done_time), e.place_index,
                         number(e.cycle_time), number(e.time_scale), e.prediction_iterations,
                         number(c.conveyor.surface_z), number(at.x), number(at.y), number(at.z));
    } else {
      out += ",,,,,,,,,,,,\n";
    }
  }
  write_output(out, path, "--events");
}

// The robot trace of --trace: written to a temporary file next to the target and renamed over it
// at the end, so a failure never leaves a fragment or destroys an existing file.
class TraceWriter {
 public:
  explicit TraceWriter(const std::string& path) : path_(path) {
    tmp_ = path + ".tmp-XXXXXX";
    const int fd = ::mkstemp(tmp_.data());
    if (fd < 0) throw UsageError{"--trace: cannot write '" + path + "'"};
    // mkstemp creates the file 0600; give it the permissions a plain fopen would.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    file_ = ::fdopen(fd, "wb");
    if (!file_) {
      ::close(fd);
      std::remove(tmp_.c_str());
      throw UsageError{"--trace: cannot write '" + path + "'"};
    }
    buffer_ = "t,x,y,z,q1,q2,q3,q4,state,workpiece\n";
  }
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;
  ~TraceWriter() {
    if (file_) {
      std::fclose(file_);
      std::remove(tmp_.c_str());
    }
  }

  void row(const sim::RobotSample& r) {
    // mm with 7 decimals, rad with 10: FK of the printed joints matches the printed TCP to ~1e-7 mm.
    fmt::format_to(std::back_inserter(buffer_), "{:.9f},{:.7f},{:.7f},{:.7f},{:.10f},{:.10f},{:.7f},{:.10f},{},",
                   r.t, r.tcp.x, r.tcp.y, r.tcp.z, r.q[0], r.q[1], r.q[2], r.q[3], sim::to_string(r.phase));
    if (r.workpiece) fmt::format_to(std::back_inserter(buffer_), "{}", *r.workpiece);
    buffer_ += '\n';
    if (buffer_.size() > (1u << 20)) flush();
  }

  void commit() {
    flush();
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!closed || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      std::remove(tmp_.c_str());
      throw CommandFailure{"--trace: failed writing '" + path_ + "'"};
    }
  }

 private:
  void flush() {
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
      throw CommandFailure{"--trace: failed writing '" + path_ + "'"};
    buffer_.clear();
  }
  std::string path_;
  std::string tmp_;
  std::FILE* file_{nullptr};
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
  if (!s.ok()) throw UsageError{s.error().message};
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
      if (!r.ok()) throw UsageError{fmt::format("set ({}): {}", t.label, r.error.message)};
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
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print(
        "Table 4 in simulation: missed picks per method and workpiece kind (stream {}, {} /min, seed {})\n{}",
        o.sim.stream, o.sim.rate, o.sim.seed, text);
  }
}

void run_simulate(const SimulateOptions& o) {
  cell::Cell c = load_cell_option(o.sim.cell_path);
  sim::SimulationConfig config;
  apply_sim_options(o.sim, c, config);
  config.record_events = !o.events_path.empty();
  const auto r = o.trace_path.empty() ? sim::simulate(c, config)
                                      : simulate_with_trace(c, config, o.trace_path, o.trace_period);
  if (!r.ok()) throw UsageError{r.error.message};
  nlohmann::ordered_json j = statistics_json(r.stats);
  j["method"] = std::string(pick::to_string(c.strategy.method));
  j["policy"] = std::string(cell::to_string(c.strategy.policy));
  j["joint_limits"] = std::string(kinematics::to_string(c.strategy.joint_limit_handling));
  j["stream"] = std::string(sim::to_string(config.stream.kind));
  j["rate_per_min"] = config.stream.rate;
  j["seed"] = config.seed;
  j["cell"] = c.name;
  if (!o.events_path.empty()) write_events(o.events_path, c, r.events);
  fmt::print("{}\n", j.dump(2));
}

const CommandRegistration kSimulate{[](CLI::App& root) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = root.add_subcommand("simulate", "Simulate the pick line: throughput and missed picks (JSON)");
  add_sim_flags(cmd, o->sim);
  cmd->add_option("--events", o->events_path, "write the per-workpiece event log to this CSV file");
  auto* trace = cmd->add_option("--trace", o->trace_path,
                                "write the robot trace (t,x,y,z,q1..q4,state,workpiece) to this CSV file");
  cmd->add_option("--trace-period", o->trace_period, "sampling period of --trace [s], in [0.0001, 3600]")
      ->check(CLI::Range(kMinTracePeriod, kMaxTracePeriod))
      ->needs(trace);
  cmd->add_flag("--table4", o->table4, "run the paper's Table 4 experiment (5 kinds x 500, sets (a)-(e))");
  cmd->add_option("--format", o->format, "--table4 output: text or json")
      ->check(CLI::IsMember({"text", "json"}));
  cmd->callback([o, cmd] {
    if (o->table4) {
      if (!o->events_path.empty()) throw UsageError{"--events: not available with --table4"};
      if (!o->trace_path.empty()) throw UsageError{"--trace: not available with --table4"};
      run_table4(*o, cmd->count("--count") > 0);
    } else {
      // CLI11's range check lets NaN through.
      if (!(o->trace_period >= kMinTracePeriod && o->trace_period <= kMaxTracePeriod))
        throw UsageError{fmt::format("--trace-period: must be in [{:g}, {:g}] s, got {}", kMinTracePeriod,
                                     kMaxTracePeriod, o->trace_period)};
      run_simulate(*o);
    }
  });
}};

}  // namespace
}  // namespace pickline::cli
