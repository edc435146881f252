// Playback of a finished run (RunReplay): at any time, queried in any order, it gives exactly the
// workpiece states and the robot sample a LineSimulation stepped to that time gives (the second
// method: the simulation itself, stepped forward); it refuses records it cannot play back.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/run_replay.hpp"
#include "property_env.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;

namespace {

ps::SimulationConfig config(std::size_t count, double rate, std::uint64_t seed, ps::StreamKind kind) {
  ps::SimulationConfig c;
  c.count = count;
  c.seed = seed;
  c.stream.kind = kind;
  c.stream.rate = rate;
  c.record_events = true;
  c.record_timeline = true;
  return c;
}

ps::RunReplay replayOf(const pc::Cell& cell, const ps::SimulationConfig& cfg) {
  ps::LineSimulation sim(cell, cfg);
  EXPECT_TRUE(sim.ok()) << sim.error().message;
  sim.run_to_end();
  return ps::RunReplay(ps::take_record(cell, std::move(sim)));
}

std::vector<pc::Cell> cells() {
  std::vector<pc::Cell> out;
  pc::Cell d;
  d.camera.miss_probability = 0.1;  // not_detected pieces are decided from the start
  out.push_back(d);
  pc::Cell m;  // -x belt
  m.conveyor.direction = pc::BeltDirection::NegativeX;
  m.conveyor.entry_x = 1200.0;
  m.camera.fov_x_min = 700.0;
  m.camera.fov_x_max = 900.0;
  out.push_back(m);
  pc::Cell t;  // turned, offset base; arcs
  t.robot.base = {40.0, -30.0, 210.0, 1.2};
  t.heights.arc_radius = 20.0;
  t.strategy.policy = pc::SchedulingPolicy::EarliestDeadline;
  out.push_back(t);
  return out;
}

}  // namespace

// Property: for random cells, streams and loads (up to overloaded lines with every miss cause),
// the replay at a set of random times equals the simulation stepped to the same times, in every
// field (==), and it answers the same when the times are queried backwards.
TEST(RunReplay, EqualsTheSimulationSteppedToAnyTime) {
  std::mt19937_64 rng(pickline::testing::property_seed(4242));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto all = cells();
  const int n = std::max(1, static_cast<int>(pickline::testing::property_cases(6)));
  for (int c = 0; c < n; ++c) {
    const pc::Cell& cell = all[static_cast<std::size_t>(c) % all.size()];
    const auto cfg = config(50, 6.0 + 40.0 * u(rng), rng(), static_cast<ps::StreamKind>(c % 3));
    const ps::RunReplay replay = replayOf(cell, cfg);
    ASSERT_TRUE(replay.ok()) << replay.validate().message;

    ps::LineSimulation stepped(cell, cfg);
    ASSERT_TRUE(stepped.ok());
    // Random times plus every event time of the first part of the run (boundaries matter).
    std::vector<double> times;
    const double end = replay.end_time();
    for (int k = 0; k < 40; ++k) times.push_back(u(rng) * end * 1.05);
    {
      ps::LineSimulation probe(cell, cfg);
      for (int k = 0; k < 150 && probe.advance_to_next_event(); ++k) times.push_back(probe.time());
    }
    std::sort(times.begin(), times.end());
    std::vector<std::vector<ps::WorkpieceState>> expected;
    std::vector<ps::RobotSample> expectedRobot;
    for (double t : times) {
      ASSERT_TRUE(stepped.advance_to(t));
      expected.push_back(stepped.workpiece_states());
      expectedRobot.push_back(stepped.robot());
    }
    for (std::size_t k = times.size(); k-- > 0;) {  // backwards: a playback scrubs back
      const double t = times[k];
      EXPECT_EQ(replay.robot(t), expectedRobot[k]) << "case " << c << " t = " << t;
      const auto got = replay.workpiece_states(t);
      ASSERT_EQ(got.size(), expected[k].size());
      for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i], expected[k][i]) << "case " << c << " t = " << t << " workpiece " << i << " status "
                                          << ps::to_string(got[i].status) << " vs "
                                          << ps::to_string(expected[k][i].status);
        EXPECT_EQ(replay.workpiece_state(i, t), got[i]);
      }
      EXPECT_EQ(replay.arrived_count(t),
                static_cast<std::size_t>(std::count_if(stepped.workpieces().begin(), stepped.workpieces().end(),
                                                       [t](const ps::Workpiece& w) { return w.arrival_time <= t; })));
    }
    // The end of the replay is the simulation's last event.
    stepped.run_to_end();
    ASSERT_TRUE(stepped.end_time());
    EXPECT_EQ(replay.end_time(), *stepped.end_time()) << "case " << c;
  }
}

