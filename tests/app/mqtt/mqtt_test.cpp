// Plant side end to end (issue 10 section 5): `pickline-cli run --mqtt` against a real mosquitto
// broker that the test starts on 127.0.0.1 (a free port, a generated config file), the real
// pickline-robot-sim, and subscribers of the test's own (libmosquitto, nothing shared with the
// code under test). Expectations: the run's own summary JSON on stdout, the simulator's protocol
// tables, the MQTT rules for retained messages (a late subscriber gets them with the retain flag)
// and the last will (published by the broker when the client dies). docs/mqtt.md.
#include <gtest/gtest.h>

#include <algorithm>

#include "mqtt_test_support.hpp"

namespace pickline::testing {
namespace {

constexpr double kScale = 20.0;

std::string scaleText() { return std::to_string(static_cast<int>(kScale)); }

std::size_t pickedIn(const std::string& eventsPath) {
  std::size_t n = 0;
  for (const json& e : readJsonLines(eventsPath)) n += e.value("outcome", "") == "picked";
  return n;
}

// The final counters agree with the summary the run printed (computed by the loop from its
// records, not from the event lines the publisher counts).
void expectCountersEqualSummary(const json& counters, const json& summary) {
  EXPECT_TRUE(counters.at("final").get<bool>());
  for (const char* k : {"generated", "detected", "picked", "missed", "reconnects"})
    EXPECT_EQ(counters.at(k), summary.at(k)) << k;
  EXPECT_EQ(counters.at("miss_causes"), summary.at("miss_causes"));
  EXPECT_EQ(counters.at("refusals").get<std::size_t>(), summary.at("refused").size());
  EXPECT_EQ(counters.at("alarms").get<std::size_t>(), summary.at("alarms").size());
}

TEST(Mqtt, LateSubscriberGetsRetainedStateAndCountersAndTheFinalCountersEqualTheSummary) {
  Broker broker(freePort());
  broker.start();
  const std::string prefix = "pickline/test-late";
  Subscriber early(broker.port(), prefix);
  Simulator sim;
  sim.run({"--time-scale", scaleText(), "--count", "40", "--seed", "1", "--stream-start", "enable"});
  auto args = clientArgs(sim.ports);
  args.insert(args.end(), {"--time-scale", scaleText(), "--count", "40", "--timeout", "90", "--mqtt",
                           "127.0.0.1:" + std::to_string(broker.port()), "--mqtt-prefix", prefix, "--mqtt-client-id",
                           "pickline-test-late"});
  Child client;
  const auto t0 = Clock::now();
  client.start(PICKLINE_CLI, args, false);

  // Mid-run: a subscriber that connects now gets the retained state and counters at once.
  ASSERT_TRUE(early.waitFor("counters", [](const Message& m) { return m.payload.value("picked", 0) >= 3; }, 60.0))
      << client.err();
  {
    Subscriber late(broker.port(), prefix);
    const auto state = late.waitFor("state", [](const Message& m) { return m.retained; }, 5.0);
    ASSERT_TRUE(state);
    EXPECT_TRUE(state->payload.at("online").get<bool>());
    EXPECT_EQ(state->payload.at("line"), "running");
    EXPECT_EQ(state->payload.at("links"), json({{"robot", true}, {"encoder", true}, {"detections", true}}));
    EXPECT_TRUE(state->payload.at("robot_mode") == 5 || state->payload.at("robot_mode") == 7) << state->payload;
    EXPECT_EQ(state->payload.at("client_id"), "pickline-test-late");
    const auto counters = late.waitFor("counters", [](const Message& m) { return m.retained; }, 5.0);
    ASSERT_TRUE(counters);
    EXPECT_GE(counters->payload.at("picked").get<int>(), 3);
    const auto active = late.waitFor("alarms/active", [](const Message& m) { return m.retained; }, 5.0);
    ASSERT_TRUE(active);
    EXPECT_TRUE(active->payload.at("alarms").empty());
  }

  ASSERT_EQ(client.wait(90.0), 0) << client.err();
  const double wallS = since(t0);
  const json summary = json::parse(client.out());
  EXPECT_EQ(summary.at("end"), "completed");
  EXPECT_EQ(summary.at("generated"), 40);

  // The final counters and the summary topic, as the early subscriber saw them.
  const auto finalCounters = early.waitFor("counters", [](const Message& m) { return m.payload.value("final", false); }, 5.0);
  ASSERT_TRUE(finalCounters);
  expectCountersEqualSummary(finalCounters->payload, summary);
  const auto summaryMsg = early.waitFor("summary", [](const Message&) { return true; }, 5.0);
  ASSERT_TRUE(summaryMsg);
  EXPECT_EQ(summaryMsg->payload.at("summary"), summary);
  EXPECT_EQ(summaryMsg->payload.at("exit_code"), 0);
  EXPECT_EQ(summaryMsg->payload.at("run_id"), finalCounters->payload.at("run_id"));
  // The final state: offline after a clean end (no will), sent after the final counters.
  const auto all = early.messages();
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.back().topic, prefix + "/state");
  EXPECT_FALSE(all.back().payload.at("online").get<bool>());
  EXPECT_EQ(all.back().payload.at("line"), "offline");
  EXPECT_EQ(all.back().payload.at("end"), "completed");

