// Seeded random property tests of the S-curve planner (PICKLINE_SEED, PICKLINE_CASES; default
// 100,000 cases). For every case: limits held at the 1 ms samples and at the segment ends,
// s(T) = L and v(T) = v_e within 1e-9 relative, a and v continuous at every boundary, and the
// duration equal to an independent time-optimal computation (bisection on the peak velocity).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pickline/motion/scurve.hpp"
#include "property_env.hpp"

namespace pickline::motion {
namespace {

constexpr double kRel = 1e-9;

// Independent reference: the fastest velocity change v0 -> v1 with zero end accelerations,
// written from first principles (time to ramp the acceleration, then hold it).
struct Side {
  double time, distance;
};
Side reference_side(double v0, double v1, double dv, double a, double j) {
  // Peak acceleration actually used: a itself, or sqrt(dv J) if dv is too small to reach it.
  const double ap = std::min(a, std::sqrt(dv * j));
  const double time = ap <= 0 ? 0.0 : ap / j + dv / ap;
  return {time, 0.5 * (v0 + v1) * time};
}

// Time-optimal duration by bisection on the peak velocity v_p = v_high + r, r in [0, F - v_high]
// (bisecting on the rise r keeps the digits of tiny velocity changes).
double reference_duration(const ScurveInput& in) {
  const auto& l = in.limits;
  const double vh = std::max(in.start_velocity, in.end_velocity);
  auto sides = [&](double r) {
    const Side s1 = reference_side(in.start_velocity, vh + r, r + (vh - in.start_velocity), l.max_acceleration,
                                   l.max_jerk);
    const Side s2 = reference_side(vh + r, in.end_velocity, r + (vh - in.end_velocity), l.max_acceleration,
                                   l.max_jerk);
    return Side{s1.time + s2.time, s1.distance + s2.distance};
  };
  double lo = 0.0;
  double hi = l.max_velocity - vh;
  if (sides(hi).distance <= in.distance) return sides(hi).time + (in.distance - sides(hi).distance) / l.max_velocity;
  for (int i = 0; i < 2000 && hi - lo > 0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (sides(mid).distance < in.distance ? lo : hi) = mid;
  }
  return sides(0.5 * (lo + hi)).time;
}

ScurveInput random_input(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, u01(rng)); };
  ScurveInput in;
  in.limits.max_velocity = log_uniform(10.0, 3000.0);
  in.limits.max_acceleration = log_uniform(100.0, 30000.0);
  in.limits.max_jerk = log_uniform(1000.0, 1.0e6);
  const double f = in.limits.max_velocity;
  auto pick_velocity = [&]() {
    const double r = u01(rng);
    if (r < 0.3) return 0.0;
    if (r < 0.4) return f;
    return f * u01(rng);
  };
  in.start_velocity = pick_velocity();
  in.end_velocity = pick_velocity();
  const auto seg = segment_displacement(in.start_velocity, in.end_velocity, in.limits);
  // Distances spread over every part, with some exactly on the thresholds.
  const double r = u01(rng);
  if (r < 0.05) in.distance = seg.shortest_distance;
  else if (r < 0.08) in.distance = seg.R1;
  else if (r < 0.11) in.distance = seg.R2;
  else if (r < 0.14) in.distance = seg.R3;
  else in.distance = seg.shortest_distance + log_uniform(1e-6, 1.0) * 3.0 * std::max(seg.R3, 1.0);
  return in;
}

void check_state_limits(const ProfileState& s, const ScurveInput& in, const char* where) {
  const auto& l = in.limits;
  ASSERT_LE(std::abs(s.j), l.max_jerk * (1 + kRel)) << where << " t=" << s.t;
  ASSERT_LE(std::abs(s.a), l.max_acceleration * (1 + kRel)) << where << " t=" << s.t;
  ASSERT_LE(s.v, l.max_velocity * (1 + kRel)) << where << " t=" << s.t;
  ASSERT_GE(s.v, -kRel * l.max_velocity) << where << " t=" << s.t;
}

