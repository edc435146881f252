// The frames of a cell and the one mapping from a cell and a state to the pick problem
// (cell/frames.hpp, cell/pick_problem.hpp, docs/frames.md).
#include "pickline/cell/pick_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "pickline/cell/frames.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/pick_planning.hpp"
#include "property_env.hpp"

namespace pc = pickline::cell;
namespace pk = pickline::kinematics;

namespace {

pc::Cell negative_belt_cell() {
  pc::Cell c;
  c.conveyor.direction = pc::BeltDirection::NegativeX;
  c.conveyor.entry_x = 1200.0;
  c.camera.fov_x_min = 700.0;
  c.camera.fov_x_max = 900.0;
  return c;
}

// The same cell turned by pi about the cell's z axis: every horizontal coordinate negated, the
// base yaw turned by pi, the belts running the other way.
pc::Cell turned(const pc::Cell& c) {
  pc::Cell t = c;
  t.robot.base.x = -c.robot.base.x;
  t.robot.base.y = -c.robot.base.y;
  t.robot.base.yaw = pk::wrap_angle(c.robot.base.yaw + std::numbers::pi);
  const auto flip = [](pc::BeltDirection d) {
    return d == pc::BeltDirection::PositiveX ? pc::BeltDirection::NegativeX : pc::BeltDirection::PositiveX;
  };
  t.conveyor.direction = flip(c.conveyor.direction);
  t.conveyor.center_y = -c.conveyor.center_y;
  t.conveyor.entry_x = -c.conveyor.entry_x;
  t.camera.fov_x_min = -c.camera.fov_x_max;
  t.camera.fov_x_max = -c.camera.fov_x_min;
  t.pick_window.x_min = -c.pick_window.x_max;
  t.pick_window.x_max = -c.pick_window.x_min;
  t.output.direction = flip(c.output.direction);
  t.output.center_y = -c.output.center_y;
  for (auto& p : t.output.place_points) {
    p.x = -p.x;
    p.y = -p.y;
  }
  return t;
}

}  // namespace

TEST(Frames, BeltFrameIsTheCellFrameOrItsRotationByPi) {
  const pc::BeltFrame plus = pc::belt_frame(pc::Cell{}.conveyor);
  const pc::BeltFrame minus = pc::belt_frame(negative_belt_cell().conveyor);
  const pc::CellPoint p{12.5, -340.25, 7.0};
  EXPECT_EQ(plus.to_belt(p), (pc::BeltPoint{12.5, -340.25, 7.0}));
  EXPECT_EQ(minus.to_belt(p), (pc::BeltPoint{-12.5, 340.25, 7.0}));
  // A rotation, not a mirror: the images of the cell's axes form a right-handed frame (det +1).
  const pc::BeltPoint ex = minus.to_belt({1, 0, 0}), ey = minus.to_belt({0, 1, 0}), ez = minus.to_belt({0, 0, 1});
  const double det = ex.x * (ey.y * ez.z - ey.z * ez.y) - ex.y * (ey.x * ez.z - ey.z * ez.x) +
                     ex.z * (ey.x * ez.y - ey.y * ez.x);
  EXPECT_EQ(det, 1.0);
  // Downstream is +x in the belt frame: a -x belt's travel (towards -x in the cell) maps to +x.
  EXPECT_GT(minus.to_belt({-1, 0, 0}).x, 0.0);
  // Intervals along the belt keep lo <= hi; yaw turns by pi.
  EXPECT_EQ(minus.x_range_to_belt(-350.0, 200.0), (pc::AxisInterval{-200.0, 350.0}));
  EXPECT_EQ(minus.x_range_to_cell(-200.0, 350.0), (pc::AxisInterval{-350.0, 200.0}));
  EXPECT_NEAR(minus.yaw_to_belt(0.5), 0.5 - std::numbers::pi, 1e-15);
  EXPECT_NEAR(minus.yaw_to_cell(minus.yaw_to_belt(0.5)), 0.5, 1e-15);
  const pk::BasePose b = minus.base_to_belt(pk::BasePose{10.0, 20.0, 200.0, 1.0});
  EXPECT_EQ(b.x, -10.0);
  EXPECT_EQ(b.y, -20.0);
  EXPECT_EQ(b.z, 200.0);
  EXPECT_NEAR(b.yaw, 1.0 - std::numbers::pi, 1e-15);
  // Round trips are exact.
  std::mt19937_64 rng(pickline::testing::property_seed(11));
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 1000; ++i) {
    const pc::CellPoint q{u(rng), u(rng), u(rng)};
    for (const auto& f : {plus, minus}) {
      EXPECT_EQ(f.to_cell(f.to_belt(q)), q);
      EXPECT_EQ(f.to_cell(f.to_belt_xy(q), q.z), q);
    }
  }
}