  // Counters: never going backwards, and paced: at most one per 0.25 s of the run plus the
  // first and the final one (1 Hz heartbeat included).
  const auto counters = early.messages("counters");
  for (std::size_t i = 1; i < counters.size(); ++i) {
    EXPECT_GE(counters[i].payload.at("picked"), counters[i - 1].payload.at("picked"));
    EXPECT_GE(counters[i].payload.at("generated"), counters[i - 1].payload.at("generated"));
  }
  EXPECT_LE(static_cast<double>(counters.size()), wallS / 0.25 + 2.0) << counters.size() << " in " << wallS << " s";

  // picks_per_min = picks in the last 60 s of the line's clock = the last 60 / K = 3 s of wall
  // time at K = 20: compare with the picks the subscriber itself saw arrive in the 3 s before
  // each message (its own clock), for every message at least 3 s after the first pick. The
  // tolerance covers the pacing (0.25 s) and the delivery at both ends of the window: 2 picks.
  const double windowWall = 60.0 / kScale;
  std::optional<Clock::time_point> firstPick;
  for (const auto& m : counters)
    if (!firstPick && m.payload.at("picked").get<int>() > 0) firstPick = m.received;
  ASSERT_TRUE(firstPick);
  std::size_t compared = 0;
  for (std::size_t i = 0; i < counters.size(); ++i) {
    const Message& m = counters[i];
    if (m.payload.at("final").get<bool>()) continue;
    if (std::chrono::duration<double>(m.received - *firstPick).count() < windowWall + 0.5) continue;
    // The picked count at (received - window): the newest message before that instant.
    int before = 0;
    for (std::size_t k = 0; k < i; ++k)
      if (std::chrono::duration<double>(m.received - counters[k].received).count() >= windowWall)
        before = counters[k].payload.at("picked").get<int>();
    const double seen = m.payload.at("picked").get<int>() - before;
    EXPECT_NEAR(m.payload.at("picks_per_min").get<double>(), seen, 2.0) << m.payload;
    ++compared;
  }
  EXPECT_GE(compared, 3u);

