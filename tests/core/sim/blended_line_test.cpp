// The line simulation with the blended door path (cell heights.door = "blended", issue 12
// section 1): the robot executes blended pick and place moves; at 1 ms samples of every executed
// move the level and vertical limits hold and z stays at or above the move's start and end height
// whenever the tool is horizontally away from both its start and its end point; the tool is on the
// workpiece at every pick instant; the blended line cycles faster than the sequential one on the
// same stream; a sequential cell executes no blended move.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/move_timeline.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;
namespace pp = pickline::path;

namespace {

ps::SimulationConfig regular(std::size_t count, double rate) {
  ps::SimulationConfig c;
  c.count = count;
  c.seed = 7;
  c.stream.kind = ps::StreamKind::Regular;
  c.stream.rate = rate;
  c.record_timeline = true;
  return c;
}

pc::Cell blended_cell(pc::BeltDirection direction) {
  pc::Cell c;
  if (direction == pc::BeltDirection::NegativeX) {
    c.conveyor.direction = direction;
    c.conveyor.entry_x = 1200.0;
    c.camera.fov_x_min = 700.0;
    c.camera.fov_x_max = 900.0;
  }
  c.heights.door = pp::DoorKind::Blended;
  c.heights.pick_arch = {20.0, 20.0};
  c.heights.place_arch = {15.0, 25.0};
  return c;
}

struct MoveFacts {
  std::size_t moves{0}, samples{0}, away{0};
};

// Limits and clearances of one executed blended move at 1 ms path-time samples (finite
// differences: a difference quotient is a mean of the derivative over its stencil).
void check_move(const pc::Cell& cell, const ps::DoorMove& m, double h_start, double h_end, MoveFacts& f) {
  ASSERT_TRUE(m.blended.has_value());
  const pp::BlendedDoorPath& b = *m.blended;
  const double T = 0.001;
  const auto n = static_cast<std::size_t>(std::floor(b.times.t_total / T));
  std::vector<pickline::kinematics::TrajectorySample> s;
  for (std::size_t k = 0; k <= n; ++k) s.push_back(ps::door_move_sample(m, static_cast<double>(k) * T));
  const double F = cell.motion.max_velocity, A = cell.motion.max_acceleration;
  const pickline::motion::MotionLimits vz = pc::vertical_limits(cell);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const bool left = std::hypot(s[k].x - b.p1.x, s[k].y - b.p1.y) > 1e-9;
    const bool off = std::hypot(s[k].x - b.p4.x, s[k].y - b.p4.y) > 1e-9;
    // Horizontally between the points (left P1, not yet over P4): above both heights.
    if (left && off) {
      EXPECT_GE(s[k].z, b.p1.z + h_start - 1e-9) << "t=" << s[k].t;
      EXPECT_GE(s[k].z, b.p4.z + h_end - 1e-9) << "t=" << s[k].t;
    }
    EXPECT_LE(s[k].z, b.top_z + 1e-9);
    f.away += left && off;
    if (k + 1 < s.size()) {
      EXPECT_LE(std::hypot(s[k + 1].x - s[k].x, s[k + 1].y - s[k].y) / T, F * (1 + 1e-9));
      EXPECT_LE(std::abs(s[k + 1].z - s[k].z) / T, vz.max_velocity * (1 + 1e-9));
    }
    if (k >= 1 && k + 1 < s.size()) {
      const double ax = (s[k + 1].x - 2 * s[k].x + s[k - 1].x) / (T * T);
      const double ay = (s[k + 1].y - 2 * s[k].y + s[k - 1].y) / (T * T);
      const double az = (s[k + 1].z - 2 * s[k].z + s[k - 1].z) / (T * T);
      EXPECT_LE(std::hypot(ax, ay), A * (1 + 1e-6) + 1e-3);
      EXPECT_LE(std::abs(az), vz.max_acceleration * (1 + 1e-6) + 1e-3);
    }
  }
  // Ends: at P1 and P4, q4 from start to end joints.
  EXPECT_NEAR(s.front().x, b.p1.x, 1e-9);
  const auto end = ps::door_move_sample(m, b.times.t_total);
  EXPECT_NEAR(end.x, b.p4.x, 1e-9);
  EXPECT_NEAR(end.y, b.p4.y, 1e-9);
  EXPECT_NEAR(end.z, b.p4.z, 1e-9);
  EXPECT_NEAR(end.rotation, m.end_joints[3], 1e-12);
  ++f.moves;
  f.samples += s.size();
}

