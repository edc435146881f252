// Fixed hand-computed values (shared/notes/reference-values.md and docs/scurve.md) for every
// part of the displacement segmentation and every degenerate case.
#include <gtest/gtest.h>

#include <cmath>

#include "pickline/motion/scurve.hpp"

namespace pickline::motion {
namespace {

ScurveInput rest(double L, double f, double a, double j) {
  ScurveInput in;
  in.distance = L;
  in.limits = {f, a, j};
  return in;
}

double plan_duration(const ScurveInput& in) {
  const auto r = plan_scurve(in);
  EXPECT_TRUE(r.ok()) << r.error.message;
  return r.profile.duration;
}

struct ReferenceSet {
  const char* name;
  double f, a, j, v_max1, r2, r3;
  double t10, t80, t300, t600;
};

// Table 1 (a)-(e) and two Table 2 sets, hand-derived (shared/notes/reference-values.md).
const ReferenceSet kSets[] = {
    {"a", 450, 1000, 15000, 66.6667, 8.88889, 232.5, 0.277485177, 0.636266916, 1.183333333, 1.850000000},
    {"b", 500, 1250, 20000, 78.125, 9.76562, 231.25, 0.251989446, 0.572310014, 1.062500000, 1.662500000},
    {"c", 550, 1500, 25000, 90, 10.8, 234.667, 0.233921419, 0.525761026, 0.972121212, 1.517575758},
    {"d", 600, 1750, 30000, 102.083, 11.9097, 240.714, 0.220128483, 0.489911739, 0.901190476, 1.401190476},
    {"e", 650, 2000, 35000, 114.286, 13.0612, 248.393, 0.209103183, 0.461203875, 0.843681319, 1.305219780},
    {"T2-1", 400, 1000, 30000, 33.3333, 2.22222, 173.333, 0.236092084, 0.600000000, 1.183333333, 1.933333333},
    {"T2-8", 700, 1500, 50000, 45, 2.7, 347.667, 0.196032125, 0.492853469, 0.924930165, 1.353809524},
};

TEST(ScurveReference, Table1AndTable2SetsRestToRest) {
  for (const auto& s : kSets) {
    SCOPED_TRACE(s.name);
    const auto seg = segment_displacement(0.0, 0.0, {s.f, s.a, s.j});
    EXPECT_NEAR(seg.v_max1, s.v_max1, 1e-3);
    EXPECT_DOUBLE_EQ(seg.R1, seg.R2);  // rest-to-rest: part I-II vanishes
    EXPECT_NEAR(seg.R2, s.r2, 1e-4 * s.r2);
    EXPECT_NEAR(seg.R3, s.r3, 1e-5 * s.r3);
    EXPECT_NEAR(plan_duration(rest(10, s.f, s.a, s.j)), s.t10, 1e-9);
    EXPECT_NEAR(plan_duration(rest(80, s.f, s.a, s.j)), s.t80, 1e-9);
    EXPECT_NEAR(plan_duration(rest(300, s.f, s.a, s.j)), s.t300, 1e-9);
    EXPECT_NEAR(plan_duration(rest(600, s.f, s.a, s.j)), s.t600, 1e-9);
    // The closed-form fast path agrees with the full planner.
    for (double L : {0.5, 10.0, 80.0, 300.0, 600.0})
      EXPECT_NEAR(rest_to_rest_duration(L, {s.f, s.a, s.j}), plan_duration(rest(L, s.f, s.a, s.j)), 1e-12);
  }
}

TEST(ScurveReference, PartIRestToRestHand) {
  // (a): L = 5 mm < R2 = 8.889: triangular both sides, T = 4 (L/(2J))^(1/3).
  const auto r = plan_scurve(rest(5, 450, 1000, 15000));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.profile.part, Part::I);
  const double u = std::cbrt(5.0 / 30000.0);
  EXPECT_NEAR(r.profile.duration, 4.0 * u, 1e-13);
  EXPECT_NEAR(r.profile.v_peak, 15000.0 * u * u, 1e-10);
  EXPECT_DOUBLE_EQ(r.profile.durations[1], 0.0);
  EXPECT_DOUBLE_EQ(r.profile.durations[3], 0.0);
  EXPECT_DOUBLE_EQ(r.profile.durations[5], 0.0);
  EXPECT_LT(15000.0 * r.profile.durations[0], 1000.0);  // a_max not reached
}

TEST(ScurveReference, PartIIRestToRestHand) {
  // (a): L = 10: v_p^2 + 66.667 v_p - 10000 = 0 -> v_p = 72.0759...
  const auto r = plan_scurve(rest(10, 450, 1000, 15000));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.profile.part, Part::II);
  const double thr = 1000.0 * 1000.0 / 15000.0;
  const double vp = (-thr + std::sqrt(thr * thr + 40000.0)) / 2.0;
  EXPECT_NEAR(r.profile.v_peak, vp, 1e-10);
  EXPECT_NEAR(r.profile.durations[0], 1000.0 / 15000.0, 1e-15);
  EXPECT_NEAR(r.profile.durations[1], vp / 1000.0 - 1000.0 / 15000.0, 1e-13);
}

