// pickline-robot-sim: a SCARA controller simulator on loopback (Dobot TCP/IP 4-axis, Epson Remote
// Ethernet, Modbus TCP encoder, detection lines). docs/robot-sim.md is the contract.
// Usage errors: exit 2 and one line on stderr beginning "error:" naming the flag.
#include <CLI/CLI.hpp>
#include <QCoreApplication>
#include <QHostAddress>
#include <QTimer>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "BeltWorld.h"
#include "EpsonEndpoint.h"
#include "FaultSpec.h"
#include "GroundTruthLog.h"
#include "RobotController.h"
#include "SimServer.h"
#include "pickline/cell/cell_json.hpp"
#include "pickline/link/dobot_text.hpp"
#include "pickline/sim/workpiece_stream.hpp"

using namespace pickline;
using namespace pickline::robotsim;

namespace {

constexpr double kPi = 3.14159265358979323846;
std::atomic<bool> g_stop{false};

struct UsageError {
  std::string message;
};

// A finite number check (CLI11's Range lets NaN through).
CLI::Validator finiteIn(double lo, double hi, bool openLow = false) {
  return CLI::Validator(
      [lo, hi, openLow](std::string& text) -> std::string {
        const auto v = link::parse_number(text);
        if (!v || !std::isfinite(*v)) return "must be a finite number, got '" + text + "'";
        if (openLow ? !(*v > lo && *v <= hi) : !(*v >= lo && *v <= hi))
          return "must be in " + std::string(openLow ? "(" : "[") + link::format_number(lo) + ", " +
                 link::format_number(hi) + "], got " + text;
        return {};
      },
      "", "finite");
}

std::vector<double> numbers(const std::string& flag, const std::string& text, std::size_t count) {
  std::vector<double> out;
  std::string cur;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ',') {
      const auto v = link::parse_number(cur);
      if (!v) throw UsageError{flag + ": '" + cur + "' is not a number (in '" + text + "')"};
      out.push_back(*v);
      cur.clear();
    } else {
      cur += text[i];
    }
  }
  if (out.size() != count)
    throw UsageError{flag + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'"};
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pickline-robot-sim: a SCARA controller simulator (Dobot TCP/IP, Epson Remote Ethernet, "
               "Modbus encoder, detections) on loopback; docs/robot-sim.md"};
  std::string listen = "127.0.0.1", cellPath, logPath, home, stream = "regular", kind, streamStart = "immediate";
  std::string wordOrder = "high_first", table = "holding", epsonPassword;
  int dashboardPort = 29999, motionPort = 30003, feedbackPort = 30004, epsonPort = 5000, encoderPort = 5020,
      detectionsPort = 5030;
  double timeScale = 1.0, speedScale = 1.0, accelScale = 1.0, jerkScale = 1.0, rate = 10.0, burstSpacing = 0.2;
  double streamDelay = 0.0, countsPerMm = 100.0, tolerance = 2.0, epsonTimeout = 60.0;
  double duration = 0.0;
  int feedbackPeriod = 8, burstSize = 5, encoderBits = 32, encoderAddress = 0, encoderUnit = 1, vacuumDo = 1, vacuumDi = 1;
  std::size_t count = 200;
  std::uint64_t seed = 1;
  std::int64_t encoderStart = 0;
  std::vector<std::string> archSpecs, faultSpecs;

  app.add_option("--listen", listen, "address to listen on")->capture_default_str();
  app.add_option("--cell", cellPath, "cell JSON file (default: the built-in cell)");
  const auto port = CLI::Range(0, 65535);
  app.add_option("--dashboard-port", dashboardPort, "Dobot dashboard port (0 = ephemeral)")->check(port)->capture_default_str();
  app.add_option("--motion-port", motionPort, "Dobot motion port")->check(port)->capture_default_str();
  app.add_option("--feedback-port", feedbackPort, "Dobot feedback port")->check(port)->capture_default_str();
  app.add_option("--epson-port", epsonPort, "Epson Remote Ethernet port")->check(port)->capture_default_str();
  app.add_option("--encoder-port", encoderPort, "Modbus TCP encoder port")->check(port)->capture_default_str();
  app.add_option("--detections-port", detectionsPort, "detection lines port")->check(port)->capture_default_str();
  app.add_option("--time-scale", timeScale, "simulated seconds per wall second")->check(finiteIn(0.01, 1000.0));
  app.add_option("--feedback-period-ms", feedbackPeriod, "feedback period [simulated ms]")->check(CLI::Range(1, 1000));
  app.add_option("--speed-scale", speedScale, "controller velocity limits = the cell's x S")->check(finiteIn(0.01, 100.0));
  app.add_option("--accel-scale", accelScale, "controller acceleration limits x S")->check(finiteIn(0.01, 100.0));
  app.add_option("--jerk-scale", jerkScale, "controller jerk limits x S")->check(finiteIn(0.01, 100.0));
  app.add_option("--arch", archSpecs, "Jump arch INDEX=START,ZLIMIT,END [mm, base frame]");
  app.add_option("--home", home, "start pose X,Y,Z,R (cell frame, mm, degrees)");
  app.add_option("--rate", rate, "workpieces per minute")->check(finiteIn(0.0, 60000.0, true));
  app.add_option("--stream", stream, "arrival process")->check(CLI::IsMember({"regular", "poisson", "burst"}));
  app.add_option("--count", count, "workpieces generated (0 = none)")->check(CLI::Range(std::size_t{0}, sim::kMaxWorkpieces));
  app.add_option("--seed", seed, "random seed");
  app.add_option("--kind", kind, "only this workpiece kind")
      ->check(CLI::IsMember({"white_round", "green_round", "pcb_cable", "red_square", "blue_triangle"}));
  app.add_option("--burst-size", burstSize, "workpieces per burst")->check(CLI::Range(1, 1000));
  app.add_option("--burst-spacing", burstSpacing, "gap inside a burst [s]")->check(finiteIn(0.0, 60.0));
  app.add_option("--stream-start", streamStart, "immediate or enable")->check(CLI::IsMember({"immediate", "enable"}));
  app.add_option("--stream-delay", streamDelay, "simulated seconds before the first arrival")->check(finiteIn(0.0, 1e6));
  app.add_option("--counts-per-mm", countsPerMm, "encoder counts per mm")->check(finiteIn(0.0, 1e6, true));
  app.add_option("--encoder-start", encoderStart, "encoder count at t = 0")->check(CLI::Range(std::int64_t{0}, std::int64_t{4294967295}));
  app.add_option("--encoder-bits", encoderBits, "counter width")->check(CLI::IsMember({16, 32}));
  app.add_option("--encoder-word-order", wordOrder, "word order of a 32-bit count")->check(CLI::IsMember({"high_first", "low_first"}));
  app.add_option("--encoder-table", table, "register table")->check(CLI::IsMember({"holding", "input"}));
  app.add_option("--encoder-address", encoderAddress, "first register (0-based)")->check(CLI::Range(0, 65534));
  app.add_option("--encoder-unit", encoderUnit, "Modbus unit id")->check(CLI::Range(0, 247));
  app.add_option("--vacuum-do", vacuumDo, "digital output of the vacuum")->check(CLI::Range(1, 16));
  app.add_option("--vacuum-di", vacuumDi, "digital input 'workpiece held'")->check(CLI::Range(1, 32));
  app.add_option("--pick-tolerance", tolerance, "pick and place tolerance [mm]")->check(finiteIn(0.0, 100.0, true));
  app.add_option("--epson-password", epsonPassword, "Remote Ethernet password (empty: none)");
  app.add_option("--epson-timeout", epsonTimeout, "silent Epson client dropped after [simulated s]")->check(finiteIn(0.0, 1e6, true));
  app.add_option("--fault", faultSpecs, "fault from the start (SimFault syntax), repeatable");
  app.add_option("--duration", duration, "exit after this many simulated seconds")->check(finiteIn(0.0, 1e9, true));
  app.add_option("--log", logPath, "ground-truth JSON lines file");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "error: %s\n", what.c_str());
    return 2;
  }

  cell::Cell cell;
  ControllerConfig controller;
  WorldConfig world;
  ServerSettings server;
  GroundTruthLog log;
  try {
    if (!cellPath.empty()) {
      const auto loaded = cell::load_cell_file(cellPath);
      if (!loaded.ok()) throw UsageError{"--cell: " + loaded.error.message};
      cell = loaded.cell;
    }
    QHostAddress address;
    if (!address.setAddress(QString::fromStdString(listen))) throw UsageError{"--listen: '" + listen + "' is not an IP address"};
    server.listen = address;
    server.ports = {static_cast<quint16>(dashboardPort), static_cast<quint16>(motionPort), static_cast<quint16>(feedbackPort),
                    static_cast<quint16>(epsonPort), static_cast<quint16>(detectionsPort)};
    server.encoderPort = static_cast<quint16>(encoderPort);
    server.timeScale = timeScale;
    server.feedbackPeriodMs = feedbackPeriod;
    if (duration > 0.0) server.duration = duration;
    server.streamOnEnable = streamStart == "enable";
    server.streamDelay = streamDelay;
    server.epsonTimeout = epsonTimeout;
    server.seed = seed;
    server.registers.table = table == "holding" ? link::RegisterTable::Holding : link::RegisterTable::Input;
    server.registers.address = encoderAddress;
    server.registers.counter_bits = encoderBits;
    server.registers.word_order = wordOrder == "high_first" ? link::WordOrder::HighFirst : link::WordOrder::LowFirst;
    server.registers.unit_id = encoderUnit;
    for (const std::string& f : faultSpecs) {
      const FaultParse parsed = parseFault(f);
      if (!parsed.ok()) throw UsageError{"--fault: '" + f + "': " + parsed.message};
      server.faults.push_back(parsed.spec);
    }

    controller.cell = cell;
    controller.scales = {speedScale, accelScale, jerkScale};
    controller.vacuumDo = vacuumDo;
    controller.vacuumDi = vacuumDi;
    const double approach = cell.conveyor.surface_z + std::max(cell.heights.up_height, cell.heights.down_height);
    for (auto& a : controller.arch) a = ArchParameters{1000.0, approach, 1000.0};
    // Commissioned for the cell (docs/robot-sim.md, section 5): index 1 = the pick move's arch
    // (top = surface + L_down), index 2 = the place move's (top = surface + L_up); with the cell's
    // arch heights for a blended door, else heights that clamp to the sequential door path.
    const bool blended = cell.heights.door == path::DoorKind::Blended;
    controller.arch[1] = ArchParameters{blended ? cell.heights.pick_arch.start_height : 1000.0,
                                        cell.conveyor.surface_z + cell.heights.down_height,
                                        blended ? cell.heights.pick_arch.end_height : 1000.0};
    controller.arch[2] = ArchParameters{blended ? cell.heights.place_arch.start_height : 1000.0,
                                        cell.conveyor.surface_z + cell.heights.up_height,
                                        blended ? cell.heights.place_arch.end_height : 1000.0};
    for (const std::string& spec : archSpecs) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos) throw UsageError{"--arch: expected INDEX=START,ZLIMIT,END, got '" + spec + "'"};
      const auto index = link::parse_int(spec.substr(0, eq));
      if (!index || *index < 0 || *index > 9)
        throw UsageError{"--arch: index must be an integer in 0..9, got '" + spec.substr(0, eq) + "'"};
      const auto v = numbers("--arch", spec.substr(eq + 1), 3);
      if (v[0] < 0.0 || v[2] < 0.0 || std::abs(v[1]) > 1e6 || v[0] > 1e6 || v[2] > 1e6)
        throw UsageError{"--arch: StartHeight and EndHeight must be in [0, 1e6] mm and |zLimit| <= 1e6 mm, got '" + spec + "'"};
      controller.arch[static_cast<std::size_t>(*index)] = ArchParameters{v[0], v[1] + cell.robot.base.z, v[2]};
    }
    if (home.empty()) {
      const auto& p = cell.output.place_points.front();
      controller.home = {p.x, p.y, p.z, 0.0};
    } else {
      const auto v = numbers("--home", home, 4);
      controller.home = {v[0], v[1], v[2], v[3] * kPi / 180.0};
    }
    const auto ik = kinematics::inverse(cell.robot, controller.home, cell.strategy.elbow_rule, kinematics::JointVector::Zero());
    if (ik.status != kinematics::IkStatus::Ok)
      throw UsageError{"--home: the start pose (" + link::format_number(controller.home.x) + ", " +
                       link::format_number(controller.home.y) + ", " + link::format_number(controller.home.z) +
                       ") mm is not reachable (" + std::string(kinematics::to_string(ik.status)) + ")"};

    world.cell = cell;
    const auto streamKind = sim::stream_kind_from_string(stream);
    world.stream.kind = *streamKind;
    world.stream.rate = rate;
    world.stream.burst_size = burstSize;
    world.stream.burst_spacing = burstSpacing;
    if (!kind.empty()) world.stream.kinds = {*sim::workpiece_kind_from_string(kind)};
    world.count = count;
    world.seed = seed;
    world.countsPerMm = countsPerMm;
    world.encoderStart = encoderStart;
    world.registers = server.registers;
    world.tolerance = tolerance;
    if (!logPath.empty()) {
      std::string error;
      if (!log.open(logPath, error)) throw UsageError{"--log: cannot write '" + logPath + "': " + error};
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.message.c_str());
    return 2;
  }

  BeltWorld belt(world, log);
  if (!belt.error().ok()) {
    std::string flag = "--" + belt.error().field;
    if (belt.error().field == "stream.rate") flag = "--rate";
    if (belt.error().field.rfind("cell", 0) == 0) flag = "--cell";
    std::fprintf(stderr, "error: %s: %s\n", flag.c_str(), belt.error().message.c_str());
    return 2;
  }

  std::signal(SIGTERM, [](int) { g_stop = true; });
  std::signal(SIGINT, [](int) { g_stop = true; });
  int qtArgc = 1;
  char* qtArgv[] = {argv[0], nullptr};
  QCoreApplication qapp(qtArgc, qtArgv);
  RobotController robot(controller, log, belt);
  EpsonEndpoint epson(epsonPassword, robot, log);
  SimServer sim(server, robot, belt, epson, log);
  QString failedFlag, error;
  if (!sim.start(failedFlag, error)) {
    std::fprintf(stderr, "error: %s: cannot listen on %s:%s\n", failedFlag.toStdString().c_str(), listen.c_str(),
                 error.toStdString().c_str());
    return 1;
  }

  nlohmann::ordered_json start;
  start["event"] = "listening";
  start["dashboard_port"] = sim.port(Channel::Dashboard);
  start["motion_port"] = sim.port(Channel::Motion);
  start["feedback_port"] = sim.port(Channel::Feedback);
  start["epson_port"] = sim.port(Channel::Epson);
  start["encoder_port"] = sim.encoderPort();
  start["detections_port"] = sim.port(Channel::Detections);
  start["listen"] = listen;
  start["pid"] = static_cast<long long>(::getpid());
  start["time_scale"] = timeScale;
  start["feedback_period_ms"] = feedbackPeriod;
  start["cell"] = cell.name;
  start["seed"] = seed;
  start["count"] = count;
  start["rate"] = rate;
  start["stream"] = stream;
  start["stream_start"] = streamStart;
  start["stream_delay"] = streamDelay;
  start["counts_per_mm"] = countsPerMm;
  start["encoder_start"] = encoderStart;
  start["encoder_bits"] = encoderBits;
  start["vacuum_do"] = vacuumDo;
  start["vacuum_di"] = vacuumDi;
  start["pick_tolerance_mm"] = tolerance;
  start["scales"] = {{"speed", speedScale}, {"accel", accelScale}, {"jerk", jerkScale}};
  nlohmann::ordered_json arch = nlohmann::ordered_json::array();
  for (const auto& a : controller.arch) arch.push_back({a.startHeight, a.zLimit - cell.robot.base.z, a.endHeight});
  start["arch"] = arch;
  log.write(0.0, "start", start);
  const std::string line = start.dump() + "\n";
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fflush(stdout);

  QTimer stopPoll;
  QObject::connect(&stopPoll, &QTimer::timeout, &qapp, [&] {
    if (g_stop) qapp.quit();
  });
  stopPoll.start(20);
  QObject::connect(&sim, &SimServer::finished, &qapp, &QCoreApplication::quit);
  const int rc = qapp.exec();
  sim.stop();
  nlohmann::ordered_json summary = belt.summary();
  summary["commands"] = log.count("command");
  summary["refused"] = log.count("refused");
  summary["alarms"] = log.count("alarm");
  summary["mode"] = robot.mode();
  log.write(sim.now(), "summary", summary);
  log.close();
  return rc;
}