TEST(BlendedLine, ExecutesBlendedMovesWithinLimitsAndClearances) {
  for (const auto dir : {pc::BeltDirection::PositiveX, pc::BeltDirection::NegativeX}) {
    const pc::Cell cell = blended_cell(dir);
    ASSERT_TRUE(cell.validate().ok()) << cell.validate().message;
    ps::LineSimulation sim(cell, regular(30, 12.0));
    ASSERT_TRUE(sim.ok()) << sim.error().message;
    sim.run_to_end();
    const ps::SimulationResult r = sim.result();
    EXPECT_EQ(r.stats.picked, 30u);
    MoveFacts f;
    for (const ps::TimelineEntry& e : sim.timeline().entries) {
      if (!e.move) continue;
      ASSERT_TRUE(e.move->blended.has_value());
      EXPECT_NEAR(e.duration - e.hold_duration, e.move->duration(), 1e-9);
      if (e.kind == ps::MoveKind::PickMove) {
        EXPECT_EQ(e.hold_at, 0.0);  // a blended move holds at its start
        check_move(cell, *e.move, cell.heights.pick_arch.start_height, cell.heights.pick_arch.end_height, f);
      } else {
        check_move(cell, *e.move, cell.heights.place_arch.start_height, cell.heights.place_arch.end_height, f);
      }
    }
    EXPECT_EQ(f.moves, 60u);
    EXPECT_GT(f.away, f.samples / 4);
    // The tool is on the workpiece at the pick instant, and the phase there is the descent's end.
    for (const ps::WorkpieceEvent& ev : r.events) {
      if (ev.outcome != ps::Outcome::Picked) continue;
      const ps::RobotSample at = sim.timeline().at(ev.pick_time - 1e-9);
      EXPECT_NEAR(at.tcp.x, ev.pick_x, 1e-3);
      EXPECT_NEAR(at.tcp.y, ev.pick_y, 1e-3);
      EXPECT_NEAR(at.tcp.z, cell.conveyor.surface_z, 1e-3);
      EXPECT_EQ(at.phase, ps::RobotPhase::Down);
      const ps::RobotSample grip = sim.timeline().at(ev.pick_time + 1e-9);
      EXPECT_EQ(grip.phase, ps::RobotPhase::Grip);
    }
  }
}

TEST(BlendedLine, CyclesFasterThanTheSequentialDoorOnTheSameStream) {
  const pc::Cell seq;
  const pc::Cell bl = blended_cell(pc::BeltDirection::PositiveX);
  const ps::SimulationResult a = ps::simulate(seq, regular(40, 12.0));
  const ps::SimulationResult b = ps::simulate(bl, regular(40, 12.0));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.stats.picked, 40u);
  EXPECT_EQ(b.stats.picked, 40u);
  // Motion time of a cycle: decision -> release done without the wait for the workpiece.
  double ca = 0.0, cb = 0.0;
  for (const auto& e : a.events) ca += e.cycle_time - e.wait_time;
  for (const auto& e : b.events) cb += e.cycle_time - e.wait_time;
  EXPECT_LT(cb, 0.85 * ca) << "mean cycle motion " << cb / 40 << " s vs " << ca / 40 << " s";
  // A sequential cell executes no blended move.
  ps::LineSimulation s(seq, regular(5, 12.0));
  s.run_to_end();
  for (const auto& e : s.timeline().entries)
    if (e.move) {
      EXPECT_FALSE(e.move->blended.has_value());
    }
}

}  // namespace
