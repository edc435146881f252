// Line simulation: conservation of workpieces, determinism, capacity, miss causes, the event log's
// physical consistency, the streams, and bad input.
#include "property_env.hpp"
#include "pickline/sim/line_simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <random>

#include "hand_models.hpp"
#include "pickline/kinematics/scara.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;
namespace hand = pickline::testing::hand;

namespace {

// Seed and count from PICKLINE_SEED / PICKLINE_CASES (tests/support/property_env.hpp).
std::uint64_t test_seed() { return pickline::testing::property_seed(99); }
int test_cases(int fallback) {
  return std::max(1, static_cast<int>(pickline::testing::property_cases(static_cast<std::size_t>(fallback))));
}

ps::SimulationConfig config(std::size_t count, double rate, std::uint64_t seed = 1,
                            ps::StreamKind kind = ps::StreamKind::Regular) {
  ps::SimulationConfig c;
  c.count = count;
  c.seed = seed;
  c.stream.kind = kind;
  c.stream.rate = rate;
  return c;
}

std::size_t cause(const ps::Statistics& s, ps::MissCause c) {
  return s.miss_causes[static_cast<std::size_t>(c)];
}

void expect_conservation(const ps::SimulationResult& r) {
  const auto& s = r.stats;
  EXPECT_EQ(s.picked + s.missed, s.generated);
  EXPECT_EQ(std::accumulate(s.miss_causes.begin(), s.miss_causes.end(), std::size_t{0}), s.missed);
  EXPECT_EQ(std::accumulate(s.generated_by_kind.begin(), s.generated_by_kind.end(), std::size_t{0}),
            s.generated);
  EXPECT_EQ(std::accumulate(s.missed_by_kind.begin(), s.missed_by_kind.end(), std::size_t{0}), s.missed);
  if (!r.events.empty()) {
    ASSERT_EQ(r.events.size(), s.generated);
    const auto picked = std::count_if(r.events.begin(), r.events.end(), [](const ps::WorkpieceEvent& e) {
      return e.outcome == ps::Outcome::Picked;
    });
    EXPECT_EQ(static_cast<std::size_t>(picked), s.picked);
  }
}

// Physical consistency of the log: one robot, never two things at once; a pick meets the
// workpiece where the belt has carried it; the pick point lies in the pick area; the place points
// are used round-robin; and the cycle's parts last what the hand closed forms of eq. (1) give:
// decision -> pick = T_total(pick move from the last place point) + the wait, pick -> release done
// = grip + T_total(place move) + release (unscaled moves; a slowed-down move only takes longer).
void expect_consistent_log(const pc::Cell& cell, const ps::SimulationResult& r) {
  const auto ws = pickline::kinematics::workspace(cell.robot);
  std::vector<const ps::WorkpieceEvent*> picks;
  for (const auto& e : r.events) {
    if (e.outcome != ps::Outcome::Picked) continue;
    picks.push_back(&e);
    EXPECT_TRUE(e.detected);
    EXPECT_GE(e.decision_time, e.detection_time - 1e-9);
    EXPECT_GT(e.pick_time, e.decision_time);
    EXPECT_GT(e.place_done_time, e.pick_time);
    const auto belt = hand::on_belt(cell.conveyor, e.arrival_time, e.y, e.pick_time);
    EXPECT_NEAR(e.pick_x, belt.x, 1e-6) << "workpiece " << e.id;
    EXPECT_NEAR(e.pick_y, belt.y, 1e-9);
    EXPECT_GE(e.pick_x, cell.pick_window.x_min - 1e-6);
    EXPECT_LE(e.pick_x, cell.pick_window.x_max + 1e-6);
    const double rad = std::hypot(e.pick_x - cell.robot.base.x, e.pick_y - cell.robot.base.y);
    EXPECT_GE(rad, ws.r_min - 1e-6);
    EXPECT_LE(rad, ws.r_max + 1e-6);
  }
  std::sort(picks.begin(), picks.end(), [](auto a, auto b) { return a->decision_time < b->decision_time; });
  const auto& places = cell.output.place_points;
  const double grip = cell.strategy.grip_time;
  const double release = cell.strategy.release_time;
  for (std::size_t i = 0; i < picks.size(); ++i) {
    const auto& e = *picks[i];
    if (i > 0) {
      EXPECT_GE(e.decision_time, picks[i - 1]->place_done_time - 1e-9);
    }
    // The robot starts at place point 0 and serves the points in turn from point 1 on.
    ASSERT_EQ(static_cast<std::size_t>(e.place_index), (i + 1) % places.size()) << "pick " << i;
    const auto& from = places[i == 0 ? 0 : static_cast<std::size_t>(picks[i - 1]->place_index)];
    const auto& to = places[static_cast<std::size_t>(e.place_index)];
    const double pick_move = hand::pick_move_times(cell, from, e.pick_x, e.pick_y).total();
    const double place_move = hand::place_move_times(cell, e.pick_x, e.pick_y, to).total();
    EXPECT_GE(e.wait_time, 0.0);
    if (e.time_scale == 1.0) {
      EXPECT_NEAR(e.pick_time - e.decision_time, pick_move + e.wait_time, 1e-6) << "workpiece " << e.id;
      EXPECT_NEAR(e.place_done_time - e.pick_time, grip + place_move + release, 1e-6) << "workpiece " << e.id;
      EXPECT_NEAR(e.cycle_time, pick_move + e.wait_time + grip + place_move + release, 1e-6);
    } else {
      EXPECT_LT(e.time_scale, 1.0);
      EXPECT_GE(e.pick_time - e.decision_time, pick_move - 1e-9);
      EXPECT_GE(e.place_done_time - e.pick_time, grip + place_move + release - 1e-9);
    }
  }
}

}  // namespace

