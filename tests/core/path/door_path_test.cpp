// Door path: geometry, eq. (1) time model, validation of r, sampling. Hand-computed values with
// F = 450 mm/s, a_max = 1000 mm/s^2, J_max = 15000 mm/s^3 (Table 1 (a)):
//   a^2/J = 66.667 mm/s, R2 = 2 (a^2/J) sqrt(a^2/(J^2)) = 8.8889 mm, R3 = F (a/J + F/a) = 232.5 mm
//   T(80)  (part II): v = (sqrt((a^2/J)^2 + 4 a L) - a^2/J)/2 = 251.4666 mm/s,
//                     T = 2 (a/J + v/a) = 0.636266916354502 s
//   T(500) (part III): 2 (a/J + F/a) + (500 - 232.5)/F = 1.0333333 + 0.5944444 = 1.6277777777777778 s
//   T(5)   (part I): 4 (L/(2J))^(1/3) = 0.22012848325964182 s
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pickline/path/door_path.hpp"

namespace pickline::path {
namespace {

DoorPathLimits table1a() {
  DoorPathLimits l;
  l.level = {450.0, 1000.0, 15000.0};
  return l;
}

TEST(DoorTimes, HandComputedEquationOne) {
  const DoorTimes t = door_times(500.0, 80.0, 80.0, 0.0, table1a());
  EXPECT_NEAR(t.t_up, 0.636266916354502, 1e-12);
  EXPECT_NEAR(t.t_down, 0.636266916354502, 1e-12);
  EXPECT_NEAR(t.t_level, 1.6277777777777778, 1e-12);
  EXPECT_NEAR(t.t_total, 2 * 0.636266916354502 + 1.6277777777777778, 1e-12);
  EXPECT_DOUBLE_EQ(t.level_length, 500.0);
  const DoorTimes s = door_times(5.0, 80.0, 80.0, 0.0, table1a());
  EXPECT_NEAR(s.t_level, 0.22012848325964182, 1e-12);
}

TEST(DoorTimes, VerticalLimitsAreSeparate) {
  DoorPathLimits l = table1a();
  l.vertical = motion::MotionLimits{450.0, 2000.0, 15000.0};
  const DoorTimes a = door_times(500.0, 80.0, 80.0, 0.0, table1a());
  const DoorTimes b = door_times(500.0, 80.0, 80.0, 0.0, l);
  EXPECT_DOUBLE_EQ(a.t_level, b.t_level);
  EXPECT_LT(b.t_up, a.t_up);
  EXPECT_DOUBLE_EQ(b.t_up, motion::rest_to_rest_duration(80.0, *l.vertical));
}

TEST(DoorTimes, ArcsBelongToTheLevelSegment) {
  // r = 10: P1P5 = 70, P5P8 = 500 + (pi - 2) 10, P8P4 = 70.
  const DoorTimes t = door_times(500.0, 80.0, 80.0, 10.0, table1a());
  EXPECT_DOUBLE_EQ(t.up_length, 70.0);
  EXPECT_DOUBLE_EQ(t.down_length, 70.0);
  EXPECT_NEAR(t.level_length, 500.0 + (std::numbers::pi - 2.0) * 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.t_up, motion::rest_to_rest_duration(70.0, table1a().level));
  // A level move shorter than 2r shrinks the radius to half of it.
  const DoorTimes s = door_times(8.0, 80.0, 80.0, 10.0, table1a());
  EXPECT_DOUBLE_EQ(s.blend_radius, 4.0);
  EXPECT_NEAR(s.level_length, 0.5 * std::numbers::pi * 8.0, 1e-12);
}

DoorPathInput input(double r = 0.0) {
  DoorPathInput in;
  in.start = {100.0, -200.0, 10.0};
  in.target_x = 400.0;
  in.target_y = 200.0;  // level distance 500
  in.up_height = 80.0;
  in.down_height = 60.0;
  in.blend_radius = r;
  in.limits = table1a();
  return in;
}

TEST(DoorPath, GeometrySharpCorners) {
  const DoorPathResult r = plan_door_path(input());
  ASSERT_TRUE(r.ok()) << r.error.message;
  const DoorPath& p = r.path;
  EXPECT_DOUBLE_EQ(p.level_distance, 500.0);
  EXPECT_DOUBLE_EQ(p.length, 80.0 + 500.0 + 60.0);
  EXPECT_EQ(p.p2, (Point3{100.0, -200.0, 90.0}));
  EXPECT_EQ(p.p3, (Point3{400.0, 200.0, 90.0}));
  EXPECT_EQ(p.p4, (Point3{400.0, 200.0, 30.0}));
  EXPECT_EQ(p.p5, p.p2);
  EXPECT_EQ(p.p8, p.p3);
  const Point3 mid = p.point_at_length(80.0 + 250.0);
  EXPECT_NEAR(mid.x, 250.0, 1e-12);
  EXPECT_NEAR(mid.y, 0.0, 1e-12);
  EXPECT_NEAR(mid.z, 90.0, 1e-12);
  EXPECT_NEAR(p.times.t_total,
              door_times(500.0, 80.0, 60.0, 0.0, table1a()).t_total, 1e-9);
}

TEST(DoorPath, GeometryWithArcs) {
  const DoorPathResult r = plan_door_path(input(20.0));
  ASSERT_TRUE(r.ok()) << r.error.message;
  const DoorPath& p = r.path;
  EXPECT_NEAR(p.length, 60.0 + 40.0 + 460.0 + std::numbers::pi * 20.0, 1e-9);
  EXPECT_NEAR(p.p5.z, 70.0, 1e-12);
  EXPECT_NEAR(p.p6.x, 100.0 + 0.6 * 20.0, 1e-12);
  EXPECT_NEAR(p.p6.y, -200.0 + 0.8 * 20.0, 1e-12);
  EXPECT_NEAR(p.p8.z, 70.0, 1e-12);
  // Mid-arc point: 45 degrees on the quarter circle around C1 = P6 - r z.
  const Point3 q = p.point_at_length(60.0 + 0.25 * std::numbers::pi * 20.0);
  const double c = 20.0 * (1.0 - std::sqrt(0.5));
  EXPECT_NEAR(q.z, 90.0 - c, 1e-9);
  EXPECT_NEAR(std::hypot(q.x - 100.0, q.y + 200.0), c, 1e-9);
  EXPECT_EQ(p.segment_at_length(61.0), DoorSegment::UpArc);
  EXPECT_EQ(p.segment_at_length(200.0), DoorSegment::Level);
  // Every point is continuous along s (no jump at segment ends).
  for (double s = 0.0; s < p.length; s += 0.5) {
    const Point3 a = p.point_at_length(s), b = p.point_at_length(s + 0.5);
    EXPECT_LE(std::hypot(b.x - a.x, b.y - a.y, b.z - a.z), 0.5 + 1e-9) << s;
  }
}

TEST(DoorPath, RadiusValidatedAgainstHeightsAndLevel) {
  DoorPathInput in = input(61.0);  // > L_down = 60
  DoorPathResult r = plan_door_path(in);
  EXPECT_EQ(r.status, DoorPathStatus::InvalidInput);
  EXPECT_EQ(r.error.field, "blend_radius");
  in = input(20.0);
  in.target_x = 120.0;
  in.target_y = -200.0;  // level 20 < 2r
  r = plan_door_path(in);
  EXPECT_EQ(r.error.field, "blend_radius");
  EXPECT_NE(r.error.message.find("level distance"), std::string::npos);
  in.shrink_blend_to_fit = true;
  r = plan_door_path(in);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.path.blend_radius, 10.0);
}

TEST(DoorPath, RejectsBadInput) {
  DoorPathInput in = input();
  in.up_height = 0.0;
  EXPECT_EQ(plan_door_path(in).error.field, "up_height");
  in = input();
  in.down_height = std::nan("");
  EXPECT_EQ(plan_door_path(in).error.field, "down_height");
  in = input();
  in.limits.level.max_velocity = -1.0;
  EXPECT_EQ(plan_door_path(in).error.field.rfind("limits.level.max_velocity", 0), 0u);
  in = input();
  in.limits.vertical = motion::MotionLimits{450.0, 0.0, 15000.0};
  EXPECT_EQ(plan_door_path(in).error.field.rfind("limits.vertical.max_acceleration", 0), 0u);
  in = input();
  in.start.x = std::numeric_limits<double>::infinity();
  EXPECT_EQ(plan_door_path(in).error.field, "start.x");
}

TEST(DoorPath, SamplingAtOneMillisecond) {
  const DoorPathResult r = plan_door_path(input(15.0));
  ASSERT_TRUE(r.ok());
  const DoorPath& p = r.path;
  const auto samples = p.sample(1e-3);
  ASSERT_GE(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples.front().t, 0.0);
  EXPECT_DOUBLE_EQ(samples.back().t, p.times.t_total);
  EXPECT_NEAR(samples.back().x, 400.0, 1e-9);
  EXPECT_NEAR(samples.back().y, 200.0, 1e-9);
  EXPECT_NEAR(samples.back().z, 30.0, 1e-9);
  EXPECT_NEAR(samples.back().speed, 0.0, 1e-6);
  // The path speed never exceeds F; position steps match speed * T_s; rest at P5 and P8.
  double max_speed = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    max_speed = std::max(max_speed, samples[i].speed);
    const double ds = samples[i].s - samples[i - 1].s;
    EXPECT_GE(ds, -1e-12);
    EXPECT_LE(ds, 450.0 * (samples[i].t - samples[i - 1].t) + 1e-9);
  }
  EXPECT_LE(max_speed, 450.0 + 1e-9);
  EXPECT_NEAR(p.at(p.times.t_up).speed, 0.0, 1e-6);
  EXPECT_NEAR(p.at(p.times.t_up).z, p.p5.z, 1e-9);
  EXPECT_NEAR(p.at(p.times.t_up + p.times.t_level).x, p.p8.x, 1e-9);
  EXPECT_TRUE(p.sample(0.0).empty());
  EXPECT_TRUE(p.sample(std::nan("")).empty());
}

TEST(DoorPath, VerticalMoveOnly) {
  DoorPathInput in = input();
  in.target_x = in.start.x;
  in.target_y = in.start.y;
  const DoorPathResult r = plan_door_path(in);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_DOUBLE_EQ(r.path.times.t_level, 0.0);
  EXPECT_NEAR(r.path.at(r.path.times.t_total).z, 30.0, 1e-9);
}

}  // namespace
}  // namespace pickline::path
