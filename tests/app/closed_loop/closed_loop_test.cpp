// End to end: `pickline-cli run` against `pickline-robot-sim`, both real processes on loopback
// TCP (ephemeral ports from the simulator's start line), the simulator faster than real time.
// Expectations come from the simulator's own ground-truth log, from the offline
// `pickline-cli simulate` of the same stream, and from the shipped protocol tables.
#include <fstream>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "closed_loop_harness.hpp"

namespace pickline::testing {
namespace {

// K: fast enough for CI (the 200 picks take about 60 s of wall time at K = 20), slow enough that a
// client or simulator not scheduled for a few ms on a loaded machine stays within the client's lead
// (100 ms of wall time = 2 s of the line at K = 20). At K = 40 a loaded 2-core machine (load 16)
// loses picks to stalls of 30+ ms; at K = 20 it does not (docs/closed-loop.md, section 6).
constexpr double kFastScale = 20.0;
constexpr double kScale = 20.0;

std::string scaleText(double k) { return std::to_string(static_cast<int>(k)); }

// The client's per-workpiece records (--events lines with an "outcome").
std::map<std::pair<int, std::uint64_t>, json> clientRecords(const std::string& eventsPath) {
  std::map<std::pair<int, std::uint64_t>, json> out;
  for (const json& e : readJsonLines(eventsPath))
    if (e.contains("outcome")) out[{e.at("epoch").get<int>(), e.at("id").get<std::uint64_t>()}] = e;
  return out;
}

std::set<std::uint64_t> idsWhere(const std::vector<json>& log, const char* event, const char* outcome = nullptr) {
  std::set<std::uint64_t> ids;
  for (const json& e : log) {
    if (e.value("event", "") != event) continue;
    if (outcome && e.value("outcome", "") != outcome) continue;
    if (e.at("id").is_number_integer() && e.at("id").get<long long>() >= 0) ids.insert(e.at("id").get<std::uint64_t>());
  }
  return ids;
}

std::set<std::uint64_t> clientIds(const std::map<std::pair<int, std::uint64_t>, json>& records, int epoch,
                                  const std::function<bool(const json&)>& pick) {
  std::set<std::uint64_t> ids;
  for (const auto& [key, r] : records)
    if (key.first == epoch && pick(r)) ids.insert(key.second);
  return ids;
}

std::string causeOf(const json& r) { return r.contains("cause") && r.at("cause").is_string() ? r.at("cause").get<std::string>() : ""; }

double nearestRankP95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

// The simulator's fate of every workpiece has been logged (placed, or left the pick window).
bool allFatesLogged(const Simulator& sim, std::size_t count) {
  const auto log = sim.log();
  std::set<std::uint64_t> fate = idsWhere(log, "place", "placed");
  for (auto id : idsWhere(log, "left")) fate.insert(id);
  for (auto id : idsWhere(log, "place", "dropped")) fate.insert(id);  // let go off a place point
  return fate.size() >= count;
}

json simSummary(Simulator& sim) {
  sim.process.kill(SIGTERM);
  sim.process.wait(10.0);
  for (const json& e : sim.log())
    if (e.value("event", "") == "summary") return e;
  return json();
}

TEST(ClosedLoop, TwoHundredPicksAllAccountedForLikeTheSimulatorLogAndTheOfflineSimulation) {
  Simulator sim;
  sim.run({"--time-scale", scaleText(kFastScale), "--count", "200", "--seed", "1", "--stream-start", "enable"});
  const std::string events = tempPath("events") + ".jsonl";
  auto args = clientArgs(sim.ports);
  args.insert(args.end(), {"--time-scale", scaleText(kFastScale), "--count", "200", "--timeout", "150", "--lead-ms", "100", "--events", events});
  Child client;
  client.start(PICKLINE_CLI, args, false);
  ASSERT_EQ(client.wait(160.0), 0) << client.err();
  const json summary = json::parse(client.out());
  ASSERT_TRUE(waitUntil([&] { return allFatesLogged(sim, 200); }, 20.0));
  const json simEnd = simSummary(sim);
  const auto log = sim.log();

  // Every workpiece accounted for once; the causes add up.
  EXPECT_EQ(summary.at("generated"), 200);
  EXPECT_EQ(summary.at("detected"), 200);
  EXPECT_EQ(summary.at("end"), "completed");
  const std::size_t picked = summary.at("picked");
  std::size_t causes = 0;
  for (const auto& [name, n] : summary.at("miss_causes").items()) causes += n.get<std::size_t>();
  EXPECT_EQ(picked + causes, 200u);
  const auto records = clientRecords(events);
  ASSERT_EQ(records.size(), 200u);
  for (std::uint64_t id = 0; id < 200; ++id) EXPECT_TRUE(records.count({0, id})) << "id " << id;

  // The simulator's log and the client agree workpiece by workpiece.
  const auto clientPicked = clientIds(records, 0, [](const json& r) { return r.at("outcome") == "picked"; });
  const auto clientMissed = clientIds(records, 0, [](const json& r) { return r.at("outcome") != "picked"; });
  const auto clientGripMissed = clientIds(records, 0, [](const json& r) { return causeOf(r) == "grip_missed"; });
  EXPECT_EQ(clientPicked, idsWhere(log, "place", "placed"));
  EXPECT_EQ(clientGripMissed, idsWhere(log, "pick", "miss"));
  EXPECT_EQ(clientMissed, idsWhere(log, "left"));
  EXPECT_EQ(simEnd.at("placed"), picked);
  EXPECT_EQ(simEnd.at("missed_picks"), clientGripMissed.size());
  EXPECT_EQ(simEnd.at("refused"), summary.at("refused").size());

  // Within 1 % of the offline simulation of the same cell, stream and seed.
  Child offline;
  offline.start(PICKLINE_CLI, {"simulate", "--count", "200", "--seed", "1"}, false);
  ASSERT_EQ(offline.wait(30.0), 0) << offline.err();
  const std::size_t offlinePicked = json::parse(offline.out()).at("picked");
  EXPECT_LE(std::abs(static_cast<double>(picked) - static_cast<double>(offlinePicked)), 0.01 * 200.0)
      << "live " << picked << " offline " << offlinePicked;

  // The position error at the pick, from the simulator's judge (tool to workpiece centre at the
  // instant the vacuum came on), independent of the client's own figure.
  std::vector<double> distances;
  for (const json& e : log)
    if (e.value("event", "") == "pick" && e.value("outcome", "") == "held") distances.push_back(e.at("distance"));
  ASSERT_FALSE(distances.empty());
  EXPECT_LE(nearestRankP95(distances), 1.0);
  // The client's own estimate (feedback + encoder) is of the same size.
  EXPECT_LE(summary.at("pick_position_error_mm").at("p95").get<double>(), 1.5);
  EXPECT_GT(summary.at("picks_per_min").get<double>(), 9.0);
}

// A blended-door cell (/heights/door "blended", issue 12 section 1) over the controller link: the
// simulator's arch table is commissioned from the cell (index 1 = pick arch, 2 = place arch) and
// executes the blended Jump; the client expects the blended durations. Ground truth: the
// simulator's log (every pick held within 1 mm, every place placed) and the offline simulation of
// the same cell. Control: the same cell with the controller's sequential arch 0 (the client still
// plans blended moves) gives grip misses and slips: the durations the client expects matter.
TEST(ClosedLoop, BlendedDoorCellRunsOverTheLinkWithTheControllersArchTable) {
  json cell = json::parse(readText(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json"));
  cell["heights"]["door"] = "blended";
  const std::string cellPath = tempPath("blended_cell") + ".json";
  {
    std::ofstream out(cellPath);
    out << cell.dump(1);
  }
  {
    Simulator sim;
    sim.run({"--cell", cellPath, "--time-scale", scaleText(kFastScale), "--count", "80", "--seed", "2", "--stream-start", "enable"});
    const std::string events = tempPath("events") + ".jsonl";
    auto args = clientArgs(sim.ports);
    args.insert(args.end(), {"--cell", cellPath, "--time-scale", scaleText(kFastScale), "--count", "80", "--timeout", "120",
                             "--events", events});
    Child client;
    client.start(PICKLINE_CLI, args, false);
    ASSERT_EQ(client.wait(130.0), 0) << client.err();
    const json summary = json::parse(client.out());
    ASSERT_TRUE(waitUntil([&] { return allFatesLogged(sim, 80); }, 20.0));
    const auto log = sim.log();
    EXPECT_EQ(summary.at("end"), "completed");
    const std::size_t picked = summary.at("picked");
    EXPECT_EQ(summary.at("chain_slips"), 0) << "the controller's moves started off the client's plan";
    const auto records = clientRecords(events);
    const auto clientPicked = clientIds(records, 0, [](const json& r) { return r.at("outcome") == "picked"; });
    EXPECT_EQ(clientPicked, idsWhere(log, "place", "placed"));
    EXPECT_TRUE(idsWhere(log, "pick", "miss").empty());
    std::vector<double> distances;
    std::set<int> pickArches, placeArches;
    for (const json& e : log) {
      if (e.value("event", "") == "pick" && e.value("outcome", "") == "held") distances.push_back(e.at("distance"));
      if (e.value("event", "") == "queued" && e.value("command", "") == "Jump") {
        // A Jump to a place point is a place (or homing) move, any other a pick move.
        bool toPlace = false;
        for (const json& p : cell.at("output").at("place_points"))
          toPlace = toPlace || (std::abs(p.at("x").get<double>() - e.at("target").at("x").get<double>()) < 1e-6 &&
                                std::abs(p.at("y").get<double>() - e.at("target").at("y").get<double>()) < 1e-6);
        (toPlace ? placeArches : pickArches).insert(e.at("arch").get<int>());
      }
    }
    ASSERT_EQ(distances.size(), picked);
    EXPECT_LE(nearestRankP95(distances), 1.0);
    EXPECT_EQ(pickArches, (std::set<int>{1}));
    EXPECT_EQ(placeArches, (std::set<int>{2}));
    Child offline;
    offline.start(PICKLINE_CLI, {"simulate", "--cell", cellPath, "--count", "80", "--seed", "2"}, false);
    ASSERT_EQ(offline.wait(30.0), 0) << offline.err();
    const std::size_t offlinePicked = json::parse(offline.out()).at("picked");
    EXPECT_LE(std::abs(static_cast<double>(picked) - static_cast<double>(offlinePicked)), 0.01 * 80.0)
        << "live " << picked << " offline " << offlinePicked;
  }
  {
    Simulator sim;
    sim.run({"--cell", cellPath, "--time-scale", scaleText(kFastScale), "--count", "15", "--seed", "2", "--stream-start", "enable"});
    auto args = clientArgs(sim.ports);
    args.insert(args.end(), {"--cell", cellPath, "--time-scale", scaleText(kFastScale), "--count", "15", "--timeout", "60",
                             "--pick-arch", "0", "--place-arch", "0"});
    Child client;
    client.start(PICKLINE_CLI, args, false);
    ASSERT_EQ(client.wait(70.0), 0) << client.err();
    const json summary = json::parse(client.out());
    EXPECT_GT(summary.at("chain_slips").get<int>(), 0);
    EXPECT_GT(summary.at("miss_causes").at("grip_missed").get<int>(), 0);
  }
}

TEST(ClosedLoop, SimulatorKilledMidRunIsReportedReconnectedAndNothingIsLostFromTheAccounting) {
  Simulator first;
  first.run({"--time-scale", scaleText(kScale), "--count", "1000", "--seed", "3", "--stream-start", "enable"});
  const SimPorts ports = first.ports;
  const std::string events = tempPath("events") + ".jsonl";
  auto args = clientArgs(ports);
  args.insert(args.end(), {"--time-scale", scaleText(kScale), "--count", "10", "--timeout", "100",
                           "--link-timeout", "20", "--events", events});
  Child client;
  client.start(PICKLINE_CLI, args, false);
  // Kill it while the robot is in the cycle after its third pick.
  ASSERT_TRUE(waitUntil(
      [&] {
        std::size_t n = 0;
        for (const json& e : readJsonLines(events)) n += e.value("outcome", "") == "picked";
        return n >= 3;
      },
      60.0))
      << client.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  first.process.kill(SIGKILL);
  ASSERT_TRUE(waitUntil([&] { return client.err().find("robot link lost") != std::string::npos; }, 10.0))
      << client.err();
  const auto beforeRestart = clientRecords(events);

  // Back on the same ports: the client reconnects and goes on.
  Simulator second;
  second.run({"--time-scale", scaleText(kScale), "--count", "10", "--seed", "4", "--stream-start", "enable"}, &ports);
  ASSERT_EQ(client.wait(100.0), 0) << client.err();
  const json summary = json::parse(client.out());
  EXPECT_EQ(summary.at("reconnects"), 1);
  EXPECT_EQ(summary.at("end"), "completed");
  EXPECT_GE(summary.at("miss_causes").at("link_lost").get<int>(), 1);
  ASSERT_TRUE(waitUntil([&] { return allFatesLogged(second, 10); }, 20.0));
  (void)simSummary(second);

  const auto records = clientRecords(events);
  // Nothing the client knew before the kill was dropped from its accounting, and every record is
  // decided.
  for (const auto& [key, r] : beforeRestart) EXPECT_TRUE(records.count(key));
  for (const auto& [key, r] : records) EXPECT_NE(r.at("outcome"), "unfinished") << r.dump();
  std::size_t causes = 0;
  for (const auto& [name, n] : summary.at("miss_causes").items()) causes += n.get<std::size_t>();
  EXPECT_EQ(summary.at("picked").get<std::size_t>() + causes, summary.at("generated").get<std::size_t>());
  EXPECT_EQ(records.size(), summary.at("generated").get<std::size_t>());

  // Epoch 0 (the killed simulator): what it placed, the client counted as picked; every
  // detection it sent more than 0.1 s before its death reached the client's accounting.
  const auto log1 = first.log();
  EXPECT_EQ(clientIds(records, 0, [](const json& r) { return r.at("outcome") == "picked"; }),
            idsWhere(log1, "place", "placed"));
  double lastT = 0.0;
  for (const json& e : log1) lastT = std::max(lastT, e.value("t", 0.0));
  for (const json& e : log1)
    if (e.value("event", "") == "detection" && e.value("clients", 0) > 0 && e.at("t").get<double>() < lastT - 0.1)
      EXPECT_TRUE(records.count({0, e.at("id").get<std::uint64_t>()})) << e.dump();
  // Epoch 1 (the new simulator): all ten, as its log says.
  const auto log2 = second.log();
  for (std::uint64_t id = 0; id < 10; ++id) EXPECT_TRUE(records.count({1, id})) << "id " << id;
  EXPECT_EQ(clientIds(records, 1, [](const json& r) { return r.at("outcome") == "picked"; }),
            idsWhere(log2, "place", "placed"));
}

// A cell file for the client whose fourth place point lies 15 mm below the belt surface: its own
// Z stroke reaches it, the simulator's (the built-in cell: q3 >= -210 mm, base at 200 mm) does not.
std::string cellWithUnreachablePlacePoint() {
  json cell = json::parse(readText(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json"));
  cell["robot"]["joint_limits"][2]["min"] = -230.0;
  cell["output"]["place_points"][3]["z"] = -15.0;
  const std::string path = tempPath("cell") + ".json";
  std::ofstream(path) << cell.dump(2);
  return path;
}

TEST(ClosedLoop, RefusedMoveIsReportedWithTheProtocolErrorIdAndTheLineGoesOn) {
  Simulator sim;
  sim.run({"--time-scale", scaleText(kScale), "--count", "12", "--seed", "2", "--stream-start", "enable"});
  const std::string events = tempPath("events") + ".jsonl";
  auto args = clientArgs(sim.ports);
  args.insert(args.end(), {"--time-scale", scaleText(kScale), "--count", "12", "--timeout", "60", "--cell",
                           cellWithUnreachablePlacePoint(), "--events", events});
  Child client;
  client.start(PICKLINE_CLI, args, false);
  ASSERT_EQ(client.wait(70.0), 0) << client.err();
  const json summary = json::parse(client.out());
  ASSERT_TRUE(waitUntil([&] { return allFatesLogged(sim, 12); }, 20.0));
  (void)simSummary(sim);

  // The simulator's refusals, as its log has them: every one is in the summary, with its id.
  std::vector<std::pair<std::string, int>> simRefused;
  for (const json& e : sim.log())
    if (e.value("event", "") == "command" && e.value("error_id", 0) != 0)
      simRefused.emplace_back(e.at("text"), e.at("error_id"));
  ASSERT_GE(simRefused.size(), 1u);
  ASSERT_EQ(summary.at("refused").size(), simRefused.size());
  for (std::size_t i = 0; i < simRefused.size(); ++i) {
    const json& r = summary.at("refused")[i];
    EXPECT_EQ(r.at("error_id"), simRefused[i].second);
    EXPECT_EQ(r.at("error_id"), -40003);  // parameter 3 (z) out of range: below the Z stroke
    EXPECT_EQ(r.at("command"), simRefused[i].first);
    EXPECT_NE(r.at("message").get<std::string>().find("-40003"), std::string::npos);
  }
  EXPECT_NE(client.err().find("error id -40003"), std::string::npos) << client.err();
  EXPECT_EQ(summary.at("miss_causes").at("refused"), simRefused.size());
  // The line went on: the other place points were served.
  EXPECT_GE(summary.at("picked").get<int>(), 6);
  EXPECT_EQ(summary.at("end"), "completed");
}

// A simulator with `count` pieces (seed) at kScale and a client run on it with --events; returns
// once the client has picked its first piece (the line is running).
void startRunUntilFirstPick(Simulator& sim, Child& client, const std::string& events, int count, int seed) {
  sim.run({"--time-scale", scaleText(kScale), "--count", std::to_string(count), "--seed", std::to_string(seed),
           "--stream-start", "enable"});
  auto args = clientArgs(sim.ports);
  args.insert(args.end(),
              {"--time-scale", scaleText(kScale), "--count", std::to_string(count), "--timeout", "60", "--events", events});
  client.start(PICKLINE_CLI, args, false);
  ASSERT_TRUE(waitUntil(
      [&] {
        for (const json& e : readJsonLines(events))
          if (e.value("outcome", "") == "picked") return true;
        return false;
      },
      60.0));
}

TEST(ClosedLoop, AlarmStopsTheLineAndShowsItsText) {
  Simulator sim;
  Child client;
  const std::string events = tempPath("events") + ".jsonl";
  ASSERT_NO_FATAL_FAILURE(startRunUntilFirstPick(sim, client, events, 100, 5));
  // Raise a collision alarm through a second dashboard connection (the simulator's test command).
  const std::string reply = request(sim.ports.dashboard, "SimFault(alarm,-2)");
  ASSERT_EQ(reply.rfind("0,", 0), 0u) << reply;
  EXPECT_EQ(client.wait(30.0), 1) << client.err();
  const json summary = json::parse(client.out());
  EXPECT_EQ(summary.at("end"), "alarm");
  ASSERT_GE(summary.at("alarms").size(), 1u);
  const json& alarm = summary.at("alarms")[0];
  EXPECT_EQ(alarm.at("id"), -2);
  // The text of the shipped protocol tables.
  const json tables = json::parse(readText(std::string(PICKLINE_SOURCE_DIR) + "/resources/link/dobot_protocol_tables.json"));
  std::string expected;
  for (const json& a : tables.at("controller_alarms"))
    if (a.at("id") == -2) expected = a.at("text");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(alarm.at("text"), expected);
  EXPECT_NE(client.err().find(expected), std::string::npos) << client.err();
  // Nothing was left undecided: what the alarm interrupted is counted as such.
  std::size_t causes = 0;
  for (const auto& [name, n] : summary.at("miss_causes").items()) causes += n.get<std::size_t>();
  EXPECT_EQ(summary.at("picked").get<std::size_t>() + causes, summary.at("generated").get<std::size_t>());
  EXPECT_GE(summary.at("miss_causes").at("alarm").get<int>(), 1);
  // The simulator raised it (its log) and stopped the arm.
  bool logged = false;
  for (const json& e : sim.log()) logged = logged || e.value("event", "") == "alarm";
  EXPECT_TRUE(logged);
}

// The race behind a CI failure: the alarm's refusal of a motion command reaches the client before
// the feedback shows RobotMode 9. Here the feedback stalls for 5 simulated seconds (0.25 s wall,
// under the 0.5 s feedback heartbeat) and the alarm is raised inside the stall, so every command
// sent meanwhile is refused while the client still sees the old mode. The run must still end as
// "alarm" with the alarm's id and text (not "refused": recovery moves sent into the alarm), and
// the refusals of the stall are marked as the alarm's.
TEST(ClosedLoop, AnAlarmWhoseRefusalsOvertakeTheFeedbackStopsTheLineAsAnAlarm) {
  Simulator sim;
  Child client;
  const std::string events = tempPath("events") + ".jsonl";
  ASSERT_NO_FATAL_FAILURE(startRunUntilFirstPick(sim, client, events, 200, 7));
  ASSERT_EQ(request(sim.ports.dashboard, "SimFault(stall,5)").rfind("0,", 0), 0u);
  ASSERT_EQ(request(sim.ports.dashboard, "SimFault(alarm,-2)").rfind("0,", 0), 0u);
  EXPECT_EQ(client.wait(30.0), 1) << client.err();
  const json summary = json::parse(client.out());
  EXPECT_EQ(summary.at("end"), "alarm") << client.err();
  ASSERT_GE(summary.at("alarms").size(), 1u);
  EXPECT_EQ(summary.at("alarms")[0].at("id"), -2);
  // The simulator refused at least one command during the alarm (else this case did not happen).
  std::size_t refusedBySim = 0;
  bool alarmSeen = false;
  for (const json& e : sim.log()) {
    if (e.value("event", "") == "alarm" && !e.value("cleared", false)) alarmSeen = true;
    if (alarmSeen && e.value("event", "") == "command" && e.value("error_id", 0) != 0) ++refusedBySim;
  }
  ASSERT_TRUE(alarmSeen);
  ASSERT_GE(refusedBySim, 1u) << "no command reached the simulator during the stall: the race was not provoked";
  // Every refusal the client recorded after the alarm says so.
  std::size_t marked = 0;
  for (const json& e : readJsonLines(events))
    if (e.value("event", "") == "refused") {
      EXPECT_TRUE(e.value("alarm", false)) << e.dump();
      ++marked;
    }
  EXPECT_GE(marked, 1u);
  std::size_t causes = 0;
  for (const auto& [name, n] : summary.at("miss_causes").items()) causes += n.get<std::size_t>();
  EXPECT_EQ(summary.at("picked").get<std::size_t>() + causes, summary.at("generated").get<std::size_t>());
}

TEST(ClosedLoop, ExitCodes) {
  // 2: usage errors name the option.
  {
    Child c;
    c.start(PICKLINE_CLI, {"run", "--robot", "127.0.0.1", "--encoder", "nowhere", "--detections", "127.0.0.1:1"}, false);
    EXPECT_EQ(c.wait(10.0), 2);
    EXPECT_EQ(c.err().rfind("error: --encoder", 0), 0u) << c.err();
  }
  {
    Child c;
    c.start(PICKLINE_CLI, {"run", "--encoder", "127.0.0.1:1", "--detections", "127.0.0.1:1"}, false);
    EXPECT_EQ(c.wait(10.0), 2);
    EXPECT_NE(c.err().find("--robot"), std::string::npos) << c.err();
  }
  // 2: a --time-scale the controller's clock contradicts.
  {
    Simulator sim;
    sim.run({"--time-scale", "10", "--count", "5"});
    auto args = clientArgs(sim.ports);
    args.insert(args.end(), {"--time-scale", "40", "--timeout", "20"});
    Child c;
    c.start(PICKLINE_CLI, args, false);
    EXPECT_EQ(c.wait(30.0), 2) << c.err();
    EXPECT_NE(c.err().find("error: --time-scale"), std::string::npos) << c.err();
  }
  // 1: the controller goes away for good.
  {
    Simulator sim;
    sim.run({"--time-scale", scaleText(kScale), "--count", "50", "--stream-start", "enable"});
    auto args = clientArgs(sim.ports);
    args.insert(args.end(), {"--time-scale", scaleText(kScale), "--count", "50", "--link-timeout", "1",
                             "--timeout", "60"});
    Child c;
    c.start(PICKLINE_CLI, args, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    sim.process.kill(SIGKILL);
    EXPECT_EQ(c.wait(20.0), 1) << c.err();
    EXPECT_NE(c.err().find("link failed for good"), std::string::npos) << c.err();
    const json summary = json::parse(c.out());
    EXPECT_EQ(summary.at("end"), "link_failed");
  }
}

}  // namespace
}  // namespace pickline::testing