TEST(Percentile, NearestRank) {
  EXPECT_DOUBLE_EQ(ps::percentile({}, 0.95), 0.0);
  EXPECT_DOUBLE_EQ(ps::percentile({3.0}, 0.95), 3.0);
  std::vector<double> v;
  for (int i = 1; i <= 20; ++i) v.push_back(21 - i);
  EXPECT_DOUBLE_EQ(ps::percentile(v, 0.95), 19.0);  // rank ceil(0.95 * 20) = 19
  EXPECT_DOUBLE_EQ(ps::percentile(v, 0.5), 10.0);
  EXPECT_DOUBLE_EQ(ps::percentile(v, 1.0), 20.0);
}

TEST(WorkpieceShapes, Table3) {
  const auto& s = ps::workpiece_shapes();
  EXPECT_DOUBLE_EQ(s[0].length, 70.0);
  EXPECT_DOUBLE_EQ(s[1].length, 20.0);
  EXPECT_DOUBLE_EQ(s[2].length, 100.0);
  EXPECT_DOUBLE_EQ(s[2].width, 12.0);
  EXPECT_DOUBLE_EQ(s[3].length, 20.0);
  EXPECT_DOUBLE_EQ(s[4].length, 35.0);
  EXPECT_NEAR(s[2].circumradius, std::hypot(50.0, 6.0), 1e-12);
  EXPECT_NEAR(s[3].circumradius, 10.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s[4].circumradius, 35.0 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(ps::workpiece_kind_from_string("pcb_cable"), ps::WorkpieceKind::PcbCable);
  EXPECT_FALSE(ps::workpiece_kind_from_string("brick"));
}

TEST(LineSimulation, BelowCapacityNothingIsMissed) {
  const pc::Cell cell;
  const auto r = ps::simulate(cell, config(300, 6.0));
  ASSERT_TRUE(r.ok()) << r.error.message;
  expect_conservation(r);
  expect_consistent_log(cell, r);
  EXPECT_EQ(r.stats.missed, 0u);
  EXPECT_NEAR(r.stats.picks_per_minute, 6.0, 0.2);
  EXPECT_GT(r.stats.cycle_mean, 2.0);  // two door moves of Table 1 (a) take ~2.5 s each
  EXPECT_GE(r.stats.cycle_p95, r.stats.cycle_mean);
  EXPECT_GT(r.stats.utilization, 0.0);
  EXPECT_LT(r.stats.utilization, 1.0);
}

TEST(LineSimulation, MissesRisePastCycleCapacity) {
  const pc::Cell cell;
  // Capacity: one pick per busy cycle. Measure it with an overloaded line, then check that the
  // misses stay ~0 below it and rise with the rate above it.
  const auto over = ps::simulate(cell, config(400, 60.0));
  ASSERT_TRUE(over.ok());
  const double capacity = over.stats.picks_per_minute;
  ASSERT_GT(capacity, 5.0);
  EXPECT_GT(over.stats.utilization, 0.95);
  std::vector<double> miss_rate;
  for (double factor : {0.6, 1.3, 2.0, 3.0}) {
    const auto r = ps::simulate(cell, config(400, capacity * factor));
    ASSERT_TRUE(r.ok());
    expect_conservation(r);
    miss_rate.push_back(static_cast<double>(r.stats.missed) / static_cast<double>(r.stats.generated));
  }
  EXPECT_LT(miss_rate[0], 0.01);
  EXPECT_GT(miss_rate[1], 0.1);
  EXPECT_GT(miss_rate[2], miss_rate[1]);
  EXPECT_GT(miss_rate[3], miss_rate[2]);
  // Past capacity the dominant cause is the robot being busy.
  const auto r = ps::simulate(cell, config(400, capacity * 3.0));
  EXPECT_GT(cause(r.stats, ps::MissCause::LeftWhileBusy), r.stats.missed / 2);
}

TEST(LineSimulation, SameSeedSameResult) {
  pc::Cell cell;
  cell.camera.miss_probability = 0.1;
  for (auto kind : {ps::StreamKind::Regular, ps::StreamKind::Poisson, ps::StreamKind::Burst}) {
    const auto a = ps::simulate(cell, config(300, 14.0, 7, kind));
    const auto b = ps::simulate(cell, config(300, 14.0, 7, kind));
    const auto c = ps::simulate(cell, config(300, 14.0, 8, kind));
    ASSERT_TRUE(a.ok());
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].outcome, b.events[i].outcome);
      EXPECT_EQ(a.events[i].pick_time, b.events[i].pick_time);
      EXPECT_EQ(a.events[i].y, b.events[i].y);
    }
    EXPECT_EQ(a.stats.picked, b.stats.picked);
    EXPECT_EQ(a.stats.cycle_mean, b.stats.cycle_mean);
    EXPECT_EQ(a.stats.miss_causes, b.stats.miss_causes);
    // A different seed changes the stream.
    EXPECT_NE(a.events[5].y, c.events[5].y);
  }
}

