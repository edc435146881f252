// The level-move rule in the line simulation: with the pallet on the far side of the robot base
// the straight level lines between belt and pallet often cross the inner workspace circle or need
// q1 beyond its limit. Every executed move must keep clear of both (checked independently here:
// the point-segment distance to the base, and the kinematics' inverse sampled along each line
// with the elbow the robot holds), and pieces whose moves cannot are missed as joint_limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;
namespace pk = pickline::kinematics;

namespace {

// The default cell with the base turned so that q1 = 0 points along +x, and the pallet on the
// other side of the base (y = -250 .. -200, downstream of the base): the lines from the pallet to
// the belt (y 300..500) cross the inner circle or need q1 beyond 2.2 rad unless the pick is
// downstream enough (x >~ 60 mm), so the robot waits there for every piece. The -x version is the
// exact mirror image (base turned by pi, everything mirrored in x).
pc::Cell far_side_cell(pc::BeltDirection direction) {
  pc::Cell c;
  const double m = direction == pc::BeltDirection::PositiveX ? 1.0 : -1.0;
  c.robot.base.yaw = m > 0.0 ? 0.0 : std::numbers::pi;
  c.output.center_y = -250.0;
  c.output.place_points = {
      {m * 200.0, -250.0, 0.0}, {m * 250.0, -250.0, 0.0}, {m * 300.0, -250.0, 0.0}, {m * 250.0, -200.0, 0.0}};
  if (m < 0.0) {
    c.conveyor.direction = direction;
    c.conveyor.entry_x = 1200.0;
    c.camera.fov_x_min = 700.0;
    c.camera.fov_x_max = 900.0;
  }
  return c;
}

double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double vx = bx - ax, vy = by - ay, wx = px - ax, wy = py - ay;
  const double len2 = vx * vx + vy * vy;
  const double t = len2 > 0.0 ? std::clamp((wx * vx + wy * vy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(wx - t * vx, wy - t * vy);
}

// Largest amount [rad] by which q1 or q2 leaves its limits along the line a -> b with `elbow`
// held (q1, q2 followed continuously from `q` at a); updates q to the joints at b. 1e9 if a
// point is out of reach.
double worst_joint_excess(const pk::ScaraParameters& robot, pk::Elbow elbow, pk::JointVector& q, double ax,
                          double ay, double bx, double by) {
  double worst = 0.0;
  for (int i = 1; i <= 400; ++i) {
    const double t = i / 400.0;
    const pk::IkResult ik =
        pk::inverse_with_elbow(robot, pk::Pose{ax + t * (bx - ax), ay + t * (by - ay), 0.0, 0.0}, elbow, q);
    if (ik.status == pk::IkStatus::OutOfReach || ik.status == pk::IkStatus::InvalidInput) return 1e9;
    for (int j = 0; j < 2; ++j) {
      q[j] += std::remainder(ik.q[j] - q[j], 2.0 * std::numbers::pi);
      const auto& lim = robot.joint_limits[static_cast<std::size_t>(j)];
      worst = std::max({worst, q[j] - lim.max, lim.min - q[j]});
    }
  }
  return worst;
}

void expect_moves_obey_the_rule(const pc::Cell& cell) {
  ps::SimulationConfig cfg;
  cfg.count = 150;
  cfg.seed = 7;
  cfg.stream.rate = 10.0;
  const ps::SimulationResult r = ps::simulate(cell, cfg);
  ASSERT_TRUE(r.error.ok()) << r.error.message;
  const auto& s = r.stats;
  EXPECT_EQ(s.picked + s.missed, s.generated);
  EXPECT_GT(s.picked, 10u);
  EXPECT_GT(s.miss_causes[static_cast<std::size_t>(ps::MissCause::JointLimit)] +
                s.miss_causes[static_cast<std::size_t>(ps::MissCause::UnreachableInTime)],
            0u);

  // The robot's path: from place point 0, pick, place, ... in time order; the elbow is the one the
  // simulation chose at the start (every move holds it).
  const pk::Workspace ws = pk::workspace(cell.robot);
  const auto& p0 = cell.output.place_points.front();
  pk::JointVector mid;
  for (int j = 0; j < pk::kJointCount; ++j)
    mid[j] = 0.5 * (cell.robot.joint_limits[static_cast<std::size_t>(j)].min +
                    cell.robot.joint_limits[static_cast<std::size_t>(j)].max);
  const pk::IkResult start =
      pk::inverse(cell.robot, pk::Pose{p0.x, p0.y, p0.z, 0.0}, cell.strategy.elbow_rule, mid);
  ASSERT_EQ(start.status, pk::IkStatus::Ok);
  pk::JointVector q = start.q;
  std::vector<const ps::WorkpieceEvent*> picks;
  for (const auto& e : r.events)
    if (e.outcome == ps::Outcome::Picked) picks.push_back(&e);
  std::sort(picks.begin(), picks.end(), [](auto a, auto b) { return a->pick_time < b->pick_time; });
  double x = p0.x, y = p0.y;
  std::size_t crossing_avoided = 0;
  for (const ps::WorkpieceEvent* e : picks) {
    const auto& to = cell.output.place_points[static_cast<std::size_t>(e->place_index)];
    EXPECT_GE(segment_distance(cell.robot.base.x, cell.robot.base.y, x, y, e->pick_x, e->pick_y),
              ws.r_min - 1e-6)
        << "pick move of workpiece " << e->id;
    EXPECT_LE(worst_joint_excess(cell.robot, start.elbow, q, x, y, e->pick_x, e->pick_y), 1e-6)
        << "pick move of workpiece " << e->id;
    EXPECT_GE(segment_distance(cell.robot.base.x, cell.robot.base.y, e->pick_x, e->pick_y, to.x, to.y),
              ws.r_min - 1e-6)
        << "place move of workpiece " << e->id;
    EXPECT_LE(worst_joint_excess(cell.robot, start.elbow, q, e->pick_x, e->pick_y, to.x, to.y), 1e-6)
        << "place move of workpiece " << e->id;
    // The straight line from the workpiece's position at the decision would often have crossed.
    const double dir = cell.conveyor.direction == pc::BeltDirection::PositiveX ? 1.0 : -1.0;
    const double x_decision =
        cell.conveyor.entry_x + dir * cell.conveyor.speed * (e->decision_time - e->arrival_time);
    if (segment_distance(cell.robot.base.x, cell.robot.base.y, x, y, x_decision, e->y) < ws.r_min)
      ++crossing_avoided;
    x = to.x;
    y = to.y;
  }
  EXPECT_GT(crossing_avoided, 0u);
}

TEST(LevelMoveSimulation, EveryExecutedMoveClearsTheInnerCircleAndTheJointLimits) {
  const pc::Cell cell = far_side_cell(pc::BeltDirection::PositiveX);
  ASSERT_TRUE(cell.validate().ok()) << cell.validate().message;
  expect_moves_obey_the_rule(cell);
}

TEST(LevelMoveSimulation, MirroredBeltObeysTheRuleToo) {
  const pc::Cell cell = far_side_cell(pc::BeltDirection::NegativeX);
  ASSERT_TRUE(cell.validate().ok()) << cell.validate().message;
  expect_moves_obey_the_rule(cell);
}

TEST(LevelMoveSimulation, ABlockedPlaceMoveIsNotExecuted) {
  // The robot starts at place point 0 on the belt's side; place point 1, where the first piece
  // must go (round-robin), lies right behind the base. A line from the belt (|x| <= 350,
  // y >= 300) to (0, -200) passes the base at 200 |x| / sqrt(x^2 + (y + 200)^2) <= 200 * 350 /
  // sqrt(350^2 + 500^2) = 114.7 mm < r_min = 167.6 mm: no piece can be placed there. The pick
  // itself is feasible (the line from place point 0 stays at y >= 250), so the plan fails only at
  // the place move: each piece is missed as joint_limit and the robot stays where it is.
  pc::Cell cell = far_side_cell(pc::BeltDirection::PositiveX);
  cell.robot.base.yaw = 0.5 * std::numbers::pi;  // q1 = 0 towards the belt
  cell.output.place_points = {{-300.0, 250.0, 0.0}, {0.0, -200.0, 0.0}};
  ASSERT_TRUE(cell.validate().ok()) << cell.validate().message;
  ps::SimulationConfig cfg;
  cfg.count = 40;
  cfg.stream.rate = 10.0;
  const ps::SimulationResult r = ps::simulate(cell, cfg);
  ASSERT_TRUE(r.error.ok()) << r.error.message;
  EXPECT_EQ(r.stats.picked, 0u);
  EXPECT_EQ(r.stats.miss_causes[static_cast<std::size_t>(ps::MissCause::JointLimit)] +
                r.stats.miss_causes[static_cast<std::size_t>(ps::MissCause::NotDetected)],
            r.stats.generated);
  EXPECT_GT(r.stats.miss_causes[static_cast<std::size_t>(ps::MissCause::JointLimit)], r.stats.generated / 2);
  // Without the blocked place point the same stream is picked.
  cell.output.place_points = {{-300.0, 250.0, 0.0}};
  EXPECT_GT(ps::simulate(cell, cfg).stats.picked, r.stats.generated / 2);
}

}  // namespace
