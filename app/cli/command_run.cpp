// `pickline-cli run`: closed-loop picking against a live controller (docs/closed-loop.md).
// Prints one JSON summary on stdout; exit 0 when the run completed, 1 when a link failed for good
// (or the line stopped on an alarm, or --timeout), 2 for usage errors.
#include <fmt/format.h>

#include <QCoreApplication>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "closed_loop_run.hpp"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "run_mqtt.hpp"
#include "run_record_options.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

struct RunOptions {
  std::string robot;
  std::string encoder;
  std::string detections;
  std::optional<std::string> cell_path;  // unset: the built-in cell
  std::uint64_t count{0};
  int dashboard_port{29999};
  int motion_port{30003};
  int feedback_port{30004};
  double time_scale{1.0};
  double timeout{0.0};
  double link_timeout{10.0};
  double lead_ms{100.0};
  std::string timing{"queue"};
  int vacuum_do{1};
  int held_di{1};
  int pick_arch{1};
  int place_arch{2};
  double counts_per_mm{100.0};
  std::string events;
};

// "HOST:PORT" of `option`.
void parse_endpoint(const std::string& option, const std::string& text, QString& host, quint16& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size())
    throw UsageError{fmt::format("{}: expected HOST:PORT, got '{}'", option, text)};
  const std::string p = text.substr(colon + 1);
  int value = 0;
  for (char c : p) {
    if (c < '0' || c > '9') throw UsageError{fmt::format("{}: port must be a number in [1, 65535], got '{}'", option, p)};
    value = value * 10 + (c - '0');
    if (value > 65535) break;
  }
  if (value < 1 || value > 65535)
    throw UsageError{fmt::format("{}: port must be in [1, 65535], got '{}'", option, p)};
  host = QString::fromStdString(text.substr(0, colon));
  port = static_cast<quint16>(value);
}

quint16 check_port(const char* option, int value) {
  if (value < 1 || value > 65535) throw UsageError{fmt::format("{}: must be in [1, 65535], got {}", option, value)};
  return static_cast<quint16>(value);
}

void check_range(const char* option, double value, double lo, double hi, const char* unit) {
  if (!(value >= lo && value <= hi))
    throw UsageError{fmt::format("{}: must be in [{:g}, {:g}]{}{}, got {}", option, lo, hi, *unit ? " " : "", unit,
                                 value)};
}

RunConfig make_config(const RunOptions& o) {
  RunConfig c;
  if (o.robot.empty()) throw UsageError{"--robot: the controller's address is required"};
  c.robotHost = QString::fromStdString(o.robot);
  parse_endpoint("--encoder", o.encoder, c.encoderHost, c.encoderPort);
  parse_endpoint("--detections", o.detections, c.detectionsHost, c.detectionsPort);
  c.dashboardPort = check_port("--dashboard-port", o.dashboard_port);
  c.motionPort = check_port("--motion-port", o.motion_port);
  c.feedbackPort = check_port("--feedback-port", o.feedback_port);
  c.cell = load_cell_option(o.cell_path);
  check_range("--time-scale", o.time_scale, 0.01, 1000.0, "");
  c.timeScale = o.time_scale;
  check_range("--timeout", o.timeout, 0.0, 1e7, "s");
  c.timeoutS = o.timeout;
  check_range("--link-timeout", o.link_timeout, 0.1, 1e6, "s");
  c.linkTimeoutS = o.link_timeout;
  check_range("--lead-ms", o.lead_ms, 1.0, 10000.0, "ms");
  c.leadMs = o.lead_ms;
  if (o.timing == "queue")
    c.timing = RunTiming::Queue;
  else if (o.timing == "send")
    c.timing = RunTiming::Send;
  else
    throw UsageError{fmt::format("--timing: must be queue or send, got '{}'", o.timing)};
  check_range("--vacuum-do", o.vacuum_do, 1, 16, "");
  c.vacuumDo = o.vacuum_do;
  check_range("--held-di", o.held_di, 1, 32, "");
  c.heldDi = o.held_di;
  check_range("--pick-arch", o.pick_arch, 0, 9, "");
  c.pickArch = o.pick_arch;
  check_range("--place-arch", o.place_arch, 0, 9, "");
  c.placeArch = o.place_arch;
  check_range("--counts-per-mm", o.counts_per_mm, 1e-6, 1e6, "");
  c.countsPerMm = o.counts_per_mm;
  if (c.cell.conveyor.direction != cell::BeltDirection::PositiveX &&
      c.cell.conveyor.direction != cell::BeltDirection::NegativeX)
    throw UsageError{"--cell: unknown belt direction"};
  // Issue 12 section 2, step 4 (the controller executing a tracking pick) is not built yet.
  if (c.cell.strategy.pick_mode != pick::PickMode::Static)
    throw UsageError{"--cell: /strategy/pick_mode \"tracking\" is not executed over the controller link yet "
                     "(simulate --pick-mode tracking plans it; docs/tracking-pick.md section 9): use \"static\""};
  c.count = o.count;
  c.eventsPath = o.events;
  if (!c.eventsPath.empty()) {
    std::FILE* f = std::fopen(c.eventsPath.c_str(), "w");
    if (!f) throw UsageError{fmt::format("--events: cannot write '{}'", c.eventsPath)};
    std::fclose(f);
  }
  return c;
}

