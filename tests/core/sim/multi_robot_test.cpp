// Several robots on one belt (sim/multi_robot.hpp): one robot = the one-robot simulation, a sparse
// stream is served by the upstream robot alone, conservation (per-robot picks sum to the line's,
// every piece decided once), each pick inside the picking robot's own pick window at the belt's
// position of the piece, claims, layouts and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/multi_robot.hpp"
#include "pickline/sim/workpiece_stream.hpp"
#include "property_env.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;

namespace {

std::vector<pc::Cell> copies(const pc::Cell& cell, std::size_t n) {
  const auto l = ps::line_cells(cell, n);
  EXPECT_TRUE(l.error.ok()) << l.error.message;
  return l.cells;
}

void expect_same_events(const std::vector<ps::WorkpieceEvent>& a, const std::vector<ps::WorkpieceEvent>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].outcome, b[i].outcome) << i;
    EXPECT_EQ(a[i].cause, b[i].cause) << i;
    EXPECT_EQ(a[i].decision_time, b[i].decision_time) << i;
    EXPECT_EQ(a[i].pick_time, b[i].pick_time) << i;
    EXPECT_EQ(a[i].pick_x, b[i].pick_x) << i;
    EXPECT_EQ(a[i].pick_y, b[i].pick_y) << i;
    EXPECT_EQ(a[i].place_index, b[i].place_index) << i;
    EXPECT_EQ(a[i].place_done_time, b[i].place_done_time) << i;
  }
}

TEST(MultiRobot, OneRobotIsTheOneRobotSimulation) {
  for (auto policy : {pc::SchedulingPolicy::Fifo, pc::SchedulingPolicy::EarliestDeadline,
                      pc::SchedulingPolicy::ShortestTime, pc::SchedulingPolicy::Horizon}) {
    for (auto kind : {ps::StreamKind::Regular, ps::StreamKind::Poisson, ps::StreamKind::Burst}) {
      pc::Cell cell;
      cell.strategy.policy = policy;
      ps::SimulationConfig config;
      config.count = 120;
      config.seed = 5;
      config.stream.kind = kind;
      config.stream.rate = 20.0;
      const auto one = ps::simulate(cell, config);
      for (auto claim : {ps::ClaimStrategy::UpstreamFirst, ps::ClaimStrategy::Balanced}) {
        const auto line = ps::simulate_line({cell}, config, claim);
        ASSERT_TRUE(line.ok()) << line.error.message;
        EXPECT_EQ(line.stats.picked, one.stats.picked);
        EXPECT_EQ(line.stats.miss_causes, one.stats.miss_causes);
        EXPECT_EQ(line.stats.duration, one.stats.duration);
        EXPECT_NEAR(line.stats.utilization, one.stats.utilization, 1e-12);
        expect_same_events(line.events, one.events);
      }
    }
  }
}

TEST(MultiRobot, SparseStreamIsPickedByTheUpstreamRobot) {
  // 5/min with a cycle of ~5 s: robot 0 is always free when the next piece comes.
  const pc::Cell cell;
  ps::SimulationConfig config;
  config.count = 100;
  config.stream.rate = 5.0;
  for (std::size_t n : {2u, 3u, 4u}) {
    const auto r = ps::simulate_line(copies(cell, n), config, ps::ClaimStrategy::UpstreamFirst);
    ASSERT_TRUE(r.ok()) << r.error.message;
    EXPECT_EQ(r.stats.picked, 100u);
    EXPECT_EQ(r.robots[0].picked, 100u);
    for (std::size_t k = 1; k < n; ++k) EXPECT_EQ(r.robots[k].picked, 0u);
    for (int who : r.picked_by) EXPECT_EQ(who, 0);
  }
  // Balanced: the upstream robot is predicted to finish first too (the piece reaches it first).
  const auto b = ps::simulate_line(copies(cell, 2), config, ps::ClaimStrategy::Balanced);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b.robots[0].picked, 100u);
}

