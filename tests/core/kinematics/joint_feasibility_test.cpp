// Joint-space feasibility of sampled trajectories: constructed violations of every kind, the
// reported time/joint/value/limit, and the slow-down rule.
#include "property_env.hpp"
#include "pickline/kinematics/joint_feasibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

namespace pk = pickline::kinematics;
namespace pm = pickline::motion;

namespace {

// Seed and count from PICKLINE_SEED / PICKLINE_CASES (tests/support/property_env.hpp).
std::uint64_t test_seed() { return pickline::testing::property_seed(77); }
int test_cases(int fallback) {
  return std::max(1, static_cast<int>(pickline::testing::property_cases(static_cast<std::size_t>(fallback))));
}

pk::ScaraParameters arm() {
  pk::ScaraParameters r;
  r.base = {0.0, 0.0, 0.0, 0.0};
  r.link_lengths = {325.0, 275.0};
  r.joint_limits = {pk::JointRange{-2.5, 2.5}, pk::JointRange{-2.6, 2.6}, pk::JointRange{-200.0, 0.0},
                    pk::JointRange{-6.3, 6.3}};
  r.joint_max_velocity = {3.0, 5.0, 1000.0, 20.0};
  r.joint_max_acceleration = {20.0, 40.0, 10000.0, 100.0};
  return r;
}

// Tool on a circle of radius `radius` around the base, at angle theta(t), z = -50, rotation 0.
// With the arm at fixed q2, q1 = theta - const, so q1's rates equal theta's rates exactly.
template <typename Theta>
pk::SampledTrajectory circle(double radius, double duration, double dt, Theta theta) {
  pk::SampledTrajectory out;
  const int n = static_cast<int>(std::floor(duration / dt + 1e-9));
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    const double a = theta(t);
    out.push_back({t, radius * std::cos(a), radius * std::sin(a), -50.0, 0.0});
  }
  return out;
}

}  // namespace

TEST(JointFeasibility, SlowCircleIsFeasible) {
  const auto traj = circle(450.0, 1.0, 1e-3, [](double t) { return 0.5 * t; });
  const auto rep = pk::check_joint_feasibility(arm(), traj);
  ASSERT_EQ(rep.status, pk::FeasibilityStatus::Feasible);
  EXPECT_NEAR(rep.peak_velocity[0], 0.5, 1e-6);
  EXPECT_NEAR(rep.peak_velocity[1], 0.0, 1e-9);
  EXPECT_NEAR(rep.peak_acceleration[0], 0.0, 1e-3);
  EXPECT_EQ(rep.samples, traj.size());
}

TEST(JointFeasibility, VelocityViolationOnJoint1) {
  // omega = 4 rad/s > 3 rad/s: q1's velocity limit, from the second sample on.
  const auto traj = circle(450.0, 0.5, 1e-3, [](double t) { return 4.0 * t; });
  const auto rep = pk::check_joint_feasibility(arm(), traj);
  ASSERT_EQ(rep.status, pk::FeasibilityStatus::Violation);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.violation->kind, pk::ViolationKind::Velocity);
  EXPECT_EQ(rep.violation->joint, 0);
  EXPECT_NEAR(rep.violation->value, 4.0, 1e-6);
  EXPECT_DOUBLE_EQ(rep.violation->limit, 3.0);
  EXPECT_NEAR(rep.violation->time, 0.0, 1e-12);
}

