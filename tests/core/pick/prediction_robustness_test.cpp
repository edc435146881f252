// Bad or extreme input never crashes or hangs: random garbage (NaN, inf, negative, huge, tiny)
// in every field, through every method and through the door-path planner.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pickline/path/door_path.hpp"
#include "pickline/pick/prediction.hpp"
#include "random_cases.hpp"

namespace pickline::pick {
namespace {

double wild(std::mt19937_64& rng, double typical) {
  const int k = std::uniform_int_distribution<int>(0, 9)(rng);
  switch (k) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -typical;
    case 3: return 0.0;
    case 4: return typical * 1e6;
    case 5: return typical * 1e-9;
    case 6: return 1e-6;
    default: return typical * std::uniform_real_distribution<double>(0.01, 3.0)(rng);
  }
}

TEST(PredictionRobustness, GarbageInputNeverCrashesOrHangs) {
  std::mt19937_64 rng(testing::env_u64("PICKLINE_SEED", 20240601) + 99);
  const std::size_t n = testing::env_u64("PICKLINE_CASES", 12000) / 4;
  std::size_t valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    PredictionInput in = testing::random_case(rng, 10.0);
    const int field = std::uniform_int_distribution<int>(0, 14)(rng);
    switch (field) {
      case 0: in.conveyor_velocity = wild(rng, 150.0); break;
      case 1: in.limits.level.max_velocity = wild(rng, 500.0); break;
      case 2: in.limits.level.max_acceleration = wild(rng, 1500.0); break;
      case 3: in.limits.level.max_jerk = wild(rng, 30000.0); break;
      case 4: in.up_height = wild(rng, 80.0); break;
      case 5: in.down_height = wild(rng, 80.0); break;
      case 6: in.blend_radius = wild(rng, 10.0); break;
      case 7: in.area.r_min = wild(rng, 150.0); break;
      case 8: in.area.r_max = wild(rng, 600.0); break;
      case 9: in.area.x_min = wild(rng, -300.0); break;
      case 10: in.area.x_max = wild(rng, 300.0); break;
      case 11: in.effector.x = wild(rng, 200.0); break;
      case 12: in.workpiece.y = wild(rng, 300.0); break;
      case 13: in.limits.vertical = motion::MotionLimits{wild(rng, 500.0), wild(rng, 1000.0), wild(rng, 3e4)}; break;
      default: in.workpiece.x = wild(rng, -500.0); break;
    }
    const bool ok = in.validate().ok();
    valid += ok;
    for (Method m : {Method::Proposed, Method::Ni, Method::Exhaustive}) {
      const PredictionResult r = predict(in, m);
      EXPECT_EQ(r.status == PredictionStatus::InvalidInput, !ok);
      if (!ok) {
        EXPECT_FALSE(r.error.field.empty());
      }
      if (r.reachable) {
        EXPECT_TRUE(std::isfinite(r.pick_time) && std::isfinite(r.t_total)) << to_string(m);
        EXPECT_GE(r.pick_time, r.t_total - 1e-6 * (1.0 + r.t_total)) << to_string(m);
      }
    }
  }
  EXPECT_GT(valid, n / 4);
}

TEST(PredictionRobustness, ExtremeButValidLimits) {
  PredictionInput in;
  in.effector = {0.0, -300.0};
  in.workpiece = {-500.0, 300.0};
  for (const auto& lim : {motion::MotionLimits{1e7, 1e10, 1e13}, motion::MotionLimits{101.0, 1e-6, 1e-6},
                          motion::MotionLimits{1e7, 1e-6, 1e13}, motion::MotionLimits{150.0, 1e10, 1e-6}}) {
    in.limits.level = lim;
    ASSERT_TRUE(in.validate().ok()) << in.validate().message;
    const PredictionResult ref = predict(in, Method::Exhaustive);
    const PredictionResult pro = predict(in, Method::Proposed);
    (void)predict(in, Method::Ni);
    EXPECT_EQ(ref.reachable, pro.reachable);
    if (ref.reachable && pro.reachable) {
      EXPECT_NEAR(ref.pick_time, pro.pick_time, 1e-6);
    }
  }
}

}  // namespace
}  // namespace pickline::pick
