// "Reach this position and velocity at time T" (pickline/motion/synchronized_profile.hpp).
// Independent expectations:
//  - the end state is checked by integrating the profile's jerk in the test (the jerk switches are
//    located by bisection on at(t).jerk, never read from the profile's boundary table);
//  - the minimum time is compared with a brute-force search over the family written here from
//    first principles (a 100,000-cell scan of the cruise velocity for roots of "distance without
//    cruise = d", bisection, plus the cruise-at-+-F candidates), and with motion::plan_scurve /
//    rest_to_rest_duration where those apply (monotone moves);
//  - a blocked duration is confirmed by the scan finding no cruise velocity that gives it;
//  - hand values (Table 1 (a): F 450, a 1000, J 15000, a^2/J = 66.67 mm/s):
//      turn round on the spot, +100 -> -100 mm/s, d = 0: one change of 200 mm/s, a/J + 200/a = 4/15 s
//      the same through a stop and a rest: 2 (a/J + 100/a) = 1/3 s
//      rest to rest 100 mm: rest_to_rest_duration = 0.702626134 s (part II)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pickline/motion/scurve.hpp"
#include "pickline/motion/synchronized_profile.hpp"
#include "property_env.hpp"

namespace pickline::motion {
namespace {

const MotionLimits kTable1a{450.0, 1000.0, 15000.0};

AxisMoveInput axis(double p0, double v0, double pT, double vT, MotionLimits l = kTable1a) {
  AxisMoveInput in;
  in.start_position = p0;
  in.start_velocity = v0;
  in.target_position = pT;
  in.target_velocity = vT;
  in.limits = l;
  return in;
}

// ---- independent reference of the family (peak acceleration form of a velocity change) ----
struct Ref {
  double v0, vT, d, f, a, j;
  static double change_time(double dv, double a, double j) {
    dv = std::abs(dv);
    if (dv == 0.0) return 0.0;
    const double ap = std::min(a, std::sqrt(dv * j));  // peak acceleration actually reached
    return ap / j + dv / ap;
  }
  double g(double v) const { return change_time(v - v0, a, j) + change_time(vT - v, a, j); }
  double s(double v) const {
    return 0.5 * (v0 + v) * change_time(v - v0, a, j) + 0.5 * (v + vT) * change_time(vT - v, a, j);
  }
  double duration(double v) const { return g(v) + (d - s(v)) / v; }
  bool admissible(double v) const { return v != 0.0 && (d - s(v)) / v >= 0.0; }
};

Ref ref_of(const AxisMoveInput& in) {
  return {in.start_velocity, in.target_velocity, in.target_position - in.start_position, in.limits.max_velocity,
          in.limits.max_acceleration, in.limits.max_jerk};
}

// Minimum duration over the family by brute force.
double brute_min_time(const Ref& r) {
  constexpr int kCells = 100000;
  double best = std::numeric_limits<double>::infinity();
  auto consider_root = [&](double lo, double hi) {
    double rlo = r.s(lo) - r.d;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      const double rm = r.s(mid) - r.d;
      if ((rm < 0) == (rlo < 0)) {
        lo = mid;
        rlo = rm;
      } else {
        hi = mid;
      }
    }
    best = std::min(best, r.g(0.5 * (lo + hi)));
  };
  double prev_v = -r.f, prev = r.s(prev_v) - r.d;
  // The special velocities where s has kinks are exact grid candidates too.
  for (double v : {r.v0, r.vT, -r.f, r.f})
    if (std::abs(r.s(v) - r.d) <= 1e-12 * (1 + std::abs(r.d))) best = std::min(best, r.g(v));
  for (int i = 1; i <= kCells; ++i) {
    const double v = -r.f + 2.0 * r.f * i / kCells;
    const double cur = r.s(v) - r.d;
    if ((cur < 0) != (prev < 0)) consider_root(prev_v, v);
    prev_v = v;
    prev = cur;
  }
  // s has square-root kinks at v0 and vT: scan +-1 % of F around them 1000 times finer.
  for (double c : {r.v0, r.vT}) {
    const double lo = std::max(c - 0.01 * r.f, -r.f), hi = std::min(c + 0.01 * r.f, r.f);
    double pv = lo, pr = r.s(lo) - r.d;
    for (int i = 1; i <= 20000; ++i) {
      const double v = lo + (hi - lo) * i / 20000;
      const double cur = r.s(v) - r.d;
      if ((cur < 0) != (pr < 0)) consider_root(pv, v);
      pv = v;
      pr = cur;
    }
  }
  if (std::abs(r.s(0.0) - r.d) <= 1e-12 * (1 + std::abs(r.d))) best = std::min(best, r.g(0.0));  // rest at 0
  // Cruising at an end velocity (one change only, plus cruise) is the end of a piece that can be
  // narrower than a scan cell (s has a square-root kink there).
  for (double v : {r.v0, r.vT})
    if (r.admissible(v)) best = std::min(best, r.duration(v));
  if (r.admissible(r.f)) best = std::min(best, r.duration(r.f));
  if (r.admissible(-r.f)) best = std::min(best, r.duration(-r.f));
  return best;
}

// Does some cruise velocity of the family give duration T (scan for a sign change of
// duration(v) - T between admissible neighbours, or a root with g = T)?
bool brute_reaches(const Ref& r, double T) {
  constexpr int kCells = 200000;
  double prev_v = -r.f;
  bool prev_ok = r.admissible(prev_v);
  double prev = prev_ok ? r.duration(prev_v) - T : 0.0;
  for (int i = 1; i <= kCells; ++i) {
    const double v = -r.f + 2.0 * r.f * i / kCells;
    const bool ok = r.admissible(v);
    const double cur = ok ? r.duration(v) - T : 0.0;
    if (ok && std::abs(cur) <= 1e-6 * T) return true;
    if (ok && prev_ok && (cur < 0) != (prev < 0)) return true;
    prev_v = v;
    prev_ok = ok;
    prev = cur;
  }
  return false;
}

// Integrates the profile's jerk sequence (segment durations and jerks, rests included) from its
// start state in steps of at most 1 ms, without its boundary table; returns the end state and
// checks at(t) against the integration at every step.
struct EndState {
  double p, v, a;
};
EndState integrate(const AxisProfile& prof, const std::string& label) {
  double p = prof.input.start_position, v = prof.input.start_velocity, a = 0.0, t = 0.0;
  const double scale = std::max({1.0, std::abs(prof.input.start_position), std::abs(prof.input.target_position)});
  auto run = [&](double duration, double jerk) {
    double left = duration;
    while (left > 0.0) {
      const double dt = std::min(left, 1e-3);
      p += (v + (0.5 * a + jerk * dt / 6.0) * dt) * dt;
      v += (a + 0.5 * jerk * dt) * dt;
      a += jerk * dt;
      t += dt;
      left -= dt;
      const AxisSample s = prof.at(t);
      EXPECT_NEAR(s.position, p, 1e-9 * scale) << label << " t=" << t;
      EXPECT_NEAR(s.velocity, v, 1e-9 * std::max(1.0, prof.input.limits.max_velocity)) << label << " t=" << t;
    }
  };
  run(prof.rest_before, 0.0);
  for (int k = 0; k < 7; ++k) run(prof.durations[k], prof.jerks[k]);
  run(prof.rest_after, 0.0);
  EXPECT_NEAR(t, prof.duration, 1e-12 * std::max(1.0, prof.duration)) << label;
  return {p, v, a};
}

void check_profile(const AxisProfile& prof, double T, const std::string& label) {
  const AxisMoveInput& in = prof.input;
  const double scale = std::max({1.0, std::abs(in.start_position), std::abs(in.target_position)});
  ASSERT_NEAR(prof.duration, T, 1e-12 * std::max(1.0, T)) << label;
  const EndState e = integrate(prof, label);
  ASSERT_NEAR(e.p, in.target_position, 1e-9 * scale) << label;
  ASSERT_NEAR(e.v, in.target_velocity, 1e-9 * std::max(1.0, in.limits.max_velocity)) << label;
  ASSERT_NEAR(e.a, 0.0, 1e-9 * in.limits.max_acceleration) << label;
  const AxisSample end = prof.at(T);
  ASSERT_NEAR(end.position, in.target_position, 1e-9 * scale) << label;
  ASSERT_NEAR(end.velocity, in.target_velocity, 1e-9 * std::max(1.0, in.limits.max_velocity)) << label;
  const AxisSample start = prof.at(0.0);
  ASSERT_EQ(start.position, in.start_position) << label;
  ASSERT_EQ(start.velocity, in.start_velocity) << label;
  // Limits at 1 ms samples and on both sides of every segment end.
  std::vector<double> ts;
  for (const AxisSample& s : prof.sample(1e-3)) ts.push_back(s.t);
  for (const AxisSample& b : prof.boundaries) {
    ts.push_back(b.t);
    ts.push_back(std::max(b.t - 1e-9, 0.0));
    ts.push_back(std::min(b.t + 1e-9, T));
  }
  const MotionLimits& l = in.limits;
  for (double t : ts) {
    const AxisSample s = prof.at(t);
    ASSERT_LE(std::abs(s.velocity), l.max_velocity * (1 + 1e-9)) << label << " t=" << t;
    ASSERT_LE(std::abs(s.acceleration), l.max_acceleration * (1 + 1e-9)) << label << " t=" << t;
    ASSERT_LE(std::abs(s.jerk), l.max_jerk * (1 + 1e-9)) << label << " t=" << t;
  }
}

TEST(SynchronizedAxis, HandValues) {
  // Turn round on the spot.
  AxisPlanResult r = plan_axis(axis(5.0, 100.0, 5.0, -100.0));
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_NEAR(r.profile.duration, 4.0 / 15.0, 1e-12);
  check_profile(r.profile, 4.0 / 15.0, "turn");
  // Slightly longer is blocked for this family; through a stop and a rest it is 1/3 s and more.
  EXPECT_EQ(plan_axis(axis(5.0, 100.0, 5.0, -100.0), 0.3).status, SyncStatus::DurationBlocked);
  EXPECT_NEAR(r.durations.intervals[1].lo, 1.0 / 3.0, 1e-12);
  r = plan_axis(axis(5.0, 100.0, 5.0, -100.0), 0.5);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.profile.cruise_velocity, 0.0);
  check_profile(r.profile, 0.5, "turn via rest");
  // Rest to rest.
  r = plan_axis(axis(0.0, 0.0, -100.0, 0.0));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.profile.duration, rest_to_rest_duration(100.0, kTable1a), 1e-12);
  EXPECT_NEAR(r.profile.duration, 0.702626134, 1e-9);
  // Nothing to do.
  r = plan_axis(axis(3.0, 0.0, 3.0, 0.0));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.profile.duration, 0.0);
}

