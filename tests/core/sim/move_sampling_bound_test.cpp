// The work bound of the joint-space check (issue 8, section 8): a cell whose limits validate but
// make a door move last for days used to make check_door_move reserve billions of samples
// (12 GB). simulate() now refuses it up front, naming /motion, when the longest level move (the
// workspace diameter, rest to rest) sampled at /strategy/sample_period exceeds kMaxMoveSamples.
#include <gtest/gtest.h>

#include <chrono>

#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::sim {
namespace {

cell::Cell slow_cell(double f, double a, double j, double belt) {
  cell::Cell c = cell::default_cell();
  c.motion = {f, a, j};
  c.conveyor.speed = belt;
  return c;
}

SimulationConfig one_piece() {
  SimulationConfig config;
  config.count = 1;
  config.stream.rate = 1.0;
  return config;
}

TEST(MoveSamplingBound, TheIssuesCellIsRefusedAtOnceNamingTheMotionLimits) {
  // The issue's cell (limits 1e-3, belt 1e-4) is refused by the belt speed's own range now
  // ([1e-3, 5000] mm/s, cell_fields.cpp); the same slowness with a belt in range validates, and
  // the simulation's bound is what refuses it: 1200 mm at F = 2e-3 mm/s is a 6e5 s level move,
  // 6e8 samples at 1 ms.
  const SimulationResult issue = simulate(slow_cell(1e-3, 1e-3, 1e-3, 1e-4), one_piece());
  EXPECT_EQ(issue.error.field, "/conveyor/speed") << issue.error.message;
  const cell::Cell c = slow_cell(2e-3, 1e-3, 1e-3, 1e-3);
  ASSERT_TRUE(c.validate().ok()) << c.validate().message;  // it validates: the bound is the simulation's
  const auto t0 = std::chrono::steady_clock::now();
  const SimulationResult r = simulate(c, one_piece());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.field, "/motion");
  EXPECT_NE(r.error.message.find("1000000"), std::string::npos) << r.error.message;
  EXPECT_NE(r.error.message.find("sample_period"), std::string::npos) << r.error.message;
  EXPECT_LT(seconds, 5.0) << "refused before any sampling";  // generous: a sanity bound, not a benchmark
}

TEST(MoveSamplingBound, TheBoundIsTheLongestLevelMoveAtTheSamplePeriod) {
  // With a, J so large that the ramps take microseconds, the level move across the workspace
  // diameter D = 2 (a1 + a2) lasts D / F (+ F/a + a/J, below 2e-6 s here). At T_s = 1 ms the bound
  // of 1,000,000 samples is a move of about 1000 s: F = D / 900 s is accepted, D / 1100 s is not.
  const double d = 2.0 * kinematics::workspace(cell::default_cell().robot).r_max;
  ASSERT_NEAR(d, 1200.0, 1e-9);
  const cell::Cell too_slow = slow_cell(d / 1100.0, 1e6, 1e9, 0.5);
  const SimulationResult refused = simulate(too_slow, one_piece());
  EXPECT_EQ(refused.error.field, "/motion") << refused.error.message;
  cell::Cell ok = slow_cell(d / 900.0, 1e6, 1e9, 0.5);
  const SimulationResult accepted = simulate(ok, one_piece());
  EXPECT_TRUE(accepted.ok()) << accepted.error.message;
  EXPECT_EQ(accepted.stats.generated, 1u);
  // A coarser sample period moves the bound: 1100 s at T_s = 2 ms is 550,000 samples.
  cell::Cell coarse = too_slow;
  coarse.strategy.sample_period = 0.002;
  const SimulationResult coarse_ok = simulate(coarse, one_piece());
  EXPECT_NE(coarse_ok.error.field, "/motion") << coarse_ok.error.message;
}

}  // namespace
}  // namespace pickline::sim