const CommandRegistration kRun{[](CLI::App& root) {
  auto o = std::make_shared<RunOptions>();
  auto ro = std::make_shared<RecordOptions>();  // issue 10: --history, --record
  auto mo = std::make_shared<MqttOptions>();    // issue 10 section 5: --mqtt
  auto* cmd = root.add_subcommand("run", "Closed-loop picking against a live controller (JSON summary)");
  cmd->add_option("--robot", o->robot, "controller address (Dobot TCP/IP: dashboard, motion, feedback ports)")
      ->required();
  cmd->add_option("--encoder", o->encoder, "belt encoder, Modbus TCP HOST:PORT")->required();
  cmd->add_option("--detections", o->detections, "camera detection lines, TCP HOST:PORT")->required();
  add_text_option(cmd, "--cell", o->cell_path, "cell file (default: the built-in cell)");
  cmd->add_option("--count", o->count,
                  "complete once the camera's id N-1 has been seen and every workpiece is decided (0 = no limit)");
  cmd->add_option("--dashboard-port", o->dashboard_port, "Dobot dashboard port (29999)");
  cmd->add_option("--motion-port", o->motion_port, "Dobot motion port (30003)");
  cmd->add_option("--feedback-port", o->feedback_port, "Dobot real-time feedback port (30004)");
  cmd->add_option("--time-scale", o->time_scale,
                  "the controller's clock runs K times faster than the wall clock (the simulator's --time-scale)");
  cmd->add_option("--timeout", o->timeout, "wall-clock limit of the run [s], 0 = none (exit 1 when reached)");
  cmd->add_option("--link-timeout", o->link_timeout, "a link down this long has failed for good [s] (10)");
  cmd->add_option("--lead-ms", o->lead_ms, "decide and send this much wall time ahead [ms] (100)");
  cmd->add_option("--timing", o->timing, "queue (timed rests in the controller's queue) or send");
  cmd->add_option("--vacuum-do", o->vacuum_do, "digital output of the vacuum (1)");
  cmd->add_option("--held-di", o->held_di, "digital input 'workpiece held' (1)");
  cmd->add_option("--pick-arch", o->pick_arch, "Arch index of the pick Jumps: the controller's entry holds the cell's pick arch (1)");
  cmd->add_option("--place-arch", o->place_arch, "Arch index of the place Jumps: the controller's entry holds the cell's place arch (2)");
  cmd->add_option("--counts-per-mm", o->counts_per_mm, "encoder counts per mm of belt travel (100)");
  cmd->add_option("--events", o->events, "write one JSON line per event (workpieces, links, alarms) to FILE");
  addRecordOptions(cmd, *ro);
  addMqttOptions(cmd, *mo);
  cmd->callback([o, ro, mo] {
    RunConfig config = make_config(*o);
    (void)mqttConfig(*mo);  // usage errors before anything starts
    int argc = 1;
    char name[] = "pickline-cli";
    char* argv[] = {name, nullptr};
    QCoreApplication app(argc, argv);
    const std::string cellName = o->cell_path ? *o->cell_path : std::string{"built-in"};
    std::shared_ptr<RunHooks> recordHooks = makeRunHooks(*ro, config, cellName);
    std::shared_ptr<RunHooks> mqttHooks = makeMqttHooks(*mo, config, cellName);
    if (recordHooks && mqttHooks) {
      auto list = std::make_shared<RunHookList>();
      list->add(recordHooks);
      list->add(mqttHooks);
      config.hooks = list;
    } else {
      config.hooks = recordHooks ? recordHooks : mqttHooks;
    }
    const RunOutcome out = runClosedLoop(config);
    fmt::print("{}", sim::run_summary_json(out.summary));
    std::fflush(stdout);
    if (out.exitCode == 2) throw UsageError{out.error};
    if (out.exitCode != 0) throw CommandFailure{out.error};
  });
}};

}  // namespace
}  // namespace pickline::cli
