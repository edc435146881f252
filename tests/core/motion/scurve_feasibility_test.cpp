// What "shorter than the direct change" means (issue 8, section 7). A move shorter than L_min,
// the distance of the fastest direct change v_s -> v_e, has no acceleration-then-deceleration
// (7-segment) profile, and the planner says exactly that. It must not claim that no monotone
// motion exists: a motion that first slows down below v_s and then speeds up to v_e covers less
// than L_min with v >= 0 throughout. This test builds such a motion by construction (bisection
// on its lowest velocity, integrated segment by segment here) for the issue's example.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "pickline/motion/scurve.hpp"
#include "property_env.hpp"

namespace pickline::motion {
namespace {

// One velocity change with zero acceleration at both ends as (jerk, duration) segments: a ramp
// of the acceleration to a_p = min(a, sqrt(|dv| J)), a hold, a ramp back (written here from
// first principles, independent of the planner).
struct Segment {
  double jerk, duration;
};
std::array<Segment, 3> change(double v_from, double v_to, double a, double j) {
  const double dv = std::abs(v_to - v_from);
  const double sign = v_to >= v_from ? 1.0 : -1.0;
  const double ap = std::min(a, std::sqrt(dv * j));
  if (ap <= 0.0) return {Segment{0, 0}, Segment{0, 0}, Segment{0, 0}};
  const double ramp = ap / j;
  const double hold = dv / ap - ramp;
  return {Segment{sign * j, ramp}, Segment{0.0, std::max(hold, 0.0)}, Segment{-sign * j, ramp}};
}

struct State {
  double a{0}, v{0}, s{0};
};
// Exact integration of constant jerk over dt.
State advance(State x, double jerk, double dt) {
  return {x.a + jerk * dt, x.v + x.a * dt + 0.5 * jerk * dt * dt,
          x.s + x.v * dt + 0.5 * x.a * dt * dt + jerk * dt * dt * dt / 6.0};
}

// The slower-first motion: v_s -> v_m (down), then v_m -> v_e (up), v_m in [0, min(v_s, v_e)].
std::vector<Segment> slower_first(double vs, double vm, double ve, double a, double j) {
  std::vector<Segment> out;
  for (const Segment& s : change(vs, vm, a, j)) out.push_back(s);
  for (const Segment& s : change(vm, ve, a, j)) out.push_back(s);
  return out;
}

State run(const std::vector<Segment>& segments, double vs) {
  State x{0.0, vs, 0.0};
  for (const Segment& s : segments) x = advance(x, s.jerk, s.duration);
  return x;
}

// Distance of the direct change v_s -> v_e from the closed form (v_s + v_e)/2 T.
double direct_distance(double vs, double ve, double a, double j) {
  const double dv = std::abs(ve - vs);
  const double ap = std::min(a, std::sqrt(dv * j));
  const double t = ap <= 0.0 ? 0.0 : ap / j + dv / ap;
  return 0.5 * (vs + ve) * t;
}

// Finds v_m with distance(v_m) = L by bisection on [0, min(v_s, v_e)]; nullopt without a sign change.
std::optional<double> lowest_velocity_for(double length, double vs, double ve, double a, double j) {
  auto excess = [&](double vm) { return run(slower_first(vs, vm, ve, a, j), vs).s - length; };
  double lo = 0.0;
  double hi = std::min(vs, ve);
  if (!(excess(lo) <= 0.0 && excess(hi) >= 0.0)) return std::nullopt;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Checks the constructed motion: ends at L with v_e and a = 0, limits held, v >= 0 everywhere.
void expect_valid_slower_first(const ScurveInput& in, double vm) {
  const auto& l = in.limits;
  const auto segments = slower_first(in.start_velocity, vm, in.end_velocity, l.max_acceleration, l.max_jerk);
  State x{0.0, in.start_velocity, 0.0};
  double v_min = x.v;
  double s_prev = 0.0;
  for (const Segment& seg : segments) {
    ASSERT_GE(seg.duration, 0.0);
    ASSERT_LE(std::abs(seg.jerk), l.max_jerk);
    for (int k = 1; k <= 1000; ++k) {
      const State y = advance(x, seg.jerk, seg.duration * k / 1000.0);
      ASSERT_LE(std::abs(y.a), l.max_acceleration * (1 + 1e-12));
      ASSERT_LE(y.v, l.max_velocity);
      ASSERT_GE(y.v, -1e-9);
      ASSERT_GE(y.s, s_prev - 1e-12) << "position must not go back (monotone motion)";
      s_prev = y.s;
      v_min = std::min(v_min, y.v);
    }
    x = advance(x, seg.jerk, seg.duration);
  }
  EXPECT_NEAR(x.s, in.distance, 1e-9 * in.distance);
  EXPECT_NEAR(x.v, in.end_velocity, 1e-9 * l.max_velocity);
  EXPECT_NEAR(x.a, 0.0, 1e-9 * l.max_acceleration);
  EXPECT_LT(v_min, std::min(in.start_velocity, in.end_velocity));  // it really slows down first
}

TEST(ScurveFeasibility, TheIssuesExampleHasAMonotoneSlowerFirstMotion) {
  ScurveInput in{27.7278, 8.9368, 232.0389, {453.79, 1923.10, 16593.30}};
  const auto& l = in.limits;
  // L_min by hand: dv = 223.1021 mm/s > a^2/J = 222.8771 mm/s, so the change holds a_max:
  // T = a/J + dv/a = 0.115896 + 0.116012 = 0.231908 s; L_min = (v_s + v_e)/2 T = 27.9421 mm.
  const double dv = in.end_velocity - in.start_velocity;
  ASSERT_GT(dv, l.max_acceleration * l.max_acceleration / l.max_jerk);
  const double t_direct = l.max_acceleration / l.max_jerk + dv / l.max_acceleration;
  const double l_min = 0.5 * (in.start_velocity + in.end_velocity) * t_direct;
  EXPECT_NEAR(l_min, 27.9420812, 1e-6);
  EXPECT_NEAR(l_min, direct_distance(in.start_velocity, in.end_velocity, l.max_acceleration, l.max_jerk), 1e-12);
  ASSERT_LT(in.distance, l_min);

  // The planner refuses it with the 7-segment wording and the shortest distance.
  const PlanResult r = plan_scurve(in);
  ASSERT_EQ(r.status, PlanStatus::ShorterThanDirectChange);
  EXPECT_NEAR(r.shortest_distance, l_min, 1e-12);
  EXPECT_EQ(r.error.field, "distance");
  EXPECT_NE(r.error.message.find("no acceleration-then-deceleration (7-segment) profile exists"), std::string::npos)
      << r.error.message;
  EXPECT_NE(r.error.message.find("27.9420812"), std::string::npos) << r.error.message;
  EXPECT_EQ(r.error.message.find("monotone"), std::string::npos) << r.error.message;
  EXPECT_EQ(r.error.message.find('\n'), std::string::npos);

  // And yet a monotone motion exists: slow down to v_m, then speed up to v_e.
  const auto vm = lowest_velocity_for(in.distance, in.start_velocity, in.end_velocity, l.max_acceleration, l.max_jerk);
  ASSERT_TRUE(vm.has_value()) << "no slower-first motion of this length";
  EXPECT_NEAR(*vm, 1.11956, 1e-4);  // docs/scurve.md quotes it
  EXPECT_LT(*vm, in.start_velocity);
  expect_valid_slower_first(in, *vm);
}

TEST(ScurveFeasibility, RandomShortMovesAreRefusedWithTheSevenSegmentWording) {
  // Distances between the shortest slower-first motion (dipping to v = 0) and L_min: a monotone
  // motion exists (built here), the 7-segment planner refuses, and says why in those words.
  std::mt19937_64 rng(pickline::testing::property_seed() + 7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t cases = pickline::testing::property_cases(500);
  std::size_t built = 0;
  for (std::size_t c = 0; built < cases && c < 100 * cases; ++c) {
    ScurveInput in;
    in.limits = {100 + 900 * u(rng), 500 + 3000 * u(rng), 5000 + 5e4 * u(rng)};
    in.start_velocity = in.limits.max_velocity * u(rng);
    in.end_velocity = in.limits.max_velocity * u(rng);
    const auto& l = in.limits;
    const double l_min = direct_distance(in.start_velocity, in.end_velocity, l.max_acceleration, l.max_jerk);
    const double l_dip =
        run(slower_first(in.start_velocity, 0.0, in.end_velocity, l.max_acceleration, l.max_jerk), in.start_velocity).s;
    if (!(l_dip < l_min * (1.0 - 1e-6))) continue;  // no room below L_min (e.g. v_s or v_e = 0)
    in.distance = l_dip + (l_min - l_dip) * (0.01 + 0.98 * u(rng));
    SCOPED_TRACE(::testing::Message() << "case " << c << " L=" << in.distance << " vs=" << in.start_velocity
                                      << " ve=" << in.end_velocity);
    const PlanResult r = plan_scurve(in);
    ASSERT_EQ(r.status, PlanStatus::ShorterThanDirectChange);
    ASSERT_NE(r.error.message.find("(7-segment) profile"), std::string::npos) << r.error.message;
    ASSERT_EQ(r.error.message.find("monotone"), std::string::npos) << r.error.message;
    const auto vm = lowest_velocity_for(in.distance, in.start_velocity, in.end_velocity, l.max_acceleration, l.max_jerk);
    ASSERT_TRUE(vm.has_value());
    expect_valid_slower_first(in, *vm);
    if (::testing::Test::HasFatalFailure()) return;
    ++built;
  }
  EXPECT_EQ(built, cases) << "the generator must produce moves in the gap (about 1 draw in 13 does)";
}

}  // namespace
}  // namespace pickline::motion
