// pickline_plant's MqttPublisher (app/plant) against a real mosquitto on 127.0.0.1, observed by a
// subscriber of the test's own: what is kept while the broker is away (the newest retained text
// only, a bounded list of events), and the pacing of the counters. docs/mqtt.md, "Decisions".
#include <gtest/gtest.h>

#include "MqttPublisher.h"
#include "mqtt_test_support.hpp"

namespace pickline::testing {
namespace {

TEST(MqttPublisher, WhileTheBrokerIsAwayOnlyTheNewestRetainedTextsAreKeptAndEventsAreBounded) {
  Broker broker(freePort());  // not started yet
  plant::MqttConfig c;
  c.port = broker.port();
  c.prefix = "t/away";
  c.clientId = "publisher-away";
  c.maxQueuedEvents = 8;
  // One attempt every 2 s: the broker and the subscriber are up between two attempts.
  c.reconnectMinS = 2.0;
  c.reconnectMaxS = 2.0;
  plant::MqttPublisher p(c);
  std::string why;
  ASSERT_TRUE(p.start(R"({"online":false})", &why)) << why;
  for (int i = 0; i < 1000; ++i) p.setPaced("counters", json({{"n", i}}).dump());
  for (int i = 0; i < 5; ++i) p.setRetained("state", json({{"online", true}, {"s", i}}).dump());
  for (int i = 0; i < 20; ++i) p.publishEvent("events", json({{"i", i}}).dump());
  ASSERT_TRUE(waitUntil([&] { return p.statistics().connectFailures >= 1; }, 5.0));
  const auto away = p.statistics();
  EXPECT_EQ(away.connects, 0u);
  EXPECT_FALSE(away.connected);
  EXPECT_EQ(away.droppedEvents, 12u);
  EXPECT_NE(away.lastError.find("127.0.0.1:" + std::to_string(broker.port())), std::string::npos) << away.lastError;

  broker.start();
  Subscriber sub(broker.port(), c.prefix);
  ASSERT_TRUE(sub.waitFor("events", [](const Message& m) { return m.payload.at("i") == 19; }, 10.0));
  EXPECT_TRUE(p.statistics().connected);
  EXPECT_TRUE(p.stop("state", json({{"online", false}, {"final", true}}).dump(), 5.0));
  ASSERT_TRUE(sub.waitFor("state", [](const Message& m) { return m.payload.value("final", false); }, 5.0));

  // Exactly the newest text of each retained topic, then the 8 newest events in order.
  const auto counters = sub.messages("counters");
  ASSERT_EQ(counters.size(), 1u);
  EXPECT_EQ(counters[0].payload.at("n"), 999);
  const auto states = sub.messages("state");
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[0].payload.at("s"), 4);
  const auto events = sub.messages("events");
  ASSERT_EQ(events.size(), 8u);
  for (std::size_t k = 0; k < events.size(); ++k) EXPECT_EQ(events[k].payload.at("i"), 12 + static_cast<int>(k));
  // The state came first after the connect.
  EXPECT_EQ(sub.messages().front().topic, c.prefix + "/state");
}

TEST(MqttPublisher, CountersArePacedAndTheNewestWins) {
  Broker broker(freePort());
  broker.start();
  Subscriber sub(broker.port(), "t/paced");
  plant::MqttConfig c;
  c.port = broker.port();
  c.prefix = "t/paced";
  c.clientId = "publisher-paced";
  c.countersMinIntervalS = 0.2;
  plant::MqttPublisher p(c);
  std::string why;
  ASSERT_TRUE(p.start(R"({"online":false})", &why)) << why;
  ASSERT_TRUE(waitUntil([&] { return p.statistics().connected; }, 10.0));
  const auto t0 = Clock::now();
  for (int i = 0; i < 200; ++i) {
    p.setPaced("counters", json({{"n", i}}).dump());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the producer's pace, not a synchronization
  }
  const double producing = since(t0);
  EXPECT_TRUE(p.stop("state", R"({"online":false,"final":true})", 5.0));
  ASSERT_TRUE(sub.waitFor("state", [](const Message& m) { return m.payload.value("final", false); }, 5.0));
  const auto counters = sub.messages("counters");
  ASSERT_GE(counters.size(), 2u);
  // The first change goes out with the network thread's next round (<= 50 ms = 10 steps), not
  // after a pace interval (0.2 s = 40 steps).
  EXPECT_LE(counters.front().payload.at("n").get<int>(), 30);
  EXPECT_EQ(counters.back().payload.at("n"), 199);  // the newest is never lost
  // At most one per 0.2 s (plus the first and the last).
  EXPECT_LE(static_cast<double>(counters.size()), producing / 0.2 + 2.0) << counters.size() << " in " << producing << " s";
  for (std::size_t i = 1; i < counters.size(); ++i) EXPECT_GT(counters[i].payload.at("n"), counters[i - 1].payload.at("n"));
}

}  // namespace
}  // namespace pickline::testing