TEST(ScurveReference, PartIIIRestToRestHand) {
  const auto r = plan_scurve(rest(600, 450, 1000, 15000));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.profile.part, Part::III);
  EXPECT_NEAR(r.profile.durations[3], (600.0 - 232.5) / 450.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.profile.v_peak, 450.0);
}

TEST(ScurveReference, NonzeroEnds) {
  struct Case {
    double L, vs, ve, f, a, j, t;
  };
  const Case cases[] = {
      {300, 200, 0, 450, 1000, 15000, 1.012962963},
      {300, 0, 200, 450, 1000, 15000, 1.012962963},
      {500, 450, 450, 450, 1000, 15000, 1.111111111},
      {120, 100, 400, 600, 1750, 30000, 0.368499903},
  };
  for (const auto& c : cases) {
    ScurveInput in{c.L, c.vs, c.ve, {c.f, c.a, c.j}};
    EXPECT_NEAR(plan_duration(in), c.t, 1e-9) << c.L << " " << c.vs << " " << c.ve;
  }
  // (120, 100 -> 400) lies in the transition part: R1 = 57.44 < L <= R2 = 139.35.
  const auto r = plan_scurve({120, 100, 400, {600, 1750, 30000}});
  EXPECT_EQ(r.profile.part, Part::I_II);
  EXPECT_GT(r.profile.durations[1], 0.0);   // acceleration side (larger change) has a hold
  EXPECT_DOUBLE_EQ(r.profile.durations[5], 0.0);
}

TEST(ScurveReference, ShorterThanDirectChangeGivesShortestDistance) {
  const auto r = plan_scurve({50, 300, 100, {450, 1000, 15000}});
  EXPECT_EQ(r.status, PlanStatus::ShorterThanDirectChange);
  // 300 -> 100: dv = 200 > a^2/J: T = a/J + dv/a = 0.26667 s, L = 200 * T = 53.333 mm
  EXPECT_NEAR(r.shortest_distance, 200.0 * (1.0 / 15.0 + 0.2), 1e-12);
  EXPECT_NE(r.error.message.find("53.333"), std::string::npos) << r.error.message;
  const auto stop = plan_scurve({50, 450, 0, {450, 1000, 15000}});
  EXPECT_EQ(stop.status, PlanStatus::ShorterThanDirectChange);
  EXPECT_NEAR(stop.shortest_distance, 116.25, 1e-12);
  EXPECT_NE(stop.error.message.find("0.516666667"), std::string::npos) << stop.error.message;
  // Exactly the shortest distance is feasible: just the deceleration side.
  const auto exact = plan_scurve({116.25, 450, 0, {450, 1000, 15000}});
  ASSERT_TRUE(exact.ok()) << exact.error.message;
  EXPECT_NEAR(exact.profile.duration, 0.516666667, 1e-9);
  EXPECT_DOUBLE_EQ(exact.profile.durations[0], 0.0);
}

TEST(ScurveReference, DegenerateCases) {
  // L = 0 at rest: an empty profile.
  auto r = plan_scurve(rest(0, 450, 1000, 15000));
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.profile.duration, 0.0);
  EXPECT_EQ(r.profile.sample(0.001).size(), 1u);
  // v_s = v_e = F: pure cruise.
  r = plan_scurve({90, 450, 450, {450, 1000, 15000}});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.profile.duration, 0.2, 1e-15);
  EXPECT_EQ(r.profile.part, Part::III);
  // F below a^2/J: a_max is never reached; no part II at all (R1 = R2 = R3).
  r = plan_scurve(rest(100, 50, 1000, 15000));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.profile.segmentation.R2, r.profile.segmentation.R3);
  EXPECT_EQ(r.profile.part, Part::III);
  EXPECT_DOUBLE_EQ(r.profile.durations[1], 0.0);
  EXPECT_NEAR(r.profile.durations[0], std::sqrt(50.0 / 15000.0), 1e-15);
  // Tiny distance.
  r = plan_scurve(rest(1e-9, 450, 1000, 15000));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.profile.duration, 4.0 * std::cbrt(1e-9 / 30000.0), 1e-15);
  EXPECT_NEAR(r.profile.at(r.profile.duration).s, 1e-9, 1e-18);
  // Equal nonzero ends, tiny distance: part I cubic with v0 > 0.
  r = plan_scurve({1e-6, 100, 100, {450, 1000, 15000}});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.profile.at(r.profile.duration).s, 1e-6, 1e-15);
  EXPECT_NEAR(r.profile.duration, 1e-8, 1e-12);
}

