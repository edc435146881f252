// SCARA forward/inverse kinematics, workspace, Jacobian, singularity distance.
// Fixed hand-computed values plus seeded random properties (PICKLINE_SEED, PICKLINE_CASES).
#include "property_env.hpp"
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "pickline/kinematics/scara.hpp"

namespace pk = pickline::kinematics;

namespace {

// Seed and count from PICKLINE_SEED / PICKLINE_CASES (tests/support/property_env.hpp).
std::uint64_t test_seed() { return pickline::testing::property_seed(20240611); }
int test_cases(int fallback) {
  return std::max(1, static_cast<int>(pickline::testing::property_cases(static_cast<std::size_t>(fallback))));
}

// An arm at the origin with yaw 0 (the hand values below assume it).
pk::ScaraParameters plain_arm() {
  pk::ScaraParameters r;
  r.base = {0.0, 0.0, 0.0, 0.0};
  r.link_lengths = {325.0, 275.0};
  r.joint_limits = {pk::JointRange{-std::numbers::pi, std::numbers::pi}, pk::JointRange{-2.6, 2.6},
                    pk::JointRange{-200.0, 0.0},
                    pk::JointRange{-2.0 * std::numbers::pi, 2.0 * std::numbers::pi}};
  return r;
}

double dist(const pk::Pose& a, const pk::Pose& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

}  // namespace

TEST(ScaraForward, HandValues) {
  const auto r = plain_arm();
  auto p = pk::forward(r, pk::JointVector(0, 0, -50, 0));
  EXPECT_NEAR(p.x, 600.0, 1e-12);
  EXPECT_NEAR(p.y, 0.0, 1e-12);
  EXPECT_NEAR(p.z, -50.0, 1e-12);
  p = pk::forward(r, pk::JointVector(0, std::numbers::pi / 2, 0, 0.25));
  EXPECT_NEAR(p.x, 325.0, 1e-12);
  EXPECT_NEAR(p.y, 275.0, 1e-12);
  EXPECT_NEAR(p.rotation, std::numbers::pi / 2 + 0.25, 1e-15);
  // Base pose: translated and turned by +90 degrees, q = 0 points along +y.
  auto moved = r;
  moved.base = {100.0, -20.0, 200.0, std::numbers::pi / 2};
  p = pk::forward(moved, pk::JointVector(0, 0, -30, 0));
  EXPECT_NEAR(p.x, 100.0, 1e-12);
  EXPECT_NEAR(p.y, 580.0, 1e-12);
  EXPECT_NEAR(p.z, 170.0, 1e-12);
  EXPECT_NEAR(p.rotation, std::numbers::pi / 2, 1e-15);
}

TEST(ScaraInverse, HandValuesBothElbows) {
  const auto r = plain_arm();
  const auto all = pk::inverse_all(r, pk::Pose{325.0, 275.0, -10.0, 1.0});
  ASSERT_EQ(all.status, pk::IkStatus::Ok);
  ASSERT_TRUE(all.exists[0] && all.exists[1]);
  EXPECT_NEAR(all.q[0][0], 0.0, 1e-12);
  EXPECT_NEAR(all.q[0][1], std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(all.q[0][2], -10.0, 1e-12);
  EXPECT_NEAR(all.q[0][3], 1.0 - std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(all.q[1][1], -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(all.q[1][0], 2.0 * std::atan2(275.0, 325.0), 1e-12);
}

TEST(ScaraInverse, ElbowRules) {
  const auto r = plain_arm();
  const pk::Pose p{325.0, 275.0, -10.0, 0.0};
  EXPECT_EQ(pk::inverse(r, p, pk::ElbowRule::PreferPositive, pk::JointVector::Zero()).elbow,
            pk::Elbow::Positive);
  EXPECT_EQ(pk::inverse(r, p, pk::ElbowRule::PreferNegative, pk::JointVector::Zero()).elbow,
            pk::Elbow::Negative);
  // Nearest: from a configuration close to the negative solution, the negative one is chosen.
  const auto neg = pk::inverse_all(r, p).q[1];
  const pk::JointVector near_neg = neg + pk::JointVector(0.05, -0.05, 0.0, 0.0);
  EXPECT_EQ(pk::inverse(r, p, pk::ElbowRule::Nearest, near_neg).elbow, pk::Elbow::Negative);
  const auto pos = pk::inverse_all(r, p).q[0];
  EXPECT_EQ(pk::inverse(r, p, pk::ElbowRule::Nearest, pos).elbow, pk::Elbow::Positive);
  // A preference yields to the limits: with q2 limited to [0.1, 2.6] only the positive elbow exists.
  auto one_sided = r;
  one_sided.joint_limits[1] = {0.1, 2.6};
  const auto res = pk::inverse(one_sided, p, pk::ElbowRule::PreferNegative, pk::JointVector::Zero());
  EXPECT_EQ(res.status, pk::IkStatus::Ok);
  EXPECT_EQ(res.elbow, pk::Elbow::Positive);
}

TEST(ScaraInverse, StatusForBadPoints) {
  const auto r = plain_arm();
  EXPECT_EQ(pk::inverse_all(r, pk::Pose{700.0, 0.0, -10.0, 0.0}).status, pk::IkStatus::OutOfReach);
  EXPECT_EQ(pk::inverse_all(r, pk::Pose{20.0, 0.0, -10.0, 0.0}).status, pk::IkStatus::OutOfReach);
  EXPECT_EQ(pk::inverse_all(r, pk::Pose{NAN, 0.0, -10.0, 0.0}).status, pk::IkStatus::InvalidInput);
  EXPECT_EQ(pk::inverse_all(r, pk::Pose{300.0, 0.0, INFINITY, 0.0}).status, pk::IkStatus::InvalidInput);
  // Z outside the stroke.
  EXPECT_EQ(pk::inverse_all(r, pk::Pose{300.0, 100.0, 10.0, 0.0}).status, pk::IkStatus::JointLimit);
  // Inside the reach but only with |q2| > 2.6: the annulus' inner part.
  const double r_inner = pk::workspace(r).r_min;
  EXPECT_EQ(pk::inverse_all(r, pk::Pose{r_inner - 5.0, 0.0, -10.0, 0.0}).status, pk::IkStatus::JointLimit);
}

TEST(ScaraWorkspace, AnnulusHandValues) {
  auto r = plain_arm();
  auto w = pk::workspace(r);
  EXPECT_NEAR(w.r_max, 600.0, 1e-12);
  EXPECT_NEAR(w.r_min, std::sqrt(325.0 * 325.0 + 275.0 * 275.0 + 2.0 * 325.0 * 275.0 * std::cos(2.6)), 1e-12);
  EXPECT_NEAR(w.z_min, -200.0, 1e-12);
  EXPECT_NEAR(w.z_max, 0.0, 1e-12);
  r.joint_limits[1] = {-std::numbers::pi, std::numbers::pi};
  w = pk::workspace(r);
  EXPECT_NEAR(w.r_min, 50.0, 1e-9);
  r.joint_limits[1] = {0.5, 2.0};  // one elbow, never stretched
  w = pk::workspace(r);
  EXPECT_NEAR(w.r_max, std::sqrt(325.0 * 325.0 + 275.0 * 275.0 + 2.0 * 325.0 * 275.0 * std::cos(0.5)), 1e-9);
  EXPECT_NEAR(w.r_min, std::sqrt(325.0 * 325.0 + 275.0 * 275.0 + 2.0 * 325.0 * 275.0 * std::cos(2.0)), 1e-9);
}

TEST(ScaraJacobian, HandValuesAndDeterminant) {
  const auto r = plain_arm();
  const auto j = pk::jacobian(r, pk::JointVector(0, std::numbers::pi / 2, 0, 0));
  EXPECT_NEAR(j(0, 0), -275.0, 1e-12);
  EXPECT_NEAR(j(0, 1), -275.0, 1e-12);
  EXPECT_NEAR(j(1, 0), 325.0, 1e-12);
  EXPECT_NEAR(j(1, 1), 0.0, 1e-12);
  EXPECT_NEAR(j.determinant(), 325.0 * 275.0, 1e-6);
}

TEST(ScaraSingularity, Distances) {
  const auto r = plain_arm();
  auto d = pk::singularity_distance(r, pk::JointVector(0.3, 0.0, 0, 0));
  EXPECT_NEAR(d.joint, 0.0, 1e-15);
  EXPECT_NEAR(d.radial, 0.0, 1e-9);
  EXPECT_NEAR(d.manipulability, 0.0, 1e-12);
  d = pk::singularity_distance(r, pk::JointVector(0.3, std::numbers::pi / 2, 0, 0));
  EXPECT_NEAR(d.joint, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(d.manipulability, 325.0 * 275.0, 1e-9);
  const double rr = std::sqrt(325.0 * 325.0 + 275.0 * 275.0);
  EXPECT_NEAR(d.radial, std::min(600.0 - rr, rr - 50.0), 1e-9);
  d = pk::singularity_distance(r, pk::JointVector(0.0, -2.9, 0, 0));
  EXPECT_NEAR(d.joint, std::numbers::pi - 2.9, 1e-12);
}

TEST(ScaraParameters, ValidateNamesField) {
  auto r = plain_arm();
  EXPECT_TRUE(r.validate().ok());
  r.link_lengths[1] = -1.0;
  EXPECT_EQ(r.validate().field, "link_lengths[1]");
  r = plain_arm();
  r.joint_limits[2] = {0.0, -5.0};
  EXPECT_EQ(r.validate().field, "joint_limits[2].max");
  r = plain_arm();
  r.joint_max_acceleration[3] = NAN;
  EXPECT_EQ(r.validate().field, "joint_max_acceleration[3]");
}

// Property: FK(IK(p)) = p within 1e-9 mm for random points in the workspace, both elbows and a
// random base pose; IK(FK(q)) recovers q for the matching elbow.
TEST(ScaraProperty, ForwardOfInverseIsIdentity) {
  std::mt19937_64 rng(test_seed());
  const int n = test_cases(20000);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int i = 0; i < n; ++i) {
    pk::ScaraParameters r = plain_arm();
    r.link_lengths = {50.0 + 500.0 * u(rng), 50.0 + 500.0 * u(rng)};
    r.base = {-500.0 + 1000.0 * u(rng), -500.0 + 1000.0 * u(rng), 300.0 * u(rng), -3.0 + 6.0 * u(rng)};
    r.joint_limits[1] = {-3.0, 3.0};
    const pk::JointVector q(-3.0 + 6.0 * u(rng), (u(rng) < 0.5 ? -1.0 : 1.0) * (0.02 + 2.95 * u(rng)),
                            -200.0 * u(rng), -6.0 + 12.0 * u(rng));
    const pk::Pose p = pk::forward(r, q);
    const auto all = pk::inverse_all(r, p, q);
    ASSERT_NE(all.status, pk::IkStatus::OutOfReach) << "case " << i;
    for (int e = 0; e < 2; ++e) {
      if (!all.exists[e]) continue;
      const pk::Pose back = pk::forward(r, all.q[e]);
      ASSERT_LT(dist(back, p), 1e-9) << "case " << i << " elbow " << e;
      ASSERT_NEAR(pk::wrap_angle(back.rotation - p.rotation), 0.0, 1e-9);
      ++checked;
    }
    const int e = q[1] >= 0 ? 0 : 1;
    ASSERT_TRUE(all.within_limits[e]);
    for (int j = 0; j < 4; ++j) ASSERT_NEAR(all.q[e][j], q[j], 1e-7) << "case " << i << " joint " << j;
  }
  EXPECT_GE(checked, n);
}

// Property: reachable() agrees with the annulus r_min <= r <= r_max when q1 is unrestricted.
TEST(ScaraProperty, ReachabilityMatchesAnnulus) {
  std::mt19937_64 rng(test_seed() + 1);
  const int n = test_cases(20000);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  pk::ScaraParameters r = plain_arm();
  r.base = {30.0, -40.0, 100.0, 0.7};
  r.joint_limits[0] = {-4.0, 4.0};  // wider than a turn: no sector cut out
  const auto w = pk::workspace(r);
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.base.x - 700.0 + 1400.0 * u(rng);
    const double y = r.base.y - 700.0 + 1400.0 * u(rng);
    const double z = r.base.z - 200.0 * u(rng);
    const double rad = std::hypot(x - r.base.x, y - r.base.y);
    if (std::abs(rad - w.r_min) < 1e-6 || std::abs(rad - w.r_max) < 1e-6) continue;
    const bool expected = rad >= w.r_min && rad <= w.r_max;
    ASSERT_EQ(pk::reachable(r, x, y, z), expected) << "x=" << x << " y=" << y << " r=" << rad;
    inside += expected;
  }
  EXPECT_GT(inside, n / 10);
  // With q1 limited, the sector behind the arm is cut out of the annulus.
  r.joint_limits[0] = {-1.0, 1.0};
  const double ang = r.base.yaw + 2.5;  // q1 + q2/2 ~ 2.5 rad: outside [-1, 1] + |q2| share
  EXPECT_FALSE(pk::reachable(r, r.base.x + 590.0 * std::cos(ang), r.base.y + 590.0 * std::sin(ang), 50.0));
  EXPECT_TRUE(pk::reachable(r, r.base.x + 590.0 * std::cos(r.base.yaw),
                            r.base.y + 590.0 * std::sin(r.base.yaw), 50.0));
}

// Property: the Jacobian matches central differences of forward().
TEST(ScaraProperty, JacobianMatchesNumericalDerivative) {
  std::mt19937_64 rng(test_seed() + 2);
  const int n = test_cases(2000);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  pk::ScaraParameters r = plain_arm();
  r.base.yaw = 0.4;
  for (int i = 0; i < n; ++i) {
    const pk::JointVector q(u(rng), u(rng), 10.0 * u(rng), u(rng));
    const auto j = pk::jacobian(r, q);
    const double h = 1e-6;
    for (int c = 0; c < 4; ++c) {
      pk::JointVector qp = q, qm = q;
      qp[c] += h;
      qm[c] -= h;
      const auto a = pk::forward(r, qp);
      const auto b = pk::forward(r, qm);
      ASSERT_NEAR((a.x - b.x) / (2 * h), j(0, c), 1e-4);
      ASSERT_NEAR((a.y - b.y) / (2 * h), j(1, c), 1e-4);
      ASSERT_NEAR((a.z - b.z) / (2 * h), j(2, c), 1e-6);
      ASSERT_NEAR((a.rotation - b.rotation) / (2 * h), j(3, c), 1e-6);
    }
    // |det J| is the manipulability of singularity_distance().
    ASSERT_NEAR(std::abs(j.determinant()), pk::singularity_distance(r, q).manipulability, 1e-6);
  }
}