TEST(MultiRobot, ConservationAndPicksInTheirOwnWindowOnRandomLines) {
  const std::uint64_t seed = pickline::testing::property_seed();
  const std::size_t cases = pickline::testing::property_cases(24);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t c = 0; c < cases; ++c) {
    pc::Cell cell;
    cell.line.pitch = 500.0 + 700.0 * u(rng);
    if (c % 3 == 1) cell.conveyor.direction = pc::BeltDirection::NegativeX, cell.conveyor.entry_x = 1200.0,
                    cell.camera.fov_x_min = 700.0, cell.camera.fov_x_max = 900.0;
    cell.strategy.policy = static_cast<pc::SchedulingPolicy>(c % 4);
    const std::size_t n = 1 + c % 4;
    ps::SimulationConfig config;
    config.count = 120;
    config.seed = seed + c;
    config.stream.kind = static_cast<ps::StreamKind>(c % 3);
    config.stream.rate = 10.0 + 40.0 * u(rng);
    const auto claim = c % 2 ? ps::ClaimStrategy::Balanced : ps::ClaimStrategy::UpstreamFirst;
    const auto r = ps::simulate_line(copies(cell, n), config, claim);
    ASSERT_TRUE(r.ok()) << r.error.message;
    ASSERT_EQ(r.robots.size(), n);
    std::size_t sum = 0;
    for (const auto& s : r.robots) sum += s.picked;
    EXPECT_EQ(sum, r.stats.picked) << "case " << c;
    EXPECT_EQ(r.stats.picked + r.stats.missed, r.stats.generated);
    std::size_t causes = 0;
    for (auto m : r.stats.miss_causes) causes += m;
    EXPECT_EQ(causes, r.stats.missed);
    std::vector<std::size_t> per(n, 0);
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      const auto& e = r.events[i];
      const int who = r.picked_by[i];
      ASSERT_EQ(who >= 0, e.outcome == ps::Outcome::Picked) << i;
      if (who < 0) continue;
      ++per[static_cast<std::size_t>(who)];
      // The pick point is where the belt has carried the piece, inside that robot's window.
      const auto& rc = r.cells[static_cast<std::size_t>(who)];
      ps::Workpiece w;
      w.arrival_time = e.arrival_time;
      w.y = e.y;
      const auto at = ps::belt_position(rc.conveyor, w, e.pick_time);
      EXPECT_NEAR(at.x, e.pick_x, 1e-6) << i;
      EXPECT_NEAR(at.y, e.pick_y, 1e-6) << i;
      EXPECT_GE(e.pick_x, rc.pick_window.x_min - 1e-6) << "case " << c << " piece " << i << " robot " << who;
      EXPECT_LE(e.pick_x, rc.pick_window.x_max + 1e-6) << "case " << c << " piece " << i << " robot " << who;
    }
    for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(per[k], r.robots[k].picked);
    // A robot never works on two pieces at once: its cycles do not overlap.
    for (std::size_t k = 0; k < n; ++k) {
      std::vector<std::pair<double, double>> spans;
      for (std::size_t i = 0; i < r.events.size(); ++i)
        if (r.picked_by[i] == static_cast<int>(k)) spans.push_back({r.events[i].decision_time, r.events[i].place_done_time});
      std::sort(spans.begin(), spans.end());
      for (std::size_t j = 1; j < spans.size(); ++j) EXPECT_GE(spans[j].first, spans[j - 1].second - 1e-9);
    }
  }
}

TEST(MultiRobot, TwoRobotsTakeTheOverflowOfOne) {
  // At 20/min one robot (capacity ~12/min) misses about 40 %; the second robot picks what passes.
  const pc::Cell cell;
  ps::SimulationConfig config;
  config.count = 300;
  config.stream.rate = 20.0;
  const auto one = ps::simulate(cell, config);
  const auto two = ps::simulate_line(copies(cell, 2), config, ps::ClaimStrategy::UpstreamFirst);
  ASSERT_TRUE(two.ok());
  EXPECT_GT(one.stats.missed, 60u);
  EXPECT_EQ(two.stats.missed, 0u);
  EXPECT_GT(two.robots[1].picked, 60u);
  // Robot 0 alone sees the stream the one-robot line sees, so it picks at least as much as the
  // lone robot minus the pieces it hands on early... here exactly the same decisions.
  EXPECT_EQ(two.robots[0].picked, one.stats.picked);
}

TEST(MultiRobot, BalancedSpreadsTheLoad) {
  // Two identical robots 1 mm apart (their pick areas coincide) at 16/min, above one robot's
  // ~12/min and below two robots' capacity. Upstream-first: robot 1 only gets a piece once it has
  // left robot 0's area, which is also (1 mm later) its own: it can hardly pick anything and the
  // line misses like one robot. Balanced: a piece goes to the robot predicted to finish it first,
  // i.e. to the idle one while the other works: both pick and nothing is missed.
  pc::Cell cell;
  cell.line.pitch = 1.0;
  ps::SimulationConfig config;
  config.count = 300;
  config.stream.rate = 16.0;
  const auto up = ps::simulate_line(copies(cell, 2), config, ps::ClaimStrategy::UpstreamFirst);
  const auto bal = ps::simulate_line(copies(cell, 2), config, ps::ClaimStrategy::Balanced);
  ASSERT_TRUE(up.ok() && bal.ok());
  EXPECT_LT(up.robots[1].picked, 10u);
  EXPECT_GT(up.stats.missed, 30u);
  EXPECT_EQ(bal.stats.missed, 0u);
  EXPECT_GT(bal.robots[1].picked, 90u);
  EXPECT_GT(bal.robots[0].picked, 90u);
}