TEST(Frames, BaseFrameIsTheFrameOfTheScaraEquations) {
  // kinematics::forward is written in the base frame: x_b = a1 cos q1 + a2 cos(q1 + q2), ...
  std::mt19937_64 rng(pickline::testing::property_seed(12));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    pk::ScaraParameters robot;
    robot.base = {-500 + 1000 * u(rng), -500 + 1000 * u(rng), 100 + 200 * u(rng), -3.0 + 6.0 * u(rng)};
    const pk::JointVector q(-2 + 4 * u(rng), -2.5 + 5 * u(rng), -200 * u(rng), -3 + 6 * u(rng));
    const double a1 = robot.link_lengths[0], a2 = robot.link_lengths[1];
    const pc::BasePoint in_base{a1 * std::cos(q[0]) + a2 * std::cos(q[0] + q[1]),
                                a1 * std::sin(q[0]) + a2 * std::sin(q[0] + q[1]), q[2]};
    const pc::BaseFrame frame = pc::base_frame(robot);
    const pc::CellPoint in_cell = frame.to_cell(in_base);
    const pk::Pose fk = pk::forward(robot, q);
    EXPECT_NEAR(in_cell.x, fk.x, 1e-9);
    EXPECT_NEAR(in_cell.y, fk.y, 1e-9);
    EXPECT_NEAR(in_cell.z, fk.z, 1e-9);
    const pc::BasePoint back = frame.to_base(in_cell);
    EXPECT_NEAR(back.x, in_base.x, 1e-9);
    EXPECT_NEAR(back.y, in_base.y, 1e-9);
    EXPECT_NEAR(back.z, in_base.z, 1e-9);
  }
}

TEST(PickProblem, HeightsAreThePickMoveOfTheSimulation) {
  pc::Cell c;
  c.heights.up_height = 100.0;  // L_up is the lift after the grip: not part of the pick move
  c.heights.down_height = 60.0;
  c.conveyor.surface_z = 5.0;
  c.output.place_points[0].z = -10.0;
  ASSERT_TRUE(c.validate().ok()) << c.validate().message;
  const pc::EffectorState e{{-150.0, 200.0, -10.0}};
  const pc::WorkpieceState d{{-600.0, 400.0, 5.0}};
  const auto in = pc::prediction_input(c, e, d);
  EXPECT_EQ(in.up_height, 60.0 + 5.0 + 10.0);  // rise to the approach height surface + L_down
  EXPECT_EQ(in.down_height, 60.0);
  EXPECT_EQ(in.blend_radius, c.heights.arc_radius);
  EXPECT_EQ(in.conveyor_velocity, 100.0);
  EXPECT_EQ(in.effector, (pickline::pick::Point2{-150.0, 200.0}));
  EXPECT_EQ(in.workpiece, (pickline::pick::Point2{-600.0, 400.0}));
  EXPECT_EQ(in.area.x_min, -350.0);
  EXPECT_EQ(in.area.x_max, 350.0);
  const auto ws = pk::workspace(c.robot);
  EXPECT_EQ(in.area.r_min, ws.r_min);
  EXPECT_EQ(in.area.r_max, ws.r_max);
  // The same heights as the simulation's pick move from that place point.
  const auto h = pc::pick_move_heights(c, c.output.place_points[0]);
  EXPECT_EQ(in.up_height, h.up);
  EXPECT_EQ(in.down_height, h.down);
  // The door moves in the cell frame.
  const auto pick_move = pc::pick_move_input(c, e, {-100.0, 410.0, 5.0}, pc::door_path_limits(c));
  EXPECT_EQ(pick_move.start, (pickline::path::Point3{-150.0, 200.0, -10.0}));
  EXPECT_EQ(pick_move.target_x, -100.0);
  EXPECT_EQ(pick_move.up_height, 75.0);
  EXPECT_EQ(pick_move.down_height, 60.0);
  EXPECT_TRUE(pick_move.shrink_blend_to_fit);
  const auto place_move = pc::place_move_input(c, {-100.0, 410.0, 5.0}, c.output.place_points[1], pc::door_path_limits(c));
  EXPECT_EQ(place_move.up_height, 100.0);                // L_up after the grip
  EXPECT_EQ(place_move.down_height, 100.0 + 5.0 - 0.0);  // down to place point 1 at z = 0
}

