// The public pick decision (sim::PickScheduler), driven by a loop of this test's own - the way a
// live client drives it: workpieces are added when their detection arrives, a step is taken
// whenever the robot is free. Expected values: the batch simulation of main before the scheduler
// existed (tests/data/sim_golden, written at 9626837), and hand invariants of each cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pickline/sim/pick_scheduler.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;

namespace {

struct Fate {
  bool picked{false};
  std::string cause;
  double decision{0.0};
  double pick{0.0};
  double pick_x{0.0};
  double pick_y{0.0};
  int place{-1};
};

// A live-style driver: the robot is free at t; every piece whose detection has arrived by t is
// handed over; with nothing to do the robot waits for the next detection.
std::map<std::size_t, Fate> drive(const pc::Cell& cell, const ps::WorkpieceStream& stream,
                                  std::vector<ps::PickCycle>* cycles = nullptr) {
  std::map<std::size_t, Fate> out;
  std::vector<ps::Workpiece> detected;
  for (const auto& w : stream.workpieces) {
    if (w.detected)
      detected.push_back(w);
    else
      out[w.id] = {false, "not_detected", w.detection_time};
  }
  std::stable_sort(detected.begin(), detected.end(),
                   [](const ps::Workpiece& a, const ps::Workpiece& b) { return a.detection_time < b.detection_time; });
  ps::PickScheduler s(cell);
  EXPECT_TRUE(s.ok()) << s.error().message;
  double t = 0.0;
  std::size_t next = 0;
  for (int guard = 0; guard < 1'000'000; ++guard) {
    while (next < detected.size() && detected[next].detection_time <= t) s.add(detected[next++]);
    const ps::SchedulerStep step = s.step(t);
    for (const auto& d : step.dropped) out[d.workpiece] = {false, std::string(ps::to_string(d.cause)), d.time};
    if (step.cycle) {
      const ps::PickCycle& c = *step.cycle;
      out[c.workpiece] = {true, "", c.decision_time, c.pick_time, c.pick_point.x, c.pick_point.y,
                          static_cast<int>(c.place_index)};
      if (cycles) cycles->push_back(c);
      t = c.release_end;
      continue;
    }
    if (s.queued() > 0 || !step.dropped.empty()) continue;
    if (next >= detected.size()) break;
    t = std::max(t, detected[next].detection_time);
  }
  return out;
}

std::vector<std::vector<std::string>> csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) row.push_back(f);
    if (!line.empty() && line.back() == ',') row.emplace_back();
    rows.push_back(row);
  }
  return rows;
}

void expect_close(double got, double want, const std::string& what) {
  // The golden files hold 9 significant digits.
  EXPECT_NEAR(got, want, 1e-7 * std::max(1.0, std::abs(want))) << what;
}

struct GoldenCase {
  const char* name;
  std::size_t count;
  std::uint64_t seed;
  ps::StreamKind stream;
  double rate;
  pc::SchedulingPolicy policy;
  int burst_size;
  double burst_spacing;
};