TEST(ScurveProperty, RandomCasesHoldLimitsEndsContinuityAndOptimality) {
  const auto seed = pickline::testing::property_seed();
  const auto cases = pickline::testing::property_cases(100'000);
  std::mt19937_64 rng(seed);
  std::size_t parts[4] = {0, 0, 0, 0};
  for (std::size_t c = 0; c < cases; ++c) {
    const ScurveInput in = random_input(rng);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " case " << c << " L=" << in.distance
                                      << " vs=" << in.start_velocity << " ve=" << in.end_velocity
                                      << " F=" << in.limits.max_velocity << " a=" << in.limits.max_acceleration
                                      << " J=" << in.limits.max_jerk);
    const auto r = plan_scurve(in);
    ASSERT_TRUE(r.ok()) << r.error.message;
    const auto& p = r.profile;
    ++parts[static_cast<int>(p.part)];
    const double scale_s = std::max(in.distance, 1e-9);
    const double f = in.limits.max_velocity;

    // Durations non-negative, sum to the total.
    double sum = 0;
    for (double d : p.durations) {
      ASSERT_GE(d, 0.0);
      sum += d;
    }
    ASSERT_NEAR(sum, p.duration, 1e-12 * std::max(1.0, p.duration));

    // End conditions.
    const ProfileState end = p.at(p.duration);
    ASSERT_NEAR(end.s, in.distance, kRel * scale_s);
    ASSERT_NEAR(end.v, in.end_velocity, kRel * f);

    // Continuity: integrate each segment independently from the previous boundary and compare
    // with the next boundary (a and v must join; a = 0 at the cruise and at both ends).
    ProfileState s = p.boundaries[0];
    ASSERT_EQ(s.a, 0.0);
    ASSERT_EQ(s.v, in.start_velocity);
    for (int k = 0; k < 7; ++k) {
      const double dt = p.durations[k];
      const double jk = p.jerks[k];
      const ProfileState next{s.t + dt, jk, s.a + jk * dt, s.v + s.a * dt + 0.5 * jk * dt * dt,
                              s.s + s.v * dt + 0.5 * s.a * dt * dt + jk * dt * dt * dt / 6.0};
      ASSERT_NEAR(next.a, p.boundaries[k + 1].a, kRel * in.limits.max_acceleration) << "boundary " << k + 1;
      ASSERT_NEAR(next.v, p.boundaries[k + 1].v, kRel * f) << "boundary " << k + 1;
      ASSERT_NEAR(next.s, p.boundaries[k + 1].s, kRel * scale_s) << "boundary " << k + 1;
      check_state_limits(p.boundaries[k + 1], in, "boundary");
      check_state_limits(next, in, "segment end");
      s = p.boundaries[k + 1];
    }

    // Limits at the 1 ms samples (coarser for very long profiles, at most 20,000 samples).
    const double period = std::max(0.001, p.duration / 20000.0);
    for (const auto& st : p.sample(period)) check_state_limits(st, in, "sample");

    // Time-optimal: equals the independent bisection on the peak velocity.
    const double ref = reference_duration(in);
    ASSERT_NEAR(p.duration, ref, 1e-9 * std::max(1.0, ref));
    // And the closed-form rest-to-rest fast path agrees.
    if (in.start_velocity == 0.0 && in.end_velocity == 0.0) {
      ASSERT_NEAR(rest_to_rest_duration(in.distance, in.limits), p.duration, 1e-9 * std::max(1.0, ref));
    }
  }
  // The generator must reach every part, or the test proves less than it says.
  for (int k = 0; k < 4; ++k) EXPECT_GT(parts[k], cases / 50) << "part index " << k;
}

// L_min from the test's own closed form: the fastest direct change v_low -> v_high
// (reference_side above), not the implementation's segmentation.
double reference_shortest_distance(const ScurveInput& in) {
  const double lo = std::min(in.start_velocity, in.end_velocity);
  const double hi = std::max(in.start_velocity, in.end_velocity);
  return reference_side(lo, hi, hi - lo, in.limits.max_acceleration, in.limits.max_jerk).distance;
}

TEST(ScurveProperty, ShorterThanMinimumIsInfeasibleAndNamesTheDistance) {
  std::mt19937_64 rng(pickline::testing::property_seed() + 1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto cases = pickline::testing::property_cases(100'000) / 10;
  std::size_t checked = 0;
  for (std::size_t c = 0; c < cases; ++c) {
    ScurveInput in;
    in.limits = {100 + 900 * u01(rng), 500 + 5000 * u01(rng), 5000 + 1e5 * u01(rng)};
    in.start_velocity = in.limits.max_velocity * u01(rng);
    in.end_velocity = in.limits.max_velocity * u01(rng);
    const double l_min = reference_shortest_distance(in);
    if (l_min < 1e-6) continue;
    ++checked;
    in.distance = l_min * (1.0 - 1e-6 - 0.99 * u01(rng));
    const auto r = plan_scurve(in);
    ASSERT_EQ(r.status, PlanStatus::ShorterThanDirectChange);
    ASSERT_NEAR(r.shortest_distance, l_min, 1e-12 * std::max(1.0, l_min));
    ASSERT_EQ(r.error.field, "distance");
    // Just above the independent L_min the direct change is a valid profile.
    in.distance = l_min * (1.0 + 1e-9);
    ASSERT_TRUE(plan_scurve(in).ok()) << "L = L_min (1 + 1e-9) must be feasible, L_min = " << l_min;
  }
  EXPECT_GT(checked, cases / 2);
}

TEST(ScurveProperty, DurationIsMonotoneInDistance) {
  // Time-optimality implies T(L) is increasing: a longer move never takes less time.
  std::mt19937_64 rng(pickline::testing::property_seed() + 2);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int c = 0; c < 2000; ++c) {
    const MotionLimits lim{50 + 1000 * u01(rng), 200 + 5000 * u01(rng), 2000 + 1e5 * u01(rng)};
    double prev = 0;
    for (double L = 0.01; L < 2000; L *= 1.07) {
      const double t = rest_to_rest_duration(L, lim);
      ASSERT_GT(t, prev);
      prev = t;
    }
  }
}

}  // namespace
}  // namespace pickline::motion