TEST(PickProblem, NegativeBeltIsTheTurnedProblem) {
  const pc::Cell c = negative_belt_cell();
  ASSERT_TRUE(c.validate().ok());
  const pc::EffectorState e{{150.0, 200.0, 0.0}};
  const pc::WorkpieceState d{{600.0, 380.0, 0.0}};
  const auto in = pc::prediction_input(c, e, d);
  EXPECT_EQ(in.effector, (pickline::pick::Point2{-150.0, -200.0}));
  EXPECT_EQ(in.workpiece, (pickline::pick::Point2{-600.0, -380.0}));
  EXPECT_EQ(in.area.base, (pickline::pick::Point2{-0.0, -0.0}));
  EXPECT_EQ(in.area.x_min, -350.0);
  EXPECT_EQ(in.area.x_max, 350.0);
  // The workpiece moves towards -x in the cell, so it is picked at a smaller x than D.
  const auto r = pickline::pick::predict(in);
  ASSERT_TRUE(r.reachable) << r.reason();
  const pc::CellPoint f = pc::pick_point_in_cell(c, r);
  EXPECT_LE(f.x, 350.0);
  EXPECT_NEAR(f.x, 600.0 - 100.0 * r.pick_time, 1e-9);
  EXPECT_EQ(f.y, 380.0);
  EXPECT_EQ(f.z, c.conveyor.surface_z);
}

TEST(PickProblem, TurningTheWholeCellTurnsThePick) {
  // A cell and its copy turned by pi about z are the same machine: the pick of the turned copy is
  // the turned pick (the belt frames of both are the same numbers), for random layouts.
  std::mt19937_64 rng(pickline::testing::property_seed(13));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = static_cast<int>(pickline::testing::property_cases(200));
  int reachable = 0;
  for (int i = 0; i < n; ++i) {
    pc::Cell c;
    c.robot.base.x = -100 + 200 * u(rng);
    c.robot.base.yaw = -3.0 + 6.0 * u(rng);
    c.motion = {300 + 400 * u(rng), 800 + 2000 * u(rng), 1e4 + 3e4 * u(rng)};
    c.heights.arc_radius = 20 * u(rng);
    c.conveyor.speed = 50 + 150 * u(rng);
    if (i % 2) c = negative_belt_cell(), c.conveyor.speed = 50 + 150 * u(rng);
    if (!c.validate().ok()) continue;
    const pc::Cell t = turned(c);
    ASSERT_TRUE(t.validate().ok()) << t.validate().message;
    const pc::EffectorState e{{-150 + 300 * u(rng), 150 + 100 * u(rng), 0.0}};
    const pc::WorkpieceState d{{-800 + 1600 * u(rng), 300 + 200 * u(rng), 0.0}};
    const pc::EffectorState et{{-e.position.x, -e.position.y, e.position.z}};
    const pc::WorkpieceState dt{{-d.position.x, -d.position.y, d.position.z}};
    const auto r = pickline::pick::predict(pc::prediction_input(c, e, d));
    const auto rt = pickline::pick::predict(pc::prediction_input(t, et, dt));
    ASSERT_EQ(r.status, rt.status);
    if (!r.reachable) continue;
    ++reachable;
    const pc::CellPoint f = pc::pick_point_in_cell(c, r), ft = pc::pick_point_in_cell(t, rt);
    // The same problem up to rounding (the arm's joints come from a second inverse kinematics).
    EXPECT_NEAR(ft.x, -f.x, 1e-9);
    EXPECT_NEAR(ft.y, -f.y, 1e-9);
    EXPECT_NEAR(rt.pick_time, r.pick_time, 1e-12);
  }
  EXPECT_GT(reachable, n / 4);
}

