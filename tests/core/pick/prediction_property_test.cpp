// Property tests: proposed == exhaustive on seeded random cases over the ranges of Tables 1 and
// 2 (T_total and pick time within 1e-6 s, same reachability), the planned door path puts the
// effector above the workpiece at the pick instant, and the pick is the earliest feasible one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pickline/path/door_path.hpp"
#include "pickline/pick/prediction.hpp"
#include "random_cases.hpp"

namespace pickline::pick {
namespace {

using testing::env_u64;
using testing::random_cases;

std::uint64_t seed() { return env_u64("PICKLINE_SEED", 20240601); }
std::size_t count() { return static_cast<std::size_t>(env_u64("PICKLINE_CASES", 12000)); }

std::string describe(const PredictionInput& in) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "E=(%.17g,%.17g) D=(%.17g,%.17g) vc=%.17g F=%.17g a=%.17g J=%.17g up=%.17g down=%.17g r=%.17g "
                "area base=(%g,%g) r=[%.17g,%.17g] x=[%.17g,%.17g]",
                in.effector.x, in.effector.y, in.workpiece.x, in.workpiece.y, in.conveyor_velocity,
                in.limits.level.max_velocity, in.limits.level.max_acceleration, in.limits.level.max_jerk,
                in.up_height, in.down_height, in.blend_radius, in.area.base.x, in.area.base.y, in.area.r_min,
                in.area.r_max, in.area.x_min, in.area.x_max);
  return buf;
}

void expect_agreement(const std::vector<PredictionInput>& cases, std::size_t& reachable_count,
                      std::size_t& lower_near_e) {
  std::size_t failures = 0;
  for (const PredictionInput& in : cases) {
    ASSERT_TRUE(in.validate().ok()) << in.validate().message;
    const PredictionResult ref = predict(in, Method::Exhaustive);
    const PredictionResult got = predict(in, Method::Proposed);
    bool ok = ref.reachable == got.reachable && ref.status == got.status;
    if (ok && ref.reachable) {
      ok = std::abs(ref.t_total - got.t_total) <= 1e-6 && std::abs(ref.pick_time - got.pick_time) <= 1e-6;
      ++reachable_count;
      const CriticalPoints cp = find_critical_points(in);
      if (got.interval >= 0) {
        const PickInterval& iv = cp.intervals[static_cast<std::size_t>(got.interval)];
        if (!iv.approaching && iv.part != motion::Part::III) ++lower_near_e;
      }
    }
    if (!ok && ++failures <= 5) {
      ADD_FAILURE() << describe(in) << "\n exhaustive: " << ref.reason() << " T=" << ref.pick_time
                    << " T_total=" << ref.t_total << "\n proposed: " << got.reason() << " T=" << got.pick_time
                    << " T_total=" << got.t_total;
    }
  }
  EXPECT_EQ(failures, 0u) << "of " << cases.size() << " cases";
}

TEST(PredictionProperty, ProposedEqualsExhaustive) {
  const auto cases = random_cases(seed(), count());
  std::size_t reachable = 0, lower_near_e = 0;
  expect_agreement(cases, reachable, lower_near_e);
  // The generator must exercise both outcomes and picks after G in parts I / II, where
  // Appendix 1's one-root argument does not hold.
  EXPECT_GT(reachable, cases.size() / 5);
  EXPECT_LT(reachable, cases.size());
  EXPECT_GT(lower_near_e, 0u);
  std::printf("[ info ] %zu cases, %zu reachable, %zu picks after G in part I/II\n", cases.size(), reachable,
              lower_near_e);
}

TEST(PredictionProperty, ProposedEqualsExhaustiveWithCornerArcs) {
  const auto cases = random_cases(seed() + 1, count() / 4, 30.0);
  std::size_t reachable = 0, lower_near_e = 0;
  expect_agreement(cases, reachable, lower_near_e);
  EXPECT_GT(reachable, 0u);
}

TEST(PredictionProperty, PickIsFeasibleAndEarliest) {
  const auto cases = random_cases(seed() + 2, count() / 4);
  for (const PredictionInput& in : cases) {
    const PredictionResult r = predict(in, Method::Proposed);
    if (!r.reachable) continue;
    const double rb = std::hypot(r.pick_point.x - in.area.base.x, r.pick_point.y - in.area.base.y);
    ASSERT_TRUE(rb >= in.area.r_min - 1e-9 && rb <= in.area.r_max + 1e-9 &&
                r.pick_point.x >= in.area.x_min - 1e-9 && r.pick_point.x <= in.area.x_max + 1e-9)
        << describe(in);
    // Feasible: the robot is there no later than the workpiece.
    EXPECT_GE(r.pick_time - r.t_total, -1e-9) << describe(in);
    EXPECT_NEAR(r.pick_time, r.t_total + r.wait_time, 1e-12);
    // Earliest: 1 ms earlier the workpiece is either outside the area or unreachable in time.
    const double t = r.pick_time - 1e-3;
    const Point2 f{in.workpiece.x + in.conveyor_velocity * t, in.workpiece.y};
    if (t >= 0.0 && in.area.contains(f)) {
      const double h = std::hypot(f.x - in.effector.x, f.y - in.effector.y);
      const auto dt = path::door_times(h, in.up_height, in.down_height, in.blend_radius, in.limits);
      EXPECT_LT(t, dt.t_total) << describe(in);
    }
  }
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
    EXPECT_NEAR(last.x, wx, 0.05) << describe(in);
    EXPECT_NEAR(last.y, in.workpiece.y, 0.05) << describe(in);
    EXPECT_NEAR(last.z, in.up_height - in.down_height, 1e-9);
    EXPECT_NEAR(t_pick, r.pick_time, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 10u);
}

TEST(PredictionProperty, NiIsNeverEarlierThanTheOptimum) {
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
      if (!ni.reachable) ++missed;
      else if (ni.pick_time > ref.pick_time + 1e-6) ++later;
      else ++same;
      if (ni.status == PredictionStatus::NoConvergence) ++no_conv;
    }
    if (ni.reachable) {
      EXPECT_GE(ni.pick_time - ni.t_total, -1e-8) << describe(in);
      ASSERT_TRUE(ref.reachable) << describe(in);
      EXPECT_GE(ni.pick_time, ref.pick_time - 1e-6) << describe(in);
    }
  }
  std::printf("[ info ] ni vs exhaustive on %zu reachable cases: %zu same, %zu later, %zu missed (%zu no "
              "convergence); mean evaluations ni %.2f, proposed %.2f\n",
              ref_reachable, same, later, missed, no_conv,
              static_cast<double>(ni_iter) / static_cast<double>(std::max<std::size_t>(ref_reachable, 1)),
              static_cast<double>(pro_iter) / static_cast<double>(std::max<std::size_t>(ref_reachable, 1)));
}

}  // namespace
}  // namespace pickline::pick