TEST(LineSimulation, StreamsHaveTheirRates) {
  const pc::Cell cell;
  auto gaps = [&](ps::StreamKind kind) {
    auto cfg = config(4000, 20.0, 3, kind);
    cfg.stream.burst_size = 4;
    cfg.stream.burst_spacing = 0.5;
    const auto r = ps::simulate(cell, cfg);
    std::vector<double> g;
    for (std::size_t i = 1; i < r.events.size(); ++i)
      g.push_back(r.events[i].arrival_time - r.events[i - 1].arrival_time);
    return g;
  };
  const auto regular = gaps(ps::StreamKind::Regular);
  for (double g : regular) ASSERT_NEAR(g, 3.0, 1e-9);
  const auto poisson = gaps(ps::StreamKind::Poisson);
  const double mean =
      std::accumulate(poisson.begin(), poisson.end(), 0.0) / static_cast<double>(poisson.size());
  EXPECT_NEAR(mean, 3.0, 0.15);
  double var = 0.0;
  for (double g : poisson) var += (g - mean) * (g - mean);
  EXPECT_NEAR(std::sqrt(var / static_cast<double>(poisson.size())), 3.0, 0.25);  // exponential: sd = mean
  const auto burst = gaps(ps::StreamKind::Burst);
  // Bursts of 4 at 0.5 s: most gaps are the spacing (bursts may overlap, which shortens some).
  const auto spaced =
      std::count_if(burst.begin(), burst.end(), [](double g) { return std::abs(g - 0.5) < 1e-9; });
  EXPECT_GT(static_cast<double>(spaced), 0.6 * static_cast<double>(burst.size()));
  for (double g : burst) ASSERT_GE(g, 0.0);
  const double burst_mean =
      std::accumulate(burst.begin(), burst.end(), 0.0) / static_cast<double>(burst.size());
  EXPECT_NEAR(burst_mean, 3.0, 0.3);
}

