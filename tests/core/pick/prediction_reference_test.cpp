// Hand-computed prediction cases, the semantics (wait at the entry, too late, passed, missed), the
// non-monotone case where the paper's Appendix 1 fails, and input validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pickline/pick/prediction.hpp"

namespace pickline::pick {
namespace {

// Table 1 (a): F = 450, a_max = 1000, J_max = 15000, v_c = 100, L_up = L_down = 80; area: base
// (0, 0), r 150..600, window [-400, 400] (the defaults).
PredictionInput base_case() {
  PredictionInput in;
  in.effector = {0.0, -300.0};
  in.workpiece = {-500.0, 300.0};
  return in;
}

TEST(Prediction, HandComputedPartThree) {
  // Part III: T_total(h) = K + h/F with K = 2 T(80) + 2 (a/J + F/a) - R3/F = 1.7892004993756707 s,
  // h(T)^2 = (x_d + v_c T - x_e)^2 + dy^2. F^2 (T - K)^2 = h^2 is a quadratic in T:
  //   (F^2 - v_c^2) T^2 - 2 (F^2 K + v_c p) T + F^2 K^2 - p^2 - dy^2 = 0,  p = x_d - x_e = -500,
  // whose root with T > K, h > R3 is T = 3.18237205387744 s (x_f = -181.762794612256 mm).
  const double F = 450.0, vc = 100.0, K = 1.7892004993756707, p = -500.0, dy = 600.0;
  const double A = F * F - vc * vc, B = -2.0 * (F * F * K + vc * p), C = F * F * K * K - p * p - dy * dy;
  const double t_closed = (-B + std::sqrt(B * B - 4.0 * A * C)) / (2.0 * A);
  EXPECT_NEAR(t_closed, 3.18237205387744, 1e-12);
  // The level move E -> F passes |E x F| / |EF| = 300 * 181.76 / 626.93 = 87.0 mm from the base:
  // with the default r_min = 150 it would enter the inner circle (level_move_test.cpp treats
  // that case), so this part-III case takes r_min = 50 mm.
  PredictionInput in = base_case();
  in.area.r_min = 50.0;
  for (Method m : {Method::Proposed, Method::Ni, Method::Exhaustive}) {
    const PredictionResult r = predict(in, m);
    ASSERT_TRUE(r.reachable) << to_string(m) << ": " << r.reason();
    EXPECT_NEAR(r.pick_time, 3.18237205387744, 1e-9) << to_string(m);
    EXPECT_NEAR(r.t_total, r.pick_time, 1e-9) << to_string(m);
    EXPECT_NEAR(r.pick_point.x, -181.762794612256, 1e-6) << to_string(m);
    EXPECT_DOUBLE_EQ(r.pick_point.y, 300.0);
    EXPECT_NEAR(r.level_distance, 626.9271995257959, 1e-6);
    EXPECT_NEAR(r.t_up, 0.636266916354502, 1e-12);
    EXPECT_NEAR(r.t_down, 0.636266916354502, 1e-12);
    EXPECT_NEAR(r.t_level, 2.0 * (1000.0 / 15000.0 + 450.0 / 1000.0) + (626.9271995257959 - 232.5) / 450.0, 1e-6);
    EXPECT_EQ(r.part, motion::Part::III);
    EXPECT_FALSE(r.at_entry);
    EXPECT_EQ(r.interval, 0);
    EXPECT_EQ(r.trajectory_case, TrajectoryCase::Gamma);
  }
}

TEST(Prediction, RobotWaitsAtTheUpstreamBoundary) {
  PredictionInput in = base_case();
  in.effector = {-350.0, 250.0};
  in.workpiece = {-1000.0, 300.0};  // reaches x_min = -400 at T = 6 s
  for (Method m : {Method::Proposed, Method::Ni, Method::Exhaustive}) {
    const PredictionResult r = predict(in, m);
    ASSERT_TRUE(r.reachable) << to_string(m);
    EXPECT_TRUE(r.at_entry);
    EXPECT_DOUBLE_EQ(r.pick_point.x, -400.0);
    EXPECT_NEAR(r.pick_time, 6.0, 1e-12);
    EXPECT_NEAR(r.wait_time, 6.0 - r.t_total, 1e-12);
    EXPECT_GT(r.wait_time, 3.0);
  }
}

TEST(Prediction, UnreachableCases) {
  PredictionInput in = base_case();
  in.workpiece = {380.0, 300.0};  // leaves the window in 0.2 s < T_up + T_down
  EXPECT_EQ(predict(in).status, PredictionStatus::TooLate);
  EXPECT_FALSE(predict(in).reachable);
  EXPECT_EQ(predict(in, Method::Exhaustive).status, PredictionStatus::TooLate);
  in.workpiece = {450.0, 300.0};
  EXPECT_EQ(predict(in).status, PredictionStatus::AlreadyPassed);
  in.workpiece = {-500.0, 650.0};  // lane outside r_max
  EXPECT_EQ(predict(in).status, PredictionStatus::NoIntersection);
  EXPECT_EQ(predict(in, Method::Ni).status, PredictionStatus::NoIntersection);
  EXPECT_EQ(predict(in).reason(), "path misses the pick area");
}

TEST(PickArea, TwoStretchesInsideTheInnerCircle) {
  PickArea area;  // base (0,0), r 150..600, x in [-400, 400]
  const AreaStretches s = area_stretches(area, 100.0);
  ASSERT_EQ(s.count, 2u);
  EXPECT_DOUBLE_EQ(s.items[0].x_begin, -400.0);
  EXPECT_NEAR(s.items[0].x_end, -std::sqrt(150.0 * 150.0 - 100.0 * 100.0), 1e-12);
  EXPECT_NEAR(s.items[1].x_begin, std::sqrt(150.0 * 150.0 - 100.0 * 100.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.items[1].x_end, 400.0);
  EXPECT_EQ(area_stretches(area, 300.0).count, 1u);
  const AreaStretches edge = area_stretches(area, 580.0);  // chord +-153.6 inside the window
  ASSERT_EQ(edge.count, 1u);
  EXPECT_NEAR(edge.items[0].x_end, std::sqrt(600.0 * 600.0 - 580.0 * 580.0), 1e-12);
  EXPECT_EQ(area_stretches(area, 601.0).count, 0u);
  EXPECT_TRUE(area.contains({0.0, 300.0}));
  EXPECT_FALSE(area.contains({0.0, 100.0}));
  EXPECT_FALSE(area.contains({450.0, 0.0}));
}

TEST(CriticalPoints, CaseAlphaOrderedWithLabels) {
  // Effector over the belt lane: the path crosses the R3 and R2 circles before and after G.
  PredictionInput in = base_case();
  in.effector = {0.0, 302.0};
  in.workpiece = {-600.0, 300.0};
  const CriticalPoints cp = find_critical_points(in);
  EXPECT_NEAR(cp.R2, 8.88888888888889, 1e-9);
  EXPECT_NEAR(cp.R3, 232.5, 1e-9);
  ASSERT_EQ(cp.point_count, 7u);  // entry, R3, R2, G, R2, R3, exit
  const char* labels = "ABCGDEF";
  const CriticalKind kinds[] = {CriticalKind::AreaEntry, CriticalKind::CircleR3, CriticalKind::CircleR2,
                                CriticalKind::Closest,   CriticalKind::CircleR2, CriticalKind::CircleR3,
                                CriticalKind::AreaExit};
  for (std::size_t i = 0; i < cp.point_count; ++i) {
    EXPECT_EQ(cp.points[i].label, labels[i]) << i;
    EXPECT_EQ(cp.points[i].kind, kinds[i]) << i;
    if (i > 0) {
      EXPECT_GT(cp.points[i].x, cp.points[i - 1].x);
    }
    EXPECT_NEAR(cp.points[i].time, (cp.points[i].x + 600.0) / 100.0, 1e-12);
  }
  EXPECT_NEAR(cp.points[1].x, -std::sqrt(232.5 * 232.5 - 4.0), 1e-9);
  EXPECT_NEAR(cp.points[2].distance, cp.R2, 1e-9);
  ASSERT_EQ(cp.interval_count, 6u);
  const motion::Part parts[] = {motion::Part::III, motion::Part::II, motion::Part::I,
                                motion::Part::I,   motion::Part::II, motion::Part::III};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(cp.intervals[i].part, parts[i]) << i;
    EXPECT_EQ(cp.intervals[i].approaching, i < 3) << i;
  }
  EXPECT_EQ(cp.trajectory_case, TrajectoryCase::Alpha);
  EXPECT_EQ(interval_index_at(cp, 0.5), 3);

  in.effector = {0.0, 160.0};  // 140 mm from the lane (R2 < 140 < R3): parts II and III only
  EXPECT_EQ(find_critical_points(in).trajectory_case, TrajectoryCase::Beta);
  in.effector = {0.0, -300.0};
  EXPECT_EQ(find_critical_points(in).trajectory_case, TrajectoryCase::Gamma);
}

TEST(CriticalPoints, TwoStretchesHaveNoIntervalAcrossTheGap) {
  PredictionInput in = base_case();
  in.workpiece = {-600.0, 100.0};
  const CriticalPoints cp = find_critical_points(in);
  ASSERT_EQ(cp.stretches.count, 2u);
  for (std::size_t i = 0; i < cp.interval_count; ++i) {
    const PickInterval& iv = cp.intervals[i];
    EXPECT_TRUE(iv.x_end <= cp.stretches.items[0].x_end || iv.x_begin >= cp.stretches.items[1].x_begin);
  }
}

// Table 1 (c) parameters, effector 5 mm beside the lane, the workpiece reaching G 1 ms before the
// robot could be there. g(x) = T_wp(x) - T_total(|E x|) then has three roots after G: near
// x = 0.21 (up), 5.63 (down), 47.3 (up). Two lie in the part-I interval [G, R2 circle], and g is
// negative at both its ends: Appendix 1's "one root per interval" fails, and a method that checks
// only the interval ends would pick at x = 47.3, 0.23 s late.
PredictionInput appendix_counterexample() {
  PredictionInput in;
  in.limits.level = {550.0, 1500.0, 25000.0};
  in.conveyor_velocity = 200.0;
  in.up_height = in.down_height = 60.0;
  in.effector = {0.0, 300.0};
  const double t5 = path::door_times(5.0, 60.0, 60.0, 0.0, in.limits).t_total;
  in.workpiece = {-200.0 * (t5 - 0.001), 305.0};
  return in;
}

TEST(Prediction, AppendixOneCounterexample) {
  const PredictionInput in = appendix_counterexample();
  auto g = [&](double x) {
    const double h = std::hypot(x - in.effector.x, in.workpiece.y - in.effector.y);
    return (x - in.workpiece.x) / in.conveyor_velocity - path::door_times(h, 60.0, 60.0, 0.0, in.limits).t_total;
  };
  const CriticalPoints cp = find_critical_points(in);
  const int k = interval_index_at(cp, 1.0);
  ASSERT_GE(k, 0);
  const PickInterval& iv = cp.intervals[static_cast<std::size_t>(k)];
  EXPECT_EQ(iv.part, motion::Part::I);
  EXPECT_FALSE(iv.approaching);
  EXPECT_LT(g(iv.x_begin), 0.0);
  EXPECT_LT(g(iv.x_end), 0.0);
  int changes = 0;
  for (int i = 1; i <= 2000; ++i) {
    const double a = iv.x_begin + (iv.x_end - iv.x_begin) * (i - 1) / 2000.0;
    const double b = iv.x_begin + (iv.x_end - iv.x_begin) * i / 2000.0;
    changes += (g(a) >= 0.0) != (g(b) >= 0.0);
  }
  EXPECT_EQ(changes, 2);

  const PredictionResult ref = predict(in, Method::Exhaustive);
  const PredictionResult pro = predict(in, Method::Proposed);
  ASSERT_TRUE(ref.reachable && pro.reachable);
  EXPECT_NEAR(pro.pick_time, ref.pick_time, 1e-9);
  // The root by hand. In part I the level time is 4 (h / (2J))^(1/3) (eqs. (5), (6)) and
  // T_up + T_down does not depend on h (r = 0), so with x_d = -v_c (T_total(5) - 0.001):
  //   g(x) = (x - x_d)/v_c - T_total(h(x)) = x/v_c - 0.001 - 4 (2J)^(-1/3) (h^(1/3) - 5^(1/3)),
  //   h(x) = sqrt(25 + x^2) (E is 5 mm beside the lane, G at x = 0).
  // The first root after G solves x = v_c (0.001 + 4 (2J)^(-1/3) ((25 + x^2)^(1/6) - 5^(1/3))),
  // a contraction (slope ~0.1 near x = 0.2), iterated from x = 0.2; to second order in x it is
  // the smaller root of x - 0.2 = k x^2, k = (2/15) v_c (2J)^(-1/3) 5^(-2/3), x = 0.2111.
  const double vc = 200.0, J = 25000.0, c = 4.0 / std::cbrt(2.0 * J);
  double x_hand = 0.2;
  for (int i = 0; i < 60; ++i) x_hand = vc * (0.001 + c * (std::pow(25.0 + x_hand * x_hand, 1.0 / 6.0) - std::cbrt(5.0)));
  const double kq = 2.0 / 15.0 * vc / std::cbrt(2.0 * J) * std::pow(5.0, -2.0 / 3.0);
  const double x_quadratic = (1.0 - std::sqrt(1.0 - 0.8 * kq)) / (2.0 * kq);
  EXPECT_NEAR(x_hand, x_quadratic, 1e-4);
  EXPECT_NEAR(x_hand, 0.2111, 1e-4);
  EXPECT_LT(g(x_hand - 1e-6), 0.0);
  EXPECT_GE(g(x_hand + 1e-6), 0.0);
  EXPECT_NEAR(pro.pick_point.x, x_hand, 1e-7);
  EXPECT_EQ(pro.interval, k);
  EXPECT_EQ(pro.part, motion::Part::I);
  const PredictionResult ni = predict(in, Method::Ni);
  if (ni.reachable) {
    EXPECT_GE(ni.pick_time, pro.pick_time - 1e-9);
  }
}

TEST(PredictionValidation, NamesTheFieldAndRange) {
  struct Case {
    void (*mutate)(PredictionInput&);
    const char* field;
  };
  const Case cases[] = {
      {[](PredictionInput& i) { i.conveyor_velocity = std::nan(""); }, "conveyor_velocity"},
      {[](PredictionInput& i) { i.conveyor_velocity = 0.0; }, "conveyor_velocity"},
      {[](PredictionInput& i) { i.conveyor_velocity = -5.0; }, "conveyor_velocity"},
      {[](PredictionInput& i) { i.conveyor_velocity = 450.0; }, "conveyor_velocity"},  // v_c >= F
      {[](PredictionInput& i) { i.up_height = 0.0; }, "up_height"},
      {[](PredictionInput& i) { i.down_height = -1.0; }, "down_height"},
      {[](PredictionInput& i) { i.blend_radius = 90.0; }, "blend_radius"},
      {[](PredictionInput& i) { i.limits.level.max_velocity = 0.0; }, "limits.level.max_velocity"},
      {[](PredictionInput& i) { i.limits.level.max_jerk = std::nan(""); }, "limits.level.max_jerk"},
      {[](PredictionInput& i) { i.area.r_min = 600.0; }, "area.r_min"},
      {[](PredictionInput& i) { i.area.x_max = -400.0; }, "area.x_max"},
      {[](PredictionInput& i) { i.area.x_min = 700.0; i.area.x_max = 800.0; }, "area.x_max"},
      {[](PredictionInput& i) { i.effector.x = std::numeric_limits<double>::infinity(); }, "effector.x"},
      {[](PredictionInput& i) { i.workpiece.y = std::nan(""); }, "workpiece.y"},
  };
  for (const Case& c : cases) {
    PredictionInput in = base_case();
    c.mutate(in);
    for (Method m : {Method::Proposed, Method::Ni, Method::Exhaustive}) {
      const PredictionResult r = predict(in, m);
      EXPECT_EQ(r.status, PredictionStatus::InvalidInput) << c.field;
      EXPECT_FALSE(r.reachable);
      EXPECT_EQ(r.error.field, c.field);
      EXPECT_NE(r.error.message.find(c.field), std::string::npos) << r.error.message;
    }
  }
  PredictionInput in = base_case();
  in.conveyor_velocity = 450.0;
  EXPECT_NE(predict(in).error.message.find("[1e-06, 450)"), std::string::npos) << predict(in).error.message;
  // A subnormal or tiny v_c is refused: every time would overflow (issue 8: null times).
  for (double vc : {1e-320, 1e-300, 9.9e-7}) {
    in.conveyor_velocity = vc;
    EXPECT_EQ(predict(in).error.field, "conveyor_velocity") << vc;
  }
}

TEST(Prediction, MethodNames) {
  for (Method m : {Method::Proposed, Method::Ni, Method::Exhaustive})
    EXPECT_EQ(method_from_string(to_string(m)), m);
  EXPECT_FALSE(method_from_string("newton").has_value());
}

}  // namespace
}  // namespace pickline::pick
