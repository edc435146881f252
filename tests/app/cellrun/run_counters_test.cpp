// RunCounters (app/cellrun): the Dashboard's counters from hand-written event lines of the closed
// loop (the `--events` format, sim::run_record_json) and statuses; every expectation worked out by
// hand in the comments.
#include <gtest/gtest.h>

#include "run_counters.hpp"

namespace pickline::cellrun {
namespace {

RunStatus at(double t) {
  RunStatus s;
  s.timeValid = true;
  s.controllerS = t;
  s.line = LineState::Running;
  return s;
}

constexpr auto kLeft = static_cast<std::size_t>(sim::RunMissCause::LeftWhileBusy);
constexpr auto kGrip = static_cast<std::size_t>(sim::RunMissCause::GripMissed);

TEST(RunCounters, ShiftWindowCycleTimeAndLeftTheWindow) {
  RunCounters c(5.0);           // a 5 s rolling window
  c.setWindowExit(1000.0, 100.0);  // 1000 mm from the entry to the window's end at 100 mm/s: 10 s
  c.beginRun();
  c.addStatus(at(5.0), 0.0);  // the shift's first line time: 5 s
  EXPECT_TRUE(c.addEvent(R"({"id":0,"kind":"white_round","epoch":0,"detected":true,"outcome":"picked","cause":null,
    "detection_time":1,"arrival_time":0.5,"decision_time":2,"planned_pick_time":6,"measured_pick_time":6.0,
    "timing_error_ms":2.0,"position_error_mm":0.5})"));
  EXPECT_TRUE(c.addEvent(R"({"id":1,"detected":true,"outcome":"picked","cause":null,"arrival_time":2,
    "decision_time":4,"planned_pick_time":9,"measured_pick_time":9.0,"timing_error_ms":-1.0,"position_error_mm":0.25})"));
  // Missed at 7 s, arrived at 3 s: leaves the window at 3 + 10 = 13 s.
  EXPECT_TRUE(c.addEvent(R"({"id":2,"detected":true,"outcome":"missed","cause":"left_while_busy","arrival_time":3,
    "decision_time":7})"));
  EXPECT_TRUE(c.addEvent(R"({"event":"links","robot":true,"encoder":true,"detections":true})"));
  EXPECT_FALSE(c.addEvent("not json"));

  EXPECT_EQ(c.shift().picked, 2u);
  EXPECT_EQ(c.shift().missed, 1u);
  EXPECT_EQ(c.shift().missCauses[kLeft], 1u);
  EXPECT_EQ(c.shift().missCauses[kGrip], 0u);
  EXPECT_EQ(c.detected(), 3u);
  ASSERT_EQ(c.cycleTimes().size(), 1u);  // pick to pick: 9 - 6 = 3 s
  EXPECT_DOUBLE_EQ(c.cycleTimes().back().value, 3.0);
  EXPECT_DOUBLE_EQ(c.lastCycleTime(), 3.0);
  ASSERT_EQ(c.timingErrors().size(), 2u);
  EXPECT_DOUBLE_EQ(c.timingErrors().back().value, -1.0);
  EXPECT_DOUBLE_EQ(c.positionErrors().front().value, 0.5);

  c.addStatus(at(12.9), 0.0);
  EXPECT_EQ(c.leftUnpicked(), 0u);  // still in the window until 13 s
  c.addStatus(at(13.5), 0.0);
  EXPECT_EQ(c.leftUnpicked(), 1u);
  // Shift: 2 picks over 13.5 - 5 = 8.5 s of line time = 14.1176 per minute.
  EXPECT_NEAR(c.shift().picksPerMinute, 2.0 / 8.5 * 60.0, 1e-12);
  // Window [8.5, 13.5]: the pick at 9 s; the miss at 7 s and the pick at 6 s are older.
  const PickCounts w = c.window();
  EXPECT_EQ(w.picked, 1u);
  EXPECT_EQ(w.missed, 0u);
  EXPECT_DOUBLE_EQ(w.spanS, 5.0);
  EXPECT_DOUBLE_EQ(w.picksPerMinute, 12.0);

  // A new run (a new controller clock): the shift sums the spans, the window restarts.
  c.beginRun();
  c.addStatus(at(100.0), 0.0);
  c.addStatus(at(101.5), 0.0);
  // 2 picks over 8.5 + 1.5 = 10 s: 12 per minute.
  EXPECT_NEAR(c.shift().picksPerMinute, 12.0, 1e-12);
  EXPECT_EQ(c.window().picked, 0u);
  c.resetShift();
  EXPECT_EQ(c.shift().picked, 0u);
  EXPECT_EQ(c.leftUnpicked(), 0u);
  EXPECT_TRUE(c.cycleTimes().empty());
}

TEST(RunCounters, AlarmsRaisedAcknowledgedCleared) {
  RunCounters c;
  RunStatus s = at(1.0);
  s.alarms = {{-2, 0, "collision"}};
  c.addStatus(s, 100.0);
  c.addStatus(s, 100.5);  // still active: not raised twice
  ASSERT_EQ(c.alarms().size(), 1u);
  EXPECT_EQ(c.alarms()[0].id, -2);
  EXPECT_EQ(c.alarms()[0].text, "collision");
  EXPECT_DOUBLE_EQ(c.alarms()[0].raisedUtc, 100.0);
  EXPECT_FALSE(c.alarms()[0].acknowledged());
  EXPECT_TRUE(c.acknowledge(0, 101.0));
  EXPECT_FALSE(c.acknowledge(0, 102.0));  // once
  EXPECT_FALSE(c.acknowledge(1, 102.0));  // out of range
  EXPECT_DOUBLE_EQ(c.alarms()[0].acknowledgedUtc, 101.0);
  EXPECT_FALSE(c.alarms()[0].cleared());
  s.alarms.clear();
  c.addStatus(s, 103.0);
  EXPECT_DOUBLE_EQ(c.alarms()[0].clearedUtc, 103.0);
  // The same id again later: a new row.
  s.alarms = {{-2, 0, "collision"}};
  c.addStatus(s, 110.0);
  ASSERT_EQ(c.alarms().size(), 2u);
  EXPECT_FALSE(c.alarms()[1].cleared());
  c.resetShift();  // keeps only the active one
  ASSERT_EQ(c.alarms().size(), 1u);
  EXPECT_DOUBLE_EQ(c.alarms()[0].raisedUtc, 110.0);
}

TEST(RunCounters, AnIdGapCountsAsLeftAtOnce) {
  RunCounters c;
  c.setWindowExit(1000.0, 100.0);
  EXPECT_TRUE(c.addEvent(R"({"id":7,"kind":"","epoch":0,"detected":false,"outcome":"missed","cause":"not_detected"})"));
  EXPECT_EQ(c.shift().missCauses[static_cast<std::size_t>(sim::RunMissCause::NotDetected)], 1u);
  EXPECT_EQ(c.leftUnpicked(), 1u);
  EXPECT_EQ(c.detected(), 0u);
}

}  // namespace
}  // namespace pickline::cellrun