TEST(JointFeasibility, AccelerationViolationReportsTime) {
  // theta = 0.5 alpha (t - 0.2)^2 for t > 0.2 with alpha = 25 > 20 rad/s^2: the first
  // acceleration violation is at the kink t = 0.2 (+- one sample); velocity stays < 3 until
  // t = 0.2 + 3/25 = 0.32 s.
  const auto traj =
      circle(450.0, 0.3, 1e-3, [](double t) { return t < 0.2 ? 0.0 : 12.5 * (t - 0.2) * (t - 0.2); });
  const auto rep = pk::check_joint_feasibility(arm(), traj);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.violation->kind, pk::ViolationKind::Acceleration);
  EXPECT_EQ(rep.violation->joint, 0);
  EXPECT_NEAR(rep.violation->time, 0.2, 1.5e-3);
  EXPECT_DOUBLE_EQ(rep.violation->limit, 20.0);
  EXPECT_GT(std::abs(rep.violation->value), 20.0);
  EXPECT_NEAR(rep.peak_acceleration[0], 25.0, 1e-4);
}

TEST(JointFeasibility, PositionViolationAtTheFirstCrossing) {
  // q1 = theta - c with c = atan2(a2 sin q2, a1 + a2 cos q2) for the positive elbow at r = 450.
  const double a1 = 325.0, a2 = 275.0, rad = 450.0;
  const double q2 = std::acos((rad * rad - a1 * a1 - a2 * a2) / (2 * a1 * a2));
  const double c = std::atan2(a2 * std::sin(q2), a1 + a2 * std::cos(q2));
  // theta rises at 1 rad/s from 1.9: q1 passes 2.5 at t = (2.5 + c - 1.9).
  const auto traj = circle(rad, 1.5, 1e-3, [](double t) { return 1.9 + t; });
  pk::FeasibilityOptions opt;
  opt.elbow_rule = pk::ElbowRule::PreferPositive;
  const auto rep = pk::check_joint_feasibility(arm(), traj, opt);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.elbow, pk::Elbow::Positive);
  EXPECT_EQ(rep.violation->kind, pk::ViolationKind::Position);
  EXPECT_EQ(rep.violation->joint, 0);
  EXPECT_DOUBLE_EQ(rep.violation->limit, 2.5);
  EXPECT_NEAR(rep.violation->time, 2.5 + c - 1.9, 1.001e-3);
  EXPECT_GT(rep.violation->value, 2.5);
  EXPECT_LT(rep.violation->value, 2.5 + 1.01e-3);
}

TEST(JointFeasibility, ZStrokeAndZVelocity) {
  pk::SampledTrajectory traj;
  for (int i = 0; i <= 100; ++i) traj.push_back({i * 1e-3, 400.0, 100.0, -150.0 - 1500.0 * i * 1e-3, 0.0});
  auto rep = pk::check_joint_feasibility(arm(), traj);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.violation->kind, pk::ViolationKind::Velocity);  // 1500 mm/s > 1000 mm/s, first
  EXPECT_EQ(rep.violation->joint, 2);
  EXPECT_NEAR(rep.violation->value, -1500.0, 1e-6);
  // Slower: the stroke end (-200 mm) is crossed at t = 50/500 s... at 500 mm/s, t = 0.1 s.
  traj.clear();
  for (int i = 0; i <= 150; ++i) traj.push_back({i * 1e-3, 400.0, 100.0, -150.0 - 500.0 * i * 1e-3, 0.0});
  rep = pk::check_joint_feasibility(arm(), traj);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.violation->kind, pk::ViolationKind::Position);
  EXPECT_EQ(rep.violation->joint, 2);
  EXPECT_DOUBLE_EQ(rep.violation->limit, -200.0);
  EXPECT_NEAR(rep.violation->time, 0.101, 1e-9);
}

TEST(JointFeasibility, LeavingTheReachIsUnreachable) {
  pk::SampledTrajectory traj;
  for (int i = 0; i <= 200; ++i) traj.push_back({i * 1e-3, 500.0 + i, 0.0, -50.0, 0.0});
  // Crossing the outer circle passes the stretched singularity, where q2's rates grow without
  // bound: raise the rate limits so that the reach itself is what fails.
  auto r = arm();
  r.joint_max_velocity = {1e6, 1e6, 1e6, 1e6};
  r.joint_max_acceleration = {1e9, 1e9, 1e9, 1e9};
  const auto rep = pk::check_joint_feasibility(r, traj);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.violation->kind, pk::ViolationKind::Unreachable);
  EXPECT_EQ(rep.violation->joint, -1);
  EXPECT_NEAR(rep.violation->time, 0.101, 1e-9);  // x = 601 > 600
}