TEST(SynchronizedAxis, MonotoneMovesEqualTheCoreScurve) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < 2000; ++c) {
    const MotionLimits l{200 + 800 * u(rng), 500 + 3000 * u(rng), 5000 + 50000 * u(rng)};
    ScurveInput si;
    si.limits = l;
    si.start_velocity = c % 3 == 0 ? 0.0 : l.max_velocity * u(rng);
    si.end_velocity = c % 5 == 0 ? 0.0 : l.max_velocity * u(rng);
    const Segmentation seg = segment_displacement(si.start_velocity, si.end_velocity, l);
    si.distance = seg.shortest_distance + 800 * u(rng) * u(rng);
    const PlanResult core = plan_scurve(si);
    ASSERT_TRUE(core.ok());
    const AxisPlanResult r = plan_axis(axis(10.0, si.start_velocity, 10.0 + si.distance, si.end_velocity, l));
    ASSERT_TRUE(r.ok()) << r.error.message;
    ASSERT_NEAR(r.profile.duration, core.profile.duration, 1e-9 * std::max(1.0, core.profile.duration)) << c;
  }
}

TEST(SynchronizedAxis, LongerDurationsArriveExactly) {
  // Lowering the cruise velocity until the duration is T; x from rest to the belt velocity.
  for (double T : {0.94, 1.0, 1.5, 3.0, 10.0}) {
    const AxisPlanResult r = plan_axis(axis(0.0, 0.0, 250.0, 150.0), T);
    ASSERT_TRUE(r.ok()) << r.error.message;
    check_profile(r.profile, T, "T=" + std::to_string(T));
    EXPECT_LE(r.profile.cruise_velocity, 450.0);
  }
  // A reversal is needed: the meeting point lies behind the start, the velocity points forward.
  const AxisPlanResult back = plan_axis(axis(0.0, 0.0, -100.0, 100.0));
  ASSERT_TRUE(back.ok());
  EXPECT_LT(back.profile.cruise_velocity, 0.0);
  check_profile(back.profile, back.profile.duration, "reversal");
  EXPECT_NEAR(back.profile.duration, brute_min_time(ref_of(back.profile.input)), 1e-9);
}

