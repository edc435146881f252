// The level-move rule (pickline/pick/level_move.hpp): hand-built cases with closed-form answers
// (a workpiece behind the base, a q1 limit on the lane), the rule against an independent sampled
// check on random arms and lines, the mirrored frame, and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "level_move_reference.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/pick/prediction.hpp"
#include "property_env.hpp"

namespace pickline::pick {
namespace {

constexpr Method kMethods[] = {Method::Proposed, Method::Ni, Method::Exhaustive};

// K = T_up + T_down + 2 t_acc - R3/F for Table 1 (a) (F = 450, a = 1000, J = 15000) with
// L_up = L_down = 80 mm: T(80) = 2 (a/J + v/a), v = (sqrt(c^2 + 4 a 80) - c)/2, c = a^2/J, and
// R3 = F (a/J + F/a) = 232.5 mm. In part III, T_total(h) = K + h/F.
double table1a_k() {
  const double a = 1000.0, j = 15000.0, f = 450.0, c = a * a / j;
  const double v = 0.5 * (std::sqrt(c * c + 4.0 * a * 80.0) - c);
  const double t80 = 2.0 * (a / j + v / a);
  return 2.0 * t80 + 2.0 * (a / j + f / a) - f * (a / j + f / a) / f;
}

// Table 1 (a), E below the base, the workpiece's lane y = 300 on the other side of it.
PredictionInput behind_the_base() {
  PredictionInput in;  // base (0, 0), r 150..600, window [-400, 400]
  in.effector = {0.0, -300.0};
  in.workpiece = {-500.0, 300.0};
  return in;
}

TEST(LevelMove, LineThroughTheInnerCircleIsBlocked) {
  const PredictionInput in = behind_the_base();
  // Distance from the base to the line E -> (x, 300): 300 |x| / sqrt(x^2 + 600^2) = 150 at
  // x^2 = 120000, so |x| < 200 sqrt(3) = 346.41 mm is blocked.
  const double xb = 200.0 * std::sqrt(3.0);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {0.0, 300.0}), LevelMoveBlock::InnerCircle);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {xb - 1e-4, 300.0}), LevelMoveBlock::InnerCircle);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {-xb + 1e-4, 300.0}), LevelMoveBlock::InnerCircle);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {xb + 1e-4, 300.0}), LevelMoveBlock::None);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {-xb - 1e-4, 300.0}), LevelMoveBlock::None);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {xb, 300.0}), LevelMoveBlock::None);  // touches
  // The critical points say so: the area stretch [-400, 400] loses (-xb, xb).
  const CriticalPoints cp = find_critical_points(in);
  ASSERT_EQ(cp.pick_stretch_count, 2u);
  EXPECT_DOUBLE_EQ(cp.pick_stretches[0].x_begin, -400.0);
  EXPECT_NEAR(cp.pick_stretches[0].x_end, -xb, 1e-6);
  EXPECT_EQ(cp.pick_stretches[0].end, CriticalKind::LevelMoveBlocked);
  EXPECT_NEAR(cp.pick_stretches[1].x_begin, xb, 1e-6);
  EXPECT_EQ(cp.pick_stretches[1].begin, CriticalKind::LevelMoveClear);
  EXPECT_DOUBLE_EQ(cp.pick_stretches[1].x_end, 400.0);
}