TEST(JointFeasibility, BadInputIsReportedNotThrown) {
  EXPECT_EQ(pk::check_joint_feasibility(arm(), {}).status, pk::FeasibilityStatus::InvalidInput);
  pk::SampledTrajectory t{{0.0, 400.0, 0.0, -50.0, 0.0}, {0.0, 400.0, 0.0, -50.0, 0.0}};
  auto rep = pk::check_joint_feasibility(arm(), t);
  EXPECT_EQ(rep.status, pk::FeasibilityStatus::InvalidInput);
  EXPECT_EQ(rep.error.field, "trajectory[1].t");
  t[1] = {0.001, NAN, 0.0, -50.0, 0.0};
  EXPECT_EQ(pk::check_joint_feasibility(arm(), t).error.field, "trajectory[1]");
  auto bad = arm();
  bad.link_lengths[0] = 0.0;
  EXPECT_EQ(pk::check_joint_feasibility(bad, {{0.0, 400.0, 0.0, -50.0, 0.0}}).error.field,
            "robot.link_lengths[0]");
}

TEST(JointFeasibility, StartJointsKeepTheElbow) {
  const auto traj = circle(450.0, 0.2, 1e-3, [](double t) { return 0.1 + t; });
  const auto all = pk::inverse_all(arm(), pk::Pose{traj[0].x, traj[0].y, traj[0].z, 0.0});
  pk::FeasibilityOptions opt;
  opt.start_joints = all.q[1];
  const auto rep = pk::check_joint_feasibility(arm(), traj, opt);
  EXPECT_TRUE(rep.feasible());
  EXPECT_EQ(rep.elbow, pk::Elbow::Negative);
}

TEST(JointFeasibility, ExactEndPointDoesNotFakeAPeak) {
  // A trajectory with a last sample 1e-9 s after the previous one (the S-curve sampler appends
  // the exact end point).
  auto traj = circle(450.0, 0.5, 1e-3, [](double t) { return 0.5 * t; });
  const auto last = traj.back();
  traj.push_back({last.t + 1e-9, 450.0 * std::cos(0.5 * (last.t + 1e-9)),
                  450.0 * std::sin(0.5 * (last.t + 1e-9)), -50.0, 0.0});
  const auto rep = pk::check_joint_feasibility(arm(), traj);
  EXPECT_TRUE(rep.feasible());
  EXPECT_NEAR(rep.peak_velocity[0], 0.5, 1e-6);
}

namespace {
// A rest-to-rest S-curve along an arc of the circle r = 450 through `angle` rad, sampled at 1 ms.
pk::TrajectoryBuilder arc_builder(double angle) {
  return [angle](const pm::MotionLimits& limits) {
    pm::ScurveInput in;
    in.distance = 450.0 * angle;
    in.limits = limits;
    const auto plan = pm::plan_scurve(in);
    pk::SampledTrajectory out;
    if (!plan.ok()) return out;
    for (const auto& s : plan.profile.sample(1e-3)) {
      const double a = s.s / 450.0;
      out.push_back({s.t, 450.0 * std::cos(a), 450.0 * std::sin(a), -50.0, 0.0});
    }
    return out;
  };
}
}  // namespace