TEST(SynchronizedAxis, BlockedIntervalsAreRealAndRestFillsThem) {
  // Start and end at 450 mm/s with only 100 mm to go: slowing to a stop already needs 116 mm, so
  // anything slower than the dip profiles needs a reversal, which takes >= 1.698 s.
  const AxisMoveInput in = axis(0.0, 450.0, 100.0, 450.0);
  const AxisDurations ds = axis_durations(in);
  ASSERT_EQ(ds.count, 2);
  EXPECT_NEAR(ds.minimum(), 100.0 / 450.0, 1e-12);
  const double gap_mid = 0.5 * (ds.intervals[0].hi + ds.intervals[1].lo);
  EXPECT_FALSE(ds.contains(gap_mid));
  EXPECT_FALSE(brute_reaches(ref_of(in), gap_mid));
  EXPECT_TRUE(brute_reaches(ref_of(in), ds.intervals[1].lo + 0.1));
  const AxisPlanResult blocked = plan_axis(in, gap_mid);
  EXPECT_EQ(blocked.status, SyncStatus::DurationBlocked);
  EXPECT_EQ(blocked.error.field, "duration");
  EXPECT_NE(blocked.error.message.find("blocked"), std::string::npos);
  EXPECT_DOUBLE_EQ(ds.earliest_from(gap_mid), ds.intervals[1].lo);
  for (double T : {ds.intervals[0].hi, ds.intervals[1].lo, ds.intervals[1].lo + 0.5}) {
    const AxisPlanResult r = plan_axis(in, T);
    ASSERT_TRUE(r.ok()) << r.error.message;
    check_profile(r.profile, T, "edge");
  }
  // From rest to 400 mm/s over a little more than the direct change: the family has a gap, the
  // rest at the start fills it.
  const AxisMoveInput rest = axis(0.0, 0.0, 94.0, 400.0);
  const AxisDurations rd = axis_durations(rest);
  ASSERT_EQ(rd.count, 1);
  const double T_gap = 0.49;
  EXPECT_FALSE(brute_reaches(ref_of(rest), T_gap));  // not by the family alone
  const AxisPlanResult r = plan_axis(rest, T_gap);
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r.profile.rest_before, 0.0);
  check_profile(r.profile, T_gap, "rest fills gap");
  // Leave: from the belt velocity to rest, the rest is at the end.
  const AxisPlanResult leave = plan_axis(axis(0.0, 400.0, 94.0, 0.0), T_gap);
  ASSERT_TRUE(leave.ok());
  EXPECT_GT(leave.profile.rest_after, 0.0);
  check_profile(leave.profile, T_gap, "rest at end");
}

