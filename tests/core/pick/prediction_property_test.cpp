// Property tests on seeded random cases over the ranges of Tables 1 and 2, with the level-move
// rule (inner circle always; q1 / q2 limits when the case describes the arm):
//   * proposed == exhaustive (same status, T_total and pick time within 1e-6 s), and the rule
//     really bites: in a stated share of the cases the earliest pick in time is blocked, by the
//     independent check of level_move_reference.hpp;
//   * the pick is feasible and the earliest: an independent scan finds no clearly feasible pick
//     at any earlier time (and none at all when the prediction says unreachable);
//   * the planned door path puts the effector above the workpiece at the pick instant (1e-6 mm);
//   * ni is never earlier than the optimum, and does not converge in a bounded share of cases.
// Seed and count: PICKLINE_SEED, PICKLINE_CASES (tests/support/property_env.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "level_move_reference.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/prediction.hpp"
#include "property_env.hpp"
#include "random_cases.hpp"

namespace pickline::pick {
namespace {

using testing::random_cases;

std::uint64_t seed() { return pickline::testing::property_seed(20240601); }
std::size_t count() { return pickline::testing::property_cases(12000); }

std::string describe(const PredictionInput& in) {
  char buf[1024];
  int n =
      std::snprintf(buf, sizeof buf,
                    "E=(%.17g,%.17g) D=(%.17g,%.17g) vc=%.17g F=%.17g a=%.17g J=%.17g up=%.17g down=%.17g "
                    "r=%.17g area base=(%g,%g) r=[%.17g,%.17g] x=[%.17g,%.17g]",
                    in.effector.x, in.effector.y, in.workpiece.x, in.workpiece.y, in.conveyor_velocity,
                    in.limits.level.max_velocity, in.limits.level.max_acceleration, in.limits.level.max_jerk,
                    in.up_height, in.down_height, in.blend_radius, in.area.base.x, in.area.base.y,
                    in.area.r_min, in.area.r_max, in.area.x_min, in.area.x_max);
  if (in.arm && n > 0 && static_cast<std::size_t>(n) < sizeof buf) {
    const LevelMoveArm& a = *in.arm;
    std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n),
                  " arm yaw=%.17g a=(%.17g,%.17g) q1=[%.17g,%.17g] q2=[%.17g,%.17g] elbow=%s hint=%.17g",
                  a.yaw, a.link_lengths[0], a.link_lengths[1], a.q1.min, a.q1.max, a.q2.min, a.q2.max,
                  a.elbow == kinematics::Elbow::Positive ? "+" : "-", a.q1_hint);
  }
  return buf;
}

bool is_blocked_status(PredictionStatus s) {
  return s == PredictionStatus::LevelMoveEntersInnerCircle || s == PredictionStatus::LevelMoveBreaksQ2Limit ||
         s == PredictionStatus::LevelMoveBreaksQ1Limit;
}

PredictionStatus status_of(LevelMoveBlock b) {
  switch (b) {
    case LevelMoveBlock::InnerCircle:
      return PredictionStatus::LevelMoveEntersInnerCircle;
    case LevelMoveBlock::JointQ2:
      return PredictionStatus::LevelMoveBreaksQ2Limit;
    case LevelMoveBlock::JointQ1:
      return PredictionStatus::LevelMoveBreaksQ1Limit;
    case LevelMoveBlock::None:
      break;
  }
  return PredictionStatus::TooLate;
}

struct AgreementStats {
  std::size_t reachable{0}, lower_near_e{0}, in_time{0}, bites{0}, with_arm{0};
  std::array<std::size_t, 4> bites_by_cause{};  // indexed by LevelMoveBlock
  std::size_t blocked_status{0};
};

AgreementStats expect_agreement(const std::vector<PredictionInput>& cases) {
  AgreementStats st;
  std::size_t failures = 0;
  for (const PredictionInput& in : cases) {
    EXPECT_TRUE(in.validate().ok()) << in.validate().message;
    st.with_arm += in.arm ? 1 : 0;
    const PredictionResult ref = predict(in, Method::Exhaustive);
    const PredictionResult got = predict(in, Method::Proposed);
    bool ok = ref.reachable == got.reachable && ref.status == got.status;
    if (ok && ref.reachable) {
      ok = std::abs(ref.t_total - got.t_total) <= 1e-6 && std::abs(ref.pick_time - got.pick_time) <= 1e-6;
      ++st.reachable;
      const CriticalPoints cp = find_critical_points(in);
      if (got.interval >= 0) {
        const PickInterval& iv = cp.intervals[static_cast<std::size_t>(got.interval)];
        if (!iv.approaching && iv.part != motion::Part::III) ++st.lower_near_e;
      }
    }
    st.blocked_status += is_blocked_status(got.status) ? 1 : 0;
    // Does the rule bite? The earliest pick in time without it, checked independently.
    const double t0 = testing::earliest_in_time(in);
    if (t0 >= 0.0) {
      ++st.in_time;
      const testing::IndependentVerdict v =
          testing::independent_level_move(in, testing::workpiece_at(in, t0));
      if (v.clearly_blocked) {
        ++st.bites;
        ++st.bites_by_cause[static_cast<std::size_t>(v.cause)];
        // Then the prediction is later than t0, or it says why there is none: the rule blocking t0.
        if (got.reachable)
          ok = ok && got.pick_time > t0;
        else
          ok = ok && (v.cause_sure ? got.status == status_of(v.cause) : is_blocked_status(got.status));
      } else if (v.clearly_clear) {
        // Not blocked: the rule must not have changed the pick (t0 itself is feasible).
        ok = ok && got.reachable && std::abs(got.pick_time - t0) <= 1e-6;
      }
    }
    if (!ok && ++failures <= 5) {
      ADD_FAILURE() << describe(in) << "\n exhaustive: " << ref.reason() << " T=" << ref.pick_time
                    << " T_total=" << ref.t_total << "\n proposed: " << got.reason() << " T=" << got.pick_time
                    << " T_total=" << got.t_total << "\n earliest in time without the rule: " << t0;
    }
  }
  EXPECT_EQ(failures, 0u) << "of " << cases.size() << " cases";
  return st;
}