namespace pickline::motion {
namespace {

TEST(ScurveProperty, FullAllowedRangesNeverGiveAWrongProfile) {
  // Log-uniform over every range validate() accepts (1e-6 .. 1e7 mm/s, .. 1e10 mm/s^2, .. 1e13
  // mm/s^3, L from 1e-12 to 1e9 mm): either infeasible (and then truly shorter than L_min) or a
  // profile that ends at L and v_e within 1e-9 relative and holds the limits at every boundary.
  std::mt19937_64 rng(pickline::testing::property_seed() + 3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto lu = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
  const auto cases = pickline::testing::property_cases(100'000) * 2;
  std::size_t feasible = 0;
  for (std::size_t c = 0; c < cases; ++c) {
    ScurveInput in;
    in.limits = {lu(kMinLimit, kMaxVelocityLimit), lu(kMinLimit, kMaxAccelerationLimit), lu(kMinLimit, kMaxJerkLimit)};
    const double f = in.limits.max_velocity;
    double r = u(rng);
    in.start_velocity = r < 0.3 ? 0.0 : (r < 0.4 ? f : f * u(rng));
    r = u(rng);
    in.end_velocity = r < 0.3 ? 0.0 : (r < 0.4 ? f : f * u(rng));
    in.distance = u(rng) < 0.1 ? 0.0 : lu(1e-12, kMaxDistance);
    SCOPED_TRACE(::testing::Message() << "case " << c << " L=" << in.distance << " vs=" << in.start_velocity
                                      << " ve=" << in.end_velocity << " F=" << f);
    const auto res = plan_scurve(in);
    // Independent L_min (closed form in this test); 1e-12 relative is the planner's documented slack.
    const double l_min = reference_shortest_distance(in);
    if (res.status == PlanStatus::ShorterThanDirectChange) {
      ASSERT_LT(in.distance, l_min * (1.0 + 1e-9));
      continue;
    }
    ASSERT_TRUE(res.ok()) << res.error.message;
    ASSERT_GE(in.distance, l_min * (1.0 - 1e-9)) << "planned a move shorter than L_min = " << l_min;
    ++feasible;
    const auto end = res.profile.at(res.profile.duration);
    ASSERT_TRUE(std::isfinite(res.profile.duration));
    ASSERT_NEAR(end.s, in.distance, 1e-9 * in.distance);
    ASSERT_NEAR(end.v, in.end_velocity, 1e-9 * f);
    for (const auto& b : res.profile.boundaries) {
      ASSERT_LE(std::abs(b.a), in.limits.max_acceleration * (1 + 1e-9));
      ASSERT_LE(b.v, f * (1 + 1e-9));
      ASSERT_GE(b.v, -1e-9 * f);
    }
  }
  EXPECT_GT(feasible, cases / 4);
}

TEST(ScurveReference, DistanceJustBelowATinyMinimumIsInfeasible) {
  // Found by the full-range test: an absolute 1e-12 mm slack let L = 0.6 L_min (L_min ~ 2e-12 mm) through
  // with a profile of length L_min. The slack is relative now.
  ScurveInput in{0.0, 2.19577e-05, 0.0, {0.000127282, 151384, 2.59874e9}};
  const auto seg = segment_displacement(in.start_velocity, in.end_velocity, in.limits);
  in.distance = 0.6 * seg.shortest_distance;
  EXPECT_EQ(plan_scurve(in).status, PlanStatus::ShorterThanDirectChange);
  in.distance = seg.shortest_distance * (1.0 - 1e-13);
  const auto r = plan_scurve(in);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.profile.at(r.profile.duration).s, in.distance, 1e-9 * in.distance);
}

}  // namespace
}  // namespace pickline::motion