// Every status of the life cycle occurs, and a placed piece sits at its place point.
TEST(RunReplay, StatusesOfAnOverloadedLine) {
  pc::Cell cell;
  cell.camera.miss_probability = 0.1;
  const auto replay = replayOf(cell, config(80, 40.0, 3, ps::StreamKind::Poisson));
  ASSERT_TRUE(replay.ok());
  std::vector<int> seen(6, 0);
  for (double t = 0.0; t <= replay.end_time(); t += 0.05)
    for (const auto& s : replay.workpiece_states(t)) ++seen[static_cast<std::size_t>(s.status)];
  for (std::size_t k = 0; k < seen.size(); ++k)
    EXPECT_GT(seen[k], 0) << ps::to_string(static_cast<ps::WorkpieceStatus>(k));
  const auto& ev = replay.record().events;
  for (const auto& e : ev) {
    if (e.outcome != ps::Outcome::Picked) continue;
    const auto s = replay.workpiece_state(e.id, e.place_done_time + 1.0);
    const auto& p = cell.output.place_points[static_cast<std::size_t>(e.place_index)];
    EXPECT_EQ(s.status, ps::WorkpieceStatus::Placed);
    EXPECT_DOUBLE_EQ(s.position.x, p.x);
    EXPECT_DOUBLE_EQ(s.position.y, p.y);
    // Just after the pick instant the piece is at the tool point, which is on the belt surface
    // at the pick point.
    const auto h = replay.workpiece_state(e.id, e.pick_time);
    EXPECT_EQ(h.status, ps::WorkpieceStatus::Held);
    EXPECT_NEAR(h.position.x, e.pick_x, 1e-6);
    EXPECT_NEAR(h.position.y, e.pick_y, 1e-6);
    EXPECT_NEAR(h.position.z, cell.conveyor.surface_z, 1e-6);
  }
}

TEST(RunReplay, RefusesRecordsItCannotPlayBack) {
  pc::Cell cell;
  {
    auto cfg = config(30, 20.0, 1, ps::StreamKind::Regular);
    cfg.record_timeline = false;  // past entries dropped
    ps::LineSimulation sim(cell, cfg);
    sim.run_to_end();
    const ps::RunReplay r(ps::take_record(cell, std::move(sim)));
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.validate().field, "timeline.entries");
    EXPECT_NE(r.validate().message.find("record_timeline"), std::string::npos);
    EXPECT_EQ(r.workpiece_state(0, 1.0), ps::WorkpieceState{});
  }
  {
    auto cfg = config(30, 20.0, 1, ps::StreamKind::Regular);
    cfg.record_events = false;
    ps::LineSimulation sim(cell, cfg);
    sim.run_to_end();
    const ps::RunReplay r(ps::take_record(cell, std::move(sim)));
    EXPECT_EQ(r.validate().field, "events");
    EXPECT_NE(r.validate().message.find("0 events for 30 workpieces"), std::string::npos) << r.validate().message;
  }
  const ps::RunReplay empty;
  EXPECT_FALSE(empty.ok());
  EXPECT_TRUE(empty.workpiece_states(0.0).empty());
}