TEST(SlowDown, ScalesUntilTheLimitsHold) {
  // F = 2000 mm/s on r = 450 mm: q1' up to 4.44 rad/s > 3 rad/s.
  const pm::MotionLimits fast{2000.0, 20000.0, 400000.0};
  const auto build = arc_builder(2.0);
  const auto first = pk::check_joint_feasibility(arm(), build(fast));
  ASSERT_TRUE(first.violation);
  const double expected = pk::required_time_scale(arm(), first);
  EXPECT_LT(expected, 1.0);
  EXPECT_GT(expected, 0.0);
  const auto res = pk::slow_down_until_feasible(arm(), build, fast);
  ASSERT_TRUE(res.feasible);
  EXPECT_LE(res.scale, expected + 1e-12);
  EXPECT_GT(res.scale, 0.9 * expected);
  EXPECT_NEAR(res.limits.max_velocity, 2000.0 * res.scale, 1e-9);
  EXPECT_NEAR(res.limits.max_acceleration, 20000.0 * res.scale * res.scale, 1e-6);
  EXPECT_NEAR(res.limits.max_jerk, 400000.0 * std::pow(res.scale, 3), 1e-3);
  EXPECT_LE(res.report.peak_velocity[0], 3.0 * (1 + 1e-6));
  EXPECT_LE(res.report.peak_acceleration[0], 20.0 * (1 + 1e-6));
}

TEST(SlowDown, PositionViolationCannotBeFixed) {
  const auto build = [](const pm::MotionLimits&) {
    pk::SampledTrajectory t;
    for (int i = 0; i <= 150; ++i) t.push_back({i * 1e-3, 400.0, 100.0, -150.0 - 500.0 * i * 1e-3, 0.0});
    return t;
  };
  const auto res = pk::slow_down_until_feasible(arm(), build, pm::MotionLimits{});
  EXPECT_FALSE(res.feasible);
  ASSERT_TRUE(res.report.violation);
  EXPECT_EQ(res.report.violation->kind, pk::ViolationKind::Position);
  EXPECT_EQ(res.iterations, 1);
}

// Property: time scaling scales the joint peaks by s and s^2 (the slow-down rule's premise).
TEST(SlowDownProperty, PeaksScaleWithTime) {
  std::mt19937_64 rng(test_seed());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = std::min(test_cases(40), 2000);
  for (int i = 0; i < n; ++i) {
    const double angle = 0.3 + 1.5 * u(rng);
    const pm::MotionLimits lim{300.0 + 1000.0 * u(rng), 1000.0 + 5000.0 * u(rng), 10000.0 + 50000.0 * u(rng)};
    const double s = 0.3 + 0.6 * u(rng);
    const auto b = arc_builder(angle);
    const auto r1 = pk::check_joint_feasibility(arm(), b(lim));
    const auto r2 = pk::check_joint_feasibility(arm(), b(pk::scale_limits(lim, s)));
    ASSERT_NE(r1.status, pk::FeasibilityStatus::InvalidInput);
    ASSERT_NEAR(r2.peak_velocity[0], s * r1.peak_velocity[0], 2e-3 * r1.peak_velocity[0]) << i;
    ASSERT_NEAR(r2.peak_acceleration[0], s * s * r1.peak_acceleration[0], 3e-2 * r1.peak_acceleration[0])
        << i;
  }
}

TEST(JointFeasibility, JointRotationModeReadsQ4) {
  // Same circle; the rotation field is q4 itself, rising at 30 rad/s > 20 rad/s.
  auto traj = circle(450.0, 0.2, 1e-3, [](double t) { return 0.3 * t; });
  for (auto& s : traj) s.rotation = 30.0 * s.t;
  pk::FeasibilityOptions opt;
  opt.rotation_mode = pk::RotationMode::Joint;
  auto rep = pk::check_joint_feasibility(arm(), traj, opt);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.violation->kind, pk::ViolationKind::Velocity);
  EXPECT_EQ(rep.violation->joint, 3);
  EXPECT_NEAR(rep.violation->value, 30.0, 1e-9);
  // In tool mode the same numbers are the tool's rotation: q4 = phi - q1 - q2 turns at 29.7 rad/s.
  rep = pk::check_joint_feasibility(arm(), traj);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.violation->joint, 3);
  EXPECT_NEAR(rep.violation->value, 29.7, 1e-6);
  // q4 = 7 rad is outside [-6.3, 6.3]: a position violation in joint mode, no turn is applied.
  for (auto& s : traj) s.rotation = 7.0;
  rep = pk::check_joint_feasibility(arm(), traj, opt);
  ASSERT_TRUE(rep.violation);
  EXPECT_EQ(rep.violation->kind, pk::ViolationKind::Position);
  EXPECT_EQ(rep.violation->joint, 3);
  EXPECT_DOUBLE_EQ(rep.violation->limit, 6.3);
}