  // After the run: everything is still retained for a newcomer.
  Subscriber after(broker.port(), prefix);
  const auto retainedCounters = after.waitFor("counters", [](const Message& m) { return m.retained; }, 5.0);
  ASSERT_TRUE(retainedCounters);
  EXPECT_EQ(retainedCounters->payload, finalCounters->payload);
  const auto retainedSummary = after.waitFor("summary", [](const Message& m) { return m.retained; }, 5.0);
  ASSERT_TRUE(retainedSummary);
  EXPECT_EQ(retainedSummary->payload.at("summary"), summary);
}

TEST(Mqtt, AlarmIsPublishedAsRaisedAndActiveWithTheControllerText) {
  Broker broker(freePort());
  broker.start();
  const std::string prefix = "plant/line1/cell-3";
  Subscriber sub(broker.port(), prefix);
  Simulator sim;
  sim.run({"--time-scale", scaleText(), "--count", "100", "--seed", "5", "--stream-start", "enable"});
  const std::string events = tempPath("events") + ".jsonl";
  auto args = clientArgs(sim.ports);
  args.insert(args.end(), {"--time-scale", scaleText(), "--count", "100", "--timeout", "60", "--events", events,
                           "--mqtt", "127.0.0.1:" + std::to_string(broker.port()), "--mqtt-prefix", prefix});
  Child client;
  client.start(PICKLINE_CLI, args, false);
  ASSERT_TRUE(waitUntil([&] { return pickedIn(events) >= 1; }, 60.0)) << client.err();
  const std::string reply = request(sim.ports.dashboard, "SimFault(alarm,-2)");
  ASSERT_EQ(reply.rfind("0,", 0), 0u) << reply;
  EXPECT_EQ(client.wait(30.0), 1) << client.err();
  const json summary = json::parse(client.out());
  ASSERT_EQ(summary.at("end"), "alarm");
  ASSERT_GE(summary.at("alarms").size(), 1u);
  const std::string text = summary.at("alarms")[0].at("text");
  EXPECT_FALSE(text.empty());

  const auto raised = sub.waitFor("alarms/events", [](const Message& m) { return m.payload.value("event", "") == "raised"; }, 5.0);
  ASSERT_TRUE(raised);
  EXPECT_EQ(raised->payload.at("id"), -2);
  EXPECT_EQ(raised->payload.at("text"), text);
  EXPECT_FALSE(raised->retained);
  // The alarm state while it was active, and the robot mode 9 in the state.
  EXPECT_TRUE(sub.waitFor("state", [](const Message& m) { return m.payload.value("alarm_active", false) &&
                                                                 m.payload.value("robot_mode", 0) == 9; }, 5.0));
  const auto finalCounters = sub.waitFor("counters", [](const Message& m) { return m.payload.value("final", false); }, 5.0);
  ASSERT_TRUE(finalCounters);
  expectCountersEqualSummary(finalCounters->payload, summary);
  EXPECT_GE(finalCounters->payload.at("miss_causes").at("alarm").get<int>(), 1);

  // A newcomer after the run: the alarm is still active (the line stopped on it), retained.
  Subscriber after(broker.port(), prefix);
  const auto active = after.waitFor("alarms/active", [](const Message& m) { return m.retained; }, 5.0);
  ASSERT_TRUE(active);
  ASSERT_EQ(active->payload.at("alarms").size(), 1u);
  EXPECT_EQ(active->payload.at("alarms")[0].at("id"), -2);
  EXPECT_EQ(active->payload.at("alarms")[0].at("text"), text);
  const auto state = after.waitFor("state", [](const Message& m) { return m.retained; }, 5.0);
  ASSERT_TRUE(state);
  EXPECT_EQ(state->payload.at("end"), "alarm");
  EXPECT_FALSE(state->payload.at("online").get<bool>());
  // Events are not retained: a newcomer gets none.
  EXPECT_TRUE(after.messages("alarms/events").empty());
}

TEST(Mqtt, KillMinusNineLeavesTheLastWillOfflineRetained) {
  Broker broker(freePort());
  broker.start();
  const std::string prefix = "pickline/test-will";
  Subscriber sub(broker.port(), prefix);
  Simulator sim;
  sim.run({"--time-scale", scaleText(), "--count", "400", "--seed", "2", "--stream-start", "enable"});
  auto args = clientArgs(sim.ports);
  args.insert(args.end(), {"--time-scale", scaleText(), "--timeout", "120", "--mqtt",
                           "127.0.0.1:" + std::to_string(broker.port()), "--mqtt-prefix", prefix});
  Child client;
  client.start(PICKLINE_CLI, args, false);
  ASSERT_TRUE(sub.waitFor("state", [](const Message& m) { return m.payload.value("line", "") == "running"; }, 60.0))
      << client.err();
  const std::string runId = sub.messages("state").back().payload.at("run_id");
  client.kill(SIGKILL);
  // The broker publishes the will (the client had no chance to say anything).
  const auto will = sub.waitFor("state", [](const Message& m) { return !m.payload.value("online", true); }, 10.0);
  ASSERT_TRUE(will);
  EXPECT_EQ(will->payload.at("line"), "offline");
  EXPECT_NE(will->payload.at("reason").get<std::string>().find("last will"), std::string::npos) << will->payload;
  EXPECT_EQ(will->payload.at("run_id"), runId);
  // ... and keeps it retained for whoever comes next.
  Subscriber after(broker.port(), prefix);
  const auto retained = after.waitFor("state", [](const Message& m) { return m.retained; }, 5.0);
  ASSERT_TRUE(retained);
  EXPECT_EQ(retained->payload.at("line"), "offline");
  EXPECT_EQ(retained->payload.at("reason"), will->payload.at("reason"));
}

TEST(Mqtt, BrokerAbsentAtStartThenKilledAndRestartedOnTheSamePortPublishingResumes) {
  Broker broker(freePort());  // not started yet: the run must start without it
  const std::string prefix = "pickline/test-reconnect";
  Simulator sim;
  sim.run({"--time-scale", scaleText(), "--count", "400", "--seed", "3", "--stream-start", "enable"});
  const std::string events = tempPath("events") + ".jsonl";
  auto args = clientArgs(sim.ports);
  args.insert(args.end(), {"--time-scale", scaleText(), "--timeout", "150", "--events", events, "--mqtt",
                           "127.0.0.1:" + std::to_string(broker.port()), "--mqtt-prefix", prefix});
  Child client;
  client.start(PICKLINE_CLI, args, false);
  // The line runs without a broker.
  ASSERT_TRUE(waitUntil([&] { return pickedIn(events) >= 2; }, 60.0)) << client.err();
  EXPECT_NE(client.err().find("mqtt: cannot reach 127.0.0.1:" + std::to_string(broker.port())), std::string::npos)
      << client.err();

  // The broker comes: the newest state and counters are published, nothing stale before them
  // (nothing was queued meanwhile): the first counters message a subscriber gets (live, or
  // retained if it subscribed late) is at least as new as the events file before the broker came.
  auto comeBack = [&](const char* phase) {
    const std::size_t pickedBefore = pickedIn(events);
    broker.start();
    Subscriber first(broker.port(), prefix);
    const auto state = first.waitFor("state", [](const Message& m) { return m.payload.value("online", false); }, 15.0);
    ASSERT_TRUE(state) << phase << ": " << client.err();
    EXPECT_EQ(state->payload.at("line"), "running") << phase;
    ASSERT_TRUE(first.waitFor("counters", [](const Message&) { return true; }, 5.0)) << phase;
    EXPECT_GE(first.messages("counters").front().payload.at("picked").get<std::size_t>(), pickedBefore) << phase;
    // Retained on the new broker (it started empty): a second subscriber gets both at once.
    Subscriber second(broker.port(), prefix);
    const auto retained = second.waitFor("state", [](const Message& m) { return m.retained; }, 5.0);
    ASSERT_TRUE(retained) << phase;
    EXPECT_TRUE(retained->payload.at("online").get<bool>()) << phase;
    EXPECT_TRUE(second.waitFor("counters", [](const Message& m) { return m.retained; }, 5.0)) << phase;
    // Live counters follow (the line goes on).
    EXPECT_TRUE(second.waitFor("counters", [](const Message& m) { return !m.retained; }, 10.0)) << phase;
  };
  comeBack("first connect");
  EXPECT_NE(client.err().find("mqtt: connected to 127.0.0.1:" + std::to_string(broker.port())), std::string::npos);

  // Kill the broker mid-run; the line goes on; the broker returns on the same port, empty.
  broker.kill();
  const std::size_t pickedAtKill = pickedIn(events);
  ASSERT_TRUE(waitUntil([&] { return pickedIn(events) >= pickedAtKill + 2; }, 60.0)) << client.err();
  ASSERT_TRUE(client.running());
  comeBack("reconnect");
  EXPECT_NE(client.err().find("connected to 127.0.0.1:" + std::to_string(broker.port()) + " again"), std::string::npos)
      << client.err();

  // A clean stop: the final counters equal the summary.
  Subscriber last(broker.port(), prefix);
  client.kill(SIGTERM);
  ASSERT_EQ(client.wait(30.0), 0) << client.err();
  const json summary = json::parse(client.out());
  EXPECT_EQ(summary.at("end"), "stopped");
  const auto finalCounters = last.waitFor("counters", [](const Message& m) { return m.payload.value("final", false); }, 5.0);
  ASSERT_TRUE(finalCounters);
  expectCountersEqualSummary(finalCounters->payload, summary);
  broker.kill();
}

TEST(Mqtt, BadOptionsGetAClearErrorAndExitTwo) {
  const std::vector<std::string> base = {"run", "--robot", "127.0.0.1", "--encoder", "127.0.0.1:1", "--detections",
                                         "127.0.0.1:2"};
  struct Case {
    std::vector<std::string> extra;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--mqtt", "localhost"}, "--mqtt: expected HOST:PORT"},
      {{"--mqtt", ":1883"}, "--mqtt: the host must have 1..253 characters"},
      {{"--mqtt", "127.0.0.1:0"}, "--mqtt port: must be an integer in [1, 65535], got '0'"},
      {{"--mqtt", "127.0.0.1:65536"}, "--mqtt port: must be an integer in [1, 65535], got '65536'"},
      {{"--mqtt", "127.0.0.1:18x3"}, "--mqtt port: '18x3'"},
      {{"--mqtt", "bad host:1883"}, "--mqtt: host 'bad host' has a character outside"},
      {{"--mqtt", "[::1:1883"}, "--mqtt: expected HOST:PORT"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt-prefix", "a/+/b"}, "--mqtt-prefix: 'a/+/b' contains the wildcard '+'"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt-prefix", "a/#"}, "contains the wildcard '#'"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt-prefix", "a//b"}, "--mqtt-prefix: 'a//b' has an empty level"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt-prefix", "a/"}, "has an empty level"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt-prefix", "$SYS/x"}, "starts with '$'"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt-prefix", ""}, "--mqtt-prefix"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt-client-id", "a b"}, "--mqtt-client-id: 'a b' has a character outside"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt-client-id", std::string(65, 'x')}, "has 65 characters"},
      {{"--mqtt-prefix", "a/b"}, "--mqtt-prefix: needs --mqtt HOST:PORT"},
      {{"--mqtt-client-id", "x"}, "--mqtt-client-id: needs --mqtt HOST:PORT"},
      {{"--mqtt", "127.0.0.1:1883", "--mqtt", "127.0.0.1:1884"}, "--mqtt"},
  };
  for (const Case& c : cases) {
    auto args = base;
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    Child child;
    child.start(PICKLINE_CLI, args, false);
    EXPECT_EQ(child.wait(10.0), 2) << c.expected;
    const std::string err = child.err();
    EXPECT_NE(err.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << err;
    EXPECT_EQ(err.rfind("error: ", 0), 0u) << err;
  }
}

}  // namespace
}  // namespace pickline::testing