class SchedulerGolden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(SchedulerGolden, LiveStyleDriverReproducesTheBatchSimulationOfMain) {
  const GoldenCase g = GetParam();
  pc::Cell cell;
  cell.strategy.policy = g.policy;
  ps::StreamConfig sc;
  sc.kind = g.stream;
  sc.rate = g.rate;
  sc.burst_size = g.burst_size;
  sc.burst_spacing = g.burst_spacing;
  const auto stream = ps::generate_workpieces(cell, sc, g.count, g.seed);
  ASSERT_TRUE(stream.ok());
  const auto fates = drive(cell, stream);
  const auto rows = csv(std::string(PICKLINE_TEST_DATA_DIR) + "/sim_golden/" + g.name + ".events.csv");
  ASSERT_EQ(rows.size(), g.count + 1);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < rows[0].size(); ++i) col[rows[0][i]] = i;
  std::size_t picked = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    const std::size_t id = std::stoul(row[col["id"]]);
    ASSERT_TRUE(fates.count(id)) << "id " << id;
    const Fate& f = fates.at(id);
    const bool golden_picked = row[col["outcome"]] == "picked";
    ASSERT_EQ(f.picked, golden_picked) << g.name << " id " << id;
    if (!golden_picked) {
      EXPECT_EQ(f.cause, row[col["cause"]]) << g.name << " id " << id;
      continue;
    }
    ++picked;
    const std::string tag = std::string(g.name) + " id " + std::to_string(id);
    expect_close(f.decision, std::stod(row[col["decision_time"]]), tag + " decision_time");
    expect_close(f.pick, std::stod(row[col["pick_time"]]), tag + " pick_time");
    expect_close(f.pick_x, std::stod(row[col["pick_x"]]), tag + " pick_x");
    expect_close(f.pick_y, std::stod(row[col["pick_y"]]), tag + " pick_y");
    EXPECT_EQ(f.place, std::stoi(row[col["place_index"]])) << tag;
  }
  EXPECT_GT(picked, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    GoldenCases, SchedulerGolden,
    ::testing::Values(GoldenCase{"default_regular", 300, 1, ps::StreamKind::Regular, 10.0,
                                 pc::SchedulingPolicy::Fifo, 5, 0.2},
                      GoldenCase{"poisson_edf", 300, 7, ps::StreamKind::Poisson, 20.0,
                                 pc::SchedulingPolicy::EarliestDeadline, 5, 0.2},
                      GoldenCase{"burst_stf", 300, 3, ps::StreamKind::Burst, 15.0,
                                 pc::SchedulingPolicy::ShortestTime, 4, 0.6}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(PickScheduler, EveryCycleMeetsItsWorkpieceOnTheBeltAndAddsUp) {
  pc::Cell cell;
  ps::StreamConfig sc;
  sc.kind = ps::StreamKind::Poisson;
  sc.rate = 14.0;
  const auto stream = ps::generate_workpieces(cell, sc, 120, 9);
  std::vector<ps::PickCycle> cycles;
  const auto fates = drive(cell, stream, &cycles);
  ASSERT_GT(cycles.size(), 30u);
  std::map<std::size_t, ps::Workpiece> by_id;
  for (const auto& w : stream.workpieces) by_id[w.id] = w;
  double previous_release = 0.0;
  std::size_t expected_place = 1;  // the robot starts at place point 0, round-robin from there
  for (const auto& c : cycles) {
    // Where the belt has carried the workpiece at the pick instant (the stream's own formula).
    const auto at = ps::belt_position(cell.conveyor, by_id.at(c.workpiece), c.pick_time);
    EXPECT_NEAR(c.pick_point.x, at.x, 1e-6);
    EXPECT_NEAR(c.pick_point.y, at.y, 1e-9);
    EXPECT_DOUBLE_EQ(c.pick_point.z, cell.conveyor.surface_z);
    // The cycle's pieces add up: hold + pick move, grip, place move, release.
    EXPECT_NEAR(c.pick_time - c.decision_time, c.hold + c.pick_path.times.t_total, 1e-9);
    EXPECT_NEAR(c.grip_end - c.pick_time, cell.strategy.grip_time, 1e-12);
    EXPECT_NEAR(c.place_end - c.grip_end, c.place_path.times.t_total, 1e-9);
    EXPECT_NEAR(c.release_end - c.place_end, cell.strategy.release_time, 1e-12);
    EXPECT_GE(c.hold, 0.0);
    // One robot: a cycle starts when the previous one has ended, at the place point it left.
    EXPECT_GE(c.decision_time, previous_release - 1e-12);
    previous_release = c.release_end;
    EXPECT_EQ(c.place_index, expected_place);
    expected_place = (expected_place + 1) % cell.output.place_points.size();
    const auto& pp = cell.output.place_points[c.place_index];
    EXPECT_DOUBLE_EQ(c.place_point.x, pp.x);
    EXPECT_DOUBLE_EQ(c.place_point.y, pp.y);
    EXPECT_DOUBLE_EQ(c.place_path.p4.x, pp.x);
    EXPECT_DOUBLE_EQ(c.pick_path.p4.x, c.pick_point.x);
  }
  // Everything generated is decided exactly once.
  EXPECT_EQ(fates.size(), stream.workpieces.size());
}

TEST(PickScheduler, ResetRobotAndDropAll) {
  pc::Cell cell;
  ps::PickScheduler s(cell);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.robot().place_index, 0u);
  EXPECT_EQ(s.robot().next_place, 1u);
  s.reset_robot(2);
  EXPECT_EQ(s.robot().place_index, 2u);
  EXPECT_EQ(s.robot().next_place, 3u);
  EXPECT_DOUBLE_EQ(s.robot().point.x, cell.output.place_points[2].x);
  s.reset_robot(3, 1);
  EXPECT_EQ(s.robot().next_place, 1u);
  s.reset_robot(99);  // clamped
  EXPECT_EQ(s.robot().place_index, cell.output.place_points.size() - 1);

  ps::Workpiece a;
  a.id = 7;
  a.arrival_time = 0.0;
  a.y = 400.0;
  a.detection_time = 3.0;
  ps::Workpiece b = a;
  b.id = 8;
  b.detection_time = 9.0;
  s.add(b);
  s.add(a);
  EXPECT_EQ(s.undecided(), 2u);
  EXPECT_EQ(s.queued(), 0u);
  ASSERT_TRUE(s.next_available());
  EXPECT_DOUBLE_EQ(*s.next_available(), 3.0);  // sorted by availability, not by add()
  const auto step = s.step(1.0);                 // nothing available yet
  EXPECT_FALSE(step.cycle);
  EXPECT_TRUE(step.dropped.empty());
  const auto drops = s.drop_all(ps::MissCause::LeftWhileBusy, 2.0);
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(s.undecided(), 0u);
}

TEST(PickScheduler, InvalidCellIsReportedAndNothingHappens) {
  pc::Cell cell;
  cell.conveyor.speed = -1.0;
  ps::PickScheduler s(cell);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.error().field, "/conveyor/speed");
  ps::Workpiece w;
  s.add(w);
  EXPECT_EQ(s.undecided(), 0u);
  EXPECT_FALSE(s.step(10.0).cycle);
}

}  // namespace