TEST(LevelMove, InnerCircleDelaysThePickToWhereTheLineClears) {
  // Without the rule the pick would be at T = 3.18 s, x = -181.8 (prediction_reference_test:
  // HandComputedPartThree), on a line 87 mm from the base. The first clear stretch
  // [-400, -xb] is passed at T = (500 - xb)/100 = 1.54 s, before the robot can be there
  // (T_total >= K + 600/F = 3.12 s); the second one starts at x = xb = 200 sqrt(3), reached at
  // T = (xb + 500)/100 = 8.464 s, when the robot (T_total = K + sqrt(xb^2 + 600^2)/F = 3.33 s)
  // has been waiting there for 5.1 s.
  const PredictionInput in = behind_the_base();
  const double xb = 200.0 * std::sqrt(3.0);
  // "Enters" means closer than r' = r_min (1 - 1e-9) - 1e-9 (kLevelMoveRadiusSlack): the clear
  // stretch starts where the line is tangent to the circle r', x' = 600 r' / sqrt(300^2 - r'^2),
  // 4.6e-7 mm before x_b.
  const double rs = 150.0 - kLevelMoveRadiusSlack * (1.0 + 150.0);
  const double xs = 600.0 * rs / std::sqrt(300.0 * 300.0 - rs * rs);
  EXPECT_NEAR(xb - xs, 4.65e-7, 1e-8);
  const double t_pick = (xs + 500.0) / 100.0;
  const double h = std::sqrt(xs * xs + 600.0 * 600.0);
  const double t_total = table1a_k() + h / 450.0;
  EXPECT_NEAR((xb + 500.0) / 100.0, 8.46410161513775, 1e-12);
  for (Method m : kMethods) {
    const PredictionResult r = predict(in, m);
    ASSERT_TRUE(r.reachable) << to_string(m) << ": " << r.reason();
    EXPECT_NEAR(r.pick_point.x, xs, 1e-9) << to_string(m);
    EXPECT_NEAR(r.pick_time, t_pick, 1e-11) << to_string(m);
    EXPECT_NEAR(r.t_total, t_total, 1e-9) << to_string(m);
    EXPECT_NEAR(r.wait_time, t_pick - t_total, 1e-9) << to_string(m);
    EXPECT_NEAR(r.level_distance, h, 1e-9) << to_string(m);
    EXPECT_EQ(r.part, motion::Part::III);
  }
  EXPECT_TRUE(predict(in, Method::Proposed).at_entry);
  // A smaller inner circle (the line passes 87 mm from the base) gives back the paper's pick.
  PredictionInput small = in;
  small.area.r_min = 50.0;
  EXPECT_NEAR(predict(small).pick_time, 3.18237205387744, 1e-9);
  // A window inside the blocked stretch: no feasible pick, and the reason says why.
  PredictionInput narrow = in;
  narrow.area.x_min = -300.0;
  narrow.area.x_max = 300.0;
  for (Method m : kMethods) {
    const PredictionResult r = predict(narrow, m);
    EXPECT_FALSE(r.reachable) << to_string(m);
    EXPECT_EQ(r.status, PredictionStatus::LevelMoveEntersInnerCircle) << to_string(m);
    EXPECT_EQ(r.reason(), "level move to every pick in time enters the inner workspace circle (r_min)");
  }
  // Too late for the robot in the clear stretch and blocked elsewhere: the reason is the time.
  PredictionInput late = in;
  late.area.x_min = -300.0;
  late.area.x_max = 350.0;        // clear only on [346.41, 350]
  late.workpiece = {0.0, 300.0};  // reaches x = 346.41 after 3.464 s
  const double t_clear = xb / 100.0;
  ASSERT_GT(t_clear, t_total);  // 3.464 s > 3.329 s: in time, the pick is there (with a wait)
  EXPECT_NEAR(predict(late).pick_time, t_clear, 1e-8);
  late.conveyor_velocity = 120.0;  // now at 346.41 after 2.89 s < 3.33 s and past 350 at 2.92 s
  for (Method m : kMethods) EXPECT_EQ(predict(late, m).status, PredictionStatus::TooLate) << to_string(m);
}

// A SCARA at the origin, q1 = 0 along +y (yaw = pi/2), a = (325, 275), q1 in [-1, 1] rad, q2 in
// [-2.6, 2.6] rad, the negative elbow; E = (200, 400) on the workpiece's lane y = 400.
PredictionInput q1_case() {
  PredictionInput in;
  in.area.r_min = std::sqrt(325.0 * 325.0 + 275.0 * 275.0 + 2.0 * 325.0 * 275.0 * std::cos(2.6));
  in.area.r_max = 600.0;
  in.effector = {200.0, 400.0};
  in.workpiece = {-700.0, 400.0};
  LevelMoveArm arm;
  arm.yaw = 0.5 * std::numbers::pi;
  arm.link_lengths = {325.0, 275.0};
  arm.q1 = {-1.0, 1.0};
  arm.q2 = {-2.6, 2.6};
  arm.elbow = kinematics::Elbow::Negative;
  arm.q1_hint = 0.2;
  in.arm = arm;
  return in;
}

