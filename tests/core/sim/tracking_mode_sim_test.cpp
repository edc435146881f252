// The line simulation in tracking pick mode (/strategy/pick_mode = tracking). Independent
// expectations: the workpiece's own position on the belt (entry_x + v_c (t - arrival), written out
// here) against the executed timeline during every grip, the timeline's continuity at every entry
// boundary, and the static mode's figures unchanged by the mode's existence (the golden files of
// tests/data/sim_golden hold that byte by byte; here: static == the default cell's static).
#include <gtest/gtest.h>

#include <cmath>

#include "pickline/cell/cell.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::sim {
namespace {

SimulationConfig config(std::size_t count, double rate) {
  SimulationConfig c;
  c.count = count;
  c.seed = 7;
  c.stream.rate = rate;
  c.record_timeline = true;
  return c;
}

void check_run(const cell::Cell& cell, const SimulationConfig& cfg) {
  LineSimulation sim(cell, cfg);
  ASSERT_TRUE(sim.ok()) << sim.error().message;
  sim.run_to_end();
  const MoveTimeline& tl = sim.timeline();
  const auto& pieces = sim.workpieces();
  const double d = cell.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  int grips = 0;
  for (const TimelineEntry& e : tl.entries) {
    if (e.kind != MoveKind::GripDwell) continue;
    ASSERT_TRUE(e.tracking) << "a tracking run's grip follows the workpiece";
    const Workpiece& w = pieces.at(*e.workpiece);
    for (double t = e.start; t < e.end(); t += 1e-3) {
      const RobotSample s = evaluate(tl.robot, e, t);
      const double x = cell.conveyor.entry_x + d * cell.conveyor.speed * (t - w.arrival_time);
      ASSERT_NEAR(s.tcp.x, x, 1e-6) << "piece " << w.id << " t " << t;
      ASSERT_NEAR(s.tcp.y, w.y, 1e-6) << "piece " << w.id << " t " << t;
      ASSERT_NEAR(s.tcp.z, cell.conveyor.surface_z, 1e-9) << "piece " << w.id << " t " << t;
    }
    ++grips;
  }
  EXPECT_GT(grips, 10);
  // Continuity: the tool point at each boundary from both sides (1 ms of travel at most F).
  for (std::size_t i = 1; i < tl.entries.size(); ++i) {
    const TimelineEntry& a = tl.entries[i - 1];
    const TimelineEntry& b = tl.entries[i];
    const RobotSample l = evaluate(tl.robot, a, a.end());
    const RobotSample r = evaluate(tl.robot, b, b.start);
    ASSERT_NEAR(l.tcp.x, r.tcp.x, 1e-6) << i;
    ASSERT_NEAR(l.tcp.y, r.tcp.y, 1e-6) << i;
    ASSERT_NEAR(l.tcp.z, r.tcp.z, 1e-6) << i;
    for (int j = 0; j < 3; ++j) ASSERT_NEAR(l.q[j], r.q[j], 1e-6) << i << " joint " << j;
  }
}

TEST(TrackingModeSimulation, TheToolIsOnTheWorkpieceDuringEveryGrip) {
  cell::Cell cell = cell::default_cell();
  cell.strategy.pick_mode = pick::PickMode::Tracking;
  check_run(cell, config(60, 20.0));
}

TEST(TrackingModeSimulation, MirroredBelt) {
  cell::Cell b = cell::default_cell();
  b.strategy.pick_mode = pick::PickMode::Tracking;
  b.conveyor.direction = cell::BeltDirection::NegativeX;
  b.conveyor.center_y = -b.conveyor.center_y;
  b.conveyor.entry_x = -b.conveyor.entry_x;
  const double f0 = b.camera.fov_x_min;
  b.camera.fov_x_min = -b.camera.fov_x_max;
  b.camera.fov_x_max = -f0;
  b.pick_window = {-b.pick_window.x_max, -b.pick_window.x_min};
  b.robot.base.yaw = kinematics::wrap_angle(b.robot.base.yaw + 3.14159265358979323846);
  for (auto& p : b.output.place_points) p = {-p.x, -p.y, p.z};
  b.output.center_y = -b.output.center_y;
  ASSERT_TRUE(b.validate().ok()) << b.validate().message;
  check_run(b, config(40, 20.0));
  // (The stream's lanes are not mirrored with the cell, so the figures of the two runs differ; the
  // plan's own mirror symmetry is TrackingPickPlanning.MirroredBeltGivesTheMirroredPlan.)
}

TEST(TrackingModeSimulation, StaticModeIsTheDefault) {
  cell::Cell a = cell::default_cell();
  cell::Cell b = a;
  b.strategy.pick_mode = pick::PickMode::Static;
  SimulationConfig c = config(200, 30.0);
  c.record_timeline = false;
  const SimulationResult ra = simulate(a, c), rb = simulate(b, c);
  EXPECT_EQ(ra.stats.picked, rb.stats.picked);
  EXPECT_EQ(ra.stats.cycle_mean, rb.stats.cycle_mean);
  EXPECT_EQ(ra.stats.utilization, rb.stats.utilization);
  // Tracking on the same stream picks and its cycles are real (longer than the grip and release).
  b.strategy.pick_mode = pick::PickMode::Tracking;
  const SimulationResult rt = simulate(b, c);
  ASSERT_TRUE(rt.ok());
  EXPECT_GT(rt.stats.picked, 0u);
  EXPECT_GT(rt.stats.cycle_mean, b.strategy.grip_time + b.strategy.release_time);
  EXPECT_GT(rt.stats.utilization, 0.0);
  EXPECT_LE(rt.stats.utilization, 1.0);
}

}  // namespace
}  // namespace pickline::sim
