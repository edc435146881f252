// The throughput optimizer's building blocks (sim/throughput_optimizer.hpp, issue 12 section 5):
// the joint-derived box against a hand calculation, the wear index and the Pareto front against
// hand-made sets, the rate bisection against the upward scan sim::zero_miss_rate (a second method),
// and the coordinate bisection against direct simulations of its result and of lower limits.
#include <gtest/gtest.h>

#include <cmath>

#include "pickline/sim/multi_robot.hpp"
#include "pickline/sim/throughput_optimizer.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;
using pickline::motion::MotionLimits;

TEST(ThroughputOptimizer, JointBoxOfTheDefaultCellByHand) {
  const pc::Cell cell;  // a1 = 325, a2 = 275; qd = 7.3, 12 rad/s, q3 1100 mm/s; qdd = 30, 50 rad/s^2, q3 12000
  const ps::JointBoundReason why = ps::joint_bound_reason(cell);
  EXPECT_DOUBLE_EQ(why.horizontal_velocity, 7.3 * 600.0 + 12.0 * 275.0);      // 7680 mm/s
  EXPECT_DOUBLE_EQ(why.horizontal_acceleration, 30.0 * 600.0 + 50.0 * 275.0);  // 31750 mm/s^2
  EXPECT_TRUE(why.vertical_uses_level);
  const ps::LimitBox box = ps::joint_limit_box(cell);
  // The vertical moves use the level limits, so q3's limits cap F and a_max.
  EXPECT_DOUBLE_EQ(box.upper.max_velocity, 1100.0);
  EXPECT_DOUBLE_EQ(box.upper.max_acceleration, 12000.0);
  EXPECT_DOUBLE_EQ(box.upper.max_jerk, 12000.0 / (10 * 0.001));  // 1.2e6: a jerk phase of 10 samples
  EXPECT_DOUBLE_EQ(box.lower.max_velocity, 110.0);                // 1.1 x v_c (1100 / 20 = 55 is below it)
  EXPECT_DOUBLE_EQ(box.lower.max_acceleration, 600.0);            // 12000 / 20
  EXPECT_DOUBLE_EQ(box.lower.max_jerk, 6000.0);                   // 600 / 0.1 s
  EXPECT_TRUE(box.validate().ok());
  // The cell's own limits lie inside the box.
  EXPECT_GT(cell.motion.max_velocity, box.lower.max_velocity);
  EXPECT_LT(cell.motion.max_jerk, box.upper.max_jerk);
  EXPECT_GT(cell.motion.max_jerk, box.lower.max_jerk);

  // With vertical limits of their own, only the arm joints bound the level move.
  pc::Cell own = cell;
  own.heights.vertical_limits = MotionLimits{500.0, 5000.0, 50000.0};
  const ps::LimitBox b2 = ps::joint_limit_box(own);
  EXPECT_DOUBLE_EQ(b2.upper.max_velocity, 7680.0);
  EXPECT_DOUBLE_EQ(b2.upper.max_acceleration, 31750.0);
  EXPECT_DOUBLE_EQ(b2.upper.max_jerk, 3.175e6);
  EXPECT_DOUBLE_EQ(b2.lower.max_velocity, 384.0);
  EXPECT_DOUBLE_EQ(b2.lower.max_acceleration, 1587.5);
  EXPECT_DOUBLE_EQ(b2.lower.max_jerk, 15875.0);
}

TEST(ThroughputOptimizer, BoxValidationNamesTheQuantity) {
  ps::LimitBox box;
  box.lower.max_acceleration = 20000.0;  // above the upper bound
  const auto v = box.validate();
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.field, "box.a_max");
  EXPECT_NE(v.message.find("20000"), std::string::npos) << v.message;
}

TEST(ThroughputOptimizer, WearIndexByHand) {
  ps::LimitBox box;
  box.upper = {1000.0, 10000.0, 1e6};
  EXPECT_DOUBLE_EQ(ps::wear_index(box.upper, box), 1.0);
  EXPECT_DOUBLE_EQ(ps::wear_index({500.0, 5000.0, 5e5}, box), 0.5);
  EXPECT_DOUBLE_EQ(ps::wear_index({450.0, 1000.0, 15000.0}, box), (0.45 + 0.1 + 0.015) / 3.0);
}

TEST(ThroughputOptimizer, LevelsAndRounding) {
  const auto v = ps::geometric_levels(110.0, 1100.0, 3);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], 110.0);
  EXPECT_DOUBLE_EQ(v[1], 348.0);  // sqrt(110 * 1100) = 347.85 -> 3 digits
  EXPECT_EQ(v[2], 1100.0);
  const auto four = ps::geometric_levels(1.0, 1000.0, 4);
  EXPECT_DOUBLE_EQ(four[1], 10.0);
  EXPECT_DOUBLE_EQ(four[2], 100.0);
  EXPECT_EQ(ps::geometric_levels(5.0, 7.0, 1), std::vector<double>{7.0});
  EXPECT_DOUBLE_EQ(ps::round_3_digits(523.456), 523.0);
  EXPECT_DOUBLE_EQ(ps::round_3_digits(12345.0), 12300.0);
  EXPECT_DOUBLE_EQ(ps::round_3_digits(99960.0), 1e5);
  EXPECT_NEAR(ps::round_3_digits(0.0012345), 0.00123, 1e-15);
}