TEST(PickProblem, TurnedCellPlansTheSamePickInTheSimulation) {
  // The simulation's pick planning (prediction, door moves checked in joint space with the base
  // yaw turned by pi) of the turned cell plans the turned pick.
  std::mt19937_64 rng(pickline::testing::property_seed(14));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = static_cast<int>(pickline::testing::property_cases(100));
  int planned = 0;
  for (int i = 0; i < n; ++i) {
    pc::Cell c = i % 2 ? negative_belt_cell() : pc::Cell{};
    c.conveyor.speed = 50 + 150 * u(rng);
    c.heights.arc_radius = 20 * u(rng);
    const pc::Cell t = turned(c);
    ASSERT_TRUE(c.validate().ok() && t.validate().ok());
    const pc::CellPoint d{i % 2 ? 400 + 400 * u(rng) : -800 + 400 * u(rng), 310 + 180 * u(rng), 0.0};
    const std::size_t place = static_cast<std::size_t>(i) % c.output.place_points.size();
    const auto a = pickline::sim::plan_pick_from_place(c, place, d);
    const auto b = pickline::sim::plan_pick_from_place(t, place, {-d.x, -d.y, d.z});
    ASSERT_EQ(a.status, b.status) << i;
    if (a.status != pickline::sim::PickPlanStatus::Planned) continue;
    ++planned;
    EXPECT_NEAR(b.pick.x, -a.pick.x, 1e-9) << i;
    EXPECT_NEAR(b.pick.y, -a.pick.y, 1e-9) << i;
    EXPECT_NEAR(b.time_scale, a.time_scale, 1e-9) << i;
    EXPECT_NEAR(b.prediction.pick_time, a.prediction.pick_time, 1e-9) << i;
  }
  EXPECT_GT(planned, n / 2);
}

TEST(PickProblem, BlendedDoorOnBothBeltDirections) {
  // The blended door (issue 12 section 1) through the one mapping, +x and -x belts: the mapping
  // hands door and pick arch to the problem, proposed == exhaustive (1e-6 s) on both, and the
  // turned cell picks the turned point at the same time.
  std::mt19937_64 rng(pickline::testing::property_seed(15));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = static_cast<int>(pickline::testing::property_cases(400));
  int reachable = 0, vertical_bound = 0;
  for (int i = 0; i < n; ++i) {
    pc::Cell c = i % 2 ? negative_belt_cell() : pc::Cell{};
    c.heights.door = pickline::path::DoorKind::Blended;
    c.heights.pick_arch = {5 + 75 * u(rng), 5 + 75 * u(rng)};
    c.conveyor.speed = 50 + 150 * u(rng);
    const pc::Cell t = turned(c);
    ASSERT_TRUE(c.validate().ok() && t.validate().ok()) << c.validate().message;
    const pc::EffectorState e{{-150 + 300 * u(rng), 150 + 100 * u(rng), 0.0}};
    const pc::WorkpieceState d{{-800 + 1600 * u(rng), 300 + 200 * u(rng), 0.0}};
    const pc::EffectorState et{{-e.position.x, -e.position.y, e.position.z}};
    const pc::WorkpieceState dt{{-d.position.x, -d.position.y, d.position.z}};
    const auto in = pc::prediction_input(c, e, d);
    EXPECT_EQ(in.door, pickline::path::DoorKind::Blended);
    EXPECT_EQ(in.arch, c.heights.pick_arch);  // E at belt height: the rise is L_down, no clamping
    const pc::Cell& cc = c;
    for (const pc::Cell* cell : {&cc, &t}) {
      const auto p = pc::prediction_input(*cell, cell == &cc ? e : et, cell == &cc ? d : dt);
      const auto a = pickline::pick::predict(p, pickline::pick::Method::Proposed);
      const auto b = pickline::pick::predict(p, pickline::pick::Method::Exhaustive);
      ASSERT_EQ(a.status, b.status) << i;
      if (a.reachable) EXPECT_NEAR(a.pick_time, b.pick_time, 1e-6) << i;
    }
    const auto r = pickline::pick::predict(in);
    const auto rt = pickline::pick::predict(pc::prediction_input(t, et, dt));
    ASSERT_EQ(r.status, rt.status);
    if (!r.reachable) continue;
    ++reachable;
    vertical_bound += r.regime == pickline::path::BlendedRegime::VerticalBound ? 1 : 0;
    const pc::CellPoint f = pc::pick_point_in_cell(c, r), ft = pc::pick_point_in_cell(t, rt);
    EXPECT_NEAR(ft.x, -f.x, 1e-9);
    EXPECT_NEAR(ft.y, -f.y, 1e-9);
    EXPECT_NEAR(rt.pick_time, r.pick_time, 1e-12);
  }
  EXPECT_GT(reachable, n / 4);
}