TEST(ScurveReference, SamplingIncludesExactEnd) {
  const auto r = plan_scurve(rest(80, 450, 1000, 15000));
  ASSERT_TRUE(r.ok());
  const auto samples = r.profile.sample(0.001);
  ASSERT_EQ(samples.size(), 638u);  // 0..0.636 s every 1 ms, then T = 0.636266916
  EXPECT_DOUBLE_EQ(samples.front().t, 0.0);
  EXPECT_DOUBLE_EQ(samples.back().t, r.profile.duration);
  EXPECT_NEAR(samples.back().s, 80.0, 1e-12);
  EXPECT_NEAR(samples[100].t, 0.1, 1e-15);
  EXPECT_FALSE(validate_sampling(1.0, 0.0).ok());
  EXPECT_FALSE(validate_sampling(1.0e6, 1e-9).ok());
  // The period's range is (0, 1000] s whatever the duration (a 1e300 s period used to pass).
  EXPECT_TRUE(validate_sampling(1.0, 1.0e3).ok());
  const auto huge = validate_sampling(1.0, 1.0e300);
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.message.find("(0, 1000] s, got 1e+300"), std::string::npos) << huge.message;
  EXPECT_TRUE(r.profile.sample(-1.0).empty());
}

TEST(ScurveReference, TimeAtPositionInvertsPosition) {
  const auto r = plan_scurve({300, 100, 50, {450, 1000, 15000}});
  ASSERT_TRUE(r.ok());
  for (double s : {0.0, 1e-6, 5.0, 100.0, 299.0, 300.0}) {
    const double t = r.profile.time_at_position(s);
    EXPECT_NEAR(r.profile.at(t).s, s, 1e-9) << s;
  }
}

TEST(ScurveReference, RestToRestDistanceInvertsDuration) {
  const MotionLimits lim{450, 1000, 15000};
  for (double L : {0.0, 1e-6, 3.0, 8.88888888888889, 50.0, 232.5, 1000.0}) {
    const double t = rest_to_rest_duration(L, lim);
    EXPECT_NEAR(rest_to_rest_distance(t, lim), L, 1e-9 * std::max(1.0, L)) << L;
  }
}

TEST(ScurveValidation, EveryBadFieldIsNamedWithItsRange) {
  const ScurveInput good{100, 0, 0, {450, 1000, 15000}};
  struct Bad {
    ScurveInput in;
    const char* field;
  };
  const double nan = std::nan("");
  const double inf = INFINITY;
  auto with = [&](auto mutate) {
    ScurveInput in = good;
    mutate(in);
    return in;
  };
  const Bad bad[] = {
      {with([](ScurveInput& i) { i.distance = -1; }), "distance"},
      {with([&](ScurveInput& i) { i.distance = nan; }), "distance"},
      {with([&](ScurveInput& i) { i.distance = inf; }), "distance"},
      {with([](ScurveInput& i) { i.start_velocity = -0.1; }), "start_velocity"},
      {with([](ScurveInput& i) { i.start_velocity = 451; }), "start_velocity"},
      {with([](ScurveInput& i) { i.end_velocity = 451; }), "end_velocity"},
      {with([&](ScurveInput& i) { i.end_velocity = nan; }), "end_velocity"},
      {with([](ScurveInput& i) { i.limits.max_velocity = 0; }), "max_velocity"},
      {with([&](ScurveInput& i) { i.limits.max_velocity = -inf; }), "max_velocity"},
      {with([](ScurveInput& i) { i.limits.max_acceleration = 0; }), "max_acceleration"},
      {with([&](ScurveInput& i) { i.limits.max_acceleration = nan; }), "max_acceleration"},
      {with([](ScurveInput& i) { i.limits.max_jerk = -5; }), "max_jerk"},
      {with([&](ScurveInput& i) { i.limits.max_jerk = inf; }), "max_jerk"},
  };
  for (const auto& b : bad) {
    const auto r = plan_scurve(b.in);
    EXPECT_EQ(r.status, PlanStatus::InvalidInput);
    EXPECT_EQ(r.error.field, b.field);
    EXPECT_NE(r.error.message.find(b.field), std::string::npos) << r.error.message;
    EXPECT_NE(r.error.message.find("must be a finite number in"), std::string::npos) << r.error.message;
  }
  const auto r = plan_scurve(with([](ScurveInput& i) { i.start_velocity = 451; }));
  EXPECT_EQ(r.error.message,
            "start_velocity: v_s (start velocity) must be a finite number in [0, 450] mm/s (0 to F), got 451");
  // The parts of the one error vocabulary (common/validation.hpp).
  EXPECT_EQ(r.error.label, "v_s (start velocity)");
  EXPECT_EQ(r.error.unit, "mm/s");
  EXPECT_EQ(r.error.range, "[0, 450]");
  EXPECT_EQ(r.error.value, "451");
}

}  // namespace
}  // namespace pickline::motion
