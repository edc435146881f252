// joint_trajectory(): the joints of every sample of a checked trajectory, against closed forms
// (a tool on a circle about the base: q1 = theta - const, q2 constant; a vertical move with
// z = z0 - c t^2: q3'' = -2c, q3' = -2ct) and against the check's own report (same peaks, same
// violation), with the exact end point appended as the door paths do.
#include "pickline/kinematics/joint_feasibility.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pk = pickline::kinematics;

namespace {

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

}  // namespace

TEST(JointTrajectory, CircleAboutTheBaseHasTheAngleRatesOnQ1AndAFixedElbow) {
  // theta(t) = 0.2 + 0.8 t + 0.5 t^2: q1' = 0.8 + t, q1'' = 1 (central differences are exact for
  // quadratics), q2 fixed by the radius: cos q2 = (R^2 - a1^2 - a2^2) / (2 a1 a2).
  const double R = 450.0, dt = 1e-3;
  pk::SampledTrajectory traj;
  for (int i = 0; i <= 600; ++i) {
    const double t = i * dt;
    const double th = 0.2 + 0.8 * t + 0.5 * t * t;
    traj.push_back({t, R * std::cos(th), R * std::sin(th), -50.0, 0.0});
  }
  traj.push_back({0.6 + 1e-5, R * std::cos(0.2 + 0.8 * 0.60001 + 0.5 * 0.60001 * 0.60001),
                  R * std::sin(0.2 + 0.8 * 0.60001 + 0.5 * 0.60001 * 0.60001), -50.0, 0.0});  // exact end
  const auto jt = pk::joint_trajectory(arm(), traj);
  ASSERT_EQ(jt.report.status, pk::FeasibilityStatus::Feasible);
  ASSERT_EQ(jt.samples.size(), traj.size());
  const double q2 = std::acos((R * R - 325.0 * 325.0 - 275.0 * 275.0) / (2.0 * 325.0 * 275.0));
  for (std::size_t i = 1; i + 2 < jt.samples.size(); ++i) {
    const auto& s = jt.samples[i];
    EXPECT_DOUBLE_EQ(s.t, traj[i].t);
    EXPECT_NEAR(std::abs(s.position[1]), q2, 1e-9);
    EXPECT_NEAR(s.velocity[0], 0.8 + s.t, 1e-6) << "t = " << s.t;
    EXPECT_NEAR(s.acceleration[0], 1.0, 1e-4) << "t = " << s.t;
    EXPECT_NEAR(s.velocity[1], 0.0, 1e-6);
    EXPECT_NEAR(s.position[2], -50.0, 1e-12);  // q3 = z - base.z
  }
  // q1 follows theta up to a constant offset (the elbow's share of the angle).
  const double offset = jt.samples[0].position[0] - 0.2;
  for (std::size_t i = 0; i < jt.samples.size(); i += 50) {
    const double t = jt.samples[i].t;
    EXPECT_NEAR(jt.samples[i].position[0], 0.2 + 0.8 * t + 0.5 * t * t + offset, 1e-9);
  }
  // The first sample has the first interval's velocity; the appended end point (closer than a
  // quarter of the spacing) repeats its predecessor's rates.
  EXPECT_NEAR(jt.samples.front().velocity[0], (traj[1].t > 0 ? 0.8 + 0.5 * dt : 0.0), 1e-6);
  EXPECT_EQ(jt.samples.back().velocity, jt.samples[jt.samples.size() - 2].velocity);
}

TEST(JointTrajectory, VerticalMoveHasTheClosedFormRatesOnQ3) {
  const double c = 2000.0, dt = 1e-3;  // z = -20 - c t^2 [mm]: q3' = -2 c t, q3'' = -2 c
  pk::SampledTrajectory traj;
  for (int i = 0; i <= 200; ++i) {
    const double t = i * dt;
    traj.push_back({t, 300.0, 200.0, -20.0 - c * t * t, 0.0});
  }
  const auto jt = pk::joint_trajectory(arm(), traj);
  ASSERT_EQ(jt.report.status, pk::FeasibilityStatus::Feasible);
  for (std::size_t i = 1; i + 1 < jt.samples.size(); ++i) {
    EXPECT_NEAR(jt.samples[i].velocity[2], -2.0 * c * jt.samples[i].t, 1e-6);
    EXPECT_NEAR(jt.samples[i].acceleration[2], -2.0 * c, 1e-3);
    EXPECT_NEAR(jt.samples[i].velocity[0], 0.0, 1e-9);
  }
  EXPECT_NEAR(jt.samples.back().position[2], -20.0 - c * 0.04, 1e-9);
}

TEST(JointTrajectory, PeaksAndViolationAreTheChecksOwn) {
  // A fast circle breaks q1's velocity limit (3 rad/s) at t = (3 - 0.5) / 10 = 0.25 s.
  const double R = 450.0, dt = 1e-3;
  pk::SampledTrajectory traj;
  for (int i = 0; i <= 400; ++i) {
    const double t = i * dt;
    const double th = 0.5 * t + 5.0 * t * t;  // theta' = 0.5 + 10 t
    traj.push_back({t, R * std::cos(th), R * std::sin(th), -50.0, 0.0});
  }
  const auto rep = pk::check_joint_feasibility(arm(), traj);
  const auto jt = pk::joint_trajectory(arm(), traj);
  ASSERT_EQ(rep.status, pk::FeasibilityStatus::Violation);
  ASSERT_EQ(jt.report.status, pk::FeasibilityStatus::Violation);
  ASSERT_TRUE(jt.report.violation.has_value());
  EXPECT_EQ(jt.report.violation->kind, pk::ViolationKind::Velocity);
  EXPECT_EQ(jt.report.violation->joint, 0);
  EXPECT_NEAR(jt.report.violation->time, 0.25, 1.5e-3);
  EXPECT_EQ(jt.report.violation->sample, rep.violation->sample);
  EXPECT_EQ(jt.report.peak_velocity, rep.peak_velocity);
  EXPECT_EQ(jt.report.peak_acceleration, rep.peak_acceleration);
  // The peaks over the kept joints are the report's, and the violation's value is a sample's.
  pk::JointVector peakV = pk::JointVector::Zero(), peakA = pk::JointVector::Zero();
  for (const auto& s : jt.samples) {
    peakV = peakV.cwiseMax(s.velocity.cwiseAbs());
    peakA = peakA.cwiseMax(s.acceleration.cwiseAbs());
  }
  EXPECT_EQ(peakV, jt.report.peak_velocity);
  EXPECT_EQ(peakA, jt.report.peak_acceleration);
  EXPECT_DOUBLE_EQ(jt.samples[jt.report.violation->sample].velocity[0], jt.report.violation->value);
}

TEST(JointTrajectory, StopsAtTheFirstUnreachableSample) {
  pk::SampledTrajectory traj;
  for (int i = 0; i <= 100; ++i) traj.push_back({i * 0.1, 300.0 + 5.0 * i, 0.0, -50.0, 0.0});  // 50 mm/s, leaves 600 mm
  const auto jt = pk::joint_trajectory(arm(), traj);
  ASSERT_EQ(jt.report.status, pk::FeasibilityStatus::Violation);
  EXPECT_EQ(jt.report.violation->kind, pk::ViolationKind::Unreachable);
  EXPECT_EQ(jt.samples.size(), jt.report.violation->sample);
  EXPECT_LT(jt.samples.back().position[0], 1.0);
}