TEST(PickProblem, ArchHeightsFollowTheMoveKind) {
  pc::Cell c;
  c.heights.door = pickline::path::DoorKind::Blended;
  c.heights.down_height = 60.0;
  c.heights.pick_arch = {30.0, 15.0};
  c.heights.place_arch = {25.0, 70.0};
  c.output.place_points[0].z = 40.0;  // a raised place point: the pick move from it rises 20 mm
  ASSERT_TRUE(c.validate().ok()) << c.validate().message;
  // Pick move from the raised place point: start height clamped to its rise of 60 - 40 = 20 mm.
  EXPECT_EQ(pc::pick_move_arch(c, 40.0), (pickline::path::ArchHeights{20.0, 15.0}));
  EXPECT_EQ(pc::pick_move_arch(c, 0.0), (pickline::path::ArchHeights{30.0, 15.0}));
  // Place move onto it: descent of L_up - 40 = 40 mm, end height clamped to it.
  EXPECT_EQ(pc::place_move_arch(c, c.output.place_points[0]), (pickline::path::ArchHeights{25.0, 40.0}));
  const auto in = pc::prediction_input(c, pc::EffectorState{{-150.0, 200.0, 40.0}}, pc::WorkpieceState{{-600.0, 400.0, 0.0}});
  EXPECT_EQ(in.arch, (pickline::path::ArchHeights{20.0, 15.0}));
  EXPECT_EQ(in.up_height, 20.0);
  // Above the top: the cell names the pointer and the range.
  c.heights.pick_arch.end_height = 61.0;
  const auto v = c.validate();
  EXPECT_EQ(v.field, "/heights/pick_arch/end_height");
  EXPECT_NE(v.message.find("(0, 60]"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("61"), std::string::npos) << v.message;
  // A sequential cell keeps any arch heights (not used).
  c.heights.door = pickline::path::DoorKind::Sequential;
  EXPECT_TRUE(c.validate().ok()) << c.validate().message;
  c.heights.pick_arch.end_height = 0.0;  // but (0, 1000] always
  EXPECT_EQ(c.validate().field, "/heights/pick_arch/end_height");
}

TEST(PickProblem, ValidationNamesCellPointersAndStateFields) {
  pc::Cell c;
  const pc::EffectorState e{{-150.0, 200.0, 0.0}};
  const pc::WorkpieceState d{{-600.0, 400.0, 0.0}};
  EXPECT_TRUE(pc::validate_pick_problem(c, e, d).ok());
  c.conveyor.speed = 460.0;  // >= F
  EXPECT_EQ(pc::validate_pick_problem(c, e, d).field, "/conveyor/speed");
  c = pc::Cell{};
  const auto high = pc::validate_pick_problem(c, pc::EffectorState{{-150.0, 200.0, 80.0}}, d);
  EXPECT_EQ(high.field, "effector.z");
  EXPECT_NE(high.message.find("got 80"), std::string::npos) << high.message;
  const auto nan = pc::validate_pick_problem(c, e, pc::WorkpieceState{{std::nan(""), 400.0, 0.0}});
  EXPECT_EQ(nan.field, "workpiece.x");
  EXPECT_NE(nan.message.find("D x (workpiece)"), std::string::npos) << nan.message;
}
