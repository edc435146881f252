// Prediction with the blended door path (issue 12, section 1; docs/prediction.md section 9):
//   * hand-derived cases: the vertical-bound pick at exactly T_up + T_down, a level-bound pick
//     whose T solves T = t_up_to_start + T_level(|EF(T)|) + t_end_to_surface with the two partial
//     times found by bisection on planned S-curves (not by the closed form the code uses), and
//     start = end = top reproducing the sequential prediction bit for bit;
//   * seeded property tests (PICKLINE_SEED / PICKLINE_CASES, tests/support/property_env.hpp):
//     proposed == exhaustive on the blended model (same status, pick time and T_total within
//     1e-6 s) over 10,000 cases by default, both regimes and both sides of G hit; the pick is in
//     time by path::blended_door_times; never later than the sequential pick; ni never earlier;
//   * validation of the arch heights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "pickline/motion/scurve.hpp"
#include "pickline/path/blended_door_path.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/prediction.hpp"
#include "property_env.hpp"
#include "random_cases.hpp"

namespace pickline::pick {
namespace {

std::uint64_t seed() { return pickline::testing::property_seed(20261215); }
std::size_t count() { return pickline::testing::property_cases(10000); }

// Time at which a rest-to-rest S-curve of `distance` (planned by plan_scurve) first reaches
// `position`, by bisection on the profile's s(t): independent of motion::rest_to_rest_time_at_position.
double time_to_reach(double distance, double position, const motion::MotionLimits& limits) {
  const auto plan = motion::plan_scurve({distance, 0.0, 0.0, limits});
  EXPECT_TRUE(plan.ok());
  double lo = 0.0, hi = plan.profile.duration;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (plan.profile.at(mid).s >= position ? hi : lo) = mid;
  }
  return hi;
}

double planned_duration(double distance, const motion::MotionLimits& limits) {
  const auto plan = motion::plan_scurve({distance, 0.0, 0.0, limits});
  EXPECT_TRUE(plan.ok());
  return plan.profile.duration;
}

// Table 1 (a): F 450 mm/s, a_max 1000 mm/s^2, J_max 15000 mm/s^3, heights 80 mm, arch 20 mm
// (25 %), v_c 100 mm/s; an area that keeps the level-move rule out of the way.
PredictionInput table1a_blended() {
  PredictionInput in;
  in.limits.level = {450.0, 1000.0, 15000.0};
  in.conveyor_velocity = 100.0;
  in.up_height = 80.0;
  in.down_height = 80.0;
  in.door = path::DoorKind::Blended;
  in.arch = {20.0, 20.0};
  in.area.base = {0.0, -400.0};
  in.area.r_min = 50.0;
  in.area.r_max = 800.0;
  in.area.x_min = -600.0;
  in.area.x_max = 600.0;
  return in;
}

TEST(BlendedPrediction, VerticalBoundPickIsAtTupPlusTdown) {
  // E = (0, -50), D = (-50, 0): |ED| = 70.7 mm < L* (136.2 mm, docs/blended-door-path.md). No
  // move is shorter than T_up + T_down = 2 x T(80 mm) = 1.2725 s (the doc's table), and at that
  // time the workpiece is at x = -50 + 100 x 1.2725 = 77.25 mm, |EF| = 92 mm < L*: the pick is
  // there, exactly at T_up + T_down, in the vertical-bound regime.
  PredictionInput in = table1a_blended();
  in.effector = {0.0, -50.0};
  in.workpiece = {-50.0, 0.0};
  const double t_vertical = 2.0 * planned_duration(80.0, in.limits.level);
  EXPECT_NEAR(t_vertical, 1.2725, 5e-5);
  for (Method m : {Method::Proposed, Method::Exhaustive, Method::Ni}) {
    const PredictionResult r = predict(in, m);
    ASSERT_TRUE(r.reachable) << to_string(m) << ": " << r.reason();
    EXPECT_NEAR(r.pick_time, t_vertical, m == Method::Exhaustive ? 1e-9 : 1e-12) << to_string(m);
    EXPECT_NEAR(r.pick_point.x, -50.0 + 100.0 * t_vertical, 1e-7) << to_string(m);
    EXPECT_EQ(r.pick_point.y, 0.0);
    EXPECT_EQ(r.door, path::DoorKind::Blended);
    EXPECT_EQ(r.regime, path::BlendedRegime::VerticalBound) << to_string(m);
    EXPECT_LT(r.level_distance, r.level_breakpoint);
    EXPECT_NEAR(r.level_breakpoint, 136.2, 0.05);
    EXPECT_NEAR(r.t_total, t_vertical, 1e-9);
    EXPECT_LE(r.wait_time, 1e-9);
  }
  // The sequential door for the same case: T_up + T_level + T_down > 2 s.
  in.door = path::DoorKind::Sequential;
  EXPECT_GT(predict(in, Method::Proposed).pick_time, 2.0);
}

TEST(BlendedPrediction, LevelBoundPickSolvesTheOffsetEquation) {
  // E = (0, -300), D = (-500, 300): a long level move (~600 mm, part III), level-bound. The pick
  // time T solves T = t_up_to_start + T_level(|E F(T)|) + t_end_to_surface (eq. (1) with
  // T_up + T_down replaced by the constant offset, eq. (17) of the paper in part III). Both
  // partial times by bisection on the planned 80 mm S-curve: t(20 mm) each (the descent is the
  // rise reversed in time).
  PredictionInput in = table1a_blended();
  in.effector = {0.0, -300.0};
  in.workpiece = {-500.0, 300.0};
  const double t_part = time_to_reach(80.0, 20.0, in.limits.level);
  const double offset = 2.0 * t_part;
  const PredictionResult r = predict(in, Method::Proposed);
  ASSERT_TRUE(r.reachable) << r.reason();
  EXPECT_EQ(r.regime, path::BlendedRegime::LevelBound);
  EXPECT_EQ(r.part, motion::Part::III);
  EXPECT_FALSE(r.at_entry);
  const double x = in.workpiece.x + in.conveyor_velocity * r.pick_time;
  EXPECT_NEAR(r.pick_point.x, x, 1e-9);
  const double h = std::hypot(x - in.effector.x, in.workpiece.y - in.effector.y);
  const double rhs = offset + planned_duration(h, in.limits.level);
  EXPECT_NEAR(r.pick_time, rhs, 1e-9);
  EXPECT_NEAR(r.t_total, rhs, 1e-9);
  // The sequential pick of the same case (3.18237205387744 s, prediction_reference_test.cpp) is
  // later: the blended move saves (T_up - t_part) + (T_down - t_part) = 0.808 s of motion time.
  PredictionInput seq = in;
  seq.door = path::DoorKind::Sequential;
  const PredictionResult s = predict(seq, Method::Proposed);
  ASSERT_TRUE(s.reachable);
  EXPECT_NEAR(s.pick_time, 3.18237205387744, 1e-9);
  const double t_up = planned_duration(80.0, in.limits.level);
  EXPECT_NEAR(2.0 * (t_up - t_part), 0.808, 5e-4);
  EXPECT_LT(r.pick_time, s.pick_time - 0.5);
  EXPECT_EQ(predict(in, Method::Exhaustive).regime, path::BlendedRegime::LevelBound);
  EXPECT_NEAR(predict(in, Method::Exhaustive).pick_time, r.pick_time, 1e-9);
  EXPECT_NEAR(predict(in, Method::Ni).pick_time, r.pick_time, 1e-9);
}

TEST(BlendedPrediction, StartEqualsEndEqualsTopIsTheSequentialPredictionExactly) {
  // h_s = L_up, h_e = L_down: t_up_to_start = T_up, t_end_to_surface = T_down, L* = 0, and the
  // time model is eq. (1) bit for bit (docs/blended-door-path.md): same status, same pick point
  // and times, for every method (no corner radius: the blended door has none).
  const auto cases = testing::random_cases(seed() + 10, std::max<std::size_t>(count() / 10, 100));
  std::size_t reachable = 0, mismatches = 0;
  for (PredictionInput seq : cases) {
    PredictionInput bl = seq;
    bl.door = path::DoorKind::Blended;
    bl.arch = {seq.up_height, seq.down_height};
    for (Method m : {Method::Proposed, Method::Exhaustive, Method::Ni}) {
      const PredictionResult a = predict(seq, m), b = predict(bl, m);
      const bool same = a.status == b.status && a.reachable == b.reachable && a.pick_time == b.pick_time &&
                        a.pick_point.x == b.pick_point.x && a.pick_point.y == b.pick_point.y &&
                        a.t_total == b.t_total && a.wait_time == b.wait_time && a.at_entry == b.at_entry;
      if (!same && ++mismatches <= 5)
        ADD_FAILURE() << to_string(m) << ": sequential " << a.reason() << " T=" << a.pick_time << " blended "
                      << b.reason() << " T=" << b.pick_time;
      if (m == Method::Proposed && a.reachable) ++reachable;
    }
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(reachable, cases.size() / 5);
}

struct BlendedStats {
  std::size_t reachable{0}, vertical_bound{0}, level_bound{0}, after_g{0}, at_entry{0}, degenerate{0};
};

// One random blended case: arch heights 25 % of the tops in a third of the cases, anywhere in
// (0, top] in another third, and small (0..10 mm) or at the top in the rest; a third of the
// cases with vertical limits of their own.
PredictionInput blended_case(std::mt19937_64& rng, PredictionInput in) {
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  in.door = path::DoorKind::Blended;
  const int kind = std::uniform_int_distribution<int>(0, 5)(rng);
  if (kind <= 1)
    in.arch = {0.25 * in.up_height, 0.25 * in.down_height};
  else if (kind <= 3)
    in.arch = {U(0.0, in.up_height), U(0.0, in.down_height)};
  else if (kind == 4)
    in.arch = {U(0.0, 10.0), U(0.0, 10.0)};
  else
    in.arch = {in.up_height, U(0.5, 1.0) * in.down_height};
  if (std::uniform_int_distribution<int>(0, 2)(rng) == 0)
    in.limits.vertical = motion::MotionLimits{U(200.0, 900.0), U(500.0, 4000.0), U(5000.0, 80000.0)};
  return in;
}

TEST(BlendedPredictionProperty, ProposedEqualsExhaustive) {
  std::mt19937_64 rng(seed());
  const auto base = testing::random_cases(seed() + 1, count());
  BlendedStats st;
  std::size_t failures = 0;
  for (const PredictionInput& b : base) {
    const PredictionInput in = blended_case(rng, b);
    ASSERT_TRUE(in.validate().ok()) << in.validate().message;
    const PredictionResult ref = predict(in, Method::Exhaustive);
    const PredictionResult got = predict(in, Method::Proposed);
    bool ok = ref.status == got.status && ref.reachable == got.reachable;
    if (ok && got.reachable) {
      ok = std::abs(ref.pick_time - got.pick_time) <= 1e-6 && std::abs(ref.t_total - got.t_total) <= 1e-6;
      ++st.reachable;
      (got.regime == path::BlendedRegime::VerticalBound ? st.vertical_bound : st.level_bound)++;
      st.at_entry += got.at_entry ? 1 : 0;
      if (got.interval >= 0 && !find_critical_points(in).intervals[static_cast<std::size_t>(got.interval)].approaching)
        ++st.after_g;
      // In time by the path library's own time model, from scratch.
      const double t_total = path::blended_door_times(got.level_distance, in.up_height, in.down_height, in.arch,
                                                      in.limits).t_total;
      ok = ok && got.pick_time >= t_total - 1e-9 && std::abs(got.t_total - t_total) <= 1e-12 * (1.0 + t_total);
      if (in.arch.start_height == in.up_height) ++st.degenerate;
    }
    if (!ok && ++failures <= 5)
      ADD_FAILURE() << "E=(" << in.effector.x << "," << in.effector.y << ") D=(" << in.workpiece.x << ","
                    << in.workpiece.y << ") up=" << in.up_height << " down=" << in.down_height
                    << " h_s=" << in.arch.start_height << " h_e=" << in.arch.end_height << "\n exhaustive: "
                    << ref.reason() << " T=" << ref.pick_time << " T_total=" << ref.t_total
                    << "\n proposed: " << got.reason() << " T=" << got.pick_time << " T_total=" << got.t_total;
  }
  EXPECT_EQ(failures, 0u) << "of " << base.size() << " cases";
  // Both regimes and both sides of G must be exercised.
  EXPECT_GT(st.reachable, base.size() / 5);
  EXPECT_GT(st.vertical_bound, base.size() / 200);
  EXPECT_GT(st.level_bound, base.size() / 10);
  EXPECT_GT(st.after_g, 0u);
  EXPECT_GT(st.at_entry, 0u);
  std::printf("[ info ] %zu blended cases: %zu reachable (%zu vertical-bound, %zu level-bound, %zu after G, %zu at "
              "an entry, %zu with h_s = L_up)\n",
              base.size(), st.reachable, st.vertical_bound, st.level_bound, st.after_g, st.at_entry, st.degenerate);
}

TEST(BlendedPredictionProperty, NeverLaterThanSequentialAndNiNeverEarlier) {
  // T_total(blended) <= T_total(eq. (1)) for every distance (r = 0), so the earliest feasible pick
  // is never later; ni (one Newton root) is never earlier than the optimum.
  std::mt19937_64 rng(seed() + 2);
  const auto base = testing::random_cases(seed() + 3, std::max<std::size_t>(count() / 4, 100));
  std::size_t both = 0, faster = 0, ni_checked = 0;
  for (const PredictionInput& seq : base) {
    const PredictionInput in = blended_case(rng, seq);
    PredictionInput seq_same_limits = seq;
    seq_same_limits.limits = in.limits;
    const PredictionResult s = predict(seq_same_limits, Method::Proposed);
    const PredictionResult b = predict(in, Method::Proposed);
    if (s.reachable) {
      EXPECT_TRUE(b.reachable) << b.reason();  // the sequential pick is feasible for the blended door too
      if (b.reachable) {
        ++both;
        EXPECT_LE(b.pick_time, s.pick_time + 1e-9);
        // Strictly earlier when the arch is below the top at both ends (the clearance plane is
        // then below it: T_total(blended) < eq. (1) at every distance) and the sequential pick is
        // a root inside a stretch (not a wait at its start): g(blended) > 0 there.
        if (!s.at_entry && in.arch.start_height < in.up_height && in.arch.end_height < in.down_height) {
          EXPECT_LT(b.pick_time, s.pick_time);
          ++faster;
        }
      }
    }
    const PredictionResult n = predict(in, Method::Ni);
    if (n.reachable && b.reachable) {
      ++ni_checked;
      EXPECT_GE(n.pick_time, b.pick_time - 1e-6);
    }
  }
  EXPECT_GT(both, base.size() / 5);
  EXPECT_GT(faster, both / 10);
  EXPECT_GT(ni_checked, 0u);
}

TEST(BlendedPrediction, ArchHeightsAreValidated) {
  PredictionInput in = table1a_blended();
  in.effector = {0.0, -300.0};
  in.workpiece = {-500.0, 300.0};
  in.arch.start_height = 80.5;
  PredictionResult r = predict(in);
  EXPECT_EQ(r.status, PredictionStatus::InvalidInput);
  EXPECT_EQ(r.error.field, "arch.start_height");
  EXPECT_NE(r.error.message.find("[0, 80]"), std::string::npos) << r.error.message;
  EXPECT_NE(r.error.message.find("80.5"), std::string::npos) << r.error.message;
  in.arch = {20.0, -1.0};
  r = predict(in);
  EXPECT_EQ(r.error.field, "arch.end_height");
  in.arch = {20.0, std::nan("")};
  EXPECT_EQ(predict(in).error.field, "arch.end_height");
  // The sequential door does not use (or check) them.
  in.door = path::DoorKind::Sequential;
  EXPECT_TRUE(predict(in).reachable);
}

}  // namespace
}  // namespace pickline::pick
