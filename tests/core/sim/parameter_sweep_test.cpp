// One sweep point (the function the CLI's sweep and the GUI's sweep view share): the point's
// values and nothing else change in the cell; a point the cell rejects names the cell's field.
#include <gtest/gtest.h>

#include "pickline/sim/parameter_sweep.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;

TEST(ParameterSweep, AppliesExactlyThePointsValues) {
  pc::Cell cell;
  cell.heights.vertical_limits = pickline::motion::MotionLimits{300.0, 2500.0, 40000.0};
  const ps::SweepPoint p{600.0, 1500.0, 30000.0, 150.0};
  const pc::Cell c = ps::apply_sweep_point(cell, p);
  EXPECT_EQ(c.motion.max_velocity, 600.0);
  EXPECT_EQ(c.motion.max_acceleration, 1500.0);
  EXPECT_EQ(c.motion.max_jerk, 30000.0);
  EXPECT_EQ(c.conveyor.speed, 150.0);
  EXPECT_EQ(ps::sweep_point_of(c), p);
  // Everything else is the input cell's.
  pc::Cell back = c;
  back.motion = cell.motion;
  back.conveyor.speed = cell.conveyor.speed;
  EXPECT_EQ(back, cell);
  EXPECT_EQ(ps::sweep_point_of(cell), (ps::SweepPoint{450.0, 1000.0, 15000.0, 100.0}));
}

TEST(ParameterSweep, SimulatesTheModifiedCell) {
  pc::Cell cell;
  ps::SimulationConfig cfg;
  cfg.count = 40;
  cfg.stream.rate = 30.0;
  const ps::SweepPoint slow{300.0, 600.0, 8000.0, 100.0};
  const ps::SweepPoint fast{700.0, 2000.0, 30000.0, 100.0};
  const auto a = ps::simulate_sweep_point(cell, cfg, slow);
  const auto b = ps::simulate_sweep_point(cell, cfg, fast);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  // A cell edited by hand gives the same run.
  pc::Cell hand = cell;
  hand.motion = {300.0, 600.0, 8000.0};
  const auto h = ps::simulate(hand, cfg);
  EXPECT_EQ(a.stats.picked, h.stats.picked);
  EXPECT_EQ(a.stats.picks_per_minute, h.stats.picks_per_minute);
  // The overloaded line (30/min) picks more with the faster limits.
  EXPECT_GT(b.stats.picked, a.stats.picked);
}

TEST(ParameterSweep, InvalidPointNamesTheCellField) {
  pc::Cell cell;
  ps::SimulationConfig cfg;
  cfg.count = 10;
  const auto r = ps::simulate_sweep_point(cell, cfg, {100.0, 1000.0, 15000.0, 150.0});  // v_c >= F
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.field, "/conveyor/speed") << r.error.field;  // the cell pointer (docs/errors.md)
  EXPECT_FALSE(r.error.message.empty());
}