TEST(LevelMove, QOneLimitDelaysThePick) {
  // q1 = 1 rad puts the elbow joint at J = 325 (cos(pi/2 + 1), sin(pi/2 + 1)); the points with
  // q1 = 1 lie on the circle of radius 275 around J. On the lane y = 400 that circle is crossed at
  // x = J.x -+ sqrt(275^2 - (400 - J.y)^2) = -432.4 and -114.5; between them the negative elbow
  // needs q1 > 1 (at x = -250: q1 = phi + beta = 0.559 + 0.602 = 1.161). The moves along the lane
  // from E = (200, 400) to x >= -114.5 stay at q1 <= 1, so the pick stretch starts at
  // x_c = -325 sin 1 + sqrt(275^2 - (400 - 325 cos 1)^2).
  const PredictionInput in = q1_case();
  ASSERT_TRUE(in.validate().ok()) << in.validate().message;
  const double x_c =
      -325.0 * std::sin(1.0) + std::sqrt(275.0 * 275.0 - std::pow(400.0 - 325.0 * std::cos(1.0), 2));
  EXPECT_NEAR(x_c, -114.516, 1e-3);
  const double t_pick = (x_c + 700.0) / 100.0;
  const double t_total = table1a_k() + (200.0 - x_c) / 450.0;
  ASSERT_GT(t_pick, t_total);  // the robot is there first and waits
  // The rule admits q1 up to 1 + 1e-9 rad (kLevelMoveAngleSlack); q1 changes by ~1.8e-3 rad/mm
  // along the lane there, so a method that bisects on the rule (exhaustive) may stop ~6e-7 mm
  // inside: tolerance 1e-6 mm (1e-8 s).
  for (Method m : kMethods) {
    const PredictionResult r = predict(in, m);
    ASSERT_TRUE(r.reachable) << to_string(m) << ": " << r.reason();
    EXPECT_NEAR(r.pick_point.x, x_c, 1e-6) << to_string(m);
    EXPECT_NEAR(r.pick_time, t_pick, 1e-8) << to_string(m);
    EXPECT_NEAR(r.t_total, t_total, 1e-8) << to_string(m);
    EXPECT_TRUE(r.at_entry) << to_string(m);
  }
  EXPECT_NEAR(predict(in, Method::Proposed).pick_point.x, x_c, 1e-9);  // the closed form itself
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {-250.0, 400.0}), LevelMoveBlock::JointQ1);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {x_c + 1e-6, 400.0}), LevelMoveBlock::None);
  // Without the arm the pick is where the workpiece, approaching E on its lane, meets the robot:
  // 450 (T - K) = 200 - (-700 + 100 T), so T = (900 + 450 K)/550 = 3.100 s at x = -390.0.
  PredictionInput free = in;
  free.arm.reset();
  const double t_free = (900.0 + 450.0 * table1a_k()) / 550.0;
  EXPECT_NEAR(predict(free).pick_time, t_free, 1e-9);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {-700.0 + 100.0 * t_free, 400.0}),
            LevelMoveBlock::JointQ1);
  // A window inside the blocked stretch: the reason is q1's limit.
  PredictionInput narrow = in;
  narrow.area.x_max = -150.0;
  for (Method m : kMethods) {
    const PredictionResult r = predict(narrow, m);
    EXPECT_EQ(r.status, PredictionStatus::LevelMoveBreaksQ1Limit) << to_string(m) << ": " << r.reason();
    EXPECT_EQ(r.reason(), "level move to every pick in time breaks joint q1's limit (elbow held)");
  }
}

TEST(LevelMove, AsymmetricQTwoLimitsShrinkTheHeldElbowsReach) {
  // With q2 in [-1.5, 2.6] the negative elbow cannot fold beyond |q2| = 1.5: its inner circle is
  // r(1.5) = sqrt(a1^2 + a2^2 + 2 a1 a2 cos 1.5) = 440.3 mm, larger than the area's r_min.
  PredictionInput in = q1_case();
  in.arm->q1 = {-3.0, 3.0};
  in.arm->q2 = {-1.5, 2.6};
  in.effector = {0.0, 500.0};
  in.arm->q1_hint = 0.0;
  ASSERT_TRUE(in.validate().ok()) << in.validate().message;
  const double r15 = std::sqrt(325.0 * 325.0 + 275.0 * 275.0 + 2.0 * 325.0 * 275.0 * std::cos(1.5));
  EXPECT_NEAR(r15, 440.334, 1e-3);
  // Lane y = 400 < r15: F at x = 0 is too close to the base for this elbow.
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {0.0, 400.0}), LevelMoveBlock::JointQ2);
  const double w = std::sqrt(r15 * r15 - 400.0 * 400.0);  // F on the circle r15: x = +-w
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {w - 1e-4, 400.0}), LevelMoveBlock::JointQ2);
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {w + 1e-3, 400.0}), LevelMoveBlock::None);
  // The positive elbow folds to 2.6 rad: its inner circle is the area's, and F is fine.
  in.arm->elbow = kinematics::Elbow::Positive;
  ASSERT_TRUE(in.validate().ok()) << in.validate().message;
  EXPECT_EQ(check_level_move(in.area, in.arm, in.effector, {0.0, 400.0}), LevelMoveBlock::None);
}