TEST(ThroughputOptimizer, ParetoFrontOfAHandMadeSet) {
  // (wear, rate): index 3 is the cheapest, 1 and 5 are equal (the first is kept), 2 is the fastest;
  // 0 is dominated by 1, 4 by 2.
  const std::vector<std::pair<double, double>> p = {{0.5, 10}, {0.3, 10}, {0.6, 12}, {0.2, 5}, {0.6, 11}, {0.3, 10}};
  EXPECT_EQ(ps::pareto_front(p), (std::vector<std::size_t>{3, 1, 2}));
  EXPECT_TRUE(ps::pareto_front({}).empty());
}

TEST(ThroughputOptimizer, RateGridRunsByHand) {
  ps::RateGrid g;
  EXPECT_EQ(g.top(), 960u);
  EXPECT_EQ(g.bisection_runs(), 10u);  // ceil(log2(961))
  g = {1.0, 1.0};
  EXPECT_EQ(g.top(), 1u);
  EXPECT_EQ(g.bisection_runs(), 1u);
  g = {1.0, 3.0};
  EXPECT_EQ(g.bisection_runs(), 2u);
  g = {0.1, 0.3};  // 0.3 / 0.1 = 2.9999999999999996: the margin keeps 3
  EXPECT_EQ(g.top(), 3u);
  g = {0.0, 10.0};
  EXPECT_EQ(g.validate().field, "rate_step");
  g = {1.0, 0.5};
  EXPECT_EQ(g.validate().field, "max_rate");
}

// The bisection against the upward scan of sim::zero_miss_rate with the same grid: never below
// it, its rate runs without a miss and one step more misses (unless saturated).
TEST(ThroughputOptimizer, BisectionAgreesWithTheUpwardScan) {
  ps::SimulationConfig cfg;
  cfg.count = 60;
  cfg.record_events = false;
  const ps::RateGrid grid{0.5, 60.0};
  for (const MotionLimits m : {MotionLimits{450.0, 1000.0, 15000.0}, MotionLimits{700.0, 3000.0, 60000.0},
                               MotionLimits{250.0, 700.0, 8000.0}}) {
    pc::Cell cell;
    cell.motion = m;
    const ps::ZeroMissBisection b = ps::zero_miss_rate_bisection(cell, cfg, grid);
    ASSERT_TRUE(b.ok()) << b.error.message;
    const ps::ZeroMissRate scan = ps::zero_miss_rate({cell}, cfg, ps::ClaimStrategy::UpstreamFirst, grid.step, grid.max_rate);
    ASSERT_TRUE(scan.ok());
    EXPECT_GE(b.rate, scan.rate) << m.max_velocity;
    EXPECT_LE(b.runs, grid.bisection_runs());
    EXPECT_LT(b.runs, scan.runs) << "the bisection should need fewer runs than the scan";
    ASSERT_GT(b.k, 0u);
    EXPECT_EQ(b.rate, grid.step * static_cast<double>(b.k));
    const ps::RateProbe at = ps::run_at_rate(cell, cfg, b.rate);
    EXPECT_TRUE(at.zero_miss);
    EXPECT_EQ(at.stats.picks_per_minute, b.at_rate.picks_per_minute);
    if (!b.saturated) {
      EXPECT_FALSE(ps::run_at_rate(cell, cfg, b.rate + grid.step).zero_miss);
    }
  }
}

TEST(ThroughputOptimizer, HigherLimitsNeverLowerTheZeroMissRateOnTheseCells) {
  // Monotonicity the search relies on, checked along the box's diagonal of the default cell.
  ps::SimulationConfig cfg;
  cfg.count = 60;
  const ps::RateGrid grid{0.5, 120.0};
  const pc::Cell cell;
  const ps::LimitBox box = ps::joint_limit_box(cell);
  double previous = 0.0;
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    pc::Cell c = cell;
    c.motion = {box.lower.max_velocity * std::pow(box.upper.max_velocity / box.lower.max_velocity, s),
                box.lower.max_acceleration * std::pow(box.upper.max_acceleration / box.lower.max_acceleration, s),
                box.lower.max_jerk * std::pow(box.upper.max_jerk / box.lower.max_jerk, s)};
    const auto b = ps::zero_miss_rate_bisection(c, cfg, grid);
    ASSERT_TRUE(b.ok());
    EXPECT_GE(b.rate, previous) << "s = " << s;
    previous = b.rate;
  }
  EXPECT_GT(previous, 20.0);  // the top corner is well above the default cell's ~12.5 /min
}

