#pragma once
// Seeded random prediction problems over the ranges of the paper's Tables 1 and 2, shared by the
// property tests and (a copy in) the benchmark. Seed and count come from PICKLINE_SEED and
// PICKLINE_CASES.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "../../support/property_env.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::pick::testing {

// PICKLINE_SEED / PICKLINE_CASES through the one strict parser of tests/support/property_env.hpp
// (junk is refused loudly there, never replaced by the default).
inline std::uint64_t env_u64(const char* name, std::uint64_t fallback) {
  if (std::string(name) == "PICKLINE_CASES") return pickline::testing::property_cases(fallback);
  return pickline::testing::property_seed(fallback);
}

//! Ranges: F 400..700 mm/s, a_max 1000..2000 mm/s^2, J_max 15000..50000 mm/s^3 (Tables 1, 2),
//! v_c 100..200 mm/s, L_up / L_down 60..150 mm. Workspace annulus around the origin, window
//! [x_min, x_max]; the effector anywhere in the annulus (also over the belt, to reach the
//! non-monotone region near E), the workpiece upstream of or inside the window, any lane.
//! The level-move rule: lanes on the far side of the base make the line E -> F cross the inner
//! circle; half of the cases describe the arm (random SCARA at the origin, any yaw, q1 ranges
//! +-1.4..3.4 rad, so some wider than 2 pi, q2 ranges +-2.3..2.9 rad, not always symmetric,
//! either elbow), with the effector placed by forward kinematics inside the joint limits and the
//! area annulus taken from the arm's workspace, so q1 / q2 limits bite too.
inline PredictionInput random_case(std::mt19937_64& rng, double blend_radius_max = 0.0) {
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  PredictionInput in;
  in.limits.level.max_velocity = U(400.0, 700.0);
  in.limits.level.max_acceleration = U(1000.0, 2000.0);
  in.limits.level.max_jerk = U(15000.0, 50000.0);
  in.conveyor_velocity = U(100.0, 200.0);
  in.up_height = U(60.0, 150.0);
  in.down_height = U(60.0, 150.0);
  in.blend_radius = blend_radius_max > 0.0 ? U(0.0, blend_radius_max) : 0.0;
  in.area.base = {0.0, 0.0};
  in.area.x_min = U(-450.0, -150.0);
  in.area.x_max = U(150.0, 450.0);
  const bool with_arm = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
  if (!with_arm) {
    in.area.r_min = U(100.0, 200.0);
    in.area.r_max = U(500.0, 700.0);
    const double rho = U(in.area.r_min, in.area.r_max);
    const double phi = U(-std::numbers::pi, std::numbers::pi);
    in.effector = {rho * std::cos(phi), rho * std::sin(phi)};
  } else {
    LevelMoveArm arm;
    arm.base = {0.0, 0.0};
    arm.yaw = U(-std::numbers::pi, std::numbers::pi);
    const double a1 = U(250.0, 400.0), a2 = U(200.0, 330.0);
    arm.link_lengths = {a1, a2};
    const double q1_centre = U(-0.3, 0.3), q1_half = U(1.4, 3.4);
    arm.q1 = {q1_centre - q1_half, q1_centre + q1_half};
    arm.q2 = {-U(2.3, 2.9), U(2.3, 2.9)};
    const bool positive = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
    arm.elbow = positive ? kinematics::Elbow::Positive : kinematics::Elbow::Negative;
    // Annulus of both elbows, as kinematics::workspace gives it (q2 ranges contain 0).
    const double q2_abs = std::max(-arm.q2.min, arm.q2.max);
    in.area.r_min = std::sqrt(a1 * a1 + a2 * a2 + 2.0 * a1 * a2 * std::cos(q2_abs));
    in.area.r_max = a1 + a2;
    // The effector by forward kinematics, inside the limits with the chosen elbow.
    const double q1 = U(arm.q1.min + 0.05, arm.q1.max - 0.05);
    const double q2 = positive ? U(0.3, arm.q2.max - 0.05) : -U(0.3, -arm.q2.min - 0.05);
    const double t1 = arm.yaw + q1, t12 = t1 + q2;
    in.effector = {a1 * std::cos(t1) + a2 * std::cos(t12), a1 * std::sin(t1) + a2 * std::sin(t12)};
    arm.q1_hint = q1;
    in.arm = arm;
  }
  const double lane = std::uniform_int_distribution<int>(0, 3)(rng);
  // One case in four puts the workpiece in the effector's lane (passes right under E).
  const double y = lane == 0 ? in.effector.y + U(-15.0, 15.0) : U(-in.area.r_max * 1.05, in.area.r_max * 1.05);
  in.workpiece = {U(-1000.0, 300.0), y};
  return in;
}

inline std::vector<PredictionInput> random_cases(std::uint64_t seed, std::size_t count,
                                                 double blend_radius_max = 0.0) {
  std::mt19937_64 rng(seed);
  std::vector<PredictionInput> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(random_case(rng, blend_radius_max));
  return out;
}

}  // namespace pickline::pick::testing