// Property: the check's joint peaks equal finite differences of independent per-sample IK
// (inverse_with_elbow) on random smooth moves (the check computes angles incrementally).
TEST(JointFeasibilityProperty, PeaksMatchIndependentInverseKinematics) {
  std::mt19937_64 rng(test_seed() + 5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = std::min(test_cases(200), 5000);
  auto r = arm();
  r.joint_max_velocity = {1e6, 1e6, 1e6, 1e6};
  r.joint_max_acceleration = {1e9, 1e9, 1e9, 1e9};
  r.joint_limits[0] = {-10.0, 10.0};
  int checked = 0;
  for (int c = 0; c < n; ++c) {
    // A cubic-eased line between two random points of the annulus, 1 ms samples.
    auto point = [&] {
      const double rad = 200.0 + 380.0 * u(rng), ang = -3.0 + 6.0 * u(rng);
      return std::pair{rad * std::cos(ang), rad * std::sin(ang)};
    };
    const auto [x0, y0] = point();
    const auto [x1, y1] = point();
    const double duration = 0.3 + 1.5 * u(rng);
    pk::SampledTrajectory traj;
    const int m = static_cast<int>(duration / 1e-3);
    for (int i = 0; i <= m; ++i) {
      const double s = static_cast<double>(i) / m, e = s * s * (3 - 2 * s);
      traj.push_back({i * 1e-3, x0 + (x1 - x0) * e, y0 + (y1 - y0) * e, -50.0, 0.2 * e});
    }
    pk::FeasibilityOptions opt;
    opt.elbow_rule = u(rng) < 0.5 ? pk::ElbowRule::PreferPositive : pk::ElbowRule::PreferNegative;
    const auto rep = pk::check_joint_feasibility(r, traj, opt);
    if (rep.violation) continue;  // the line crosses the inner circle: unreachable
    ++checked;
    std::vector<pk::JointVector> q;
    pk::JointVector hint = pk::inverse(r, pk::Pose{traj[0].x, traj[0].y, traj[0].z, traj[0].rotation},
                                       opt.elbow_rule, pk::JointVector::Zero())
                               .q;
    for (const auto& s : traj) {
      const auto ik = pk::inverse_with_elbow(r, pk::Pose{s.x, s.y, s.z, s.rotation}, rep.elbow, hint);
      ASSERT_EQ(ik.status, pk::IkStatus::Ok);
      q.push_back(ik.q);
      hint = ik.q;
    }
    pk::JointVector vmax = pk::JointVector::Zero(), amax = pk::JointVector::Zero();
    for (std::size_t i = 1; i + 1 < q.size(); ++i)
      for (int j = 0; j < 4; ++j) {
        vmax[j] = std::max(vmax[j], std::abs((q[i + 1][j] - q[i - 1][j]) / 2e-3));
        amax[j] = std::max(amax[j], std::abs((q[i + 1][j] - 2 * q[i][j] + q[i - 1][j]) / 1e-6));
      }
    for (int j = 0; j < 4; ++j) {
      ASSERT_NEAR(rep.peak_velocity[j], vmax[j], 1e-7 * (1 + vmax[j])) << c << " joint " << j;
      ASSERT_NEAR(rep.peak_acceleration[j], amax[j], 1e-3 * (1 + amax[j])) << c << " joint " << j;
    }
  }
  EXPECT_GT(checked, n / 4);
}