TEST(LineSimulation, WorkpiecesStayOnTheBelt) {
  pc::Cell cell;
  auto cfg = config(2000, 6.0, 5);
  const auto r = ps::simulate(cell, cfg);
  const auto span = pc::belt_span(cell.conveyor);
  std::array<int, ps::kWorkpieceKindCount> seen{};
  for (const auto& e : r.events) {
    const double rad = ps::shape_of(e.kind).circumradius;
    ASSERT_GE(e.y - rad, span.y_min - 1e-9);
    ASSERT_LE(e.y + rad, span.y_max + 1e-9);
    ++seen[static_cast<std::size_t>(e.kind)];
  }
  for (int n : seen) EXPECT_GT(n, 300);  // ~400 each
}

TEST(LineSimulation, CameraMisses) {
  pc::Cell cell;
  cell.camera.miss_probability = 1.0;
  auto r = ps::simulate(cell, config(100, 6.0));
  EXPECT_EQ(cause(r.stats, ps::MissCause::NotDetected), 100u);
  EXPECT_EQ(r.stats.picked, 0u);
  cell.camera.miss_probability = 0.25;
  r = ps::simulate(cell, config(2000, 6.0));
  EXPECT_NEAR(static_cast<double>(cause(r.stats, ps::MissCause::NotDetected)), 500.0, 80.0);
  expect_conservation(r);
  // A belt so fast that the piece crosses the view between two frames is never detected.
  cell = pc::Cell{};
  cell.camera.frame_rate = 0.5;
  cell.camera.fov_x_min = -900.0;
  cell.camera.fov_x_max = -800.0;
  r = ps::simulate(cell, config(200, 6.0));
  EXPECT_GT(cause(r.stats, ps::MissCause::NotDetected), 150u);
}

TEST(LineSimulation, JointLimitsRejectOrSlowDown) {
  pc::Cell cell;
  // A slow elbow: q2 at most 1.5 rad/s. Table 1 (a) moves need more on most picks.
  cell.robot.joint_max_velocity[1] = 1.5;
  cell.strategy.joint_limit_handling = pickline::kinematics::JointLimitHandling::Reject;
  auto reject = ps::simulate(cell, config(150, 4.0));
  ASSERT_TRUE(reject.ok());
  expect_conservation(reject);
  EXPECT_GT(cause(reject.stats, ps::MissCause::JointLimit), 20u);
  cell.strategy.joint_limit_handling = pickline::kinematics::JointLimitHandling::SlowDown;
  auto slow = ps::simulate(cell, config(150, 4.0));
  expect_conservation(slow);
  expect_consistent_log(cell, slow);
  EXPECT_GT(slow.stats.slowed_down, 20u);
  EXPECT_LT(cause(slow.stats, ps::MissCause::JointLimit), cause(reject.stats, ps::MissCause::JointLimit));
  EXPECT_GT(slow.stats.picked, reject.stats.picked);
  for (const auto& e : slow.events)
    if (e.outcome == ps::Outcome::Picked) {
      EXPECT_LE(e.time_scale, 1.0);
    }
}

TEST(LineSimulation, FastBeltIsUnreachable) {
  pc::Cell cell;
  cell.conveyor.speed = 420.0;  // nearly F = 450: the robot can hardly ever catch up
  cell.pick_window = {-100.0, 100.0};
  const auto r = ps::simulate(cell, config(100, 2.0));
  ASSERT_TRUE(r.ok()) << r.error.message;
  expect_conservation(r);
  EXPECT_GT(cause(r.stats, ps::MissCause::UnreachableInTime), 50u);
}