TEST(SynchronizedAxis, RejectsBadInput) {
  AxisPlanResult r = plan_axis(axis(0.0, 500.0, 10.0, 0.0));  // |v0| > F
  EXPECT_EQ(r.status, SyncStatus::InvalidInput);
  EXPECT_EQ(r.error.field, "start_velocity");
  EXPECT_NE(r.error.message.find("500"), std::string::npos);
  r = plan_axis(axis(0.0, 0.0, std::nan(""), 0.0));
  EXPECT_EQ(r.error.field, "target_position");
  r = plan_axis(axis(0.0, 0.0, 10.0, 0.0, MotionLimits{450.0, 0.0, 15000.0}));
  EXPECT_EQ(r.error.field.rfind("limits.max_acceleration", 0), 0u);
  r = plan_axis(axis(0.0, 0.0, 100.0, 0.0), 0.5);  // minimum is 0.7026 s
  EXPECT_EQ(r.status, SyncStatus::BelowMinimumDuration);
  EXPECT_EQ(r.error.field, "duration");
  EXPECT_NE(r.error.message.find("0.702626"), std::string::npos) << r.error.message;
  r = plan_axis(axis(0.0, 0.0, 100.0, 0.0), -1.0);
  EXPECT_EQ(r.error.field, "duration");
  const std::vector<AxisMoveInput> axes{axis(0, 0, 10, 0), axis(0, 0, 10, 900)};
  const SyncPlanResult s = plan_synchronized(axes);
  EXPECT_EQ(s.status, SyncStatus::InvalidInput);
  EXPECT_EQ(s.error.field, "axes[1].target_velocity");
  EXPECT_EQ(plan_synchronized(std::span<const AxisMoveInput>{}).error.field, "axes");
}