TEST(MultiRobot, LayoutsFromPitchOrFromTheCellFile) {
  pc::Cell cell;
  cell.line.pitch = 900.0;
  const auto l = ps::line_cells(cell, 3);
  ASSERT_TRUE(l.error.ok());
  ASSERT_EQ(l.cells.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const double dx = 900.0 * static_cast<double>(k);
    EXPECT_DOUBLE_EQ(l.cells[k].robot.base.x, cell.robot.base.x + dx);
    EXPECT_DOUBLE_EQ(l.cells[k].pick_window.x_min, cell.pick_window.x_min + dx);
    EXPECT_DOUBLE_EQ(l.cells[k].output.place_points[2].x, cell.output.place_points[2].x + dx);
    EXPECT_EQ(l.cells[k].conveyor, cell.conveyor);
  }
  // A -x belt: downstream is -x.
  pc::Cell minus = cell;
  minus.conveyor.direction = pc::BeltDirection::NegativeX;
  EXPECT_DOUBLE_EQ(ps::line_cells(minus, 2).cells[1].robot.base.x, cell.robot.base.x - 900.0);
  // Listed robots, given out of order: the line sorts them upstream first.
  cell.line.robots = {{1000.0}, {0.0}};
  const auto listed = ps::line_cells(cell, 2);
  ASSERT_TRUE(listed.error.ok());
  EXPECT_DOUBLE_EQ(listed.cells[0].robot.base.x, 1000.0);
  ps::SimulationConfig config;
  config.count = 20;
  config.stream.rate = 5.0;
  const auto r = ps::simulate_line(listed.cells, config);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.cells[0].robot.base.x, 0.0);
  EXPECT_EQ(r.robots[0].picked, 20u);
  // Mismatch between the list and the count asked for.
  const auto bad = ps::line_cells(cell, 3);
  EXPECT_EQ(bad.error.field, "/line/robots");
  EXPECT_NE(bad.error.message.find("lists 2 robots, 3 asked for"), std::string::npos) << bad.error.message;
}

TEST(MultiRobot, BadInputIsNamed) {
  const pc::Cell cell;
  ps::SimulationConfig config;
  config.count = 10;
  EXPECT_EQ(ps::simulate_line({}, config).error.field, "robots");
  EXPECT_EQ(ps::simulate_line(std::vector<pc::Cell>(5, cell), config).error.field, "robots");
  EXPECT_EQ(ps::line_cells(cell, 0).error.field, "robots");
  EXPECT_EQ(ps::line_cells(cell, 5).error.field, "robots");
  pc::Cell other = cell;
  other.conveyor.speed = 120.0;
  EXPECT_EQ(ps::simulate_line({cell, other}, config).error.field, "robots[1]/conveyor");
  pc::Cell broken = cell;
  broken.motion.max_velocity = -1.0;
  const auto e = ps::simulate_line({cell, broken}, config);
  EXPECT_EQ(e.error.field, "robots[1]/motion/max_velocity");
  EXPECT_NE(e.error.message.find("robot 1"), std::string::npos);
  config.count = 0;
  EXPECT_FALSE(ps::simulate_line({cell}, config).ok());
}

TEST(MultiRobot, ZeroMissRateOfTheGrid) {
  // The default cell's cycle is ~5 s (two door moves of ~2.4 s and the dwells): about 12/min.
  const pc::Cell cell;
  ps::SimulationConfig config;
  config.count = 120;
  const auto z = ps::zero_miss_rate({cell}, config, ps::ClaimStrategy::UpstreamFirst, 1.0, 40.0);
  ASSERT_TRUE(z.ok());
  EXPECT_GT(z.rate, 8.0);
  EXPECT_LT(z.rate, 16.0);
  EXPECT_DOUBLE_EQ(z.first_miss, z.rate + 1.0);
  // Independent check of the two neighbouring grid rates.
  config.stream.rate = z.rate;
  EXPECT_EQ(ps::simulate(cell, config).stats.missed, 0u);
  config.stream.rate = z.first_miss;
  EXPECT_GT(ps::simulate(cell, config).stats.missed, 0u);
  EXPECT_FALSE(ps::zero_miss_rate({cell}, config, ps::ClaimStrategy::UpstreamFirst, 0.0, 10.0).ok());
}

}  // namespace