TEST(PredictionProperty, ProposedEqualsExhaustive) {
  const auto cases = random_cases(seed(), count());
  const AgreementStats st = expect_agreement(cases);
  // The generator must exercise both outcomes and picks after G in parts I / II, where
  // Appendix 1's one-root argument does not hold.
  EXPECT_GT(st.reachable, cases.size() / 5);
  EXPECT_LT(st.reachable, cases.size());
  EXPECT_GT(st.lower_near_e, 0u);
  // The level-move rule must bite in a good share of the cases that have a pick in time: the
  // earliest such pick is blocked (independent check). Measured with the default seed: 36 % of
  // them (inner circle 25 %, q2 5 %, q1 7 %); asserted: >= 20 %, and each rule in >= 1 %.
  const double share =
      static_cast<double>(st.bites) / static_cast<double>(std::max<std::size_t>(st.in_time, 1));
  EXPECT_GE(share, 0.20) << st.bites << " of " << st.in_time;
  for (LevelMoveBlock b : {LevelMoveBlock::InnerCircle, LevelMoveBlock::JointQ2, LevelMoveBlock::JointQ1})
    EXPECT_GE(st.bites_by_cause[static_cast<std::size_t>(b)], st.in_time / 100) << to_string(b);
  EXPECT_GT(st.blocked_status, 0u);
  std::printf(
      "[ info ] %zu cases (%zu with the arm), %zu reachable, %zu picks after G in part I/II; rule bites in "
      "%zu of %zu cases with a pick in time (%.1f %%: inner circle %zu, q2 %zu, q1 %zu); %zu unreachable "
      "because of it\n",
      cases.size(), st.with_arm, st.reachable, st.lower_near_e, st.bites, st.in_time, 100.0 * share,
      st.bites_by_cause[1], st.bites_by_cause[2], st.bites_by_cause[3], st.blocked_status);
}

TEST(PredictionProperty, ProposedEqualsExhaustiveWithCornerArcs) {
  const auto cases = random_cases(seed() + 1, count() / 4, 30.0);
  const AgreementStats st = expect_agreement(cases);
  EXPECT_GT(st.reachable, 0u);
  EXPECT_GT(st.bites, 0u);
}

TEST(PredictionProperty, PickIsFeasibleAndEarliest) {
  const auto cases = random_cases(seed() + 2, count() / 4);
  std::size_t reachable = 0, waits_after_block = 0, unreachable_checked = 0;
  for (const PredictionInput& in : cases) {
    const PredictionResult r = predict(in, Method::Proposed);
    if (r.status == PredictionStatus::InvalidInput) {
      ADD_FAILURE() << r.reason();
      continue;
    }
    if (!r.reachable) {
      if (r.status == PredictionStatus::NoIntersection || r.status == PredictionStatus::AlreadyPassed)
        continue;
      // Unreachable: no clearly feasible pick anywhere in the area.
      ++unreachable_checked;
      const double t = testing::first_clearly_feasible(in, 0.0, testing::window_exit_time(in));
      EXPECT_LT(t, 0.0) << "feasible pick at T = " << t << " missed (" << r.reason() << ")\n" << describe(in);
      continue;
    }
    ++reachable;
    // Inside the area, in time, and the level move not blocked (independent check).
    EXPECT_TRUE(testing::inside_area(in, r.pick_point, -1e-9)) << describe(in);
    EXPECT_GE(r.pick_time - r.t_total, -1e-9) << describe(in);
    EXPECT_NEAR(r.pick_time, r.t_total + r.wait_time, 1e-12);
    const testing::IndependentVerdict v = testing::independent_level_move(in, r.pick_point);
    EXPECT_FALSE(v.clearly_blocked) << "level move blocked: " << to_string(v.cause) << "\n" << describe(in);
    // Earliest: at no earlier time is a pick clearly feasible (scan of [0, T - 1e-7 s]).
    const double t = testing::first_clearly_feasible(in, 0.0, r.pick_time - 1e-7);
    EXPECT_LT(t, 0.0) << "earlier feasible pick at T = " << t << " < " << r.pick_time << "\n" << describe(in);
    if (r.at_entry && testing::time_slack(in, std::max(r.pick_time - 1e-3, 0.0)) > 0.0 &&
        testing::inside_area(in, testing::workpiece_at(in, r.pick_time - 1e-3), 0.0))
      ++waits_after_block;  // the robot waits where the level move becomes clear
  }
  EXPECT_GT(reachable, cases.size() / 5);
  EXPECT_GT(waits_after_block, 0u);
  EXPECT_GT(unreachable_checked, 0u);
  std::printf("[ info ] %zu reachable (%zu wait where the level move clears), %zu unreachable checked\n",
              reachable, waits_after_block, unreachable_checked);
}