TEST(SynchronizedAxes, ThreeAxesArriveTogether) {
  // Intercept: x from rest to the belt velocity 150 mm/s, y and z rest to rest.
  MotionLimits z{300.0, 800.0, 10000.0};
  const std::vector<AxisMoveInput> axes{axis(-300.0, 0.0, 120.0, 150.0), axis(-350.0, 0.0, 260.0, 0.0),
                                        axis(50.0, 0.0, 20.0, 0.0, z)};
  const SyncPlanResult r = plan_synchronized(axes);
  ASSERT_TRUE(r.ok()) << r.error.message;
  double slowest = 0.0;
  for (const AxisDurations& d : r.durations) slowest = std::max(slowest, d.minimum());
  EXPECT_DOUBLE_EQ(r.profile.duration, slowest);  // all start or end at rest: no gaps
  for (std::size_t k = 0; k < axes.size(); ++k) check_profile(r.profile.axes[k], r.profile.duration, "axis " + std::to_string(k));
  // A requested later duration.
  const SyncPlanResult later = plan_synchronized(axes, slowest + 0.4);
  ASSERT_TRUE(later.ok());
  for (std::size_t k = 0; k < axes.size(); ++k) check_profile(later.profile.axes[k], slowest + 0.4, "later");
  // Too early names the axis.
  const SyncPlanResult early = plan_synchronized(axes, 0.5 * slowest);
  EXPECT_EQ(early.status, SyncStatus::BelowMinimumDuration);
  EXPECT_EQ(early.error.field.rfind("axes[", 0), 0u);
}

TEST(SynchronizedAxes, SkipsBlockedIntervals) {
  // Axis 0 has the gap (0.236, 1.698) s; axis 1 needs 0.9 s: the common duration is 1.698 s.
  const std::vector<AxisMoveInput> axes{axis(0.0, 450.0, 100.0, 450.0), axis(0.0, 0.0, 220.0, 0.0)};
  const SyncPlanResult r = plan_synchronized(axes);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_DOUBLE_EQ(r.profile.duration, r.durations[0].intervals[1].lo);
  check_profile(r.profile.axes[0], r.profile.duration, "gap axis");
  check_profile(r.profile.axes[1], r.profile.duration, "rest axis");
  const SyncPlanResult asked = plan_synchronized(axes, 1.0);
  EXPECT_EQ(asked.status, SyncStatus::DurationBlocked);
  EXPECT_EQ(asked.error.field, "axes[0].duration");
}

TEST(SynchronizedAxisProperty, MinimumTimeAndExactArrival) {
  std::mt19937_64 rng(testing::property_seed());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t cases = testing::property_cases(400);
  int blocked_seen = 0, reversal_seen = 0;
  for (std::size_t c = 0; c < cases; ++c) {
    const MotionLimits l{200 + 600 * u(rng), 500 + 2500 * u(rng), 5000 + 45000 * u(rng)};
    auto vel = [&](int mode) {
      if (mode == 0) return 0.0;
      return l.max_velocity * (2 * u(rng) - 1);
    };
    const double v0 = vel(static_cast<int>(c % 3)), vT = vel(static_cast<int>((c / 3) % 3));
    const double d = (c % 7 == 0) ? 5 * (2 * u(rng) - 1) : 600 * (2 * u(rng) - 1);
    const AxisMoveInput in = axis(100.0, v0, 100.0 + d, vT, l);
    const std::string label = "case " + std::to_string(c) + " F=" + std::to_string(l.max_velocity) + " a=" +
                              std::to_string(l.max_acceleration) + " J=" + std::to_string(l.max_jerk) +
                              " v0=" + std::to_string(v0) + " vT=" + std::to_string(vT) + " d=" + std::to_string(d);
    const AxisPlanResult r = plan_axis(in);
    ASSERT_TRUE(r.ok()) << label << " " << r.error.message;
    const double T_min = r.profile.duration;
    const double T_ref = brute_min_time(ref_of(in));
    ASSERT_NEAR(T_min, T_ref, 1e-9 * std::max(1.0, T_ref)) << label << " v0=" << v0 << " vT=" << vT << " d=" << d;
    check_profile(r.profile, T_min, label + " min");
    if (HasFatalFailure()) return;
    // A random longer duration: reachable (then exact) or blocked (then the scan confirms it,
    // unless the axis rests through it).
    const double T = T_min + (c % 2 ? 0.05 : 1.5) * u(rng);
    const AxisPlanResult rt = plan_axis(in, T);
    if (rt.ok()) {
      check_profile(rt.profile, T, label + " T");
      if (HasFatalFailure()) return;
      if (rt.profile.cruise_velocity * d < 0 || rt.profile.cruise_velocity * v0 < 0) ++reversal_seen;
    } else {
      ASSERT_EQ(rt.status, SyncStatus::DurationBlocked) << label;
      ASSERT_FALSE(brute_reaches(ref_of(in), T)) << label << " T=" << T;
      ++blocked_seen;
    }
  }
  if (cases >= 200) {
    EXPECT_GT(blocked_seen, 0);
    EXPECT_GT(reversal_seen, 0);
  }
}

}  // namespace
}  // namespace pickline::motion