TEST(LineSimulation, PoliciesMethodsAndMirroredBelt) {
  for (auto policy : {pc::SchedulingPolicy::Fifo, pc::SchedulingPolicy::EarliestDeadline,
                      pc::SchedulingPolicy::ShortestTime}) {
    for (auto method : {pickline::pick::Method::Proposed, pickline::pick::Method::Ni}) {
      pc::Cell cell;
      cell.strategy.policy = policy;
      cell.strategy.method = method;
      const auto r = ps::simulate(cell, config(150, 18.0, 11, ps::StreamKind::Poisson));
      ASSERT_TRUE(r.ok());
      expect_conservation(r);
      expect_consistent_log(cell, r);
      EXPECT_GT(r.stats.picked, 50u);
    }
  }
  pc::Cell mirrored;
  mirrored.conveyor.direction = pc::BeltDirection::NegativeX;
  mirrored.conveyor.entry_x = 1200.0;
  mirrored.camera.fov_x_min = 700.0;
  mirrored.camera.fov_x_max = 900.0;
  ASSERT_TRUE(mirrored.validate().ok()) << mirrored.validate().message;
  const auto m = ps::simulate(mirrored, config(200, 6.0));
  const auto p = ps::simulate(pc::Cell{}, config(200, 6.0));
  ASSERT_TRUE(m.ok());
  expect_consistent_log(mirrored, m);
  EXPECT_EQ(m.stats.missed, 0u);
  // The mirror image of the default cell picks at the mirrored points (the robot is symmetric
  // about x = 0 up to its joint limits, which the moves stay clear of).
  EXPECT_NEAR(m.stats.cycle_mean, p.stats.cycle_mean, 0.05 * p.stats.cycle_mean);
}

TEST(LineSimulation, BadInputIsReported) {
  pc::Cell cell;
  EXPECT_EQ(ps::simulate(cell, config(0, 6.0)).error.field, "count");
  EXPECT_EQ(ps::simulate(cell, config(10, NAN)).error.field, "stream.rate");
  EXPECT_EQ(ps::simulate(cell, config(10, -1.0)).error.field, "stream.rate");
  auto cfg = config(10, 6.0);
  cfg.stream.kinds.clear();
  EXPECT_EQ(ps::simulate(cell, cfg).error.field, "stream.kinds");
  cell.robot.link_lengths[0] = NAN;
  const auto r = ps::simulate(cell, config(10, 6.0));
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.field, "/robot/link_lengths/0");
}

// Property: for random cells (speeds, limits, windows, latency, misses) and random streams,
// policies and methods, every workpiece is accounted for exactly once and the log is physical.
TEST(LineSimulationProperty, ConservationAndConsistency) {
  std::mt19937_64 rng(test_seed());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = std::min(test_cases(12), 500);
  for (int i = 0; i < n; ++i) {
    pc::Cell cell;
    cell.motion = {400.0 + 300.0 * u(rng), 1000.0 + 1000.0 * u(rng), 15000.0 + 20000.0 * u(rng)};
    cell.conveyor.speed = 80.0 + 150.0 * u(rng);
    cell.camera.detection_latency = 0.3 * u(rng);
    cell.camera.miss_probability = 0.1 * u(rng);
    cell.pick_window.x_min = -350.0 + 200.0 * u(rng);
    cell.pick_window.x_max = cell.pick_window.x_min + 100.0 + 400.0 * u(rng);
    cell.heights.arc_radius = 30.0 * u(rng);
    cell.strategy.policy = static_cast<pc::SchedulingPolicy>(i % 3);
    cell.strategy.method = u(rng) < 0.5 ? pickline::pick::Method::Proposed : pickline::pick::Method::Ni;
    ASSERT_TRUE(cell.validate().ok()) << cell.validate().message;
    const auto kind = static_cast<ps::StreamKind>(i % 3);
    const auto r = ps::simulate(cell, config(120, 5.0 + 30.0 * u(rng), rng(), kind));
    ASSERT_TRUE(r.ok()) << r.error.message;
    expect_conservation(r);
    expect_consistent_log(cell, r);
  }
}