TEST(PredictionProperty, DoorPathPutsEffectorAboveWorkpieceAtPick) {
  const auto cases = random_cases(seed() + 3, std::max<std::size_t>(count() / 40, 50), 20.0);
  std::size_t checked = 0;
  for (const PredictionInput& in : cases) {
    const PredictionResult r = predict(in, Method::Proposed);
    if (!r.reachable) continue;
    const path::DoorPathResult plan = path::plan_door_path(door_path_for(in, r, 0.0));
    ASSERT_TRUE(plan.ok()) << plan.error.message;
    EXPECT_NEAR(plan.path.times.t_total, r.t_total, 1e-9) << describe(in);
    // Simulate at 1 ms; the robot starts after the wait so that it arrives at the pick instant.
    const std::vector<path::PathSample> samples = plan.path.sample(1e-3);
    ASSERT_FALSE(samples.empty());
    const path::PathSample& last = samples.back();
    const double t_pick = r.wait_time + last.t;
    const double wx = in.workpiece.x + in.conveyor_velocity * t_pick;
    // docs/prediction.md: the path ends on the workpiece to rounding (~1e-9 mm).
    EXPECT_NEAR(last.x, wx, 1e-6) << describe(in);
    EXPECT_NEAR(last.y, in.workpiece.y, 1e-6) << describe(in);
    EXPECT_NEAR(last.z, in.up_height - in.down_height, 1e-9);
    EXPECT_NEAR(t_pick, r.pick_time, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 10u);
}

TEST(PredictionProperty, NiIsNeverEarlierThanTheOptimumAndRarelyFails) {
  const auto cases = random_cases(seed() + 4, count());
  std::size_t same = 0, later = 0, missed = 0, no_conv = 0, ref_reachable = 0;
  long ni_iter = 0, pro_iter = 0;
  for (const PredictionInput& in : cases) {
    const PredictionResult ref = predict(in, Method::Exhaustive);
    const PredictionResult ni = predict(in, Method::Ni);
    const PredictionResult pro = predict(in, Method::Proposed);
    if (ref.reachable) {
      ++ref_reachable;
      ni_iter += ni.iterations;
      pro_iter += pro.iterations;
      if (!ni.reachable)
        ++missed;
      else if (ni.pick_time > ref.pick_time + 1e-6)
        ++later;
      else
        ++same;
      if (ni.status == PredictionStatus::NoConvergence) ++no_conv;
    }
    if (ni.reachable) {
      EXPECT_GE(ni.pick_time - ni.t_total, -1e-8) << describe(in);
      ASSERT_TRUE(ref.reachable) << describe(in);
      EXPECT_GE(ni.pick_time, ref.pick_time - 1e-6) << describe(in);
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(ref_reachable, 1));
  // docs/prediction.md measures ni's non-convergence at ~2 % of the reachable cases (3 x 50,000
  // cases). With ~7,000 reachable cases here the binomial standard deviation of that share is
  // ~0.17 %, so [0.5 %, 3.5 %] is a > 5 sigma band: outside it ni has changed. It must also find
  // the optimum in the large majority of cases (>= 95 %).
  EXPECT_GE(static_cast<double>(no_conv) / n, 0.005) << no_conv << " of " << ref_reachable;
  EXPECT_LE(static_cast<double>(no_conv) / n, 0.035) << no_conv << " of " << ref_reachable;
  EXPECT_GE(static_cast<double>(same) / n, 0.95) << same << " of " << ref_reachable;
  std::printf(
      "[ info ] ni vs exhaustive on %zu reachable cases: %zu same, %zu later, %zu missed (%zu no "
      "convergence, %.2f %%); mean evaluations ni %.2f, proposed %.2f\n",
      ref_reachable, same, later, missed, no_conv, 100.0 * static_cast<double>(no_conv) / n,
      static_cast<double>(ni_iter) / n, static_cast<double>(pro_iter) / n);
}

}  // namespace
}  // namespace pickline::pick