TEST(LevelMove, AgreesWithSampledInverseKinematics) {
  // Random arms, effectors (by forward kinematics within the limits) and targets: whenever the
  // independent sampled check is sure, the rule says the same (and names the same cause).
  std::mt19937_64 rng(pickline::testing::property_seed(77));
  const std::size_t n = pickline::testing::property_cases(4000);
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::size_t clear = 0, blocked = 0, mismatches = 0;
  std::array<std::size_t, 4> by_cause{};
  for (std::size_t i = 0; i < n; ++i) {
    PredictionInput in;
    LevelMoveArm arm;
    arm.base = {U(-100.0, 100.0), U(-100.0, 100.0)};
    arm.yaw = U(-std::numbers::pi, std::numbers::pi);
    const double a1 = U(200.0, 400.0), a2 = U(150.0, 350.0);
    arm.link_lengths = {a1, a2};
    const double c1 = U(-0.5, 0.5), h1 = U(1.0, 3.5);
    arm.q1 = {c1 - h1, c1 + h1};
    arm.q2 = {-U(1.2, 3.0), U(1.2, 3.0)};
    const bool positive = U(0.0, 1.0) < 0.5;
    arm.elbow = positive ? kinematics::Elbow::Positive : kinematics::Elbow::Negative;
    const double q1 = U(arm.q1.min + 0.01, arm.q1.max - 0.01);
    const double q2 = positive ? U(0.2, arm.q2.max - 0.01) : -U(0.2, -arm.q2.min - 0.01);
    const double t1 = arm.yaw + q1;
    in.effector = {arm.base.x + a1 * std::cos(t1) + a2 * std::cos(t1 + q2),
                   arm.base.y + a1 * std::sin(t1) + a2 * std::sin(t1 + q2)};
    arm.q1_hint = q1;
    in.arm = arm;
    in.area.base = arm.base;
    in.area.r_min =
        U(0.0, 1.0) < 0.5
            ? 0.0
            : std::min(U(50.0, 200.0), std::hypot(in.effector.x - arm.base.x, in.effector.y - arm.base.y));
    in.area.r_max = a1 + a2;
    ASSERT_TRUE(in.validate().ok()) << in.validate().message;
    const double rho = U(0.0, a1 + a2 + 50.0), phi = U(-std::numbers::pi, std::numbers::pi);
    const Point2 f{arm.base.x + rho * std::cos(phi), arm.base.y + rho * std::sin(phi)};
    const testing::IndependentVerdict v = testing::independent_level_move(in, f);
    const LevelMoveBlock got = check_level_move(in.area, in.arm, in.effector, f);
    if (v.clearly_clear) {
      ++clear;
      if (got != LevelMoveBlock::None && ++mismatches <= 5)
        ADD_FAILURE() << "rule: " << to_string(got) << ", sampled: clear";
    } else if (v.clearly_blocked) {
      ++blocked;
      ++by_cause[static_cast<std::size_t>(v.cause)];
      const bool same = v.cause_sure ? got == v.cause : got != LevelMoveBlock::None;
      if (!same && ++mismatches <= 5)
        ADD_FAILURE() << "rule: " << to_string(got) << ", sampled: " << to_string(v.cause) << " E=("
                      << in.effector.x << "," << in.effector.y << ") F=(" << f.x << "," << f.y << ") base=("
                      << arm.base.x << "," << arm.base.y << ") yaw=" << arm.yaw << " a=(" << a1 << "," << a2
                      << ") q1=[" << arm.q1.min << "," << arm.q1.max << "] q2=[" << arm.q2.min << ","
                      << arm.q2.max << "] elbow " << (positive ? "+" : "-") << " hint " << arm.q1_hint
                      << " r_min " << in.area.r_min;
    }
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(clear, n / 10);
  EXPECT_GT(blocked, n / 10);
  for (LevelMoveBlock b : {LevelMoveBlock::InnerCircle, LevelMoveBlock::JointQ2, LevelMoveBlock::JointQ1})
    EXPECT_GT(by_cause[static_cast<std::size_t>(b)], n / 50) << to_string(b);
}

TEST(LevelMove, MirroredArmDescribesTheSameMoves) {
  // arm_from_robot(..., mirror_x = true) describes the robot in the frame x' = -x: forward
  // kinematics of the mirrored joints is the mirrored point, and every move gets the same verdict.
  std::mt19937_64 rng(pickline::testing::property_seed(78));
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  for (int i = 0; i < 500; ++i) {
    kinematics::ScaraParameters robot;
    robot.base = {U(-200.0, 200.0), U(-200.0, 200.0), 100.0, U(-std::numbers::pi, std::numbers::pi)};
    robot.link_lengths = {U(200.0, 400.0), U(150.0, 350.0)};
    robot.joint_limits[0] = {-U(1.0, 3.0), U(1.0, 3.0)};
    robot.joint_limits[1] = {-U(1.5, 2.8), U(1.5, 2.8)};
    const kinematics::JointVector q(U(robot.joint_limits[0].min, robot.joint_limits[0].max),
                                    (U(0.0, 1.0) < 0.5 ? 1.0 : -1.0) * U(0.3, 1.4), -10.0, 0.0);
    const kinematics::Pose p = kinematics::forward(robot, q);
    const LevelMoveArm cell = arm_from_robot(robot, q, false);
    const LevelMoveArm mirrored = arm_from_robot(robot, q, true);
    ASSERT_TRUE(mirrored.validate().ok()) << mirrored.validate().message;
    EXPECT_NE(cell.elbow, mirrored.elbow);
    // FK of the mirrored description at (-q1, -q2) is the mirrored tool point.
    kinematics::ScaraParameters m = robot;
    m.base.x = mirrored.base.x;
    m.base.yaw = mirrored.yaw;
    const kinematics::Pose pm = kinematics::forward(m, kinematics::JointVector(-q[0], -q[1], q[2], q[3]));
    EXPECT_NEAR(pm.x, -p.x, 1e-9);
    EXPECT_NEAR(pm.y, p.y, 1e-9);
    PickArea area;
    area.base = {robot.base.x, robot.base.y};
    area.r_min = 0.0;
    area.r_max = robot.link_lengths[0] + robot.link_lengths[1];
    PickArea area_m = area;
    area_m.base.x = -area.base.x;
    ASSERT_TRUE(validate_level_move_start(area, cell, {p.x, p.y}).ok());
    ASSERT_TRUE(validate_level_move_start(area_m, mirrored, {-p.x, p.y}).ok());
    for (int k = 0; k < 10; ++k) {
      const double rho = U(0.0, area.r_max), phi = U(-std::numbers::pi, std::numbers::pi);
      const Point2 f{area.base.x + rho * std::cos(phi), area.base.y + rho * std::sin(phi)};
      EXPECT_EQ(check_level_move(area, cell, {p.x, p.y}, f),
                check_level_move(area_m, mirrored, {-p.x, p.y}, {-f.x, f.y}));
    }
  }
}

TEST(LevelMove, ValidationNamesTheField) {
  PredictionInput in = q1_case();
  ASSERT_TRUE(in.validate().ok());
  struct Case {
    void (*mutate)(PredictionInput&);
    const char* field;
    const char* text;
  };
  const Case cases[] = {
      {[](PredictionInput& i) { i.arm->yaw = 7.0; }, "arm.yaw", "[-6.28319, 6.28319] rad, got 7"},
      {[](PredictionInput& i) { i.arm->link_lengths[1] = 0.0; }, "arm.link_lengths[1]", "(0, 100000] mm"},
      {[](PredictionInput& i) { i.arm->q1.max = -2.0; }, "arm.q1.max", "greater than q1.min"},
      {[](PredictionInput& i) { i.arm->q2.min = std::nan(""); }, "arm.q2.min", "got NaN"},
      {[](PredictionInput& i) { i.arm->q1_hint = 20.0; }, "arm.q1_hint", "got 20"},
      {[](PredictionInput& i) {
         i.effector = {0.0, 100.0};
       },
       "effector", "must be at or outside the inner workspace circle"},
      {[](PredictionInput& i) {
         i.effector = {0.0, 700.0};
       },
       "effector", "must be within the arm's reach"},
      {[](PredictionInput& i) {
         i.effector = {-400.0, 100.0};
       },
       "effector", "needs q1 ="},
  };
  for (const Case& c : cases) {
    PredictionInput bad = in;
    c.mutate(bad);
    const Validation v = bad.validate();
    EXPECT_EQ(v.field, c.field) << v.message;
    EXPECT_NE(v.message.find(c.text), std::string::npos) << v.message;
    EXPECT_EQ(predict(bad).status, PredictionStatus::InvalidInput);
  }
  // Without an arm only the inner circle restricts the start.
  PredictionInput no_arm = in;
  no_arm.arm.reset();
  no_arm.effector = {-400.0, 100.0};
  EXPECT_TRUE(no_arm.validate().ok());
  no_arm.effector = {100.0, 100.0};  // 141 mm from the base, r_min = 167.6 mm
  EXPECT_EQ(no_arm.validate().field, "effector");
}

}  // namespace
}  // namespace pickline::pick