TEST(ThroughputOptimizer, CoordinateBisectionLowersEachLimitToWhereMissesBegin) {
  ps::SimulationConfig cfg;
  cfg.count = 60;
  const pc::Cell cell;
  const ps::LimitBox box = ps::joint_limit_box(cell);
  const ps::Design start{box.upper, pc::SchedulingPolicy::Fifo, ps::DoorModel::Sequential};
  const double rate = 20.0;
  ps::RefineOptions ro;
  ro.relative_tolerance = 0.02;
  ro.max_rounds = 3;
  ro.max_runs = 400;
  const ps::Refinement r = ps::lower_limits_at_rate(cell, cfg, start, box, rate, ro);
  ASSERT_TRUE(r.ok()) << r.error.message;
  ASSERT_TRUE(r.start_feasible);
  EXPECT_FALSE(r.capped);
  EXPECT_LE(r.runs, ro.max_runs);
  // Lower than the start everywhere it could move, inside the box.
  EXPECT_LE(r.limits.max_velocity, box.upper.max_velocity);
  EXPECT_LE(r.limits.max_acceleration, box.upper.max_acceleration);
  EXPECT_LE(r.limits.max_jerk, box.upper.max_jerk);
  EXPECT_LT(ps::wear_index(r.limits, box), 0.75);  // from 1 at the start
  EXPECT_GE(r.limits.max_velocity, box.lower.max_velocity);
  // A direct simulation of the result: no miss at the rate, the figures reported.
  pc::Cell c = cell;
  c.motion = r.limits;
  const ps::RateProbe direct = ps::run_at_rate(c, cfg, rate);
  EXPECT_TRUE(direct.zero_miss);
  EXPECT_EQ(direct.stats.picks_per_minute, r.stats.picks_per_minute);
  // Each limit is (nearly) as low as it goes: 5 % less misses, unless it sits on the box's floor.
  for (int i = 0; i < 3; ++i) {
    MotionLimits m = r.limits;
    double& x = i == 0 ? m.max_jerk : (i == 1 ? m.max_acceleration : m.max_velocity);
    const double floor_value =
        i == 0 ? box.lower.max_jerk : (i == 1 ? box.lower.max_acceleration : box.lower.max_velocity);
    if (x <= floor_value) continue;
    x = std::max(floor_value, x / 1.05);
    c.motion = m;
    EXPECT_FALSE(ps::run_at_rate(c, cfg, rate).zero_miss) << "limit " << i << " could go lower";
  }
}

TEST(ThroughputOptimizer, InfeasibleStartComesBackUnchanged) {
  ps::SimulationConfig cfg;
  cfg.count = 40;
  const pc::Cell cell;
  const ps::LimitBox box = ps::joint_limit_box(cell);
  const ps::Design start{box.lower, pc::SchedulingPolicy::Fifo, ps::DoorModel::Sequential};
  const ps::Refinement r = ps::lower_limits_at_rate(cell, cfg, start, box, 200.0, {});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.start_feasible);
  EXPECT_EQ(r.runs, 1u);
  EXPECT_EQ(r.limits, box.lower);
  ps::RefineOptions none;
  none.max_runs = 0;
  const ps::Refinement capped = ps::lower_limits_at_rate(cell, cfg, start, box, 5.0, none);
  EXPECT_TRUE(capped.capped);
  EXPECT_EQ(capped.runs, 0u);
}

TEST(ThroughputOptimizer, DoorModelsOfTheCellModel) {
  const auto doors = ps::door_models(pc::Cell{});
  ASSERT_EQ(doors.size(), 2u);
  EXPECT_EQ(ps::to_string(doors[0]), "sequential");
  EXPECT_EQ(ps::to_string(doors[1]), "blended");
  EXPECT_EQ(ps::door_model_from_string("sequential"), ps::DoorModel::Sequential);
  EXPECT_EQ(ps::door_model_from_string("blended"), ps::DoorModel::Blended);
  EXPECT_FALSE(ps::door_model_from_string("arched").has_value());
  // apply_design sets the cell's door (the arch heights stay the cell's).
  ps::Design bd;
  bd.limits = pc::Cell{}.motion;
  bd.door = ps::DoorModel::Blended;
  const pc::Cell blended = ps::apply_design(pc::Cell{}, bd);
  EXPECT_EQ(blended.heights.door, pickline::path::DoorKind::Blended);
  EXPECT_EQ(blended.heights.pick_arch.start_height, pc::Cell{}.heights.pick_arch.start_height);
  // apply_design sets the limits and the policy and keeps the rest.
  pc::Cell cell;
  const ps::Design d{{600.0, 2000.0, 40000.0}, pc::SchedulingPolicy::Horizon, ps::DoorModel::Sequential};
  pc::Cell c = ps::apply_design(cell, d);
  EXPECT_EQ(c.motion, d.limits);
  EXPECT_EQ(c.strategy.policy, pc::SchedulingPolicy::Horizon);
  c.motion = cell.motion;
  c.strategy.policy = cell.strategy.policy;
  EXPECT_EQ(c, cell);
}
