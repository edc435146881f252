// Timing inside a rest-to-rest S-curve and the minimum-time bounds from rest
// (pickline/motion/rest_to_rest_timing.hpp). Expectations come from elsewhere: the planned
// profile's own state evaluated by bisection (ScurveProfile::at), step-by-step integration of the
// jerk, and hand values with Table 1 (a): F = 450, a = 1000, J = 15000, L = 80 mm:
//   v_p = (sqrt((a^2/J)^2 + 4 a L) - a^2/J)/2 = 251.46679151 mm/s, t1 = a/J = 1/15 s,
//   v1 = J t1^2/2 = 33.333 mm/s, s1 = J t1^3/6 = 0.740741 mm; h = 20 mm lies in phase 2:
//   t(20) = t1 + (-v1 + sqrt(v1^2 + 2 a (20 - s1)))/a = 0.23240525407965 s.
//   Apex (turn at the top without resting): side to v, then jerk -J to -a and hold; bisection
//   (in Python) on v gives v = 251.79172045 mm/s, t = 0.60358344090473 s.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pickline/motion/rest_to_rest_timing.hpp"
#include "property_env.hpp"

namespace pickline::motion {
namespace {

const MotionLimits kTable1a{450.0, 1000.0, 15000.0};

TEST(RestToRestTiming, HandValuesTable1a) {
  EXPECT_NEAR(rest_to_rest_time_at_position(80.0, 20.0, kTable1a), 0.23240525407965462, 1e-12);
  // Symmetry: passing L - h takes T - t(h).
  EXPECT_NEAR(rest_to_rest_time_at_position(80.0, 60.0, kTable1a), 0.636266916354502 - 0.23240525407965462, 1e-12);
  // Full throttle reaches 20 mm at the same instant (the rise is at full throttle until phase 3).
  EXPECT_NEAR(full_throttle_time(20.0, kTable1a), 0.23240525407965462, 1e-12);
  EXPECT_NEAR(apex_arrival_time(80.0, kTable1a), 0.6035834409047262, 1e-9);
  // Phase 1: s = J t^3 / 6.
  EXPECT_NEAR(rest_to_rest_time_at_position(80.0, 0.5, kTable1a), std::cbrt(6.0 * 0.5 / 15000.0), 1e-14);
  // Cruise (L = 600 > R3 = 232.5): side time 2/15 + 0.45 - ... t = (a/J + F/a) + (s - R3/2)/F.
  EXPECT_NEAR(rest_to_rest_time_at_position(600.0, 300.0, kTable1a), (1.0 / 15.0 + 0.45) + (300.0 - 116.25) / 450.0,
              1e-12);
  // Ends: exactly 0 and exactly the rest-to-rest duration.
  EXPECT_EQ(rest_to_rest_time_at_position(80.0, 0.0, kTable1a), 0.0);
  EXPECT_EQ(rest_to_rest_time_at_position(80.0, 80.0, kTable1a), rest_to_rest_duration(80.0, kTable1a));
  EXPECT_EQ(rest_to_rest_time_at_position(80.0, 95.0, kTable1a), rest_to_rest_duration(80.0, kTable1a));
  EXPECT_EQ(rest_to_rest_time_at_position(0.0, 0.0, kTable1a), 0.0);
}

// Full throttle by explicit integration of the jerk in small steps (independent of the closed
// forms): j = +J while a < a_max and the velocity can still level off at F, then -J, then cruise.
double integrate_full_throttle(double t_end, const MotionLimits& l) {
  const double dt = 1e-6;
  double a = 0.0, v = 0.0, s = 0.0;
  for (double t = 0.0; t < t_end - 0.5 * dt; t += dt) {
    double j = 0.0;
    const double v_leveled = v + a * a / (2.0 * l.max_jerk);  // velocity if we ramp a to 0 now
    if (v_leveled < l.max_velocity - 1e-12) j = a < l.max_acceleration ? l.max_jerk : 0.0;
    else j = a > 0.0 ? -l.max_jerk : 0.0;
    const double a1 = std::clamp(a + j * dt, 0.0, l.max_acceleration);
    const double jj = (a1 - a) / dt;
    s += v * dt + 0.5 * a * dt * dt + jj * dt * dt * dt / 6.0;
    v += a * dt + 0.5 * jj * dt * dt;
    a = a1;
  }
  return s;
}

TEST(RestToRestTiming, FullThrottleMatchesIntegratedJerk) {
  for (double t : {0.03, 0.0666, 0.2, 0.45, 0.5, 0.6, 1.2}) {
    EXPECT_NEAR(full_throttle_distance(t, kTable1a), integrate_full_throttle(t, kTable1a), 2e-3) << t;
  }
  const MotionLimits low_f{50.0, 1000.0, 15000.0};  // F < a^2/J: no constant-acceleration phase
  for (double t : {0.02, 0.05, 0.1, 0.3}) {
    EXPECT_NEAR(full_throttle_distance(t, low_f), integrate_full_throttle(t, low_f), 2e-3) << t;
  }
}

TEST(RestToRestTimingProperty, AgreesWithPlannedProfiles) {
  std::mt19937_64 rng(testing::property_seed());
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, u01(rng)); };
  const std::size_t cases = testing::property_cases(20000);
  for (std::size_t c = 0; c < cases; ++c) {
    MotionLimits l{log_uniform(10.0, 3000.0), log_uniform(100.0, 30000.0), log_uniform(1000.0, 1.0e6)};
    ScurveInput in;
    in.distance = log_uniform(1e-3, 2000.0);
    in.limits = l;
    const PlanResult r = plan_scurve(in);
    ASSERT_TRUE(r.ok());
    const ScurveProfile& p = r.profile;
    const double h = in.distance * u01(rng);
    // Independent: bisection on the profile's evaluated position.
    const double t_ref = p.time_at_position(h);
    const double t = rest_to_rest_time_at_position(in.distance, h, l);
    ASSERT_NEAR(t, t_ref, 1e-9 * std::max(1.0, p.duration)) << "case " << c << " L=" << in.distance << " h=" << h;
    ASSERT_NEAR(p.at(t).s, h, 1e-9 * std::max(1.0, in.distance)) << c;
    // Full throttle is ahead of (or level with) every admissible motion from rest, here the
    // rest-to-rest profile, at every instant; so its time to h is no later.
    const double tau = p.duration * u01(rng);
    ASSERT_LE(p.at(tau).s, full_throttle_distance(tau, l) + 1e-9 * std::max(1.0, in.distance)) << c;
    ASSERT_LE(full_throttle_time(h, l), t + 1e-12 * std::max(1.0, t)) << c;
    ASSERT_NEAR(full_throttle_distance(full_throttle_time(h, l), l), h, 1e-9 * std::max(1.0, h)) << c;
    // The apex arrival (no rest at the end) lies between full throttle and rest-to-rest.
    const double apex = apex_arrival_time(in.distance, l);
    ASSERT_LE(apex, p.duration + 1e-12 * p.duration) << c;
    ASSERT_GE(apex, full_throttle_time(in.distance, l) - 1e-12 * p.duration) << c;
  }
}

}  // namespace
}  // namespace pickline::motion
