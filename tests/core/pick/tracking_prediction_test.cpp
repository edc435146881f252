// The tracking pick in prediction (pickline/pick/tracking_prediction.hpp). Independent expectations:
// the workpiece's own motion x_d + v_c t (follow), the pick area's stretch by hand (circle and
// window), the rise and follow durations from the core rest-to-rest S-curve, a brute-force scan of
// the meet time over path::plan_intercept with the area rule written out here, the limits at 1 ms
// samples and around every junction, and the joints from inverse kinematics with finite
// differences computed in the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/pick/tracking_prediction.hpp"
#include "property_env.hpp"

namespace pickline::pick {
namespace {

TrackingPickInput base_input() {
  TrackingPickInput in;
  PredictionInput& p = in.problem;
  p.effector = {-150.0, 200.0};
  p.workpiece = {-650.0, 400.0};
  p.conveyor_velocity = 100.0;
  p.up_height = 80.0;
  p.down_height = 80.0;
  p.limits.level = {450.0, 1000.0, 15000.0};
  p.area = PickArea{{0.0, 0.0}, 150.0, 600.0, -350.0, 350.0};
  in.effector_z = 0.0;
  in.lift_height = 80.0;
  in.grip_time = 0.05;
  return in;
}

// The stretch of y = 400 by hand: the circle r = 600 gives |x| <= sqrt(600^2 - 400^2) = 447.2, so
// the window [-350, 350] is the stretch.
constexpr double kEntry = -350.0, kExit = 350.0;

double follow_duration(const TrackingPickInput& in) {
  const motion::MotionLimits z = in.problem.limits.vertical_limits();
  return motion::rest_to_rest_duration(in.problem.down_height, z) + in.grip_time +
         motion::rest_to_rest_duration(in.lift_height, z);
}

TEST(TrackingPrediction, FollowMovesWithTheWorkpiece) {
  const TrackingPickInput in = base_input();
  const TrackingPickPlan plan = plan_tracking_pick(in);
  ASSERT_TRUE(plan.planned()) << to_string(plan.status) << " " << plan.error.message;
  const double v_c = in.problem.conveyor_velocity;
  const Point2 d = in.problem.workpiece;
  EXPECT_NEAR(plan.leave_start - plan.meet_time, follow_duration(in), 1e-12);
  int n = 0;
  for (double t = plan.meet_time; t <= plan.leave_start; t += 1e-3, ++n) {
    const path::TrackingSample s = plan.at(t);
    EXPECT_NEAR(s.x, d.x + v_c * t, 1e-9) << t;
    EXPECT_NEAR(s.y, d.y, 1e-9) << t;
    EXPECT_NEAR(s.vx - v_c, 0.0, 1e-9) << t;  // relative tool-piece velocity
    EXPECT_NEAR(s.vy, 0.0, 1e-9) << t;
  }
  EXPECT_GT(n, 300);
  // The grip: at the belt surface (E at z 0 = the surface here), at rest vertically, on the piece.
  for (double t = plan.grip_start; t <= plan.grip_end; t += 1e-3) {
    const path::TrackingSample s = plan.at(t);
    EXPECT_NEAR(s.z, 0.0, 1e-9);
    EXPECT_NEAR(s.vz, 0.0, 1e-12);
  }
  EXPECT_NEAR(plan.grip_point.x, d.x + v_c * plan.grip_start, 1e-9);
  EXPECT_NEAR(plan.approach_z, 80.0, 1e-12);
  EXPECT_NEAR(plan.lift_z, 80.0, 1e-12);
}

TEST(TrackingPrediction, JoinsAreContinuousAndLimitsHold) {
  for (bool hold_norm : {true, false}) {
    TrackingPickInput in = base_input();
    in.hold_norm = hold_norm;
    in.problem.limits.vertical = motion::MotionLimits{300.0, 800.0, 10000.0};
    in.leave_target = Point2{150.0, 200.0};
    const TrackingPickPlan plan = plan_tracking_pick(in);
    ASSERT_TRUE(plan.planned()) << plan.error.message;
    // Each junction: the left piece's end state equals the right piece's start state.
    const motion::ProfileState rise_end = plan.rise.at(plan.rise.duration);
    const path::TrackingSample i0 = plan.intercept.at(0.0), i1 = plan.intercept.at(plan.intercept.duration);
    const path::TrackingSample f0 = plan.follow.at(0.0), f1 = plan.follow.at(plan.follow.duration);
    const path::TrackingSample l0 = plan.leave.at(0.0), l1 = plan.leave.at(plan.leave.duration);
    EXPECT_NEAR(rise_end.s, in.problem.up_height, 1e-9);
    EXPECT_NEAR(rise_end.v, 0.0, 1e-9);
    EXPECT_NEAR(rise_end.a, 0.0, 1e-9);
    EXPECT_NEAR(i0.z, plan.approach_z, 1e-12);
    EXPECT_NEAR(std::hypot(i0.vx, i0.vy), 0.0, 1e-12);
    auto same = [](const path::TrackingSample& a, const path::TrackingSample& b, const char* where) {
      const double r = 1e-9;
      EXPECT_NEAR(a.x, b.x, r * std::max(1.0, std::abs(a.x))) << where;
      EXPECT_NEAR(a.y, b.y, r * std::max(1.0, std::abs(a.y))) << where;
      EXPECT_NEAR(a.z, b.z, r * std::max(1.0, std::abs(a.z))) << where;
      EXPECT_NEAR(a.vx, b.vx, 1e-7) << where;
      EXPECT_NEAR(a.vy, b.vy, 1e-7) << where;
      EXPECT_NEAR(a.vz, b.vz, 1e-7) << where;
      EXPECT_NEAR(a.ax, b.ax, 1e-6) << where;
      EXPECT_NEAR(a.ay, b.ay, 1e-6) << where;
      EXPECT_NEAR(a.az, b.az, 1e-6) << where;
    };
    same(i1, f0, "meet");
    same(f1, l0, "leave start");
    EXPECT_NEAR(l1.x, 150.0, 1e-9);
    EXPECT_NEAR(l1.y, 200.0, 1e-9);
    EXPECT_NEAR(std::hypot(l1.vx, l1.vy), 0.0, 1e-9);
    // Limits at 1 ms samples and +-1e-9 s around each junction.
    const double r = 1 + 1e-9;
    const double s = hold_norm ? 1.0 / std::sqrt(2.0) : 1.0;
    const motion::MotionLimits lv = in.problem.limits.level, vz = *in.problem.limits.vertical;
    std::vector<double> times;
    for (double t = 0.0; t <= plan.duration; t += 1e-3) times.push_back(t);
    for (double tj : {plan.rise.duration, plan.meet_time, plan.leave_start, plan.duration})
      for (double dt : {-1e-9, 0.0, 1e-9}) times.push_back(std::clamp(tj + dt, 0.0, plan.duration));
    for (double t : times) {
      const path::TrackingSample p = plan.at(t);
      ASSERT_LE(std::abs(p.vx), lv.max_velocity * s * r) << t;
      ASSERT_LE(std::abs(p.vy), lv.max_velocity * s * r) << t;
      ASSERT_LE(std::abs(p.ax), lv.max_acceleration * s * r) << t;
      ASSERT_LE(std::abs(p.ay), lv.max_acceleration * s * r) << t;
      ASSERT_LE(std::abs(p.jx), lv.max_jerk * s * r) << t;
      ASSERT_LE(std::abs(p.jy), lv.max_jerk * s * r) << t;
      if (hold_norm) {
        ASSERT_LE(std::hypot(p.vx, p.vy), lv.max_velocity * r) << t;
        ASSERT_LE(std::hypot(p.ax, p.ay), lv.max_acceleration * r) << t;
      }
      ASSERT_LE(std::abs(p.vz), vz.max_velocity * r) << t;
      ASSERT_LE(std::abs(p.az), vz.max_acceleration * r) << t;
      ASSERT_LE(std::abs(p.jz), vz.max_jerk * r) << t;
      // Clearance: horizontal motion only at the approach or the lift height.
      if (std::hypot(p.vx, p.vy) > 1e-6 && t < plan.meet_time) {
        ASSERT_NEAR(p.z, plan.approach_z, 1e-9) << t;
      }
      if (t > plan.leave_start) {
        ASSERT_NEAR(p.z, plan.lift_z, 1e-9) << t;
      }
    }
  }
}

// Brute force: the first meet time on a 0.5 ms grid at which the intercept can arrive (plan_intercept
// with that meeting time) and the whole follow lies in [kEntry, kExit].
double brute_force_meet(const TrackingPickInput& in) {
  const PredictionInput& p = in.problem;
  const double t_up = motion::rest_to_rest_duration(p.up_height, p.limits.vertical_limits());
  const double t_f = follow_duration(in);
  for (double T = t_up; T < 30.0; T += 5e-4) {
    const double x_m = p.workpiece.x + p.conveyor_velocity * T;
    if (x_m < kEntry) continue;
    if (x_m + p.conveyor_velocity * t_f > kExit) return -1.0;
    path::InterceptInput ii;
    ii.start = {p.effector.x, p.effector.y, in.effector_z + p.up_height};
    ii.meeting = {x_m, p.workpiece.y, ii.start.z};
    ii.belt_velocity = p.conveyor_velocity;
    ii.meeting_time = T - t_up;
    ii.limits = tracking_limits(p, in.hold_norm);
    if (path::plan_intercept(ii).ok()) return T;
  }
  return -1.0;
}

TEST(TrackingPrediction, EarliestMeetAgainstBruteForce) {
  std::mt19937_64 rng(testing::property_seed());
  std::uniform_real_distribution<double> ex(-300.0, 300.0), ey(150.0, 250.0), dx(-1200.0, 250.0),
      vc(40.0, 250.0), lim(0.0, 1.0);
  const std::size_t cases = testing::property_cases(30);
  int planned = 0, entry = 0, late = 0;
  for (std::size_t k = 0; k < cases; ++k) {
    TrackingPickInput in = base_input();
    in.problem.effector = {ex(rng), ey(rng)};
    in.problem.workpiece = {dx(rng), 400.0};
    in.problem.conveyor_velocity = vc(rng);
    const double u = lim(rng);
    in.problem.limits.level = {450.0 + 200.0 * u, 1000.0 + 1000.0 * u, 15000.0 + 20000.0 * u};
    const double expected = brute_force_meet(in);
    const TrackingPickPlan plan = plan_tracking_pick(in);
    if (expected < 0.0) {
      EXPECT_FALSE(plan.planned()) << k << " meet " << plan.meet_time;
      ++late;
      continue;
    }
    ASSERT_TRUE(plan.planned()) << k << " " << to_string(plan.status) << " expected " << expected;
    ++planned;
    // The grid's first feasible point is at most one grid step after the true earliest time.
    EXPECT_LE(plan.meet_time, expected + 1e-9) << k;
    EXPECT_GE(plan.meet_time, expected - 5e-4 - 1e-9) << k;
    EXPECT_GE(plan.meeting.x, kEntry - 1e-9) << k;
    EXPECT_LE(plan.meeting.x + in.problem.conveyor_velocity * follow_duration(in), kExit + 1e-9) << k;
    entry += plan.at_entry ? 1 : 0;
  }
  EXPECT_GT(planned, 0);
  // Coverage of both kinds of case needs the default count (the sanitizer run scales it to 5 %).
  if (cases >= 30) {
    EXPECT_GT(entry, 0) << "no case met the workpiece at the area entry";
    EXPECT_GT(late, 0) << "no case was too late";
  }
}

TEST(TrackingPrediction, WaitsForTheWorkpieceAtTheAreaEntry) {
  TrackingPickInput in = base_input();
  in.problem.effector = {-300.0, 250.0};
  in.problem.workpiece = {-1200.0, 400.0};
  const TrackingPickPlan plan = plan_tracking_pick(in);
  ASSERT_TRUE(plan.planned());
  EXPECT_TRUE(plan.at_entry);
  EXPECT_NEAR(plan.meeting.x, kEntry, 1e-9);
  EXPECT_NEAR(plan.meet_time, (kEntry + 1200.0) / 100.0, 1e-9);
  EXPECT_GT(plan.meet_time, plan.earliest_meet);
}

TEST(TrackingPrediction, StatusesOutsideTheArea) {
  TrackingPickInput in = base_input();
  in.problem.workpiece = {-650.0, 700.0};  // the line y = 700 misses the circle r = 600
  EXPECT_EQ(plan_tracking_pick(in).status, TrackingPickStatus::NoIntersection);
  // The last meeting that leaves room for the whole follow is at x = kExit - v_c T_follow.
  const double x_last = kExit - in.problem.conveyor_velocity * follow_duration(in);
  in.problem.workpiece = {x_last + 5.0, 400.0};
  EXPECT_EQ(plan_tracking_pick(in).status, TrackingPickStatus::AlreadyPassed);
  // Just upstream of it: a meeting would have to happen within 0.05 s, the rise alone takes longer.
  ASSERT_GT(motion::rest_to_rest_duration(80.0, in.problem.limits.level), 0.05);
  in.problem.workpiece = {x_last - 5.0, 400.0};
  EXPECT_EQ(plan_tracking_pick(in).status, TrackingPickStatus::TooLate);
}

// Joints along the plan by inverse kinematics (elbow of the start), velocities and accelerations by
// central differences on the 1 ms grid.
void expect_within_joint_limits(const kinematics::ScaraParameters& robot, const TrackingPickPlan& plan,
                                const kinematics::JointVector& q0) {
  const double h = 1e-3;
  const kinematics::Elbow elbow = q0[1] >= 0.0 ? kinematics::Elbow::Positive : kinematics::Elbow::Negative;
  std::vector<kinematics::JointVector> q;
  kinematics::JointVector hint = q0;
  for (double t = 0.0; t <= plan.duration; t += h) {
    const path::TrackingSample s = plan.at(t);
    const kinematics::IkResult ik = kinematics::inverse_with_elbow(robot, {s.x, s.y, s.z, 0.0}, elbow, hint);
    ASSERT_EQ(ik.status, kinematics::IkStatus::Ok) << t;
    q.push_back(ik.q);
    hint = ik.q;
  }
  for (std::size_t i = 1; i + 1 < q.size(); ++i)
    for (int j = 0; j < 3; ++j) {
      const double v = (q[i + 1][j] - q[i - 1][j]) / (2 * h);
      const double a = (q[i + 1][j] - 2 * q[i][j] + q[i - 1][j]) / (h * h);
      ASSERT_LE(std::abs(v), robot.joint_max_velocity[j] * (1 + 1e-6)) << "joint " << j << " sample " << i;
      ASSERT_LE(std::abs(a), robot.joint_max_acceleration[j] * (1 + 1e-6)) << "joint " << j << " sample " << i;
    }
}

TEST(TrackingPrediction, JointCheckHoldsTheRobotsLimits) {
  const cell::Cell c = cell::default_cell();
  TrackingPickInput in = base_input();
  kinematics::ScaraParameters robot = c.robot;
  const auto ik0 = kinematics::inverse(robot, {in.problem.effector.x, in.problem.effector.y, 0.0, 0.0},
                                       kinematics::ElbowRule::Nearest, kinematics::JointVector::Zero());
  ASSERT_EQ(ik0.status, kinematics::IkStatus::Ok);
  in.robot = robot;
  in.start_joints = ik0.q;
  const TrackingPickPlan free_plan = plan_tracking_pick(base_input());
  const TrackingPickPlan plan = plan_tracking_pick(in);
  ASSERT_TRUE(plan.planned()) << to_string(plan.status);
  EXPECT_TRUE(plan.joints.feasible());
  EXPECT_GE(plan.meet_time, free_plan.meet_time - 1e-12);
  expect_within_joint_limits(robot, plan, ik0.q);

  // q1 limited to 80 % of the plan's own peak: that meeting breaks it, the plan found later holds
  // it (or none exists). The workpiece at the entry, so that the first meeting is the limits' earliest.
  in.problem.workpiece = {-350.0, 400.0};
  const TrackingPickPlan fast = plan_tracking_pick(in);
  ASSERT_TRUE(fast.planned());
  ASSERT_FALSE(fast.at_entry);
  ASSERT_GT(fast.joints.peak_velocity[0], 0.1);
  expect_within_joint_limits(robot, fast, ik0.q);
  robot.joint_max_velocity[0] = 0.8 * fast.joints.peak_velocity[0];
  in.robot = robot;
  const TrackingPickPlan slow = plan_tracking_pick(in);
  if (slow.planned()) {
    EXPECT_GT(slow.meet_time, fast.meet_time);
    EXPECT_GT(slow.candidates, 1);
    expect_within_joint_limits(robot, slow, ik0.q);
  } else {
    EXPECT_EQ(slow.status, TrackingPickStatus::JointLimit);
  }
  // A q1 too slow for any intercept in the window: every meeting in time breaks it.
  robot = c.robot;
  robot.joint_max_velocity[0] = 0.05;
  in.robot = robot;
  EXPECT_EQ(plan_tracking_pick(in).status, TrackingPickStatus::JointLimit);
}

TEST(TrackingPrediction, RejectsBadInput) {
  auto field = [](TrackingPickInput in) { return plan_tracking_pick(in).error.field; };
  TrackingPickInput in = base_input();
  in.grip_time = -1.0;
  EXPECT_EQ(field(in), "grip_time");
  in = base_input();
  in.lift_height = std::nan("");
  EXPECT_EQ(field(in), "lift_height");
  in = base_input();
  in.problem.effector.x = std::nan("");
  EXPECT_EQ(field(in), "problem.effector.x");
  in = base_input();
  in.sample_period = 0.0;
  EXPECT_EQ(field(in), "sample_period");
  in = base_input();
  in.problem.conveyor_velocity = 400.0;  // < F = 450 but > F / sqrt(2) = 318
  const TrackingPickPlan p = plan_tracking_pick(in);
  EXPECT_EQ(p.status, TrackingPickStatus::InvalidInput);
  EXPECT_EQ(p.error.field, "problem.conveyor_velocity");
  EXPECT_NE(p.error.message.find("318.19"), std::string::npos) << p.error.message;
  in.hold_norm = false;
  EXPECT_TRUE(plan_tracking_pick(in).error.ok());
  in = base_input();
  in.leave_target = Point2{1e7, 0.0};
  EXPECT_EQ(field(in), "leave_target.x");
}

}  // namespace
}  // namespace pickline::pick
